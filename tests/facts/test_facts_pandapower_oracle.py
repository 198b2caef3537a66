"""pandapower (test extra) as an independent oracle of the network solve (rigs/SPEC.md 4.9, 8).

The same rig is built as a pandapower network: ten 1-km lines with the section's r, x and c (its
pi model puts C/2 at each end, as the artificial line does), the load as a constant-impedance shunt,
each converter as an ext_grid at its EMF (magnitude and angle) behind its impedance as a line without
capacitance, a bolted fault as a large shunt. Its Newton-Raphson load flow must give the engine's
node voltages and powers.
"""
import cmath
import math

import pytest

pp = pytest.importorskip("pandapower")

from labpanel.engines.plants.facts import (BASE_V_LN, RigParams, settings_for_mode, solve, source_emf,  # noqa: E402
                                           sssc_injection, statcom_emf)

V_LL_KV = 0.22
RIG1, RIG2 = RigParams.rig1(), RigParams.rig2()
FAULT_OHM = 0.1  # near-bolted (the line has 25 ohm); Newton-Raphson from a flat start fails much closer to 0


def _branch(net, a, b, z: complex, c_f: float = 0.0):
    return pp.create_line_from_parameters(net, a, b, length_km=1.0, r_ohm_per_km=z.real, x_ohm_per_km=z.imag,
                                          c_nf_per_km=c_f * 1e9, max_i_ka=1.0)


def _emf(net, bus, e: complex):
    pp.create_ext_grid(net, bus, vm_pu=abs(e) / BASE_V_LN, va_degree=math.degrees(cmath.phase(e)))


def pandapower_solution(params: RigParams, s, ssc_pcc_volts: float | None = None) -> dict:
    """Node voltages (V L-N phasors) of S', n1..n10 and the sending-end S (VA, 3-phase) by pandapower;
    with ssc_pcc_volts, pandapower's own STATCOM (create_ssc) holds the PCC at that voltage."""
    net = pp.create_empty_network(f_hz=50.0, sn_mva=0.001)
    line = params.line
    nodes = [pp.create_bus(net, vn_kv=V_LL_KV) for _ in range(line.sections + 1)]
    for k in range(line.sections):
        _branch(net, nodes[k], nodes[k + 1], line.z_section, line.c_f)
    y_load = params.load.admittance(s.load_pct, s.load_kind)
    if y_load:
        pp.create_shunt(net, nodes[-1], p_mw=V_LL_KV ** 2 * y_load.real, q_mvar=-V_LL_KV ** 2 * y_load.imag,
                        vn_kv=V_LL_KV)
    if s.fault:
        where = nodes[-1] if s.fault == "R" else nodes[line.midpoint]
        y = 1.0 / FAULT_OHM
        pp.create_shunt(net, where, p_mw=V_LL_KV ** 2 * y, q_mvar=0.0, vn_kv=V_LL_KV)
    b = params.breakers
    e_src = source_emf(s)
    series = None
    if s.is_closed(b.bypass):
        _emf(net, nodes[0], complex(e_src))
    elif s.is_closed(b.series_source_side) and s.is_closed(b.series_line_side):
        src = pp.create_bus(net, vn_kv=V_LL_KV)
        injecting = s.is_closed(b.sssc) and s.sssc_running
        z = params.sssc.z_leakage_ohm + (0j if injecting else complex(0, params.sssc.x_magnetizing_ohm))
        e = e_src + (sssc_injection(params, s) if injecting else 0j)
        _emf(net, src, e)
        series = (_branch(net, src, nodes[0], z), e)
    if s.statcom_running and s.is_closed(b.statcom):
        st = pp.create_bus(net, vn_kv=V_LL_KV)
        _emf(net, st, statcom_emf(params, s))
        _branch(net, st, nodes[params.statcom_node], params.statcom.z_coupling_ohm)
    # flat start: from a DC start Newton-Raphson can settle on V = 0 at a bus, where the power mismatch
    # V I* vanishes too (a spurious root of the power equations, not of the circuit)
    if ssc_pcc_volts is not None:
        z = params.statcom.z_coupling_ohm
        pp.create_ssc(net, nodes[params.statcom_node], r_ohm=z.real, x_ohm=z.imag, set_vm_pu=ssc_pcc_volts / BASE_V_LN,
                      vm_internal_pu=1.0, va_internal_degree=0.0, controllable=True)
    pp.runpp(net, tolerance_mva=1e-13, max_iteration=50, init="flat")
    if (net.res_bus.vm_pu < 1e-9).any():  # the same spurious root, behind a near-short: Gauss-Seidel avoids it
        pp.runpp(net, tolerance_mva=1e-11, algorithm="gs", max_iteration=50000, init="flat")
    volts = [BASE_V_LN * net.res_bus.vm_pu[n] * cmath.exp(1j * math.radians(net.res_bus.va_degree[n])) for n in nodes]
    if series is None:
        grid = net.res_ext_grid.iloc[0]
        s_send = complex(grid.p_mw, grid.q_mvar) * 1e6
    else:
        index, e = series
        s_from = complex(net.res_line.p_from_mw[index], net.res_line.q_from_mvar[index]) * 1e6
        s_send = s_from * (e_src / e) if e else 0j  # the meter sits at S, before the injection
    return {"nodes": volts, "s_send": s_send, "net": net}


CASES = {
    "rig1 RL 100 uncompensated": (RIG1, "none", dict(load_pct=100)),
    "rig1 RC 80 uncompensated": (RIG1, "none", dict(load_pct=80, load_kind="RC")),
    "rig2 STATCOM at M, -6 deg": (RIG2, "statcom", dict(load_pct=100, delta_st_deg=-6.0)),
    "rig2 STATCOM at M, 40 %, -22 deg": (RIG2, "statcom", dict(load_pct=40, delta_st_deg=-22.0)),
    "rig1 STATCOM at R, -17 deg": (RIG1, "statcom", dict(load_pct=100, delta_st_deg=-17.0)),
    "rig1 STATCOM at R, RC 100, +60 deg": (RIG1, "statcom", dict(load_pct=100, load_kind="RC", delta_st_deg=60.0)),
    "rig1 SSSC at 41.28 deg": (RIG1, "sssc", dict(load_pct=100, theta_se_deg=41.28)),
    "rig1 SSSC RC 60 at 121.9 deg": (RIG1, "sssc", dict(load_pct=60, load_kind="RC", theta_se_deg=121.9)),
    "rig1 UPFC": (RIG1, "upfc", dict(load_pct=80, delta_st_deg=-18.0, theta_se_deg=65.2)),
    "rig1 open series winding": (RIG1, "sssc", dict(load_pct=100, sssc_running=False)),
    "rig1 fault at M": (RIG1, "none", dict(load_pct=100, fault="M")),
    "rig2 fault at R, STATCOM on": (RIG2, "statcom", dict(load_pct=60, fault="R", delta_st_deg=-10.0)),
}


@pytest.mark.parametrize("name", list(CASES))
def test_engine_matches_pandapower(name):
    params, mode, values = CASES[name]
    s = settings_for_mode(params, mode, **values)
    if "fault" in values:
        params = _with_fault_ohm(params, FAULT_OHM)
    r = solve(params, s)
    oracle = pandapower_solution(params, s)
    for ours, theirs in zip(r.node_voltages, oracle["nodes"]):
        assert abs(ours - theirs) < 2e-5, (name, ours, theirs)  # volts
    s_send = complex(r.sending.P_kW, r.sending.Q_kVAR) * 1000
    assert abs(s_send - oracle["s_send"]) < 2e-3  # VA
    assert r.receiving.V == pytest.approx(abs(oracle["nodes"][-1]), abs=2e-5)


def test_the_reference_points_of_spec_section_8():
    """Spec 8: pandapower gives V_R = 81.294 V at -14.974 deg for the uncompensated 100 % R-L line."""
    s = settings_for_mode(RIG1, "none", load_pct=100)
    v_r = pandapower_solution(RIG1, s)["nodes"][-1]
    assert abs(v_r) == pytest.approx(81.294, abs=5e-4)
    assert math.degrees(cmath.phase(v_r)) == pytest.approx(-14.974, abs=5e-4)
    ours = solve(RIG1, s).receiving.v_phasor
    assert abs(ours - v_r) < 2e-5


def _with_fault_ohm(params, ohm):
    from dataclasses import replace

    return replace(params, fault_ohm=ohm)


def test_voltage_control_mode_matches_pandapowers_statcom():
    """The theory's voltage-regulation mode: pandapower's create_ssc holding |V_M| = 110 V on rig 2 at 100 %
    (spec 8: EMF 118.296 V at -9.109 deg, 435.76 var, V_R 93.118 V) is our voltage_control_point."""
    from labpanel.engines.plants.facts.procedure import voltage_control_point

    s = settings_for_mode(RIG2, "statcom", load_pct=100)
    ours = voltage_control_point(RIG2, s, 110.0)
    r = solve(RIG2, ours)
    e = statcom_emf(RIG2, ours)
    oracle = pandapower_solution(RIG2, s.replace(statcom_running=False), ssc_pcc_volts=110.0)
    ssc = oracle["net"].res_ssc.iloc[0]
    assert abs(e) == pytest.approx(ssc.vm_internal_pu * BASE_V_LN, abs=1e-4)
    assert math.degrees(cmath.phase(e)) == pytest.approx(ssc.va_internal_degree, abs=1e-5)
    assert abs(e) == pytest.approx(118.296, abs=5e-4) and math.degrees(cmath.phase(e)) == pytest.approx(-9.109, abs=5e-4)
    assert r.statcom.Q_kVAR * 1000 == pytest.approx(435.76, abs=0.005)
    assert r.receiving.V == pytest.approx(abs(oracle["nodes"][-1]), abs=1e-5)
    assert r.receiving.V == pytest.approx(93.118, abs=5e-4)
    assert abs(r.statcom.dc_power_kW) < 1e-9  # no active power through the converter
