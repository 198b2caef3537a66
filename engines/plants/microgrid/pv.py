"""The rig's 90-V solar panel as a single-diode De Soto model, and arrays of them (spec 5.1, G1).

A "panel" is what the solar-wind wiring panel presents: 5 rooftop modules of 18 V pre-wired in series,
180 cells, 200 W at STC. Its five reference parameters were fitted to the datasheet of G1 (Isc, Voc,
the MPP with dP/dV = 0 there, and dVoc/dT); De Soto's rules translate them to an irradiance and a
cell temperature, and the Lambert-W closed form gives I(V) and V(I) without iteration. The hot
functions are numba-compiled: an operating point is a few hundred nanoseconds.

Arrays: panels in series carry one current and add their voltages (each panel with its own
irradiance and temperature, so a shaded or reversed panel is modelled, with the bypass diode that
every real module has); strings in parallel share one voltage and add their currents.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np
from numba import njit

BOLTZMANN_EV = 8.617333262e-5  # eV/K
T_REF_K = 298.15
G_REF = 1000.0
MIN_IRRADIANCE = 1e-3  # W/m²: below this the panel is dark (photocurrent 0, shunt resistance capped)
BYPASS_DIODE_DROP = 0.7  # V: the bypass diode across each 90-V panel clamps its reverse voltage


@dataclass(frozen=True)
class PanelDatasheet:
    """The 90-V panel's datasheet (spec G1): what the fit reproduces."""

    v_mp: float = 90.0
    i_mp: float = 2.222
    v_oc: float = 108.0
    i_sc: float = 2.40
    alpha_isc_pct: float = 0.06  # %/K
    beta_voc_pct: float = -0.38  # %/K
    noct: float = 45.0  # °C
    cells: int = 180


@dataclass(frozen=True)
class DeSotoParams:
    """Single-diode reference parameters at STC (spec 5.1) and the De Soto translation constants.

    a_ref is n·Ns·Vth in volts; alpha_sc is the short-circuit current's temperature coefficient in A/K.
    """

    a_ref: float = 4.6167
    i_l_ref: float = 2.40309
    i_o_ref: float = 1.6124e-10
    r_s: float = 1.8747
    r_sh_ref: float = 1454.1
    alpha_sc: float = 0.0006 * 2.40
    eg_ref: float = 1.121
    d_eg_dt: float = -0.0002677


PANEL = DeSotoParams()
DATASHEET = PanelDatasheet()


def cell_temperature(irradiance: float, ambient_c: float, noct: float = DATASHEET.noct) -> float:
    """T_cell = T_amb + (NOCT − 20)/800 · G, in °C (the NOCT rule of spec 5.1)."""
    return ambient_c + (noct - 20.0) / 800.0 * irradiance


@njit(cache=True)
def _translate(g, t_cell_c, a_ref, i_l_ref, i_o_ref, r_sh_ref, alpha_sc, eg_ref, d_eg_dt):
    """De Soto: (I_L, I_0, R_sh, a) at irradiance g (W/m²) and cell temperature (°C)."""
    tk = t_cell_c + 273.15
    g = max(g, MIN_IRRADIANCE)
    eg = eg_ref * (1.0 + d_eg_dt * (tk - T_REF_K))
    a = a_ref * tk / T_REF_K
    i_l = g / G_REF * (i_l_ref + alpha_sc * (tk - T_REF_K))
    i_o = i_o_ref * (tk / T_REF_K) ** 3 * math.exp(eg_ref / (BOLTZMANN_EV * T_REF_K) - eg / (BOLTZMANN_EV * tk))
    r_sh = r_sh_ref * G_REF / g
    return i_l, i_o, r_sh, a


@njit(cache=True)
def lambertw_exp(x):
    """W(e^x) for real x, the principal branch, by Newton on w + ln w = x (no overflow for large x)."""
    if x < -30.0:
        return math.exp(x)  # W(z) = z(1 - z + ...) for tiny z
    if x > 1.0:
        w = x - math.log(x)
    else:
        ex = math.exp(x)
        w = ex / (1.0 + ex)
    for _ in range(60):
        step = (w + math.log(w) - x) / (1.0 + 1.0 / w)
        w_new = w - step
        if w_new <= 0.0:
            w_new = w * 0.1
        if abs(w_new - w) <= 1e-15 * (1.0 + abs(w_new)):
            return w_new
        w = w_new
    return w


@njit(cache=True)
def current_at(v, i_l, i_o, r_s, r_sh, a):
    """Panel current (A) at terminal voltage v (V): the Lambert-W closed form of the single diode."""
    if r_s == 0.0:
        return i_l - i_o * math.expm1(v / a) - v / r_sh
    k = 1.0 + r_s / r_sh
    x = math.log(r_s * i_o / (a * k)) + (r_s * (i_l + i_o) + v) / (a * k)
    return (i_l + i_o - v / r_sh) / k - a / r_s * lambertw_exp(x)


@njit(cache=True)
def voltage_at(i, i_l, i_o, r_s, r_sh, a):
    """Panel voltage (V) carrying current i (A), without its bypass diode (may be negative)."""
    x = math.log(i_o * r_sh / a) + r_sh * (i_l + i_o - i) / a
    return (i_l + i_o - i) * r_sh - i * r_s - a * lambertw_exp(x)


@njit(cache=True)
def _string_voltage(i, params, polarity):
    """Series string at current i: the sum of its panels' voltages, bypass diodes clamping each."""
    total = 0.0
    for k in range(params.shape[0]):
        i_l, i_o, r_s, r_sh, a = params[k, 0], params[k, 1], params[k, 2], params[k, 3], params[k, 4]
        if polarity[k] > 0:
            v = voltage_at(i, i_l, i_o, r_s, r_sh, a)
            if v < -BYPASS_DIODE_DROP:
                v = -BYPASS_DIODE_DROP
            total += v
        else:
            # A reversed panel carries the string's current backwards through itself: driven past its
            # open-circuit voltage it absorbs power; its own bypass diode clamps it the other way.
            v = voltage_at(-i, i_l, i_o, r_s, r_sh, a)
            if v < -BYPASS_DIODE_DROP:
                v = -BYPASS_DIODE_DROP
            total -= v
    return total


@njit(cache=True)
def string_current(v, params, polarity):
    """Current (A) of a series string at voltage v: V(I) is monotone, so bisection then Newton-free."""
    n = params.shape[0]
    if n == 0:
        return 0.0
    hi = 0.0
    for k in range(n):
        hi = max(hi, params[k, 0])
    hi = hi * 1.5 + 1e-3 + max(0.0, -v) / 1.0
    lo = -hi - max(0.0, v) / 10.0
    # V(lo) > v > V(hi): widen until bracketed
    for _ in range(60):
        if _string_voltage(lo, params, polarity) > v:
            break
        lo *= 2.0
    for _ in range(60):
        if _string_voltage(hi, params, polarity) < v:
            break
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if _string_voltage(mid, params, polarity) > v:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-12 * (1.0 + abs(mid)):
            break
    return 0.5 * (lo + hi)


@njit(cache=True)
def uniform_array_current(v, i_l, i_o, r_s, r_sh, a, n_series, n_parallel):
    """Array of identical panels (n_series per string, n_parallel strings) at voltage v: exact and fast."""
    return n_parallel * current_at(v / n_series, i_l, i_o, r_s, r_sh, a)


@njit(cache=True)
def uniform_iv(voltages, i_l, i_o, r_s, r_sh, a, n_series, n_parallel, out):
    for k in range(voltages.shape[0]):
        out[k] = n_parallel * current_at(voltages[k] / n_series, i_l, i_o, r_s, r_sh, a)


@njit(cache=True)
def uniform_mpp(i_l, i_o, r_s, r_sh, a, n_series, n_parallel):
    """(V, I) of the maximum power point by golden-section search on P(V) over 0..Voc."""
    voc = n_series * voltage_at(0.0, i_l, i_o, r_s, r_sh, a)
    lo, hi = 0.0, voc
    ratio = 0.6180339887498949
    x1 = hi - ratio * (hi - lo)
    x2 = lo + ratio * (hi - lo)
    p1 = x1 * uniform_array_current(x1, i_l, i_o, r_s, r_sh, a, n_series, n_parallel)
    p2 = x2 * uniform_array_current(x2, i_l, i_o, r_s, r_sh, a, n_series, n_parallel)
    for _ in range(80):
        if p1 < p2:
            lo, x1, p1 = x1, x2, p2
            x2 = lo + ratio * (hi - lo)
            p2 = x2 * uniform_array_current(x2, i_l, i_o, r_s, r_sh, a, n_series, n_parallel)
        else:
            hi, x2, p2 = x2, x1, p1
            x1 = hi - ratio * (hi - lo)
            p1 = x1 * uniform_array_current(x1, i_l, i_o, r_s, r_sh, a, n_series, n_parallel)
        if hi - lo < 1e-7 * voc:
            break
    v = 0.5 * (lo + hi)
    return v, uniform_array_current(v, i_l, i_o, r_s, r_sh, a, n_series, n_parallel)


@dataclass(frozen=True)
class PanelConditions:
    """Irradiance (W/m²) on a panel and its cell temperature (°C)."""

    irradiance: float = 1000.0
    cell_temp: float = 25.0

    @classmethod
    def from_ambient(cls, irradiance: float, ambient_c: float) -> "PanelConditions":
        return cls(irradiance, cell_temperature(irradiance, ambient_c))


def panel_parameters(conditions: PanelConditions, params: DeSotoParams = PANEL) -> tuple[float, float, float, float, float]:
    """(I_L, I_0, R_s, R_sh, a) of one panel at its irradiance and cell temperature."""
    if not math.isfinite(conditions.irradiance) or conditions.irradiance < 0.0:
        raise ValueError(f"irradiance {conditions.irradiance:g} W/m² is not possible; give 0 W/m² or more")
    if not math.isfinite(conditions.cell_temp) or not -60.0 <= conditions.cell_temp <= 120.0:
        raise ValueError(f"cell temperature {conditions.cell_temp:g} °C is outside −60 to 120 °C")
    i_l, i_o, r_sh, a = _translate(conditions.irradiance, conditions.cell_temp, params.a_ref, params.i_l_ref,
                                   params.i_o_ref, params.r_sh_ref, params.alpha_sc, params.eg_ref, params.d_eg_dt)
    return i_l, i_o, params.r_s, r_sh, a


@dataclass(frozen=True)
class OperatingPoint:
    """Voltage (V), current (A) and power (W) of a source at one point."""

    v: float
    i: float

    @property
    def p(self) -> float:
        return self.v * self.i


@dataclass(frozen=True)
class PanelInString:
    """One panel of a series string: its conditions and whether it is patched the wrong way round."""

    conditions: PanelConditions = PanelConditions()
    reversed: bool = False


@dataclass(frozen=True)
class PVArray:
    """Strings of panels in parallel; each string is panels in series, each with its own conditions.

    `PVArray.uniform(n_series, n_parallel, conditions)` is the usual case; give per-panel conditions
    (shading, a reversed panel) with `PVArray(strings=((PanelInString(...), ...), ...))`.
    """

    strings: tuple[tuple[PanelInString, ...], ...] = field(default_factory=tuple)
    params: DeSotoParams = PANEL

    @classmethod
    def uniform(cls, n_series: int, n_parallel: int = 1, conditions: PanelConditions = PanelConditions(),
                params: DeSotoParams = PANEL) -> "PVArray":
        if int(n_series) != n_series or n_series < 1:
            raise ValueError(f"{n_series} panels in series is not an array; give 1 panel or more")
        if int(n_parallel) != n_parallel or n_parallel < 1:
            raise ValueError(f"{n_parallel} strings in parallel is not an array; give 1 string or more")
        string = tuple(PanelInString(conditions) for _ in range(int(n_series)))
        return cls(strings=tuple(string for _ in range(int(n_parallel))), params=params)

    def with_conditions(self, conditions: PanelConditions) -> "PVArray":
        """The same patching with every panel at `conditions` (the instructor's irradiance and temperature)."""
        return replace(self, strings=tuple(tuple(replace(p, conditions=conditions) for p in s) for s in self.strings))

    @property
    def panel_count(self) -> int:
        return sum(len(s) for s in self.strings)

    @cached_property
    def _uniform_key(self):
        """(params, n_series, n_parallel) when every panel is alike and forward, else None (computed once)."""
        if not self.strings:
            return None
        first = self.strings[0][0]
        n = len(self.strings[0])
        for s in self.strings:
            if len(s) != n or any(p != first for p in s) or first.reversed:
                return None
        return panel_parameters(first.conditions, self.params), n, len(self.strings)

    @cached_property
    def _string_tables(self):
        tables = []
        for s in self.strings:
            table = np.array([panel_parameters(p.conditions, self.params) for p in s], dtype=float).reshape(-1, 5)
            polarity = np.array([-1 if p.reversed else 1 for p in s], dtype=np.int64)
            tables.append((table, polarity))
        return tables

    def current(self, v: float) -> float:
        """Array current (A) at terminal voltage v (V)."""
        key = self._uniform_key
        if key is not None:
            (i_l, i_o, r_s, r_sh, a), ns, npar = key
            return float(uniform_array_current(float(v), i_l, i_o, r_s, r_sh, a, ns, npar))
        return float(sum(string_current(float(v), t, pol) for t, pol in self._string_tables))

    def iv_curve(self, points: int = 200, v_max: float | None = None) -> tuple[np.ndarray, np.ndarray]:
        """(V, I) from 0 V to the open-circuit voltage (or v_max) in `points` steps."""
        voc = self.voc() if v_max is None else float(v_max)
        volts = np.linspace(0.0, max(voc, 0.0), int(points))
        amps = np.empty_like(volts)
        key = self._uniform_key
        if key is not None:
            (i_l, i_o, r_s, r_sh, a), ns, npar = key
            uniform_iv(volts, i_l, i_o, r_s, r_sh, a, ns, npar, amps)
        else:
            tables = self._string_tables
            for k, v in enumerate(volts):
                amps[k] = sum(string_current(v, t, pol) for t, pol in tables)
        return volts, amps

    def voc(self) -> float:
        """Open-circuit voltage (V): where the array's current is zero."""
        key = self._uniform_key
        if key is not None:
            (i_l, i_o, r_s, r_sh, a), ns, _ = key
            return float(ns * voltage_at(0.0, i_l, i_o, r_s, r_sh, a))
        return _root_of(self.current, 0.0, 2000.0)

    def isc(self) -> float:
        return self.current(0.0)

    def mpp(self) -> OperatingPoint:
        """The maximum power point. Mismatched arrays may have several local maxima: the global one is found."""
        key = self._uniform_key
        if key is not None:
            (i_l, i_o, r_s, r_sh, a), ns, npar = key
            v, i = uniform_mpp(i_l, i_o, r_s, r_sh, a, ns, npar)
            return OperatingPoint(float(v), float(i))
        volts, amps = self.iv_curve(400)
        k = int(np.argmax(volts * amps))
        lo, hi = volts[max(k - 1, 0)], volts[min(k + 1, volts.size - 1)]
        from scipy.optimize import minimize_scalar

        best = minimize_scalar(lambda v: -v * self.current(v), bounds=(lo, hi), method="bounded",
                               options={"xatol": 1e-6})
        return OperatingPoint(float(best.x), self.current(float(best.x)))

    def at_voltage(self, v: float) -> OperatingPoint:
        return OperatingPoint(float(v), self.current(v))


def _root_of(f, lo: float, hi: float) -> float:
    """The voltage where the decreasing function f crosses zero (bisection; f(lo) > 0)."""
    if f(lo) <= 0.0:
        return lo
    while f(hi) > 0.0:
        hi *= 2.0
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if f(mid) > 0.0:
            lo = mid
        else:
            hi = mid
        if hi - lo < 1e-9:
            break
    return 0.5 * (lo + hi)


def array_table(array: PVArray, points: int = 2049) -> tuple[np.ndarray, np.ndarray]:
    """The array's I-V curve sampled densely from 0 to Voc, for the time-stepped loop to interpolate."""
    return array.iv_curve(points)
