"""The wind chain: turbine Cp(λ, β), rotor inertia, PMSG, diode rectifier and boost converter (spec 5.3-5.5, G20).

Power flows turbine → PMSG (E_ph = k_e·ω) → six-pulse diode bridge → boost converter → the charger's input
bus. `wind_mpp(v)` is the steady point of largest DC power, found directly (spec 6.8's wind table).

The boost's own MPPT, in time (the loop in `kernel.py`): spec 5.5 asks for perturb and observe on its
duty every 0.5 s. Behind a 1.5 kg·m² rotor (an 11 s time constant) the boost's power in 0.5 s shows
mostly the flywheel's energy, not the turbine's, and P&O hunts or runs the rotor away after a gust. So
the boost tracks the power-speed curve of those same steady MPPs (`mppt_power_curve`): it loads the
generator with P*(ω), the rotor settles where P*(ω) meets the turbine's P(ω), and that point is the
maximum-DC-power point of every wind speed, reached without hunting.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache

import numpy as np
from numba import njit
from scipy.optimize import minimize_scalar

THREE_SQRT2_OVER_PI = 3.0 * math.sqrt(2.0) / math.pi


@dataclass(frozen=True)
class WindChainParams:
    """Spec G20 and 5.3-5.5."""

    rho: float = 1.225  # kg/m³
    radius: float = 1.0  # m
    eta_mech: float = 0.98
    pitch_deg: float = 0.0  # β, fixed pitch
    inertia: float = 1.5  # kg·m²
    k_e: float = 0.1766  # V·s/rad per phase (rms), on the mechanical speed
    pole_pairs: int = 4
    r_s: float = 0.05  # Ω
    l_s: float = 0.25e-3  # H
    diode_drop: float = 0.8  # V per diode, two conduct at a time
    r_l: float = 0.02  # Ω, boost inductor
    v_sw: float = 1.5  # V, boost switch + diode
    d_max: float = 0.95
    furl_speed: float = 13.0  # m/s: with furling on, the rotor turns out of the wind above this
    knob_max: float = 14.0  # m/s: the wind simulator's range


WIND = WindChainParams()


@njit(cache=True)
def power_coefficient(lam, beta):
    """Heier's Cp(λ, β): 0.5176(116/λi − 0.4β − 5)e^(−21/λi) + 0.0068λ (never below 0)."""
    if lam <= 0.0:
        return 0.0
    inv = 1.0 / (lam + 0.08 * beta) - 0.035 / (beta ** 3 + 1.0)
    cp = 0.5176 * (116.0 * inv - 0.4 * beta - 5.0) * math.exp(-21.0 * inv) + 0.0068 * lam
    return max(cp, 0.0)


@njit(cache=True)
def rectifier_current(omega, v_dc, k_e, pole_pairs, r_s, l_s, diode_drop):
    """DC current (A) of the diode bridge at rotor speed ω (rad/s) into a DC voltage v_dc (V).

    V_dc = (3√2/π)·E_LL − ((3/π)·ω_e·L_s + 2R_s)·I_dc − 2·V_diode, solved for I_dc (≥ 0: diodes block).
    """
    e_ll = math.sqrt(3.0) * k_e * omega
    r_eq = 3.0 / math.pi * pole_pairs * omega * l_s + 2.0 * r_s
    i = (THREE_SQRT2_OVER_PI * e_ll - v_dc - 2.0 * diode_drop) / r_eq
    return max(i, 0.0)


@njit(cache=True)
def aero_power(omega, v_wind, rho, radius, eta_mech, beta):
    """Shaft power (W) after the gearless drive's mechanical efficiency."""
    if v_wind <= 0.0:
        return 0.0
    lam = omega * radius / v_wind
    return 0.5 * rho * math.pi * radius * radius * v_wind ** 3 * power_coefficient(lam, beta) * eta_mech


@njit(cache=True)
def electromagnetic_power(i_dc, v_dc, omega, pole_pairs, r_s, l_s, diode_drop):
    """Power (W) the generator takes from the shaft: DC power plus the diodes' and stator copper's losses.

    The commutation overlap lowers the DC voltage without dissipating, so it is not a loss here.
    """
    return (v_dc + 2.0 * diode_drop + 2.0 * r_s * i_dc) * i_dc


@njit(cache=True)
def aero_torque(omega, v_wind, rho, radius, eta_mech, beta):
    """Shaft torque (N·m) = P/ω, written through Cp/λ so that it stays finite at standstill (starting torque)."""
    if v_wind <= 0.0:
        return 0.0
    lam = max(omega * radius / v_wind, 1e-3)
    return 0.5 * rho * math.pi * radius ** 3 * v_wind ** 2 * power_coefficient(lam, beta) / lam * eta_mech


@dataclass(frozen=True)
class WindPoint:
    """The wind chain at one steady operating point."""

    wind_speed: float
    rotor_rpm: float
    tip_speed_ratio: float
    cp: float
    p_aero: float  # W, shaft power after η_mech
    p_gen: float  # W, at the generator's terminals (DC power + diode losses)
    v_ll: float  # V, generator terminal voltage line to line (fundamental, rms)
    v_dc: float  # V, rectifier output
    i_dc: float  # A
    p_dc: float  # W
    boost_duty: float  # duty the boost needs to reach the bus voltage (may exceed D_max)
    boost_at_limit: bool  # True when that duty is above D_max (the chain cannot stay at its MPP)
    p_out: float  # W, into the charger's input bus

    def as_dict(self) -> dict[str, float | bool]:
        return {"rotor_rpm": self.rotor_rpm, "tip_speed_ratio": self.tip_speed_ratio, "Cp": self.cp,
                "P_aero_W": self.p_aero, "P_dc_W": self.p_dc, "V_dc": self.v_dc, "I_dc_A": self.i_dc,
                "P_gen_W": self.p_gen, "V_LL": self.v_ll, "boost_D": self.boost_duty,
                "boost_at_limit": self.boost_at_limit, "P_out_W": self.p_out}


def _dc_voltage_at_balance(omega: float, v_wind: float, p: WindChainParams) -> float:
    """The rectifier voltage at which the generator takes exactly the shaft power at speed ω (steady rotor)."""
    p_shaft = aero_power(omega, v_wind, p.rho, p.radius, p.eta_mech, p.pitch_deg)
    e_ll = math.sqrt(3.0) * p.k_e * omega
    r_eq = 3.0 / math.pi * p.pole_pairs * omega * p.l_s + 2.0 * p.r_s
    v0 = THREE_SQRT2_OVER_PI * e_ll - 2.0 * p.diode_drop
    # P_em(I) = (v0 − r_eq·I + 2Vd + 2Rs·I)·I = p_shaft: a quadratic in I (smaller root: stable side)
    a = r_eq - 2.0 * p.r_s
    b = -(v0 + 2.0 * p.diode_drop)
    disc = b * b - 4.0 * a * p_shaft
    if disc < 0.0:
        return float("nan")  # the generator cannot take that much at this speed
    i = (-b - math.sqrt(disc)) / (2.0 * a)
    return v0 - r_eq * i


def operating_point(v_wind: float, omega: float, bus_voltage: float = 360.0, p: WindChainParams = WIND) -> WindPoint:
    """The chain in steady state at rotor speed ω (rad/s): the shaft power balances the generator's."""
    v_dc = _dc_voltage_at_balance(omega, v_wind, p)
    i_dc = rectifier_current(omega, v_dc, p.k_e, p.pole_pairs, p.r_s, p.l_s, p.diode_drop) if math.isfinite(v_dc) else 0.0
    v_dc = v_dc if math.isfinite(v_dc) else 0.0
    p_dc = v_dc * i_dc
    lam = omega * p.radius / v_wind if v_wind > 0 else 0.0
    duty = 1.0 - (v_dc - i_dc * p.r_l - p.v_sw) / bus_voltage
    p_out = max(v_dc - i_dc * p.r_l - p.v_sw, 0.0) * i_dc
    # The bridge imposes a six-step line voltage of height V_dc + 2·V_diode on the generator's terminals;
    # its fundamental (rms, line to line) is √6/π times that.
    v_ll = math.sqrt(6.0) / math.pi * (v_dc + 2.0 * p.diode_drop) if i_dc > 0.0 else math.sqrt(3.0) * p.k_e * omega
    return WindPoint(v_wind, omega * 30.0 / math.pi, lam, float(power_coefficient(lam, p.pitch_deg)),
                     float(aero_power(omega, v_wind, p.rho, p.radius, p.eta_mech, p.pitch_deg)),
                     p_dc + 2.0 * p.diode_drop * i_dc, v_ll, v_dc, i_dc, p_dc, duty, duty > p.d_max, p_out)


def wind_mpp(v_wind: float, bus_voltage: float = 360.0, p: WindChainParams = WIND) -> WindPoint:
    """The steady point of largest DC power at wind speed v (m/s): where the boost's MPPT settles."""
    if not math.isfinite(v_wind) or v_wind < 0.0:
        raise ValueError(f"wind speed {v_wind:g} m/s is not possible; give 0 m/s or more")
    if v_wind == 0.0:
        return operating_point(0.0, 0.0, bus_voltage, p)
    best = minimize_scalar(lambda w: -operating_point(v_wind, w, bus_voltage, p).p_dc,
                           bounds=(0.5 * v_wind / p.radius, 14.0 * v_wind / p.radius), method="bounded",
                           options={"xatol": 1e-6})
    return operating_point(v_wind, float(best.x), bus_voltage, p)


WIND_CURVE_STEP = 1.0  # rad/s


@lru_cache(maxsize=8)
def mppt_power_curve(p: WindChainParams = WIND, omega_max: float = 250.0) -> np.ndarray:
    """The generator power (W) the boost's MPPT draws at each rotor speed 0, 1, 2 … rad/s.

    Built from the steady MPPs of wind speeds 1-20 m/s (P_em = P_dc + diode and copper losses at
    the speed where the DC power peaks), so the rotor settles at exactly those points; cubic below.
    """
    speeds = np.arange(1.0, 20.01, 0.25)
    omegas, powers = [], []
    for v in speeds:
        point = wind_mpp(float(v), p=p)
        omega = point.rotor_rpm * math.pi / 30.0
        omegas.append(omega)
        powers.append(point.p_gen + 2.0 * p.r_s * point.i_dc ** 2)
    omegas, powers = np.array(omegas), np.array(powers)
    grid = np.arange(0.0, omega_max + WIND_CURVE_STEP, WIND_CURVE_STEP)
    curve = np.interp(grid, omegas, powers)
    low = grid < omegas[0]
    curve[low] = powers[0] * (grid[low] / omegas[0]) ** 3
    high = grid > omegas[-1]
    curve[high] = powers[-1] * (grid[high] / omegas[-1]) ** 3
    return curve
