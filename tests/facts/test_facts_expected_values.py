"""The readings of rigs/SPEC.md section 6 at its settings (V 0.1 V, I 0.01 A, P/Q 1 W/var, PF 0.001, 0.5 deg).

PF values are signed here as the spec prints them: + lag, - lead (magnitude and Q's sign in the engine).
"""
import math

import pytest

from labpanel.engines.plants.facts import (RigParams, best_statcom_angle, line_abcd, procedure_readings,
                                           reactive_only_angle, sending_voltage_index, settings_for_mode, solve,
                                           sssc_crossing_angle)

V, I, PQ, PF, ANGLE = 0.1 + 1e-9, 0.01 + 1e-9, 0.001 + 1e-9, 0.001 + 1e-9, 0.5

RIG1, RIG2 = RigParams.rig1(), RigParams.rig2()


def signed_pf(end):
    """+PF lagging, -PF leading; a PF that rounds to 1.000 is 1.0 whatever its sign."""
    if round(end.PF, 3) == 1.0:
        return 1.0
    return end.PF if end.Q_kVAR > 0 else -end.PF


def setting(params, mode, load, kind="RL", **values):
    base = settings_for_mode(params, "none", load_pct=load, load_kind=kind)
    m_src = sending_voltage_index(params, base, 110.0)
    return settings_for_mode(params, mode, load_pct=load, load_kind=kind, m_src=m_src, **values)


# -- 6.1 the line ------------------------------------------------------------------------------------
def test_line_constants():
    (a, b), (c, d) = line_abcd(RIG1.line)
    assert a == pytest.approx(0.9510 + 0.0081j, abs=6e-5) and d == pytest.approx(a)
    assert b == pytest.approx(4.064 + 24.737j, abs=6e-4)
    assert c.imag == pytest.approx(3.862e-3, abs=6e-7) and abs(c.real) < 2e-5  # spec prints j3.862 mS
    no_load = solve(RIG1, setting(RIG1, "none", 0))
    assert no_load.receiving.V == pytest.approx(115.66, abs=0.006)
    short_110 = solve(RIG1, setting(RIG1, "none", 100).replace(fault="R"))
    assert short_110.sending.I == pytest.approx(4.17, abs=I)
    short_127 = solve(RIG1, setting(RIG1, "none", 100).replace(fault="R", m_src=127.0 / 110.0 * 110 * math.sqrt(6) / 300))
    assert short_127.sending.I == pytest.approx(4.82, abs=I)


# -- 6.2 uncompensated line: every "Without" column, both rigs -------------------------------------
UNCOMPENSATED = [
    # load, I_S, P_S, Q_S, PF_S, V_R, I_R, P_R, Q_R, PF_R, V_M, VR
    ("RL", 100, 1.36, 0.340, 0.292, 0.759, 81.3, 1.60, 0.312, 0.234, 0.800, 96.0, 35.3),
    ("RL", 80, 1.13, 0.304, 0.217, 0.815, 86.8, 1.37, 0.285, 0.213, 0.800, 99.0, 26.8),
    ("RL", 60, 0.88, 0.257, 0.134, 0.886, 92.9, 1.10, 0.245, 0.183, 0.800, 102.3, 18.4),
    ("RL", 40, 0.60, 0.194, 0.045, 0.974, 99.7, 0.79, 0.188, 0.141, 0.800, 105.9, 10.3),
    ("RC", 100, 2.76, 0.882, -0.220, -0.970, 129.5, 2.55, 0.793, -0.594, -0.800, 116.7, -15.1),
    ("RC", 80, 2.28, 0.696, -0.287, -0.924, 129.7, 2.04, 0.636, -0.477, -0.800, 118.5, -15.2),
    ("RC", 60, 1.78, 0.501, -0.310, -0.850, 128.2, 1.51, 0.466, -0.349, -0.800, 119.1, -14.2),
]


@pytest.mark.parametrize("params", [RIG1, RIG2], ids=["rig1", "rig2"])
@pytest.mark.parametrize("row", UNCOMPENSATED, ids=lambda r: f"{r[0]}{r[1]}")
def test_uncompensated_line(params, row):
    kind, load, i_s, p_s, q_s, pf_s, v_r, i_r, p_r, q_r, pf_r, v_m, vr = row
    r = solve(params, setting(params, "none", load, kind))
    assert r.sending.V == pytest.approx(110.0, abs=V)
    assert r.sending.I == pytest.approx(i_s, abs=I)
    assert r.sending.P_kW == pytest.approx(p_s, abs=PQ) and r.sending.Q_kVAR == pytest.approx(q_s, abs=PQ)
    assert signed_pf(r.sending) == pytest.approx(pf_s, abs=PF)
    assert r.receiving.V == pytest.approx(v_r, abs=V) and r.receiving.I == pytest.approx(i_r, abs=I)
    assert r.receiving.P_kW == pytest.approx(p_r, abs=PQ) and r.receiving.Q_kVAR == pytest.approx(q_r, abs=PQ)
    assert signed_pf(r.receiving) == pytest.approx(pf_r, abs=PF)
    assert r.v_midpoint == pytest.approx(v_m, abs=V)
    assert r.voltage_regulation_pct == pytest.approx(vr, abs=0.05)


def test_textbook_regulation_second_line():
    got = [solve(RIG1, setting(RIG1, "none", load)).textbook_regulation_pct for load in (100, 80, 60, 40)]
    assert got == pytest.approx([42.3, 33.3, 24.5, 16.0], abs=0.05)


# -- 6.3 Exp. S, rig 2, STATCOM at M, m = 80 % -------------------------------------------------------
EXP_S = [
    # load, delta, PF_S, P_S, Q_S, I_S, V_R, Q_st, P_st, I_st, delta(P_st=0), PF_S there, V_R there, I_st at 0 deg
    (100, -6, 1.000, 0.333, 0.006, 1.01, 90.6, 0.308, 0.080, 0.99, -8.5, 1.000, 90.4, 1.20),
    (80, -14, 1.000, 0.580, 0.002, 1.76, 93.9, 0.312, -0.215, 1.18, -7.3, -0.998, 94.7, 1.00),
    (60, -19, 1.000, 0.727, 0.003, 2.20, 97.6, 0.295, -0.419, 1.59, -6.0, -0.985, 99.2, 0.79),
    (40, -22, 1.000, 0.804, -0.004, 2.44, 101.7, 0.260, -0.568, 1.93, -4.4, -0.936, 104.2, 0.55),
]


@pytest.mark.parametrize("row", EXP_S, ids=lambda r: f"{r[0]}%")
def test_exp_s_midpoint_statcom(row):
    load, delta, pf_s, p_s, q_s, i_s, v_r, q_st, p_st, i_st, delta0, pf0, v_r0, i_st_reset = row
    s = setting(RIG2, "statcom", load)
    assert s.m_st == 0.80 and RIG2.statcom.ratio * 0.8 * 300 / math.sqrt(6) == pytest.approx(113.1, abs=0.05)
    assert best_statcom_angle(RIG2, s) == pytest.approx(delta, abs=ANGLE)
    r = solve(RIG2, s.replace(delta_st_deg=delta))
    assert signed_pf(r.sending) == pytest.approx(pf_s, abs=PF)
    assert r.sending.P_kW == pytest.approx(p_s, abs=PQ) and r.sending.Q_kVAR == pytest.approx(q_s, abs=PQ)
    assert r.sending.I == pytest.approx(i_s, abs=I) and r.receiving.V == pytest.approx(v_r, abs=V)
    assert r.statcom.Q_kVAR == pytest.approx(q_st, abs=PQ) and r.statcom.P_kW == pytest.approx(p_st, abs=PQ)
    assert r.statcom.I == pytest.approx(i_st, abs=I)
    assert r.receiving.PF == pytest.approx(0.800, abs=PF)  # G6: the load's own PF
    zero_p = reactive_only_angle(RIG2, s)
    assert zero_p == pytest.approx(delta0, abs=0.05 + 1e-9)
    r0 = solve(RIG2, s.replace(delta_st_deg=zero_p))
    assert abs(r0.statcom.P_kW) < 1e-6
    assert signed_pf(r0.sending) == pytest.approx(pf0, abs=PF) and r0.receiving.V == pytest.approx(v_r0, abs=V)
    assert solve(RIG2, s.replace(delta_st_deg=0.0)).statcom.I == pytest.approx(i_st_reset, abs=I)


def test_exp_s_table_b():
    rows = {100: (81.3, 90.6, 35.3, 21.4, 21.7), 80: (86.8, 93.9, 26.8, 17.1, 16.2),
            60: (92.9, 97.6, 18.4, 12.7, 10.8), 40: (99.7, 101.7, 10.3, 8.1, 5.6)}
    for load, (v_without, v_with, vr_without, vr_with, vr_p0) in rows.items():
        result = procedure_readings(RIG2, "STATCOM", load)
        assert result.without.receiving.V == pytest.approx(v_without, abs=V)
        assert result.with_.receiving.V == pytest.approx(v_with, abs=V)
        assert result.without.voltage_regulation_pct == pytest.approx(vr_without, abs=0.05)
        assert result.with_.voltage_regulation_pct == pytest.approx(vr_with, abs=0.05)
        s = result.with_.settings
        r0 = solve(RIG2, s.replace(delta_st_deg=reactive_only_angle(RIG2, s)))
        assert r0.voltage_regulation_pct == pytest.approx(vr_p0, abs=0.05)


# The spec prints E = 128.7 V at 341 V; its own formula n m V_dc / sqrt 6 gives 128.6 V there (128.7 V would
# be 341.3 V); the PF and V_R it prints are those of 341 V.
@pytest.mark.parametrize("v_dc, emf, pf_s, v_r", [(270, 101.8, 0.946, 82.7), (300, 113.1, 1.000, 90.6),
                                                  (320, 120.7, -0.998, 93.0), (341, 128.6, -0.970, 97.6),
                                                  (360, 135.8, -0.887, 102.0)])
def test_exp_s_sensitivity_to_the_dc_rail(v_dc, emf, pf_s, v_r):
    result = procedure_readings(RIG2, "STATCOM", 100, v_dc=v_dc)
    r = result.with_
    assert r.sending.V == pytest.approx(110.0, abs=V)
    assert r.statcom.emf_V == pytest.approx(emf, abs=V)
    assert signed_pf(r.sending) == pytest.approx(pf_s, abs=PF) and r.receiving.V == pytest.approx(v_r, abs=V)


# -- 6.4 Exp. F STATCOM, rig 1, STATCOM at R, m = 95 % ------------------------------------------------
EXP_F_STATCOM = [
    # kind, load, delta, (S: V, I, P, Q, PF), (R: V, I, P, Q, PF), Q_st, P_st
    ("RL", 100, -17, (110.0, 1.36, 0.447, -0.042, -0.996), (107.5, 1.32, 0.425, -0.038, -0.996), 0.448, 0.121),
    ("RL", 80, -18, (110.0, 1.38, 0.451, -0.059, -0.992), (108.8, 1.32, 0.428, -0.055, -0.992), 0.391, 0.019),
    ("RL", 60, -19, (110.0, 1.40, 0.454, -0.076, -0.986), (110.1, 1.32, 0.431, -0.073, -0.986), 0.331, -0.087),
    ("RC", 100, -21, (110.0, 1.87, 0.589, -0.187, -0.953), (120.4, 1.70, 0.549, -0.275, -0.894), -0.238, 0.136),
    ("RC", 80, -20, (110.0, 1.72, 0.536, -0.185, -0.945), (119.3, 1.55, 0.502, -0.232, -0.907), -0.171, 0.036),
    ("RC", 60, -19, (110.0, 1.56, 0.484, -0.180, -0.937), (118.3, 1.39, 0.456, -0.192, -0.922), -0.105, -0.060),
]


def assert_end(end, expected):
    v, i, p, q, pf = expected
    assert end.V == pytest.approx(v, abs=V) and end.I == pytest.approx(i, abs=I)
    assert end.P_kW == pytest.approx(p, abs=PQ) and end.Q_kVAR == pytest.approx(q, abs=PQ)
    assert signed_pf(end) == pytest.approx(pf, abs=PF)


@pytest.mark.parametrize("row", EXP_F_STATCOM, ids=lambda r: f"{r[0]}{r[1]}")
def test_exp_f_statcom(row):
    kind, load, delta, s_end, r_end, q_st, p_st = row
    result = procedure_readings(RIG1, "STATCOM", load, kind)
    r = result.with_
    assert r.settings.m_st == 0.95 and r.statcom.emf_V == pytest.approx(116.4, abs=V)
    assert r.settings.delta_st_deg == pytest.approx(delta, abs=ANGLE)
    assert_end(r.sending, s_end)
    assert_end(r.receiving, r_end)
    assert r.statcom.Q_kVAR == pytest.approx(q_st, abs=PQ) and r.statcom.P_kW == pytest.approx(p_st, abs=PQ)


@pytest.mark.parametrize("load, delta, pf_s, pf_r, v_r, q_st", [(100, -17, -0.994, -0.992, 108.5, -0.360),
                                                                (60, -19, 0.999, 0.999, 106.0, None)])
def test_exp_f_statcom_capacitive_at_83_percent(load, delta, pf_s, pf_r, v_r, q_st):
    r = procedure_readings(RIG1, "STATCOM", load, "RC", m_st=0.83).with_
    assert r.statcom.emf_V == pytest.approx(101.7, abs=V)
    assert r.settings.delta_st_deg == pytest.approx(delta, abs=ANGLE)
    assert r.sending.PF == pytest.approx(abs(pf_s), abs=PF) and r.receiving.PF == pytest.approx(abs(pf_r), abs=PF)
    assert r.receiving.V == pytest.approx(v_r, abs=V)
    if q_st is not None:
        assert r.statcom.Q_kVAR == pytest.approx(q_st, abs=PQ)


def test_exp_f_closing_mcb4_at_reset_angle():
    r = solve(RIG1, setting(RIG1, "statcom", 100, delta_st_deg=0.0))
    assert r.statcom.I == pytest.approx(1.77, abs=I) and r.statcom.P_kW == pytest.approx(0.455, abs=PQ)


# -- 6.5 Exp. F SSSC ---------------------------------------------------------------------------------
EXP_F_SSSC = [
    # kind, load, theta, (S: I, P, Q, PF), (R: V, I, P, Q, PF), P_se W, Q_se var, V_se vs I
    ("RL", 100, 41.3, (1.84, 0.532, 0.291, 0.877), (110.0, 2.17, 0.572, 0.429, 0.800), 93, 254, 70.0),
    ("RL", 80, 60.9, (1.44, 0.450, 0.147, 0.950), (110.0, 1.73, 0.457, 0.343, 0.800), 40, 207, 79.0),
    ("RL", 60, 75.8, (1.04, 0.341, 0.040, 0.993), (110.0, 1.30, 0.343, 0.257, 0.800), 20, 152, 82.5),
    ("RC", 100, 122.5, (2.34, 0.602, -0.484, -0.779), (110.0, 2.17, 0.572, -0.429, -0.800), 38, 342, 83.7),
    ("RC", 80, 123.0, (1.93, 0.431, -0.471, -0.676), (110.0, 1.73, 0.457, -0.343, -0.800), 71, 275, 75.5),
    ("RC", 60, 121.9, (1.53, 0.274, -0.424, -0.542), (110.0, 1.30, 0.343, -0.257, -0.800), 96, 203, 64.7),
]


@pytest.mark.parametrize("row", EXP_F_SSSC, ids=lambda r: f"{r[0]}{r[1]}")
def test_exp_f_sssc(row):
    kind, load, theta, s_end, r_end, p_se, q_se, to_current = row
    result = procedure_readings(RIG1, "SSSC", load, kind)
    r = result.with_
    assert r.sssc.amplitude_V == pytest.approx(49.0, abs=V)
    assert r.settings.theta_se_deg == pytest.approx(theta, abs=0.05 + 1e-9)
    assert_end(r.sending, (110.0, *s_end))
    assert_end(r.receiving, r_end)
    assert r.sssc.P_kW * 1000 == pytest.approx(p_se, abs=1.0) and r.sssc.Q_kVAR * 1000 == pytest.approx(q_se, abs=1.0)
    assert r.sssc.angle_to_current_deg == pytest.approx(to_current, abs=0.05 + 1e-9)


def test_exp_f_sssc_series_voltages_and_closing_at_90_degrees():
    for load, needed in ((100, 148.8), (80, 139.4), (60, 130.2)):
        r = procedure_readings(RIG1, "SSSC", load).with_
        assert abs(r.node_voltages[0]) == pytest.approx(needed, abs=0.15)  # |V_S + V_se| less the leakage drop
        assert "line_overvoltage" in {w.code for w in r.warnings}
    expected = {("RL", 100): 88.1, ("RL", 80): 94.3, ("RL", 60): 101.2, ("RC", 100): 141.9, ("RC", 80): 142.6,
                ("RC", 60): 141.2}
    for (kind, load), v_r in expected.items():
        r = solve(RIG1, setting(RIG1, "sssc", load, kind, theta_se_deg=90.0))
        assert r.receiving.V == pytest.approx(v_r, abs=V)


def test_open_series_winding_g17():
    s = setting(RIG1, "sssc", 100).replace(closed={2, 3})
    r = solve(RIG1, s)
    assert r.receiving.V == pytest.approx(26.3, abs=V)
    assert r.sssc.state == "open winding" and r.sssc.winding_V == pytest.approx(166, abs=0.5)
    assert "open_series_winding" in {w.code for w in r.warnings}
    dead = solve(RIG1, s.replace(closed={3}))
    assert dead.receiving.V == 0.0 and dead.sssc.state == "dead"


# -- 6.6 Exp. F UPFC ---------------------------------------------------------------------------------
EXP_F_UPFC = [
    # kind, load, m_st, delta, theta, (S: I, P, PF), (R: V, I, PF), Q_st var, P_st W, P_se W,
    # after repeating step 6: delta', PF_S, PF_R, V_R, I_S
    ("RL", 100, 0.95, -17, 57.3, (2.68, 0.872, 0.986), (110.0, 2.82, 0.995), 339, -355, 156, (-11, 0.987, 0.980, 111.3, 2.32)),
    ("RL", 80, 0.95, -18, 65.2, (2.72, 0.895, 0.997), (110.0, 2.83, 1.000), 336, -475, 140, (-12, 0.998, 0.995, 111.4, 2.36)),
    ("RL", 60, 0.95, -19, 72.8, (2.76, 0.909, 1.000), (110.0, 2.82, 0.997), 332, -586, 124, (-13, 0.999, 1.000, 111.5, 2.40)),
    ("RC", 100, 0.83, -17, 65.6, (2.72, 0.895, 0.997), (110.0, 2.82, 1.000), -432, -360, 139, (-11, 0.999, 0.996, 111.5, 2.37)),
]


@pytest.mark.parametrize("row", EXP_F_UPFC, ids=lambda r: f"{r[0]}{r[1]}")
def test_exp_f_upfc(row):
    kind, load, m_st, delta, theta, (i_s, p_s, pf_s), (v_r, i_r, pf_r), q_st, p_st, p_se, again = row
    r = procedure_readings(RIG1, "UPFC", load, kind, m_st=m_st).with_
    assert r.settings.delta_st_deg == pytest.approx(delta, abs=ANGLE)
    assert r.settings.theta_se_deg == pytest.approx(theta, abs=0.05 + 1e-9)
    assert r.sending.I == pytest.approx(i_s, abs=I) and r.sending.P_kW == pytest.approx(p_s, abs=PQ)
    assert r.sending.PF == pytest.approx(pf_s, abs=PF)
    assert r.receiving.V == pytest.approx(v_r, abs=V) and r.receiving.I == pytest.approx(i_r, abs=I)
    assert r.receiving.PF == pytest.approx(pf_r, abs=PF)
    assert r.statcom.Q_kVAR * 1000 == pytest.approx(q_st, abs=1.0) and r.statcom.P_kW * 1000 == pytest.approx(p_st, abs=1.0)
    assert r.sssc.P_kW * 1000 == pytest.approx(p_se, abs=1.0)
    # G25: repeating step 6 once after step 8
    delta2, pf_s2, pf_r2, v_r2, i_s2 = again
    best = best_statcom_angle(RIG1, r.settings)
    assert best == pytest.approx(delta2, abs=ANGLE)
    r2 = solve(RIG1, r.settings.replace(delta_st_deg=best))
    assert r2.sending.PF == pytest.approx(pf_s2, abs=PF) and r2.receiving.PF == pytest.approx(pf_r2, abs=PF)
    assert r2.receiving.V == pytest.approx(v_r2, abs=V) and r2.sending.I == pytest.approx(i_s2, abs=I)


def test_upfc_capacitive_at_95_percent_cannot_reach_equal_voltages():
    result = procedure_readings(RIG1, "UPFC", 100, "RC")
    assert result.with_ is None and "no SSSC angle" in result.note
    s = setting(RIG1, "upfc", 100, "RC", delta_st_deg=-21.0)
    assert sssc_crossing_angle(RIG1, s) is None
