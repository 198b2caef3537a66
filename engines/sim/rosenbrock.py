"""A Rosenbrock (2,3) pair for stiff models, as a scipy `OdeSolver` (scipy has none).

This is the modified Rosenbrock method of Shampine and Reichelt (MATLAB's ode23s): linearly
implicit, so each step solves linear systems with W = I - h*d*J instead of iterating a Newton
solve. The Jacobian J and the time derivative T are finite differences of the model's rates.
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import DenseOutput, OdeSolver
from scipy.linalg import lu_factor, lu_solve

_D = 1.0 / (2.0 + np.sqrt(2.0))
_E32 = 6.0 + np.sqrt(2.0)


class Rosenbrock(OdeSolver):
    def __init__(self, fun, t0, y0, t_bound, max_step=np.inf, rtol=1e-3, atol=1e-6, first_step=None,
                 vectorized=False, **extraneous):
        super().__init__(fun, t0, y0, t_bound, vectorized)
        self.max_step = max_step
        self.rtol, self.atol = rtol, atol
        self.f = self.fun(self.t, self.y)
        span = abs(t_bound - t0)
        self.h_abs = min(first_step or 1e-3 * span, max_step, span)
        self._dense = None

    def _jacobian(self, t, y, f):
        n = y.size
        jac = np.empty((n, n))
        for j in range(n):
            dy = np.sqrt(np.finfo(float).eps) * max(1.0, abs(y[j]))
            yj = y.copy()
            yj[j] += dy
            jac[:, j] = (self.fun(t, yj) - f) / dy
        dt = np.sqrt(np.finfo(float).eps) * max(1.0, abs(t))
        return jac, (self.fun(t + dt, y) - f) / dt

    def _step_impl(self):
        t, y, f = self.t, self.y, self.f
        jac, dfdt = self._jacobian(t, y, f)
        while True:
            h = min(self.h_abs, self.max_step, abs(self.t_bound - t))
            if h < 10 * np.spacing(t):
                return False, "the step size fell below what the time resolution allows"
            hs = h * self.direction
            w = lu_factor(np.eye(y.size) - hs * _D * jac)
            k1 = lu_solve(w, f + hs * _D * dfdt)
            f1 = self.fun(t + 0.5 * hs, y + 0.5 * hs * k1)
            k2 = lu_solve(w, f1 - k1) + k1
            y_new = y + hs * k2
            f2 = self.fun(t + hs, y_new)
            k3 = lu_solve(w, f2 - _E32 * (k2 - f1) - 2.0 * (k1 - f) + hs * _D * dfdt)
            err = hs / 6.0 * (k1 - 2.0 * k2 + k3)
            scale = self.atol + self.rtol * np.maximum(np.abs(y), np.abs(y_new))
            norm = float(np.sqrt(np.mean((err / scale) ** 2))) if y.size else 0.0
            if norm <= 1.0:
                self._dense = (t, t + hs, y.copy(), y_new.copy(), f.copy(), f2.copy())
                self.t, self.y, self.f = t + hs, y_new, f2
                self.h_abs = h * min(5.0, 0.8 * norm ** (-1.0 / 3.0)) if norm > 0 else h * 5.0
                self.step_size_taken = h
                return True, None
            self.h_abs = h * max(0.2, 0.8 * norm ** (-1.0 / 3.0))

    def _dense_output_impl(self):
        return _Hermite(*self._dense)


class _Hermite(DenseOutput):
    """Cubic Hermite interpolation between the step's ends, from their values and slopes."""

    def __init__(self, t_old, t, y0, y1, f0, f1):
        super().__init__(t_old, t)
        self.h = t - t_old
        self.y0, self.y1, self.f0, self.f1 = y0, y1, f0, f1

    def _call_impl(self, t):
        s = (np.asarray(t) - self.t_old) / self.h
        h00 = 2 * s**3 - 3 * s**2 + 1
        h10 = s**3 - 2 * s**2 + s
        h01 = -2 * s**3 + 3 * s**2
        h11 = s**3 - s**2
        out = (np.multiply.outer(self.y0, h00) + np.multiply.outer(self.f0, h10 * self.h)
               + np.multiply.outer(self.y1, h01) + np.multiply.outer(self.f1, h11 * self.h))
        return out
