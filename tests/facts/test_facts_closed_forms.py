"""The network solve against closed forms and against a plain 11x11 nodal solve written differently."""
import cmath
import math
from dataclasses import replace

import numpy as np
import pytest

from labpanel.engines.plants.facts import (RigParams, StatcomParams, line_abcd, reactive_only_angle,
                                           settings_for_mode, solve, source_emf, sssc_injection, statcom_emf)

RIG1, RIG2 = RigParams.rig1(), RigParams.rig2()


def test_abcd_of_the_ladder_is_the_closed_form_of_n_identical_sections():
    """N symmetric sections: A = cosh(N g), B = Zc sinh(N g), C = sinh(N g) / Zc with cosh g = 1 + ZY/2."""
    line = RIG1.line
    z, y = line.z_section, 2 * line.y_half_shunt
    gamma = cmath.acosh(1 + z * y / 2)
    zc = cmath.sqrt(z / (y * (1 + z * y / 4)))  # sqrt(B_section / C_section)
    n = line.sections
    (a, b), (c, d) = line_abcd(line)
    assert a == pytest.approx(cmath.cosh(n * gamma), rel=1e-12) and d == pytest.approx(a, rel=1e-12)
    assert b == pytest.approx(zc * cmath.sinh(n * gamma), rel=1e-12)
    assert c == pytest.approx(cmath.sinh(n * gamma) / zc, rel=1e-12)
    assert a * d - b * c == pytest.approx(1.0, abs=1e-12)  # a reciprocal two-port
    assert abs(zc) == pytest.approx(80.6, abs=0.05)  # G4's surge impedance


@pytest.mark.parametrize("kind, load", [("RL", 100), ("RL", 40), ("RC", 80), ("RL", 150), ("RL", 0)])
def test_uncompensated_receiving_voltage_is_v_s_over_a_plus_b_y(kind, load):
    (a, b), (c, d) = line_abcd(RIG1.line)
    s = settings_for_mode(RIG1, "none", load_pct=load, load_kind=kind)
    r = solve(RIG1, s)
    y_load = RIG1.load.admittance(load, kind)
    expected = source_emf(s) / (a + b * y_load)
    assert abs(r.receiving.v_phasor - expected) < 1e-4  # the 1 uOhm of a closed MCB 1 is all that differs
    i_s = (c + d * y_load) * expected
    assert abs(r.sending.i_phasor - i_s) < 1e-6


def test_sssc_circle_identity():
    """With the series path injecting, V_R = G (V_S + V_se) with one G for every SSSC angle (spec 9), and G is
    the closed form 1 / ((A + B Y_L) + Z_se (C + D Y_L))."""
    (a, b), (c, d) = line_abcd(RIG1.line)
    for kind, load in (("RL", 100), ("RC", 60)):
        y_load = RIG1.load.admittance(load, kind)
        g = 1.0 / ((a + b * y_load) + RIG1.sssc.z_leakage_ohm * (c + d * y_load))
        for theta in np.arange(-180, 181, 15):
            s = settings_for_mode(RIG1, "sssc", load_pct=load, load_kind=kind, theta_se_deg=float(theta))
            r = solve(RIG1, s)
            emf = source_emf(s) + sssc_injection(RIG1, s)
            assert r.receiving.V == pytest.approx(abs(g) * abs(emf), rel=1e-12)
            assert r.receiving.v_phasor == pytest.approx(g * emf, rel=1e-12)


def test_statcom_reactive_power_sign_g24():
    """For a lossless tie in phase with the PCC (P = 0): Q supplied = 3 V1 (V2 - V1) / X (G24)."""
    lossless = replace(RIG2, statcom=StatcomParams(pcc="M", ratio=127 / 110, z_coupling_ohm=complex(0, 2 * math.pi * 50 * 0.02)))
    for m in (0.70, 0.80, 0.90):
        s = settings_for_mode(lossless, "statcom", load_pct=100, m_st=m)
        s = s.replace(delta_st_deg=reactive_only_angle(lossless, s))
        r = solve(lossless, s)
        v1, v2, x = r.v_midpoint, r.statcom.emf_V, lossless.statcom.z_coupling_ohm.imag
        assert r.statcom.P_kW == pytest.approx(0.0, abs=1e-7)
        assert r.statcom.Q_kVAR * 1000 == pytest.approx(3 * v1 * (v2 - v1) / x, rel=1e-6)
    # E above V supplies vars (capacitive), below absorbs them (the manual's synchronous-condenser text)
    assert solve(lossless, s.replace(m_st=0.5)).statcom.Q_kVAR < 0 < r.statcom.Q_kVAR


def plain_nodal_solve(params: RigParams, s) -> np.ndarray:
    """Every element stamped into one 11x11 Y and one numpy solve: the textbook way, nothing reduced."""
    line, b = params.line, params.breakers
    n = line.sections + 1
    y = np.zeros((n, n), complex)
    j = np.zeros(n, complex)

    def stamp_branch(k, m, z):
        y[k, k] += 1 / z
        y[m, m] += 1 / z
        y[k, m] -= 1 / z
        y[m, k] -= 1 / z

    def stamp_source(k, emf, z):
        y[k, k] += 1 / z
        j[k] += emf / z

    for k in range(line.sections):
        stamp_branch(k, k + 1, line.z_section)
        y[k, k] += 1j * 2 * math.pi * 50 * line.c_f / 2
        y[k + 1, k + 1] += 1j * 2 * math.pi * 50 * line.c_f / 2
    y[-1, -1] += params.load.admittance(s.load_pct, s.load_kind)
    if not s.source_running:
        pass  # a stopped inverter's gates are off: an open circuit
    elif s.is_closed(b.bypass):
        stamp_source(0, source_emf(s), 1e-6)
    elif params.sssc and s.is_closed(b.series_source_side) and s.is_closed(b.series_line_side):
        if s.is_closed(b.sssc) and s.sssc_running:
            stamp_source(0, source_emf(s) + sssc_injection(params, s), params.sssc.z_leakage_ohm)
        else:
            stamp_source(0, source_emf(s), params.sssc.z_leakage_ohm + 1j * params.sssc.x_magnetizing_ohm)
    if s.statcom_running and s.is_closed(b.statcom):
        node = 5 if params.statcom.pcc == "M" else 10
        stamp_source(node, statcom_emf(params, s), params.statcom.z_coupling_ohm)
    if s.fault:
        node = 5 if s.fault == "M" else 10
        y[node, node] += 1 / params.fault_ohm
    return np.linalg.solve(y, j)


@pytest.mark.parametrize("params, mode, values", [
    (RIG1, "none", dict(load_pct=100)),
    (RIG1, "none", dict(load_pct=0)),
    (RIG1, "statcom", dict(load_pct=60, load_kind="RC", delta_st_deg=-19.0)),
    (RIG1, "sssc", dict(load_pct=80, theta_se_deg=60.9)),
    (RIG1, "upfc", dict(load_pct=100, delta_st_deg=-17, theta_se_deg=57.3)),
    (RIG1, "sssc", dict(load_pct=100, closed={2, 3})),
    (RIG1, "none", dict(load_pct=100, fault="R")),
    (RIG1, "none", dict(load_pct=100, fault="M")),
    (RIG2, "statcom", dict(load_pct=40, delta_st_deg=-22.0)),
    (RIG2, "statcom", dict(load_pct=100, m_st=0.0)),
    (RIG2, "statcom", dict(load_pct=100, fault="R", delta_st_deg=30.0)),
    (RIG2, "statcom", dict(load_pct=80, source_running=False)),
])
def test_port_reduction_equals_the_full_nodal_solve(params, mode, values):
    s = settings_for_mode(params, mode, **values)
    r = solve(params, s)
    np.testing.assert_allclose(np.array(r.node_voltages), plain_nodal_solve(params, s), atol=1e-9, rtol=0)


def test_source_filter_impedance_and_the_dc_side():
    """With the optional 2 mH output filter the sending end sags with load; the index found for 110 V is exact
    (V_S is affine in m_src), and the DC side pays P / eta for what each converter delivers."""
    from labpanel.engines.plants.facts import SourceParams, sending_voltage_index

    soft = replace(RIG2, source=SourceParams(z_filter_ohm=complex(0.2, 2 * math.pi * 50 * 2e-3)))
    s = settings_for_mode(soft, "none", load_pct=100)
    stiff_m = s.m_src
    drop = 110.0 - solve(soft, s).sending.V
    i = solve(RIG2, s).sending.i_phasor
    assert drop == pytest.approx(110.0 - abs(110.0 - soft.source.z_filter_ohm * i), abs=0.05)  # about Z_f I
    assert drop > 0.5
    m = sending_voltage_index(soft, s, 110.0)
    assert m > stiff_m and solve(soft, s.replace(m_src=m)).sending.V == pytest.approx(110.0, abs=1e-9)
    r = solve(RIG2, settings_for_mode(RIG2, "statcom", load_pct=100, delta_st_deg=-6.0))
    e_src = r.settings.m_src * 300 / math.sqrt(6)
    p_source = 3 * (e_src * r.sending.i_phasor.conjugate()).real
    p_statcom = r.statcom.dc_power_kW * 1000  # +80 W into the line plus its tie loss, over eta
    assert r.dc_power_w == pytest.approx(p_source / 0.95 + p_statcom, rel=1e-12)
    assert p_statcom == pytest.approx((r.statcom.P_kW * 1000 + 3 * 0.3 * r.statcom.I ** 2) / 0.95, rel=1e-9)
    assert r.dc_current_a == pytest.approx(r.dc_power_w / 300.0)
