"""A Rosenbrock (2,3) pair for stiff models, as a scipy `OdeSolver` (scipy has none).

This is the modified Rosenbrock method of Shampine and Reichelt (MATLAB's ode23s): linearly
implicit, so each step solves linear systems with W = I - h*d*J instead of iterating a Newton
solve. The Jacobian J and the time derivative T are finite differences of the model's rates.
Between its steps it interpolates as ode23s does (MATLAB's ntrp23s), from the step's own stages:
a Hermite cubic from the end slopes would be wrong on a stiff model, whose slopes change within a
step far faster than a cubic can follow.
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
            w = lu_factor(np.eye(y.size) - hs * _D * jac, check_finite=False)  # the checks cost more than the solve
            solve = lambda b: lu_solve(w, b, check_finite=False)  # noqa: E731
            k1 = solve(f + hs * _D * dfdt)
            f1 = self.fun(t + 0.5 * hs, y + 0.5 * hs * k1)
            k2 = solve(f1 - k1) + k1
            y_new = y + hs * k2
            f2 = self.fun(t + hs, y_new)
            k3 = solve(f2 - _E32 * (k2 - f1) - 2.0 * (k1 - f) + hs * _D * dfdt)
            err = hs / 6.0 * (k1 - 2.0 * k2 + k3)
            scale = self.atol + self.rtol * np.maximum(np.abs(y), np.abs(y_new))
            norm = float(np.sqrt(np.mean((err / scale) ** 2))) if y.size else 0.0
            if norm <= 1.0:
                self._dense = (t, t + hs, y.copy(), k1, k2)
                self.t, self.y, self.f = t + hs, y_new, f2
                self.h_abs = h * min(5.0, 0.8 * norm ** (-1.0 / 3.0)) if norm > 0 else h * 5.0
                self.step_size_taken = h
                return True, None
            self.h_abs = h * max(0.2, 0.8 * norm ** (-1.0 / 3.0))

    def _dense_output_impl(self):
        return _StageInterpolant(*self._dense)


class _StageInterpolant(DenseOutput):
    """ode23s's interpolant: y(t_old + s·h) = y0 + h·(s(1-s)/(1-2d)·k1 + s(s-2d)/(1-2d)·k2), which is
    y0 at s = 0 and the step's result y0 + h·k2 at s = 1, and second-order accurate between them
    however stiff the model (it is built from the stages, which were solved with W)."""

    def __init__(self, t_old, t, y0, k1, k2):
        super().__init__(t_old, t)
        self.h = t - t_old
        self.y0, self.k1, self.k2 = y0, k1, k2

    def _call_impl(self, t):
        s = (np.atleast_1d(t) - self.t_old) / self.h
        w1 = s * (1.0 - s) / (1.0 - 2.0 * _D)
        w2 = s * (s - 2.0 * _D) / (1.0 - 2.0 * _D)
        out = self.y0[:, None] + self.h * (np.multiply.outer(self.k1, w1) + np.multiply.outer(self.k2, w2))
        return out[:, 0] if np.ndim(t) == 0 else out
