"""The bench's clock: steps of the loop's size, commands between steps, samples thinned with speed."""
import time

import pytest

from labpanel.app.microgrid.pacer import BenchPacer


class Clockwork:
    """Counts the simulated seconds it is advanced by and notes whether a command ran mid-step."""

    def __init__(self):
        self.t = 0.0
        self.inside = False
        self.overlaps = 0

    def advance(self, dt):
        self.inside = True
        self.t += dt
        self.inside = False

    def read(self):
        return {"t": self.t}

    def poke(self):
        self.overlaps += self.inside
        return self.t


def test_step_now_advances_whole_steps_and_samples_each_second():
    clock = Clockwork()
    pacer = BenchPacer(clock.advance, clock.read, step_s=0.05)
    pacer.step_now(3.0)
    assert clock.t == pytest.approx(3.0) and pacer.sim_time == pytest.approx(3.0)
    latest, samples = pacer.take()
    assert latest == {"t": pytest.approx(3.0)}
    assert [round(t, 2) for t, _ in samples] == [0.05, 1.05, 2.05]
    assert pacer.take()[1] == []  # taken once


def test_faster_time_takes_sparser_samples():
    clock = Clockwork()
    pacer = BenchPacer(clock.advance, clock.read, step_s=0.05, speed=600)
    pacer.step_now(60.0)
    _latest, samples = pacer.take()
    assert len(samples) == 6  # one every 10 simulated seconds at 600x


def test_speed_must_be_positive():
    pacer = BenchPacer(lambda dt: None, dict)
    with pytest.raises(ValueError, match="positive"):
        pacer.set_speed(0)


def test_the_thread_runs_the_bench_and_commands_never_land_inside_a_step():
    clock = Clockwork()
    pacer = BenchPacer(clock.advance, clock.read, step_s=0.05, speed=600)
    pacer.start()
    give_up = time.monotonic() + 30  # a guard against a thread that never steps, not a speed check
    try:
        while clock.t < 20.0 and time.monotonic() < give_up:
            pacer.command(clock.poke)
    finally:
        pacer.stop()
    assert clock.t >= 20.0 and not pacer.running() and pacer.error is None
    assert clock.overlaps == 0


def test_a_failing_bench_stops_the_thread_and_keeps_the_error():
    def broken(dt):
        raise RuntimeError("the bench broke")

    pacer = BenchPacer(broken, dict, step_s=0.05, speed=600)
    pacer.start()
    pacer._thread.join(timeout=5)
    assert isinstance(pacer.error, RuntimeError)
    pacer.stop()
