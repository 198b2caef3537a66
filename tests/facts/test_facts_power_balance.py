"""Physics the solve must keep whatever the student sets: power balance and Kirchhoff at every node."""
import math

import numpy as np
from hypothesis import given, strategies as st

from labpanel.engines.plants.facts import RigParams, RigSettings, solve

RIGS = {1: RigParams.rig1(), 2: RigParams.rig2()}


settings = st.builds(
    RigSettings,
    load_pct=st.sampled_from([0.0, 10.0, 40.0, 60.0, 80.0, 100.0, 150.0]),
    load_kind=st.sampled_from(["RL", "RC"]),
    m_src=st.floats(0.0, 1.0),
    m_st=st.floats(0.0, 1.0),
    delta_st_deg=st.floats(-180.0, 180.0),
    theta_se_deg=st.floats(-180.0, 180.0),
    v_dc=st.floats(262.5, 400.0),
    closed=st.frozensets(st.integers(1, 5)),
    source_running=st.booleans(),
    statcom_running=st.booleans(),
    sssc_running=st.booleans(),
    fault=st.sampled_from([None, None, "R", "M"]),
)


@given(rig=st.sampled_from([1, 2]), s=settings)
def test_power_delivered_equals_power_absorbed(rig, s):
    """P_S (+ P_se when injecting) + P_st = series-path, line, load and fault losses (C absorbs no P)."""
    params = RIGS[rig]
    r = solve(params, s)
    v = np.array(r.node_voltages)
    line = params.line
    delivered = 1000 * (r.sending.P_kW + r.statcom.P_kW + (r.sssc.P_kW if r.sssc.state == "injecting" else 0.0))
    r_series = {"bypassed": 1e-6, "injecting": params.sssc.z_leakage_ohm.real if params.sssc else 0.0,
                "open winding": params.sssc.z_leakage_ohm.real if params.sssc else 0.0, "dead": 0.0}[r.sssc.state]
    absorbed = 3 * r_series * r.sending.I ** 2
    absorbed += 3 * line.r_ohm * float(np.sum(np.abs(np.diff(v) / line.z_section) ** 2))
    absorbed += 3 * abs(v[-1]) ** 2 * params.load.admittance(s.load_pct, s.load_kind).real
    if s.fault:
        absorbed += 3 * abs(v[-1 if s.fault == "R" else line.midpoint]) ** 2 / params.fault_ohm
    # within 1 mW (a thousandth of the meters' last digit): an unloaded line at m = 1 balances its 0.8 W of
    # charging losses only to a few microwatts, and loaded settings to ~2e-8 relative
    assert math.isclose(delivered, absorbed, rel_tol=1e-7, abs_tol=1e-3)


@given(rig=st.sampled_from([1, 2]), s=settings)
def test_kirchhoff_current_law_at_every_inner_node(rig, s):
    params = RIGS[rig]
    v = np.array(solve(params, s).node_voltages)
    line = params.line
    y_s, y_h = 1 / line.z_section, line.y_half_shunt
    for k in range(1, line.sections):
        if k == line.midpoint:
            continue  # a port: the STATCOM or a fault may inject there
        into = (v[k - 1] - v[k]) * y_s + (v[k + 1] - v[k]) * y_s
        assert abs(into - 2 * y_h * v[k]) <= 1e-9 * max(1.0, abs(v[k]) * abs(y_s))
