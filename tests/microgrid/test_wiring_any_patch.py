"""A student may patch anything: random leads never raise, and what the report says holds on the bench."""
import threading

from hypothesis import given, settings
from hypothesis import strategies as st

from labpanel.engines.plants.microgrid.charger import Trip
from labpanel.hardware.sim.microgrid_bench import MicrogridBench
from labpanel.hardware.sim.microgrid_wiring import WiringPanel

NAMES = [t.name for t in WiringPanel().terminals()]
FEW = ["P1+", "P1-", "P2+", "P2-", "P3+", "P3-", "W+", "W-", "CHG IN+", "CHG IN-", "CHG OUT+", "CHG OUT-", "A+", "A-",
       "BAT+", "BAT-"]  # fewer terminals: random leads make whole strings and circuits more often


def _leads(names):
    return st.lists(st.tuples(st.sampled_from(names), st.sampled_from(names)).filter(lambda ab: ab[0] != ab[1]),
                    max_size=14, unique_by=lambda ab: frozenset(ab))


leads = st.one_of(_leads(NAMES), _leads(FEW))


@settings(max_examples=150, deadline=None)
@given(leads)
def test_random_leads_give_a_report_and_a_bench_that_steps(patch):
    bench = MicrogridBench(soc=0.5)
    for a, b in patch:
        bench.wiring.connect(a, b)
    report = bench.wiring_report()
    for s in report.strings:
        assert len(s.panels) == len(set(s.panels)) == len(s.reversed) >= 1
    used = [k for s in report.strings for k in s.panels]
    assert len(used) == len(set(used))  # a panel is in one string at most
    assert report.input_polarity in (-1, 0, 1) and report.ammeter_sign in (-1, 0, 1)
    assert all(f.severity in ("error", "warning", "note") and f.message for f in report.findings)
    bench.charger.switch_on()
    bench.charger.reset_protection()
    bench.charger.mcb.switch_on() if bench.charger.mcb.state != "tripped" else None
    bench.charger.set_pwm(True)
    bench.charger.set_duty_percent(45)
    r = bench.step(1.0)
    assert r.charger_current >= 0.0
    if report.input_polarity < 0:
        assert bench.charger.trip is Trip.REVERSE_INPUT
    if not report.input_connected or report.output_path not in ("ammeter", "direct"):
        assert r.charger_current == 0.0  # no charge without a whole circuit
    if report.output_path != "ammeter":
        assert bench.charger.ammeter() == 0.0


def test_keys_and_meters_from_other_threads_while_the_clock_runs():
    bench = MicrogridBench(soc=0.5)
    for a, b in [("P1+", "OUT+"), ("P1-", "P2+"), ("P2-", "P3+"), ("P3-", "P4+"), ("P4-", "OUT-"),
                 ("OUT+", "CHG IN+"), ("OUT-", "CHG IN-"), ("CHG OUT+", "A+"), ("A-", "BAT+"), ("CHG OUT-", "BAT-")]:
        bench.wiring.connect(a, b)
    bench.charger.switch_on()
    bench.charger.reset_protection()
    bench.charger.mcb.switch_on()
    bench.charger.set_pwm(True)
    errors = []

    def press():
        try:
            for k in range(300):
                (bench.charger.duty_up if k % 3 else bench.charger.duty_down)()
        except Exception as exc:  # noqa: BLE001 - any exception is the failure under test
            errors.append(exc)

    def read():
        try:
            for _ in range(300):
                r = bench.readings()
                assert r.ammeter >= 0.0 and 0 <= r.duty_percent <= 95
                bench.dc_bus.draw(200.0, 0.05)
        except Exception as exc:  # noqa: BLE001
            errors.append(exc)

    bench.start(speed=60)
    try:
        threads = [threading.Thread(target=press), threading.Thread(target=read)]
        for t in threads:
            t.start()
        for t in threads:
            t.join(timeout=60)
    finally:
        bench.stop()
    assert not errors
    assert bench.charger.duty_percent == 95  # 200 ups, 100 downs, clamped at the top
    assert not bench.running
