"""Truncated Taylor series ("jets"): exact Taylor coefficients without symbolic algebra.

A :class:`Jet` holds the coefficients c_0 … c_N of f(ν0 + δ) = Σ c_n δⁿ + O(δ^{N+1}), each a
number or an array broadcast over the parameter points. Arithmetic on jets is the arithmetic
of truncated power series, so a function written with ``+ - * / **`` (and :func:`numpy.sqrt`,
:func:`numpy.exp`, :func:`numpy.log`) evaluated on ``Jet.variable(nu0, N)`` returns its Taylor
coefficients at ν0 exactly, up to floating-point round-off. This is how the Taylor coefficients
of Appendix ap:Taylor (eq:Tg–eq:Tdkappa) are computed for any radial distribution function g(ν).

The coefficients are kept as a list, one entry per order: for a single parameter point the
entries are plain floats and the arithmetic costs microseconds; for a sweep they are arrays and
every operation is vectorised over the points.
"""

from __future__ import annotations

import operator

import numpy as np

Coefficient = float | np.ndarray

_BINARY = {
    "add": operator.add,
    "subtract": operator.sub,
    "multiply": operator.mul,
    "divide": operator.truediv,
    "power": operator.pow,
}
_UNARY = ("sqrt", "exp", "log", "negative")


class Jet:
    """Truncated Taylor series Σ_{n≤N} c_n δⁿ.

    Args:
        coefficients: c_0 … c_N, each a float or an array (all broadcastable).
    """

    def __init__(self, coefficients: list[Coefficient]) -> None:
        self.c = list(coefficients)

    @classmethod
    def variable(cls, x0: np.ndarray | float, order: int) -> Jet:
        """The independent variable ν = x0 + δ, truncated at δ^order."""
        x0 = np.asarray(x0, dtype=float)
        first = float(x0) if x0.ndim == 0 else x0
        return cls([first, *([1.0] if order >= 1 else []), *([0.0] * (order - 1))])

    def __array_ufunc__(self, ufunc: np.ufunc, method: str, *inputs: object, **kwargs: object):
        """Let ``np.sqrt(jet)``, ``np.exp(jet)``, ``array * jet`` … act on the series."""
        name = {"true_divide": "divide"}.get(ufunc.__name__, ufunc.__name__)
        if method != "__call__" or kwargs:
            return NotImplemented
        if name in _UNARY and len(inputs) == 1:
            return -self if name == "negative" else getattr(self, name)()
        if name in _BINARY and len(inputs) == 2:
            left, right = inputs
            if not isinstance(left, Jet):
                left = self._constant(left)
            return _BINARY[name](left, right)
        return NotImplemented

    @property
    def order(self) -> int:
        """The truncation order N."""
        return len(self.c) - 1

    def __getitem__(self, n: int) -> Coefficient:
        return self.c[n]

    def _constant(self, value: Coefficient) -> Jet:
        """A constant as a jet of this order."""
        return Jet([value, *([0.0] * self.order)])

    def __add__(self, other: Jet | Coefficient) -> Jet:
        if isinstance(other, Jet):
            return Jet([a + b for a, b in zip(self.c, other.c, strict=True)])
        return Jet([self.c[0] + other, *self.c[1:]])

    __radd__ = __add__

    def __neg__(self) -> Jet:
        return Jet([-a for a in self.c])

    def __sub__(self, other: Jet | Coefficient) -> Jet:
        return self + (-other)

    def __rsub__(self, other: Jet | Coefficient) -> Jet:
        return (-self) + other

    def __mul__(self, other: Jet | Coefficient) -> Jet:
        if not isinstance(other, Jet):
            return Jet([a * other for a in self.c])
        a, b = self.c, other.c
        return Jet([sum(a[k] * b[n - k] for k in range(n + 1)) for n in range(len(a))])

    __rmul__ = __mul__

    def reciprocal(self) -> Jet:
        """1/f by the recursion f·h = 1."""
        a = self.c
        h = [1.0 / a[0]]
        for n in range(1, len(a)):
            h.append(-sum(a[k] * h[n - k] for k in range(1, n + 1)) * h[0])
        return Jet(h)

    def __truediv__(self, other: Jet | Coefficient) -> Jet:
        if not isinstance(other, Jet):
            return self * (1.0 / other)
        return self * other.reciprocal()

    def __rtruediv__(self, other: Jet | Coefficient) -> Jet:
        return self.reciprocal() * other

    def __pow__(self, exponent: float) -> Jet:
        """f^a for real a, by the recursion f·h' = a·f'·h (f(ν0) > 0 unless a ∈ ℕ)."""
        if isinstance(exponent, int | np.integer) and exponent >= 0:
            out = self._constant(1.0)
            for _ in range(int(exponent)):
                out = out * self
            return out
        a, p = self.c, float(exponent)
        h = [a[0] ** p]
        for n in range(1, len(a)):
            h.append(
                sum((p * k - (n - k)) * a[k] * h[n - k] for k in range(1, n + 1)) / (n * a[0])
            )
        return Jet(h)

    def sqrt(self) -> Jet:
        """√f."""
        return self**0.5

    def exp(self) -> Jet:
        """exp f, by the recursion h' = f'·h."""
        a = self.c
        h = [np.exp(a[0])]
        for n in range(1, len(a)):
            h.append(sum(k * a[k] * h[n - k] for k in range(1, n + 1)) / n)
        return Jet(h)

    def log(self) -> Jet:
        """log f, by the recursion f·h' = f'."""
        a = self.c
        h = [np.log(a[0])]
        for n in range(1, len(a)):
            h.append((a[n] - sum(k * h[k] * a[n - k] for k in range(1, n)) / n) / a[0])
        return Jet(h)

    def derivative(self) -> Jet:
        """df/dν as a jet one order shorter: (f')_n = (n + 1) c_{n+1}."""
        return Jet([n * a for n, a in enumerate(self.c[1:], start=1)])

    def truncate(self, order: int) -> Jet:
        """The same series, truncated at δ^order."""
        return Jet(self.c[: order + 1])
