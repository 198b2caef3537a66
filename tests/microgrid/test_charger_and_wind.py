"""The charger's duty sweep and the wind chain's table of spec 6.8."""
import pytest

from labpanel.engines.plants.microgrid.charger import Trip, duty_for_input, input_voltage, steady_point
from labpanel.engines.plants.microgrid.pv import PVArray
from labpanel.engines.plants.microgrid.wind import power_coefficient, wind_mpp

FOUR = PVArray.uniform(4)


@pytest.mark.parametrize("duty, power", [(0.40, 0.0), (0.44, 298.0), (0.46, 731.0), (0.47, 789.0), (0.48, 800.0),
                                         (0.50, 765.0), (0.55, 635.0), (0.60, 520.0)])
def test_duty_sweep_four_panels_at_stc_into_330_v(duty, power):
    point = steady_point(FOUR, 330.0, duty)
    assert point.pv.p == pytest.approx(power, abs=1.0)


def test_at_d_048_the_battery_takes_2_30_a_and_d_040_leaves_the_array_at_voc():
    assert steady_point(FOUR, 330.0, 0.48).battery_i == pytest.approx(2.30, abs=0.01)
    at_voc = steady_point(FOUR, 330.0, 0.40)
    assert at_voc.dc_rail_v == pytest.approx(432.0, abs=0.1) and at_voc.pv.i == 0.0


@pytest.mark.parametrize("panels, v_bat, d_mpp", [(4, 330.0, 0.478), (4, 312.0, 0.464), (5, 330.0, 0.423)])
def test_duty_of_the_maximum_power_point(panels, v_bat, d_mpp):
    v_mp = PVArray.uniform(panels).mpp().v
    assert duty_for_input(v_bat, v_mp) == pytest.approx(d_mpp, abs=0.0005)
    assert input_voltage(v_bat, duty_for_input(v_bat, v_mp)) == pytest.approx(v_mp)


def test_charger_protections_in_the_steady_point():
    assert steady_point(PVArray.uniform(6), 330.0, 0.45).trip is Trip.INPUT_OVERVOLTAGE
    assert steady_point(FOUR, 375.0, 0.45).trip is Trip.OUTPUT_OVERVOLTAGE
    # two strings of 5 with the wind's 1.3 kW into a low bank: the charger holds 10.5 A by leaving the MPP
    big = steady_point(PVArray.uniform(5, 2), 200.0, 0.32, extra_input_power=1300.0)
    assert big.current_limited and big.battery_i == pytest.approx(10.5)
    assert big.pv.v > PVArray.uniform(5, 2).mpp().v


def test_cp_peaks_at_0_480_near_lambda_8_1():
    best = max((power_coefficient(l / 100, 0.0), l / 100) for l in range(100, 1400))
    assert best[0] == pytest.approx(0.480, abs=0.0005)
    assert best[1] == pytest.approx(8.10, abs=0.02)


@pytest.mark.parametrize("v, rpm, v_dc, p_dc, duty", [
    (6.0, 480, 17.8, 170, 0.955), (8.0, 642, 23.4, 404, 0.940), (10.0, 809, 28.5, 780, 0.927),
    (10.63, 863, 30.0, 932, 0.923), (12.0, 983, 33.0, 1322, 0.915)])
def test_wind_chain_at_its_mpp(v, rpm, v_dc, p_dc, duty):
    point = wind_mpp(v)
    assert point.rotor_rpm == pytest.approx(rpm, abs=1.0)
    assert point.v_dc == pytest.approx(v_dc, abs=0.1)
    assert point.p_dc == pytest.approx(p_dc, abs=1.0)
    assert point.boost_duty == pytest.approx(duty, abs=0.001)
    assert 0.895 <= point.p_out / point.p_dc <= 0.935  # spec: "η 0.90–0.93"
    assert point.boost_at_limit == (duty > 0.95)


def test_design_wind_gives_1_kw_at_the_generator_and_24_v_line_to_line():
    point = wind_mpp(10.63)
    assert point.p_gen == pytest.approx(982.0, abs=2.0)
    assert point.v_ll == pytest.approx(24.0, abs=0.7)
    assert point.i_dc * 0.78 == pytest.approx(24.1, abs=0.5)  # line current of the bridge, √6/π·I_dc


def test_the_boost_stays_at_the_mpp_only_above_6_69_m_s():
    assert wind_mpp(6.65).boost_at_limit and not wind_mpp(6.73).boost_at_limit
