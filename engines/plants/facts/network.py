"""The network solve of one step (spec 4.9): the pi ladder with the series path, STATCOM, load and fault.

The nodal system of S', n1 ... n10 is (Y_line + D) V = J, where Y_line (sections and their shunt
halves) never changes and everything the student switches (series path, STATCOM, load, fault) adds
an admittance d and an injection j at one of three ports: S', the midpoint M and the receiving end
R. So the line's inner nodes are eliminated once per parameter set (Kron reduction to a 3x3 port
admittance Y_red, and the map V_inner = T V_ports), and each step solves only the 3x3 port system
(Y_red + D) V_p = J in closed form; the other nodes follow from T. It is the full 11-node solution,
exact, at a fraction of an 11x11 solve, and well conditioned: a closed breaker's 1e6 S sits on the
diagonal, where it dominates instead of cancelling.
"""
from __future__ import annotations

import cmath
import math
import operator
from functools import lru_cache

import numpy as np

from labpanel.engines.plants.facts.params import LineParams, RigParams
from labpanel.engines.plants.facts.readings import (EndReading, Readings, RigWarning, SsscReading,
                                                    StatcomReading)
from labpanel.engines.plants.facts.settings import RigSettings, source_emf, sssc_injection, statcom_emf

BYPASS_OHM = 1e-6  # a closed MCB in the series path (spec 4.9)


def line_admittance_matrix(line: LineParams) -> np.ndarray:
    """Y of the bare line: nodes S' (0), n1 ... n_N; series sections and C/2 at each section end."""
    n = line.sections + 1
    y = np.zeros((n, n), dtype=complex)
    ys, yh = 1.0 / line.z_section, line.y_half_shunt
    for k in range(line.sections):
        a, b = k, k + 1
        y[a, a] += ys + yh
        y[b, b] += ys + yh
        y[a, b] -= ys
        y[b, a] -= ys
    return y


def line_abcd(line: LineParams) -> np.ndarray:
    """The line's transmission matrix [[A, B], [C, D]] from S' to R, as the cascade of its sections."""
    z, y = line.z_section, 2.0 * line.y_half_shunt
    section = np.array([[1 + z * y / 2, z], [y * (1 + z * y / 4), 1 + z * y / 2]])
    return np.linalg.matrix_power(section, line.sections)


class FactsNetwork:
    """The prefactored network of one rig; `solve(settings)` gives the meters of that setting.

    Build one per RigParams (`network_for(params)` caches them) and call `solve` every step.
    """

    def __init__(self, params: RigParams):
        self.params = params
        line = params.line
        self._mid, self._end = line.midpoint, line.sections
        self._st_port = 1 if params.statcom_node == self._mid else 2
        y = line_admittance_matrix(line)
        ports = [0, self._mid, self._end]
        inner = [k for k in range(line.sections + 1) if k not in ports]
        to_inner = -np.linalg.solve(y[np.ix_(inner, inner)], y[np.ix_(inner, ports)])  # V_inner = T V_ports
        y_red = y[np.ix_(ports, ports)] + y[np.ix_(ports, inner)] @ to_inner
        self._y_ports = [[complex(y_red[i, k]) for k in range(3)] for i in range(3)]
        nodes_from_ports = np.zeros((line.sections + 1, 3), dtype=complex)
        nodes_from_ports[ports, [0, 1, 2]] = 1.0
        nodes_from_ports[inner] = to_inner
        self._nodes_from_ports = nodes_from_ports
        # the same map as rows of Python complex numbers: 11 x 3 products are cheaper without arrays
        self._node_rows = [tuple(complex(x) for x in row) for row in nodes_from_ports]
        self._abs_y_section = abs(1.0 / line.z_section)
        self._abs_a = abs(line_abcd(line)[0, 0])
        self._y_coupling = 1.0 / params.statcom.z_coupling_ohm
        self._y_fault = 1.0 / params.fault_ohm
        self._load_admittance: dict[tuple[float, str], complex] = {}  # the bank has few settings
        b, sssc = params.breakers, params.sssc
        self._bypass = b.bypass
        # without an SSSC the series path has no breakers: a set no `closed` contains
        self._series_closed = frozenset({b.series_source_side, b.series_line_side}) if sssc else frozenset({None})
        self._sssc_mcb = b.sssc
        self._z_leakage = sssc.z_leakage_ohm if sssc else 0j
        self._z_open_winding = sssc.z_leakage_ohm + complex(0.0, sssc.x_magnetizing_ohm) if sssc else 0j

    # -- the series path S -> S' (spec 4.8) --------------------------------------------------------
    def series_path(self, s: RigSettings) -> tuple[str, complex, complex]:
        """(state, series impedance or None-like 0 when open, line-side injection V_se)."""
        closed = s.closed
        if self._bypass in closed:
            return "bypassed", complex(BYPASS_OHM), 0j
        if self._series_closed <= closed:
            if self._sssc_mcb in closed and s.sssc_running:
                return "injecting", self._z_leakage, sssc_injection(self.params, s)
            return "open winding", self._z_open_winding, 0j
        return "dead", 0j, 0j

    def solve(self, s: RigSettings) -> Readings:
        """One complex nodal solve and the readings derived from it."""
        return self._readings(s, *self._solve_nodes(s))

    def node_voltages(self, s: RigSettings) -> list[complex]:
        """Only the nodal solve: the phasors of S', n1 ... n10 (for a voltage profile along the line)."""
        return self._solve_nodes(s)[0]

    def _solve_nodes(self, s: RigSettings):
        p = self.params
        state, z_series, v_se = self.series_path(s)
        e_src = source_emf(s)
        # port admittances d and injections j at S', M, R
        d = [0j, 0j, 0j]
        j = [0j, 0j, 0j]
        y_series = 0j
        if state != "dead" and s.source_running:
            y_series = 1.0 / (p.source.z_filter_ohm + z_series)
            d[0] = y_series
            j[0] = (e_src + v_se) * y_series
        key = (s.load_pct, s.load_kind)
        y_load = self._load_admittance.get(key)
        if y_load is None:
            y_load = self._load_admittance[key] = p.load.admittance(s.load_pct, s.load_kind)
        d[2] += y_load
        st_on = s.statcom_running and s.is_closed(p.breakers.statcom)
        e_st_set = statcom_emf(p, s)
        e_st = e_st_set if st_on else 0j
        if st_on:
            d[self._st_port] += self._y_coupling
            j[self._st_port] += e_st * self._y_coupling
        if s.fault == "R":
            d[2] += self._y_fault
        elif s.fault == "M":
            d[1] += self._y_fault
        vp = _solve_ports(self._y_ports, d, j)
        v0, v1, v2 = vp
        nodes = [a * v0 + b * v1 + c * v2 for a, b, c in self._node_rows]
        return nodes, state, vp, y_series, e_src, v_se, y_load, e_st, st_on, abs(e_st_set)

    # -- meters (spec 4.7) ---------------------------------------------------------------------------
    def _readings(self, s, nodes, state, vp, y_series, e_src, v_se, y_load, e_st, st_on, emf) -> Readings:
        p = self.params
        v_s_line, v_m, v_r = vp
        i_s = (e_src + v_se - v_s_line) * y_series
        v_s = e_src - p.source.z_filter_ohm * i_s if s.source_running else v_s_line if state == "bypassed" else 0j
        v_pcc = vp[self._st_port]
        i_st = (e_st - v_pcc) * self._y_coupling if st_on else 0j
        i_load = v_r * y_load
        i_r = i_load if p.receiving_meter_at_load or self._st_port != 2 else i_load - i_st
        sending = EndReading.from_phasors(v_s, i_s)
        receiving = EndReading.from_phasors(v_r, i_r)

        s_st = 3.0 * v_pcc * i_st.conjugate()
        st_dc = _dc_side(3.0 * (e_st * i_st.conjugate()).real, p.statcom.efficiency)
        statcom = StatcomReading(I=abs(i_st), P_kW=s_st.real / 1000.0, Q_kVAR=s_st.imag / 1000.0,
                                 angle_deg=s.delta_st_deg, m=s.m_st, emf_V=emf,
                                 dc_power_kW=st_dc / 1000.0, connected=st_on)
        injecting = state == "injecting"
        s_se = 3.0 * v_se * i_s.conjugate()
        winding = 0.0
        if state == "open winding" and p.sssc is not None:
            winding = p.sssc.ratio * abs(i_s) * p.sssc.x_magnetizing_ohm
        se_dc = _dc_side(s_se.real, p.sssc.efficiency) if p.sssc is not None else 0.0
        to_current = _wrap(math.degrees(cmath.phase(v_se) - cmath.phase(i_s))) if injecting and abs(i_s) > 0 else 0.0
        sssc = SsscReading(amplitude_V=abs(v_se), angle_deg=s.theta_se_deg, P_kW=s_se.real / 1000.0,
                           Q_kVAR=s_se.imag / 1000.0, angle_to_current_deg=to_current, winding_V=winding,
                           state=state, dc_power_kW=se_dc / 1000.0)
        src_dc = _dc_side(3.0 * (e_src * i_s.conjugate()).real, p.source.efficiency)

        max_section = max(map(abs, map(operator.sub, nodes, nodes[1:]))) * self._abs_y_section
        a_r = abs(v_r)
        vr = (sending.V - a_r) / a_r * 100.0 if a_r > 1e-9 else math.nan
        vr_book = (sending.V / self._abs_a - a_r) / a_r * 100.0 if a_r > 1e-9 else math.nan
        converter_currents = {"source": sending.I, "statcom": statcom.I, "sssc": sending.I if injecting else 0.0}
        warnings = _warnings(p, max(map(abs, nodes)), max(max_section, sending.I, receiving.I), statcom.I, sssc,
                             s.source_running)
        return Readings(settings=s, sending=sending, receiving=receiving, statcom=statcom, sssc=sssc,
                        v_midpoint=abs(v_m), node_voltages=tuple(nodes), max_section_current=max_section,
                        voltage_regulation_pct=vr, textbook_regulation_pct=vr_book,
                        dc_power_kW=(src_dc + st_dc + se_dc) / 1000.0, converter_currents=converter_currents,
                        warnings=warnings)


def _warnings(p: RigParams, v_line_max: float, i_line_max: float, i_statcom: float, sssc: SsscReading,
              source_running: bool) -> tuple[RigWarning, ...]:
    """The warnings the spec names (4.1, 6.5, 7.3, G17, G22, G25); a warning never trips anything."""
    line = p.line
    if (v_line_max <= line.rating_v_ln + 0.05 and i_line_max <= line.rating_a + 0.005
            and i_statcom <= p.statcom.rating_a + 0.005 and sssc.state in ("bypassed", "injecting")):
        return ()  # the usual case, decided without building any text
    found = []
    if v_line_max > line.rating_v_ln + 0.05:
        found.append(RigWarning("line_overvoltage", value=v_line_max, limit=line.rating_v_ln))
    if i_line_max > line.short_circuit_strength_a:
        found.append(RigWarning("line_overcurrent", value=i_line_max, limit=line.short_circuit_strength_a))
    elif i_line_max > line.rating_a + 0.005:
        found.append(RigWarning("line_overload", value=i_line_max, limit=line.rating_a))
    if i_statcom > p.statcom.rating_a + 0.005:
        found.append(RigWarning("statcom_overload", value=i_statcom, limit=p.statcom.rating_a))
    if sssc.state == "open winding":
        found.append(RigWarning("open_series_winding", value=sssc.winding_V))
    elif sssc.state == "dead" and source_running:
        found.append(RigWarning("line_dead"))
    return tuple(found)


def _dc_side(ac_power_w: float, efficiency: float) -> float:
    """DC power drawn for an AC power delivered (positive) or fed back to the DC bus (negative)."""
    return ac_power_w / efficiency if ac_power_w >= 0 else ac_power_w * efficiency


def _wrap(degrees: float) -> float:
    return (degrees + 180.0) % 360.0 - 180.0


def _solve_ports(y, d, j):
    """(Y + diag d) V = J for the three ports, by Cramer's rule on Python complex numbers (no array overhead)."""
    a00, a01, a02 = y[0][0] + d[0], y[0][1], y[0][2]
    a10, a11, a12 = y[1][0], y[1][1] + d[1], y[1][2]
    a20, a21, a22 = y[2][0], y[2][1], y[2][2] + d[2]
    b0, b1, b2 = j
    m0 = a11 * a22 - a12 * a21
    m1 = a10 * a22 - a12 * a20
    m2 = a10 * a21 - a11 * a20
    det = a00 * m0 - a01 * m1 + a02 * m2
    v0 = (b0 * m0 - a01 * (b1 * a22 - a12 * b2) + a02 * (b1 * a21 - a11 * b2)) / det
    v1 = (a00 * (b1 * a22 - a12 * b2) - b0 * m1 + a02 * (a10 * b2 - b1 * a20)) / det
    v2 = (a00 * (a11 * b2 - b1 * a21) - a01 * (a10 * b2 - b1 * a20) + b0 * m2) / det
    return v0, v1, v2


@lru_cache(maxsize=16)
def network_for(params: RigParams) -> FactsNetwork:
    """The cached prefactored network of these parameters."""
    return FactsNetwork(params)


def solve(params: RigParams, settings: RigSettings) -> Readings:
    """The readings of `settings` on the rig `params` (one nodal solve, spec 4.9)."""
    return network_for(params).solve(settings)
