"""Forward-mode dual numbers in the two spatial directions: a field's value and (∂_x, ∂_y).

A constitutive expression evaluated on :class:`Dual` numbers yields its value and its exact
spatial derivatives at a point (:func:`coefficients.field_equations.rhs` takes the divergences
∇·P, ∇·q so).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Number = np.ndarray | float


@dataclass(frozen=True)
class Dual:
    """First-order jet of a field at a point: value v and spatial derivatives (dx, dy).

    Arithmetic follows the product and chain rules, so a constitutive expression evaluated on
    duals yields its value and its exact ∂_x, ∂_y at that point.

    Attributes:
        v: value (array).
        dx: ∂_x of the value.
        dy: ∂_y of the value.
    """

    v: np.ndarray
    dx: np.ndarray
    dy: np.ndarray

    @staticmethod
    def _lift(other: Dual | Number) -> Dual:
        if isinstance(other, Dual):
            return other
        zero = np.zeros_like(np.asarray(other, dtype=float))
        return Dual(np.asarray(other, dtype=float), zero, zero)

    def __add__(self, other: Dual | Number) -> Dual:
        o = Dual._lift(other)
        return Dual(self.v + o.v, self.dx + o.dx, self.dy + o.dy)

    __radd__ = __add__

    def __neg__(self) -> Dual:
        return Dual(-self.v, -self.dx, -self.dy)

    def __sub__(self, other: Dual | Number) -> Dual:
        return self + (-Dual._lift(other))

    def __rsub__(self, other: Dual | Number) -> Dual:
        return Dual._lift(other) - self

    def __mul__(self, other: Dual | Number) -> Dual:
        if not isinstance(other, Dual):
            return Dual(self.v * other, self.dx * other, self.dy * other)
        return Dual(
            self.v * other.v,
            self.dx * other.v + self.v * other.dx,
            self.dy * other.v + self.v * other.dy,
        )

    __rmul__ = __mul__

    def __truediv__(self, other: Dual | Number) -> Dual:
        if not isinstance(other, Dual):
            return Dual(self.v / other, self.dx / other, self.dy / other)
        return self * other.reciprocal()

    def __rtruediv__(self, other: Dual | Number) -> Dual:
        return self.reciprocal() * other

    def reciprocal(self) -> Dual:
        """1/f."""
        return self.apply(1.0 / self.v, -1.0 / self.v**2)

    def __pow__(self, exponent: float) -> Dual:
        """f^a for real a (needs f > 0 for non-integer a)."""
        return self.apply(self.v**exponent, exponent * self.v ** (exponent - 1.0))

    def apply(self, value: np.ndarray, derivative: np.ndarray) -> Dual:
        """Chain rule: the dual of h(f) given h(f.v) and h'(f.v)."""
        return Dual(value, derivative * self.dx, derivative * self.dy)
