"""The lab manual's DC motor: its parameter table and the exact solution of its linear model.

    L di/dt = Vapp - R i - Kemf ω          J dω/dt = Kt i - B ω - T_load
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm


@dataclass(frozen=True)
class DCMotor:
    J: float = 8.5e-6  # motor inertia, kg·m²
    B: float = 3.7e-6  # viscous damping, N·m·s/rad
    R: float = 1.85  # armature resistance, Ω
    L: float = 1.95e-3  # armature inductance, H
    Kt: float = 4.24e-2  # torque constant, N·m/A
    Kemf: float = 4.24e-2  # back-emf constant, V·s/rad

    def steady_speed(self, volts: float, load_torque: float = 0.0) -> float:
        """ω at rest state: (Kt·V − R·T_load) / (R·B + Kt·Kemf)."""
        return (self.Kt * volts - self.R * load_torque) / (self.R * self.B + self.Kt * self.Kemf)

    def steady_current(self, volts: float, load_torque: float = 0.0) -> float:
        return (self.B * self.steady_speed(volts, load_torque) + load_torque) / self.Kt

    def matrices(self) -> tuple[np.ndarray, np.ndarray]:
        """A, B of x' = A x + B [V, T_load], with x = [i, ω]."""
        a = np.array([[-self.R / self.L, -self.Kemf / self.L], [self.Kt / self.J, -self.B / self.J]])
        b = np.array([[1.0 / self.L, 0.0], [0.0, -1.0 / self.J]])
        return a, b

    def exact(self, t: np.ndarray, volts: float, load_torque: float = 0.0, load_time: float = np.inf,
              x0: tuple[float, float] = (0.0, 0.0)) -> np.ndarray:
        """[i, ω] at each time for a constant voltage and a load-torque step, by the matrix exponential."""
        a, b = self.matrices()
        t = np.asarray(t, dtype=float)
        out = np.empty((t.size, 2))
        x_load = None
        for k, tk in enumerate(t):
            if tk < load_time:
                out[k] = _forced(a, b @ np.array([volts, 0.0]), np.array(x0, float), tk)
            else:
                if x_load is None:
                    x_load = _forced(a, b @ np.array([volts, 0.0]), np.array(x0, float), load_time)
                out[k] = _forced(a, b @ np.array([volts, load_torque]), x_load, tk - load_time)
        return out

    def time_constants(self) -> np.ndarray:
        """1/|λ| of the two modes, fastest first."""
        lam = np.linalg.eigvals(self.matrices()[0])
        return np.sort(1.0 / np.abs(lam))


def _forced(a: np.ndarray, u: np.ndarray, x0: np.ndarray, t: float) -> np.ndarray:
    """x(t) for x' = A x + u (u constant): x = e^{At} x0 + A^{-1} (e^{At} − I) u."""
    e = expm(a * t)
    return e @ x0 + np.linalg.solve(a, (e - np.eye(2)) @ u)


MANUAL = DCMotor()
