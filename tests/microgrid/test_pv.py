"""The 90-V panel and its arrays against spec 6.8 and against pvlib as an independent implementation."""
import numpy as np
import pytest

from labpanel.engines.plants.microgrid.pv import (DATASHEET, PANEL, PanelConditions, PanelInString, PVArray,
                                                  cell_temperature, current_at, panel_parameters, voltage_at)

pvlib = pytest.importorskip("pvlib")

STC = PanelConditions(1000.0, 25.0)
ROOFTOP = PanelConditions.from_ambient(800.0, 30.0)  # cell 55 °C
LOW = PanelConditions.from_ambient(400.0, 25.0)  # cell 37.5 °C


def test_noct_rule_gives_the_spec_cell_temperatures():
    assert cell_temperature(800.0, 30.0) == pytest.approx(55.0)
    assert cell_temperature(400.0, 25.0) == pytest.approx(37.5)


@pytest.mark.parametrize("conditions, v, i, p, voc", [
    (STC, 90.0, 2.222, 200.0, 108.0),
    (ROOFTOP, 77.1, 1.792, 138.0, 94.5),
    (LOW, 82.8, 0.894, 74.0, None),
])
def test_per_panel_mpp_of_spec_6_8(conditions, v, i, p, voc):
    array = PVArray.uniform(1, 1, conditions)
    mpp = array.mpp()
    assert mpp.v == pytest.approx(v, abs=0.1)
    assert mpp.i == pytest.approx(i, abs=0.001)
    assert mpp.p == pytest.approx(p, abs=0.5)
    if voc is not None:
        assert array.voc() == pytest.approx(voc, abs=0.1)


@pytest.mark.parametrize("conditions, expected", [
    (STC, {3: (270, 600, 324), 4: (360, 800, 432), 5: (450, 1000, 540)}),
    (ROOFTOP, {3: (231, 415, None), 4: (308, 553, None), 5: (386, 691, None)}),
    (LOW, {3: (248, 222, None), 4: (331, 296, None), 5: (414, 370, None)}),
])
def test_string_mpps_of_spec_6_8(conditions, expected):
    for n, (v, p, voc) in expected.items():
        array = PVArray.uniform(n, 1, conditions)
        mpp = array.mpp()
        assert mpp.v == pytest.approx(v, abs=0.6)
        assert mpp.p == pytest.approx(p, abs=1.0)
        if voc is not None:
            assert array.voc() == pytest.approx(voc, abs=0.1)


def test_the_600_v_input_limit_is_crossed_at_minus_4_4_degrees_with_five_panels():
    five = lambda t: PVArray.uniform(5, 1, PanelConditions(1000.0, t)).voc()
    assert five(-4.3) < 600.0 < five(-4.5)


def test_fit_of_the_datasheet_by_pvlib_gives_the_spec_reference_parameters():
    d = DATASHEET
    fitted, _ = pvlib.ivtools.sdm.fit_desoto(d.v_mp, d.i_mp, d.v_oc, d.i_sc, d.alpha_isc_pct / 100 * d.i_sc,
                                             d.beta_voc_pct / 100 * d.v_oc, d.cells)
    assert fitted["a_ref"] == pytest.approx(PANEL.a_ref, rel=2e-4)
    assert fitted["I_L_ref"] == pytest.approx(PANEL.i_l_ref, rel=1e-5)
    assert fitted["R_s"] == pytest.approx(PANEL.r_s, rel=2e-3)
    assert fitted["R_sh_ref"] == pytest.approx(PANEL.r_sh_ref, rel=1e-3)
    assert fitted["I_o_ref"] == pytest.approx(PANEL.i_o_ref, rel=5e-3)


GRID = [(g, t) for g in (100.0, 250.0, 400.0, 800.0, 1000.0, 1200.0) for t in (-10.0, 25.0, 45.0, 70.0)]


@pytest.mark.parametrize("g, t", GRID)
def test_translation_and_solution_agree_with_pvlib(g, t):
    ours = panel_parameters(PanelConditions(g, t))
    il, i0, rs, rsh, a = pvlib.pvsystem.calcparams_desoto(
        g, t, PANEL.alpha_sc, PANEL.a_ref, PANEL.i_l_ref, PANEL.i_o_ref, PANEL.r_sh_ref, PANEL.r_s,
        EgRef=PANEL.eg_ref, dEgdT=PANEL.d_eg_dt)
    assert ours == pytest.approx((il, i0, rs, rsh, a), rel=1e-9)
    ref = pvlib.pvsystem.singlediode(il, i0, rs, rsh, a)
    array = PVArray.uniform(1, 1, PanelConditions(g, t))
    mpp = array.mpp()
    assert mpp.p == pytest.approx(float(ref["p_mp"]), abs=0.01)
    assert mpp.v == pytest.approx(float(ref["v_mp"]), abs=0.05)
    assert array.voc() == pytest.approx(float(ref["v_oc"]), abs=1e-6)
    assert array.isc() == pytest.approx(float(ref["i_sc"]), abs=1e-9)
    volts = np.linspace(0.0, float(ref["v_oc"]), 23)
    expected = pvlib.pvsystem.i_from_v(volts, il, i0, rs, rsh, a)
    got = [current_at(v, il, i0, rs, rsh, a) for v in volts]
    np.testing.assert_allclose(got, expected, atol=1e-9)
    back = [voltage_at(i, il, i0, rs, rsh, a) for i in expected]
    np.testing.assert_allclose(back, volts, atol=1e-6)


def test_parallel_strings_add_currents_at_one_voltage():
    one, two = PVArray.uniform(4, 1), PVArray.uniform(4, 2)
    assert two.mpp().p == pytest.approx(2 * one.mpp().p, rel=1e-9)
    assert two.voc() == pytest.approx(one.voc())


def test_a_mismatched_string_follows_the_series_sum_and_its_bypass_diode():
    shaded = PanelConditions(300.0, 25.0)
    string = PVArray(strings=((PanelInString(STC), PanelInString(shaded)),))
    full, dim = PVArray.uniform(1, 1, STC), PVArray.uniform(1, 1, shaded)
    assert string.voc() == pytest.approx(full.voc() + dim.voc(), abs=1e-6)
    # above the shaded panel's photocurrent its bypass diode carries the current: one panel's MPP less 0.7 V
    mpp = string.mpp()
    assert mpp.p == pytest.approx(full.mpp().i * (full.mpp().v - 0.7), rel=0.01)
    # a point below the shaded panel's current: the two panels' voltages add at that current
    i = 0.5
    v = float(voltage_at(i, *panel_parameters(STC))) + float(voltage_at(i, *panel_parameters(shaded)))
    assert string.current(v) == pytest.approx(i, abs=1e-9)


def test_a_reversed_panel_subtracts_its_voltage_and_absorbs_power():
    string = PVArray(strings=tuple([tuple(PanelInString(STC, reversed=(k == 2)) for k in range(4))]))
    assert string.voc() == pytest.approx(2 * 108.0, abs=0.1)
    assert string.mpp().p < 0.75 * PVArray.uniform(4).mpp().p


def test_mismatched_parallel_strings_sum_their_curves():
    array = PVArray(strings=((PanelInString(), PanelInString()), (PanelInString(), PanelInString(PanelConditions(300, 25)))))
    v = 150.0
    a = PVArray(strings=(array.strings[0],)).current(v)
    b = PVArray(strings=(array.strings[1],)).current(v)
    assert array.current(v) == pytest.approx(a + b, abs=1e-9)


def test_bad_conditions_are_refused_with_a_sentence():
    with pytest.raises(ValueError, match="irradiance"):
        panel_parameters(PanelConditions(-5.0, 25.0))
    with pytest.raises(ValueError, match="panels in series"):
        PVArray.uniform(0)
