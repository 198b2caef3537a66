"""Faults and mistakes of rigs/SPEC.md 7.3 on the rig in time (FactsRig): the trips it lists, and latches."""
import math

import pytest

from labpanel.engines.plants.facts import (FactsRig, RigParams, RigSettings, SourceLimit, sending_voltage_index,
                                           settings_for_mode, solve)
from labpanel.engines.plants.mcb import OFF, ON, TRIPPED

RIG1, RIG2 = RigParams.rig1(), RigParams.rig2()


def run_until_trip(rig, knobs, limit_s, dt=0.05):
    t = 0.0
    while t < limit_s:
        result = rig.step(knobs, dt)
        t += dt
        if result.trips:
            return result
    return None


def closed_rig(params, *numbers):
    rig = FactsRig(params)
    for n in numbers:
        rig.mcbs[n].switch_on()
    return rig


def test_bolted_fault_at_the_load_trips_mcb1_thermally_after_83_s():
    knobs = RigSettings(fault="R")
    rig = closed_rig(RIG1, 1)
    first = rig.step(knobs)
    assert first.readings.sending.I == pytest.approx(4.17, abs=0.01) and first.readings.v_midpoint == pytest.approx(55.7, abs=0.1)
    result = run_until_trip(rig, knobs, 200)
    (trip,) = result.trips
    assert trip.device == "MCB 1" and trip.cause == "thermal"
    assert trip.at_s == pytest.approx(83.0, abs=0.5)  # the spec's 83 s is for 4.17 A; 4.173 A gives 82.6 s
    assert rig.mcbs[1].handle == TRIPPED and not rig.protections["source"].tripped
    assert result.readings.receiving.V == 0.0 and result.readings.sending.I == 0.0
    # from a bimetal at 0.5: 60 s
    warm = closed_rig(RIG1, 1)
    warm.mcbs[1].theta = 0.5
    assert run_until_trip(warm, knobs, 200).trips[0].at_s == pytest.approx(60.0, abs=0.5)


def test_closing_onto_the_fault_trips_again_sooner():
    knobs = RigSettings(fault="R")
    rig = closed_rig(RIG1, 1)
    tripped_at = run_until_trip(rig, knobs, 200).trips[0].at_s
    t0 = rig.time_s
    assert rig.mcbs[1].switch_on() is False  # the handle must go to OFF first
    rig.mcbs[1].switch_off()
    rig.step(knobs, 5.0)  # five seconds to cool a little
    assert rig.mcbs[1].switch_on()
    theta = rig.mcbs[1].theta
    assert theta == pytest.approx(math.exp(-(rig.time_s - tripped_at) / 40.0), rel=1e-9)  # cooled from 1, tau 40 s
    again = run_until_trip(rig, knobs, 200)
    # still hot: 23.7 s instead of 82.6 s from cold
    assert again.trips[0].device == "MCB 1"
    assert again.trips[0].at_s - (t0 + 5.0) == pytest.approx(rig.mcbs[1].rating.thermal_time(4.17333, theta), abs=0.01)
    assert again.trips[0].at_s - (t0 + 5.0) < 25.0


def test_short_at_the_midpoint_trips_the_source_inverter_in_20_ms():
    knobs = RigSettings(fault="M")
    rig = closed_rig(RIG1, 1)
    result = rig.step(knobs)
    (trip,) = result.trips
    assert trip.device == "source" and trip.cause == "overcurrent" and trip.at_s == pytest.approx(0.020)
    assert trip.current_a == pytest.approx(8.56, abs=0.01)
    assert rig.protections["source"].lamp and rig.mcbs[1].handle == ON
    assert rig.mcbs[1].rating.trip_time(8.56) == pytest.approx(9.3, abs=0.05)  # what MCB 1 alone would do
    # the latch holds after the fault is gone, until its reset button
    clear = RigSettings()
    for _ in range(20):
        assert rig.step(clear).readings.sending.I == 0.0
    rig.protections["source"].reset()
    assert rig.step(clear).readings.sending.V == pytest.approx(110.0, abs=0.1)
    # resetting onto the fault trips it again, in 20 ms
    rig.protections["source"].reset()
    assert rig.step(knobs).trips[0].device == "source"


@pytest.mark.parametrize("load, i_s, v_r", [(120, 1.56, 76.4), (150, 1.81, 69.9), (200, 2.15, 61.1)])
def test_overloading_the_load_bank_trips_nothing(load, i_s, v_r):
    knobs = RigSettings(load_pct=load)
    rig = closed_rig(RIG1, 1)
    r = rig.step(knobs).readings
    assert r.sending.I == pytest.approx(i_s, abs=0.01) and r.receiving.V == pytest.approx(v_r, abs=0.1)
    assert run_until_trip(rig, knobs, 3600, dt=1.0) is None


def test_rc_100_overload_warning_and_no_trip():
    knobs = RigSettings(load_kind="RC")
    rig = closed_rig(RIG1, 1)
    r = rig.step(knobs).readings
    assert r.sending.I == pytest.approx(2.76, abs=0.01)
    assert "line_overload" in {w.code for w in r.warnings}
    assert run_until_trip(rig, knobs, 3600, dt=1.0) is None


def test_closing_the_statcom_breaker_with_m_zero():
    rig1 = closed_rig(RIG1, 1, 4)
    r = rig1.step(RigSettings(statcom_running=True, m_st=0.0)).readings
    assert r.statcom.I == pytest.approx(3.32, abs=0.01) and "statcom_overload" in {w.code for w in r.warnings}
    rig2 = closed_rig(RIG2, 1, 2)
    result = rig2.step(RigSettings(statcom_running=True, m_st=0.0))
    assert {t.device for t in result.trips} == {"source", "statcom"}
    currents = {t.device: t.current_a for t in result.trips}
    assert currents["statcom"] == pytest.approx(5.56, abs=0.01) and currents["source"] == pytest.approx(5.81, abs=0.01)
    assert all(t.at_s == pytest.approx(0.020) for t in result.trips)


@pytest.mark.parametrize("angle, current", [(60.0, 5.04), (90.0, 6.46)])
def test_statcom_angle_far_off_trips_the_statcom(angle, current):
    rig = closed_rig(RIG1, 1, 4)
    result = rig.step(RigSettings(statcom_running=True, m_st=0.95, delta_st_deg=angle))
    (trip,) = result.trips
    assert trip.device == "statcom" and trip.cause == "overcurrent" and trip.current_a == pytest.approx(current, abs=0.01)
    assert not result.readings.statcom.connected and result.readings.statcom.I == 0.0


def test_low_battery():
    base = settings_for_mode(RIG1, "none", load_pct=100, v_dc=268.0)
    with pytest.raises(SourceLimit, match="reaches only"):
        sending_voltage_index(RIG1, base, 110.0)
    assert sending_voltage_index(RIG1, base.replace(v_dc=269.5), 110.0) == pytest.approx(1.0, abs=1e-3)
    rig = closed_rig(RIG1, 1, 4)
    knobs = RigSettings(m_src=1.0, v_dc=262.0, statcom_running=True, m_st=0.95, delta_st_deg=-17)
    result = rig.step(knobs)
    assert {(t.device, t.cause) for t in result.trips} == {("source", "DC undervoltage"), ("statcom", "DC undervoltage")}
    assert result.readings.sending.V == 0.0


def test_wrong_sssc_order_and_open_winding():
    rig = closed_rig(RIG1, 1)
    knobs = RigSettings(sssc_running=True)
    rig.mcbs[1].switch_off()  # MCB 1 off with MCB 2/3 open
    assert rig.step(knobs).readings.receiving.V == 0.0
    rig.mcbs[2].switch_on()
    rig.mcbs[3].switch_on()  # MCB 5 still open (G17)
    r = rig.step(knobs).readings
    assert r.receiving.V == pytest.approx(26.3, abs=0.1) and r.sssc.winding_V == pytest.approx(166, abs=0.5)
    rig.mcbs[5].switch_on()
    r = rig.step(knobs).readings
    assert r.sssc.state == "injecting" and r.receiving.V == pytest.approx(88.1, abs=0.1)


def test_display_filter_follows_with_half_a_second():
    rig = closed_rig(RIG2, 1)
    knobs = RigSettings()
    first = rig.step(knobs)
    assert first.displayed.receiving.V == pytest.approx(first.readings.receiving.V)  # starts where it is
    rig.mcbs[2].switch_on()
    on = RigSettings(statcom_running=True, m_st=0.8, delta_st_deg=-6)
    target = solve(RIG2, on.replace(closed={1, 2})).receiving.V
    start = first.readings.receiving.V
    for _ in range(10):  # 0.5 s
        shown = rig.step(on).displayed.receiving.V
    assert (shown - start) / (target - start) == pytest.approx(1 - 0.36788, abs=1e-6)
    for _ in range(200):
        shown = rig.step(on).displayed
    assert shown.receiving.V == pytest.approx(target, abs=1e-6) and shown.sending.PF == pytest.approx(0.9998, abs=1e-4)
