"""What the student tunes at the bench, done numerically: the settings the procedures reach.

- `sending_voltage_index`: the source modulation index that puts V_S at 110 V (step 4).
- `best_statcom_angle`: the 1-degree angle the PF meters lead to (step 6 / step 17), with every
  current inside its 2.5 A rating (spec 6.3: max PF_S on rig 2; 6.4: max min(PF_S, PF_R) on rig 1).
- `reactive_only_angle`: the angle where the STATCOM exchanges no active power (the textbook point).
- `sssc_crossing_angle`: the SSSC angle where V_R = V_S, the first crossing reached stepping from
  the reset angle 90 degrees (SSSC step 6, UPFC step 8; spec 6.5).
- `procedure_readings`: the "Without" and "With" readings of one loading, as the manual fills them.
- `voltage_control_point`: the theory's voltage-regulation mode (not a procedure step).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from labpanel.engines.plants.facts.network import network_for
from labpanel.engines.plants.facts.params import RigParams
from labpanel.engines.plants.facts.readings import Readings
from labpanel.engines.plants.facts.settings import RigSettings, settings_for_mode

ANGLE_STEP_DEG = 1.0  # one key press (G14)


class SourceLimit(ValueError):
    """The source inverter cannot reach the asked sending-end voltage at this DC voltage (G3)."""


def sending_voltage_index(params: RigParams, settings: RigSettings, volts: float = 110.0) -> float:
    """The m_src that makes |V_S| = volts in `settings` (exact: V_S is affine in m_src).

    Raises SourceLimit when it would need m_src above 1 (the DC bus is too low, G3).
    """
    net = network_for(params)
    on = settings.replace(source_running=True)
    v0 = net.solve(on.replace(m_src=0.0)).sending.v_phasor
    v1 = net.solve(on.replace(m_src=1.0)).sending.v_phasor
    slope = v1 - v0  # V_S(m) = v0 + slope * m; solve |v0 + slope m| = volts for m >= 0
    a = abs(slope) ** 2
    b = 2.0 * (v0 * slope.conjugate()).real
    c = abs(v0) ** 2 - volts ** 2
    disc = b * b - 4 * a * c
    if a == 0 or disc < 0:
        raise SourceLimit(f"the sending end cannot be brought to {volts:g} V in this state")
    m = (-b + math.sqrt(disc)) / (2 * a)
    if m > 1.0 + 1e-12:
        reach = abs(v0 + slope)
        raise SourceLimit(f"the source inverter reaches only {reach:.1f} V at V_dc = {settings.v_dc:g} V "
                          f"(m = 100 %); {volts:g} V needs about {settings.v_dc * m:.1f} V on the DC bus")
    return max(m, 0.0)


def _currents_ok(r: Readings, limit: float) -> bool:
    """The currents the student sees (the two meters and the STATCOM display) within the rating."""
    return max(r.sending.I, r.receiving.I, r.statcom.I) <= limit + 1e-9


def best_statcom_angle(params: RigParams, settings: RigSettings, objective: str | None = None,
                       current_limit_a: float | None = None) -> float:
    """The whole-degree STATCOM angle that maximises the power factor the procedure asks for.

    objective 'sending' (max PF_S, rig 2's step 17) or 'both' (max min(PF_S, PF_R), rig 1's step 6);
    by default 'both' with the STATCOM at R, 'sending' at M. Angles whose currents exceed the
    rating (2.5 A) are skipped, as a student stops where the meters warn, and so are angles where a
    meter shows reverse power (the STATCOM driving power back into the source: a high PF magnitude,
    but not the compensation the procedure asks for).
    """
    objective = objective or ("both" if params.statcom.pcc == "R" else "sending")
    limit = current_limit_a if current_limit_a is not None else params.line.rating_a
    net = network_for(params)
    best, best_pf = 0.0, -1.0
    for angle in np.arange(-180.0, 180.0 + 0.5, ANGLE_STEP_DEG):
        r = net.solve(settings.replace(delta_st_deg=float(angle)))
        if not _currents_ok(r, limit) or r.sending.reverse_power or (objective == "both" and r.receiving.reverse_power):
            continue  # a reverse-power reading is no unity power factor: the source would be fed
        pf = r.sending.PF if objective == "sending" else min(r.sending.PF, r.receiving.PF)
        if pf > best_pf + 1e-12:
            best, best_pf = float(angle), pf
    return best


def reactive_only_angle(params: RigParams, settings: RigSettings) -> float:
    """The STATCOM angle (nearest the PCC voltage's) at which its active power is zero."""
    net = network_for(params)

    def p_st(angle: float) -> float:
        return net.solve(settings.replace(delta_st_deg=angle)).statcom.P_kW

    return _angle_root(p_st, _pcc_angle(params, settings), "no angle gives the STATCOM zero active power in this state")


def _pcc_angle(params: RigParams, settings: RigSettings) -> float:
    """The angle of the PCC voltage with the STATCOM disconnected: where its P = 0 angles lie near."""
    node = network_for(params).solve(settings.replace(statcom_running=False)).node_voltages[params.statcom_node]
    return math.degrees(math.atan2(node.imag, node.real))


def _angle_root(f, start: float, message: str) -> float:
    """The root of f(angle) nearest `start`, bracketed by widening steps."""
    for width in (2.0, 5.0, 10.0, 20.0, 45.0, 90.0):
        lo, hi = start - width, start + width
        if f(lo) * f(hi) < 0:
            return brentq(f, lo, hi, xtol=1e-9)
    raise ValueError(message)


def sssc_crossing_angle(params: RigParams, settings: RigSettings, start_deg: float | None = None) -> float | None:
    """The SSSC angle where |V_R| = |V_S|, reached first stepping from `start_deg` (the reset 90 degrees)
    in the direction that brings the two closer; None when no angle reaches it (spec 6.6's RC case)."""
    if params.sssc is None:
        raise ValueError(f"rig {params.rig} has no SSSC")
    start = params.sssc.theta_after_reset_deg if start_deg is None else start_deg
    net = network_for(params)

    def gap(angle: float) -> float:
        r = net.solve(settings.replace(theta_se_deg=angle))
        return r.receiving.V - r.sending.V

    g0 = gap(start)
    if g0 == 0:
        return start
    direction = 1.0 if abs(gap(start + ANGLE_STEP_DEG)) < abs(g0) else -1.0
    previous, g_prev = start, g0
    for k in range(1, 361):
        angle = start + direction * k * ANGLE_STEP_DEG
        g = gap(angle)
        if g == 0 or g * g_prev < 0:
            root = brentq(gap, min(previous, angle), max(previous, angle), xtol=1e-6)
            return _wrap(root)
        previous, g_prev = angle, g
    return None


def _wrap(degrees: float) -> float:
    return (degrees + 180.0) % 360.0 - 180.0


@dataclass(frozen=True)
class ProcedureResult:
    """One loading of a procedure: what the student notes before and after compensating."""
    device: str  # "STATCOM", "SSSC" or "UPFC"
    without: Readings
    with_: Readings | None  # None when the procedure cannot reach its aim (e.g. no SSSC crossing)
    note: str = ""


def procedure_readings(params: RigParams, device: str, load_pct: float, load_kind: str = "RL",
                       v_dc: float = 300.0, m_st: float | None = None, sending_v: float = 110.0) -> ProcedureResult:
    """Run a procedure at one loading as the manual does (STATCOM 4-7, SSSC 4-7, UPFC 4-9, rig 2 13-18)."""
    net = network_for(params)
    base = settings_for_mode(params, "none", load_pct=load_pct, load_kind=load_kind, v_dc=v_dc)
    m_src = sending_voltage_index(params, base, sending_v)
    base = base.replace(m_src=m_src)
    without = net.solve(base)
    m_st = params.default_m_st if m_st is None else m_st
    if device == "STATCOM":
        s = settings_for_mode(params, "statcom", load_pct=load_pct, load_kind=load_kind, v_dc=v_dc, m_src=m_src,
                              m_st=m_st)
        s = s.replace(delta_st_deg=best_statcom_angle(params, s))
        return ProcedureResult(device, without, net.solve(s))
    if device == "SSSC":
        s = settings_for_mode(params, "sssc", load_pct=load_pct, load_kind=load_kind, v_dc=v_dc, m_src=m_src)
        theta = sssc_crossing_angle(params, s)
        if theta is None:
            return ProcedureResult(device, without, None, "no SSSC angle makes V_R equal to V_S")
        return ProcedureResult(device, without, net.solve(s.replace(theta_se_deg=theta)))
    if device == "UPFC":
        st = settings_for_mode(params, "statcom", load_pct=load_pct, load_kind=load_kind, v_dc=v_dc, m_src=m_src,
                               m_st=m_st)
        delta = best_statcom_angle(params, st)
        s = settings_for_mode(params, "upfc", load_pct=load_pct, load_kind=load_kind, v_dc=v_dc, m_src=m_src,
                              m_st=m_st, delta_st_deg=delta)
        theta = sssc_crossing_angle(params, s)
        if theta is None:
            return ProcedureResult(device, without, None, "no SSSC angle makes V_R equal to V_S")
        return ProcedureResult(device, without, net.solve(s.replace(theta_se_deg=theta)))
    raise ValueError(f"unknown device '{device}'; use STATCOM, SSSC or UPFC")


def voltage_control_point(params: RigParams, settings: RigSettings, pcc_volts: float) -> RigSettings:
    """The theory's "Voltage Regulation" mode (manual, STATCOM modes A): the STATCOM's index and angle
    that hold its PCC at `pcc_volts` with no active power through its DC side (its EMF supplies only
    vars, the network covers the tie's loss), as a STATCOM on a bare capacitor settles. Not a
    procedure step; the point pandapower's create_ssc computes.

    Raises ValueError when no index up to 1 reaches the voltage.
    """
    net = network_for(params)

    def dc_power(s: RigSettings) -> float:
        return net.solve(s).statcom.dc_power_kW

    start = _pcc_angle(params, settings)

    def at_index(m: float) -> RigSettings:
        s = settings.replace(m_st=m)
        angle = _angle_root(lambda a: dc_power(s.replace(delta_st_deg=a)), start, "no angle without DC power")
        return s.replace(delta_st_deg=angle)

    def gap(m: float) -> float:
        return abs(net.solve(at_index(m)).node_voltages[params.statcom_node]) - pcc_volts

    lo, hi = 0.3, 1.0
    if gap(lo) * gap(hi) > 0:
        raise ValueError(f"the STATCOM cannot hold {pcc_volts:g} V at its PCC with an index up to 100 %")
    return at_index(brentq(gap, lo, hi, xtol=1e-12))
