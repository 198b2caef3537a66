"""The simulated battery-charging bench, operated through its API as a student operates the rig."""
import threading

import pytest

from labpanel.engines.plants.microgrid.charger import Stage, Trip
from labpanel.engines.plants.microgrid.observations import ChargingObservationTable
from labpanel.hardware.errors import ConfigurationError
from labpanel.hardware.sim.microgrid_bench import MicrogridBench

SERIES_4 = [("P1+", "OUT+"), ("P1-", "P2+"), ("P2-", "P3+"), ("P3-", "P4+"), ("P4-", "OUT-")]
TO_CHARGER = [("OUT+", "CHG IN+"), ("OUT-", "CHG IN-")]
TO_BANK = [("CHG OUT+", "A+"), ("A-", "BAT+"), ("CHG OUT-", "BAT-")]


def patch(bench, leads):
    for a, b in leads:
        bench.wiring.connect(a, b)


def raise_duty_to_mpp(bench, step_s=1.0, limit=95):
    """Step 4/5: press duty-up until the PV power stops rising; returns the best duty and power."""
    best = (0, -1.0)
    for _ in range(limit):
        bench.charger.duty_up()
        bench.step(step_s)
        power = bench.readings().model.pv_power
        if power > best[1]:
            best = (bench.charger.duty_percent, power)
        elif power < best[1] - 20.0:
            break
    while bench.charger.duty_percent > best[0]:
        bench.charger.duty_down()
    bench.step(step_s)
    return best


def test_rig_1_battery_charging_steps_1_to_4():
    bench = MicrogridBench(soc=0.5)
    # 1. Check the voltage rating of the series connected battery bank.
    assert bench.bank_meter.rating == "300 V, 42 Ah (25 × 12 V, 42 Ah in series)"
    assert 300.0 < bench.bank_meter.voltage() < 322.3
    # 2. Connect the output of the wiring panel to the controller; its output to the bank through an ammeter.
    patch(bench, SERIES_4 + TO_CHARGER + TO_BANK)
    report = bench.wiring_report()
    assert report.panels_in_series == 4 and report.output_path == "ammeter" and not report.errors
    # 3. Switch on, reset the protection, check the DC rail voltage; switch on the charger's MCB.
    bench.charger.switch_on()
    assert bench.charger.protection_lit
    bench.charger.reset_protection()
    assert not bench.charger.protection_lit
    assert bench.charger.dc_rail_voltage() == pytest.approx(432.0, abs=0.1)  # G18: Voc of 4 panels at STC
    bench.charger.mcb.switch_on()
    # 4. Switch on the PWM generator and raise the duty to the maximum power point.
    bench.charger.set_pwm(True)
    duty, power = raise_duty_to_mpp(bench)
    v_bat = bench.bank_meter.voltage()
    assert duty == round(100 * v_bat / (v_bat + 360.0))  # D_mpp = V_bat/(V_bat + V_mp) to the nearest 1 %
    assert power == pytest.approx(800.0, abs=5.0)
    reading = bench.readings()
    assert bench.charger.ammeter() == pytest.approx(0.95 * reading.model.pv_power / v_bat, rel=0.01)
    assert reading.bank_current == pytest.approx(bench.charger.ammeter(), rel=1e-6)
    soc = bench.bank_meter.soc()
    bench.step(600.0)
    assert bench.bank_meter.soc() > soc  # the battery takes charge


def test_rig_2_battery_charging_steps_1_to_5():
    bench = MicrogridBench(soc=0.5)
    assert bench.bank_meter.nominal_voltage == 300.0  # 1.
    # 2. panels in series so that the output is 10-20 % above 300 V: 90 V each, 4 panels = 360 V
    for n in (3, 4):
        bench.wiring.clear()
        patch(bench, SERIES_4[:n] + [(f"P{n}-", "OUT-")] if n < 4 else SERIES_4)
        report = bench.wiring_report()
        assert report.panels_in_series == n and not report.at_charger
        assert any("10-20 %" in f.message for f in report.findings) == (n == 3)
    # 3. wiring panel output to the charger input; charger output to the bank through the ammeter
    patch(bench, TO_CHARGER + TO_BANK)
    # 4. switch on, reset, DC rail, MCB
    bench.charger.switch_on()
    bench.charger.reset_protection()
    assert bench.charger.dc_rail_voltage() == pytest.approx(432.0, abs=0.1)
    bench.charger.mcb.switch_on()
    # 5. PWM on, duty up to the MPP
    bench.charger.set_pwm(True)
    _, power = raise_duty_to_mpp(bench)
    assert power == pytest.approx(800.0, abs=5.0)
    assert bench.charger.dc_rail_voltage() == pytest.approx(360.0, abs=8.0)  # G18: ≈ 360 V while charging
    table = ChargingObservationTable()
    table.note_down(bench.observation())
    row = table.rows[0]
    assert row.duty_percent == bench.charger.duty_percent
    assert row.charging_power == pytest.approx(row.battery_voltage * row.charging_current)
    assert row.charging_power == pytest.approx(0.95 * row.pv_power, rel=0.01)


def ready(bench, leads=SERIES_4 + TO_CHARGER + TO_BANK):
    patch(bench, leads)
    bench.charger.switch_on()
    bench.charger.reset_protection()


def test_whole_array_reversed_trips_reverse_input_and_the_rail_reads_negative():
    bench = MicrogridBench()
    ready(bench, SERIES_4 + [("OUT+", "CHG IN-"), ("OUT-", "CHG IN+")] + TO_BANK)
    assert bench.charger.trip is Trip.REVERSE_INPUT
    assert bench.charger.dc_rail_voltage() == pytest.approx(-432.0, abs=0.1)
    bench.charger.reset_protection()
    assert bench.charger.trip is Trip.REVERSE_INPUT  # the cause is still there
    bench.wiring.disconnect("OUT+", "CHG IN-")
    bench.wiring.disconnect("OUT-", "CHG IN+")
    patch(bench, TO_CHARGER)
    bench.charger.reset_protection()
    assert bench.charger.trip is Trip.NONE


def test_one_panel_reversed_in_the_string_loses_two_panels_of_voltage():
    bench = MicrogridBench()
    leads = [("P1+", "OUT+"), ("P1-", "P2+"), ("P2-", "P3-"), ("P3+", "P4+"), ("P4-", "OUT-")]
    ready(bench, leads + TO_CHARGER + TO_BANK)
    report = bench.wiring_report()
    assert any("panel 3 is patched the wrong way round" in f.message for f in report.findings)
    assert bench.charger.trip is Trip.NONE
    assert bench.charger.dc_rail_voltage() == pytest.approx(216.0, abs=0.1)


def test_three_panels_still_charge_600_w_with_a_note():
    bench = MicrogridBench(soc=0.5)
    ready(bench, SERIES_4[:3] + [("P3-", "OUT-")] + TO_CHARGER + TO_BANK)
    assert any("10-20 %" in f.message for f in bench.wiring_report().findings)
    bench.charger.mcb.switch_on()
    bench.charger.set_pwm(True)
    _, power = raise_duty_to_mpp(bench)
    assert power == pytest.approx(600.0, abs=5.0)
    assert bench.charger.ammeter() > 1.5


def test_six_panels_in_series_exceed_600_v():
    bench = MicrogridBench(panel_count=6)
    leads = [("P1+", "OUT+")] + [(f"P{k}-", f"P{k + 1}+") for k in range(1, 6)] + [("P6-", "OUT-")]
    ready(bench, leads + TO_CHARGER + TO_BANK)
    assert bench.charger.trip is Trip.INPUT_OVERVOLTAGE
    assert bench.charger.dc_rail_voltage() == pytest.approx(648.0, abs=0.2)


def test_five_panels_on_a_cold_morning_exceed_600_v():
    bench = MicrogridBench()
    bench.instructor.set_conditions(irradiance=1000.0, cell_temp=-10.0)
    leads = [("P1+", "OUT+")] + [(f"P{k}-", f"P{k + 1}+") for k in range(1, 5)] + [("P5-", "OUT-")]
    ready(bench, leads + TO_CHARGER + TO_BANK)
    assert bench.charger.trip is Trip.INPUT_OVERVOLTAGE
    bench.instructor.set_conditions(irradiance=1000.0, cell_temp=25.0)
    bench.charger.reset_protection()
    assert bench.charger.trip is Trip.NONE


def test_an_open_string_gives_no_output():
    bench = MicrogridBench()
    ready(bench, [("P1+", "OUT+"), ("P1-", "P2+"), ("P3-", "P4+"), ("P4-", "OUT-")] + TO_CHARGER + TO_BANK)
    report = bench.wiring_report()
    assert not report.strings
    assert any("open string" in f.message for f in report.findings)
    assert bench.charger.dc_rail_voltage() == 0.0


def test_opening_the_charger_mcb_while_charging_trips_output_overvoltage():
    bench = MicrogridBench(soc=0.5)
    ready(bench)
    bench.charger.mcb.switch_on()
    bench.charger.set_pwm(True)
    bench.charger.set_duty_percent(47)
    bench.step(2.0)
    assert bench.charger.ammeter() > 2.0
    bench.charger.mcb.switch_off()
    bench.step(0.1)
    assert bench.charger.trip is Trip.OUTPUT_OVERVOLTAGE
    assert bench.charger.ammeter() == 0.0 and bench.readings().model.charger_current == 0.0


def test_pwm_before_the_mcb_trips_and_reset_recovers():
    bench = MicrogridBench()
    ready(bench)
    bench.charger.set_pwm(True)
    bench.charger.set_duty_percent(47)
    bench.step(0.5)
    assert bench.charger.trip is Trip.OUTPUT_OVERVOLTAGE
    bench.charger.mcb.switch_on()
    bench.charger.reset_protection()
    bench.step(1.0)
    assert bench.charger.trip is Trip.NONE and bench.charger.ammeter() > 0.0


def test_charger_output_reversed_onto_the_bank_trips_its_mcb():
    bench = MicrogridBench()
    ready(bench, SERIES_4 + TO_CHARGER + [("CHG OUT+", "A+"), ("A-", "BAT-"), ("CHG OUT-", "BAT+")])
    assert bench.wiring_report().output_path == "reversed"
    bench.charger.mcb.switch_on()
    assert bench.charger.mcb.state == "tripped"
    with pytest.raises(ConfigurationError, match="OFF first"):
        bench.charger.mcb.switch_on()


def test_ammeter_bypassed_or_reversed():
    bench = MicrogridBench()
    ready(bench, SERIES_4 + TO_CHARGER + [("CHG OUT+", "A-"), ("A+", "BAT+"), ("CHG OUT-", "BAT-")])
    bench.charger.mcb.switch_on()
    bench.charger.set_pwm(True)
    bench.charger.set_duty_percent(47)
    bench.step(1.0)
    assert bench.charger.ammeter() == pytest.approx(-bench.readings().model.charger_current)
    bench.wiring.clear()
    patch(bench, SERIES_4 + TO_CHARGER + [("CHG OUT+", "BAT+"), ("CHG OUT-", "BAT-")])
    bench.step(1.0)
    assert bench.charger.ammeter() == 0.0 and bench.readings().model.charger_current > 2.0


def test_duty_keys_move_in_1_percent_steps_within_0_to_95():
    bench = MicrogridBench()
    with pytest.raises(ConfigurationError, match="switch it on"):
        bench.charger.duty_up()
    bench.charger.switch_on()
    assert bench.charger.duty_up(3) == 3
    assert bench.charger.duty_down(10) == 0
    assert bench.charger.duty_up(200) == 95


def test_wind_chain_alone_charges_through_the_boost():
    bench = MicrogridBench(soc=0.5)
    ready(bench, [("W+", "CHG IN+"), ("W-", "CHG IN-")] + TO_BANK)
    bench.wind_simulator.set_wind_speed(10.63)
    bench.charger.mcb.switch_on()
    bench.charger.set_pwm(True)
    bench.charger.set_duty_percent(48)
    bench.step(120.0)
    r = bench.readings().model
    assert r.rotor_rpm == pytest.approx(863.0, abs=3.0)
    assert r.wind_power == pytest.approx(866.0, abs=5.0)
    assert bench.charger.ammeter() == pytest.approx(0.95 * r.wind_power / r.bank_voltage, rel=0.01)


def test_the_dc_bus_feeds_the_inverters_and_a_low_bank_shows_there():
    bench = MicrogridBench(soc=0.5)
    bus = bench.dc_bus
    assert bus.voltage() == pytest.approx(bench.bank_meter.voltage())
    soc = bench.bank_meter.soc()
    bus.draw(600.0, 3600.0)  # an hour of the FACTS rig's source inverter at 600 W
    taken_ah = (soc - bench.bank_meter.soc()) * 42.0
    assert taken_ah == pytest.approx(600.0 / 310.0, rel=0.03)
    assert bus.voltage() < bench.bank_meter.voltage() + 1e-9
    low = MicrogridBench(soc=0.05)
    low.dc_bus.draw(1150.0, 120.0)  # about C10 (4.2 A): i* settles, the bank passes 4.8 %
    assert 262.5 < low.dc_bus.voltage() < 269.4  # the source inverter can no longer make 110 V (G3)
    low.dc_bus.draw(2000.0, 300.0)
    assert low.dc_bus.voltage() == 0.0  # the low-voltage disconnect has opened


def test_the_bus_keeps_the_inverters_energy_while_the_clock_runs():
    bench = MicrogridBench(soc=0.8)
    bench.start(speed=600)
    try:
        for _ in range(20):
            bench.dc_bus.draw(1000.0, 1.0)
        threading.Event().wait(0.3)
    finally:
        bench.stop()
    taken_j = (0.8 - bench.bank_meter.soc()) * 42.0 * 3600.0 * 316.0
    assert taken_j == pytest.approx(20_000.0, rel=0.1)


def test_speed_factors_and_history():
    bench = MicrogridBench()
    with pytest.raises(ConfigurationError, match="60x"):
        bench.set_speed(7)
    ready(bench)
    bench.charger.mcb.switch_on()
    bench.charger.set_pwm(True)
    bench.charger.set_mppt(True)
    bench.charger.set_duty_percent(30)
    bench.start(speed=600)
    threading.Event().wait(0.5)
    bench.stop()
    history = bench.history()
    assert history["t"][-1] >= 60.0  # 0.5 s of wall time is minutes of charging at 600x
    assert history["pv_power"][-1] > 700.0  # the MPPT has climbed from 30 %
    assert set(history["stage"]) == {float(Stage.BULK)}


def test_dc_loads_and_instructor_settings():
    bench = MicrogridBench(soc=0.5)
    bench.dc_loads.set(0, True)
    bench.dc_loads.set(1, True)
    bench.step(1.0)
    r = bench.readings().model
    assert r.load_power == pytest.approx(200.0 * (r.bank_voltage / 300.0) ** 2, rel=1e-6)
    with pytest.raises(ConfigurationError):
        bench.dc_loads.set(5, True)
    with pytest.raises(ConfigurationError, match="outside 0 to 1"):
        bench.instructor.set_soc(2.0)
    with pytest.raises(ConfigurationError, match="irradiance"):
        bench.instructor.set_conditions(irradiance=-1.0)
    bench.instructor.preset("rooftop noon")
    ready(bench)
    assert bench.charger.dc_rail_voltage() == pytest.approx(4 * 94.5, abs=0.2)


def test_the_wind_chain_follows_a_wind_record():
    bench = MicrogridBench(soc=0.5)
    ready(bench, [("W+", "CHG IN+"), ("W-", "CHG IN-")] + TO_BANK)
    bench.charger.mcb.switch_on()
    bench.charger.set_pwm(True)
    bench.charger.set_duty_percent(48)
    bench.wind_simulator.set_wind_profile([0.0, 300.0, 600.0], [8.0, 12.0, 8.0])
    bench.step(150.0)
    assert bench.wind_simulator.wind_speed == pytest.approx(10.0, abs=0.02)
    bench.step(150.0)
    assert bench.readings().model.rotor_rpm == pytest.approx(983.0, abs=40.0)  # following the gust to 12 m/s
    bench.step(600.0)  # the record repeats
    assert bench.wind_simulator.wind_speed == pytest.approx(12.0, abs=0.05)
    bench.wind_simulator.set_wind_speed(6.0)
    assert not bench.wind_simulator.following_profile
    with pytest.raises(ConfigurationError, match="start at 0"):
        bench.wind_simulator.set_wind_profile([5.0, 10.0], [3.0, 4.0])


def test_the_bus_is_a_dc_source_for_the_facts_benches():
    from labpanel.engines.plants.dc_source import DCSource

    bench = MicrogridBench(soc=0.5)
    assert isinstance(bench.dc_bus, DCSource)
    v = bench.dc_bus.voltage()
    bench.dc_bus.draw(-400.0, 600.0)  # a STATCOM sinking power charges the bank ("negative: take it back")
    assert bench.bank_meter.soc() > 0.5 and bench.dc_bus.voltage() > v
