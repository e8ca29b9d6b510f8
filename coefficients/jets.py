"""Truncated Taylor series ("jets"): exact Taylor coefficients without symbolic algebra.

A :class:`Jet` holds the coefficients c_0 … c_N of f(ν0 + δ) = Σ c_n δⁿ + O(δ^{N+1}), each an
array broadcast over the parameter points. Arithmetic on jets is the arithmetic of truncated
power series, so a function written with ``+ - * / **`` (and :func:`numpy.sqrt`,
:func:`numpy.exp`, :func:`numpy.log`) evaluated on ``Jet.variable(nu0, N)`` returns its Taylor
coefficients at ν0 exactly, up to floating-point round-off. This is how the Taylor coefficients
of Appendix ap:Taylor (eq:Tg–eq:Tdkappa) are computed for any radial distribution function g(ν).
"""

from __future__ import annotations

import functools
import operator

import numpy as np

_BINARY = {
    "add": operator.add,
    "subtract": operator.sub,
    "multiply": operator.mul,
    "divide": operator.truediv,
    "power": operator.pow,
}


@functools.cache
def _cauchy_product_matrix(n: int) -> np.ndarray:
    """M with (M @ vec(a ⊗ b))_k = Σ_{i+j=k} a_i b_j, for series of n coefficients."""
    i, j = np.divmod(np.arange(n * n), n)
    return (i + j == np.arange(n)[:, None]).astype(float)


class Jet:
    """Truncated Taylor series Σ_{n≤N} c_n δⁿ with array-valued coefficients.

    Args:
        coefficients: array of shape (N + 1, ...): c_n along the first axis.
    """

    _UNARY = ("sqrt", "exp", "log", "negative")

    def __init__(self, coefficients: np.ndarray) -> None:
        self.c = np.asarray(coefficients, dtype=float)

    @classmethod
    def variable(cls, x0: np.ndarray | float, order: int) -> Jet:
        """The independent variable ν = x0 + δ, truncated at δ^order."""
        x0 = np.asarray(x0, dtype=float)
        c = np.zeros((order + 1, *x0.shape))
        c[0] = x0
        if order >= 1:
            c[1] = 1.0
        return cls(c)

    def __array_ufunc__(self, ufunc: np.ufunc, method: str, *inputs: object, **kwargs: object):
        """Let ``np.sqrt(jet)``, ``np.exp(jet)``, ``array * jet`` … act on the series."""
        name = {"true_divide": "divide"}.get(ufunc.__name__, ufunc.__name__)
        if method != "__call__" or kwargs:
            return NotImplemented
        if name in self._UNARY and len(inputs) == 1:
            return -self if name == "negative" else getattr(self, name)()
        if name in _BINARY and len(inputs) == 2:
            left, right = inputs
            if not isinstance(left, Jet):
                left = self._coerce(left)
            return _BINARY[name](left, right)
        return NotImplemented

    @property
    def order(self) -> int:
        """The truncation order N."""
        return self.c.shape[0] - 1

    def __getitem__(self, n: int) -> np.ndarray:
        return self.c[n]

    def _coerce(self, other: Jet | np.ndarray | float) -> Jet:
        if isinstance(other, Jet):
            return other
        c = np.zeros((self.order + 1, *np.broadcast_shapes(np.shape(other), self.c.shape[1:])))
        c[0] = other
        return Jet(c)

    def __add__(self, other: Jet | np.ndarray | float) -> Jet:
        return Jet(self.c + self._coerce(other).c)

    __radd__ = __add__

    def __neg__(self) -> Jet:
        return Jet(-self.c)

    def __sub__(self, other: Jet | np.ndarray | float) -> Jet:
        return Jet(self.c - self._coerce(other).c)

    def __rsub__(self, other: Jet | np.ndarray | float) -> Jet:
        return Jet(self._coerce(other).c - self.c)

    def __mul__(self, other: Jet | np.ndarray | float) -> Jet:
        if not isinstance(other, Jet):
            return Jet(self.c * np.asarray(other, dtype=float))
        a, b = np.broadcast_arrays(self.c, other.c)
        n = self.order + 1
        outer = (a[:, None] * b[None, :]).reshape(n * n, -1)
        return Jet((_cauchy_product_matrix(n) @ outer).reshape(a.shape))

    __rmul__ = __mul__

    def reciprocal(self) -> Jet:
        """1/f by the recursion f·h = 1."""
        a = self.c
        h = np.zeros_like(a)
        h[0] = 1.0 / a[0]
        for n in range(1, self.order + 1):
            h[n] = -sum(a[k] * h[n - k] for k in range(1, n + 1)) / a[0]
        return Jet(h)

    def __truediv__(self, other: Jet | np.ndarray | float) -> Jet:
        if not isinstance(other, Jet):
            return Jet(self.c / np.asarray(other, dtype=float))
        return self * other.reciprocal()

    def __rtruediv__(self, other: Jet | np.ndarray | float) -> Jet:
        return self.reciprocal() * other

    def __pow__(self, exponent: float) -> Jet:
        """f^a for real a, by the recursion f·h' = a·f'·h (f(ν0) > 0 unless a ∈ ℕ)."""
        if isinstance(exponent, int | np.integer) and exponent >= 0:
            out = self._coerce(1.0)
            for _ in range(int(exponent)):
                out = out * self
            return out
        a, p = self.c, float(exponent)
        h = np.zeros_like(a)
        h[0] = a[0] ** p
        for n in range(1, self.order + 1):
            h[n] = sum((p * k - (n - k)) * a[k] * h[n - k] for k in range(1, n + 1)) / (n * a[0])
        return Jet(h)

    def sqrt(self) -> Jet:
        """√f."""
        return self**0.5

    def exp(self) -> Jet:
        """exp f, by the recursion h' = f'·h."""
        a = self.c
        h = np.zeros_like(a)
        h[0] = np.exp(a[0])
        for n in range(1, self.order + 1):
            h[n] = sum(k * a[k] * h[n - k] for k in range(1, n + 1)) / n
        return Jet(h)

    def log(self) -> Jet:
        """log f, by the recursion f·h' = f'."""
        a = self.c
        h = np.zeros_like(a)
        h[0] = np.log(a[0])
        for n in range(1, self.order + 1):
            h[n] = (a[n] - sum(k * h[k] * a[n - k] for k in range(1, n)) / n) / a[0]
        return Jet(h)

    def derivative(self) -> Jet:
        """df/dν as a jet one order shorter: (f')_n = (n + 1) c_{n+1}."""
        n = np.arange(1, self.order + 1).reshape(-1, *([1] * (self.c.ndim - 1)))
        return Jet(n * self.c[1:])

    def truncate(self, order: int) -> Jet:
        """The same series, truncated at δ^order."""
        return Jet(self.c[: order + 1])
