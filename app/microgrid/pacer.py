"""The bench's clock: a plain thread that steps the simulated bench in time with the wall clock.

The GUI never steps the bench. This thread advances it by the loop's step, ``speed`` simulated
seconds per wall second (1x, 60x, 600x: a charge takes hours), in short slices, and leaves the
latest readings and the chart samples since the last frame for the GUI to take on its own frame
timer. Every call into the bench, from here or from a key the student presses, goes through one
lock held for one short slice, so a press never waits long and never lands inside a step.

    pacer = BenchPacer(bench.advance, read_bench, step_s=0.05)
    pacer.start()
    pacer.command(bench.charger.duty_up)      # from the GUI thread
    readings, samples = pacer.take()          # on each frame
    pacer.stop()
"""
from __future__ import annotations

import threading
import time
from collections import deque
from typing import Any, Callable

SLICE_S = 0.004  # wall time the thread may hold the bench per slice, so a key press waits no longer
IDLE_S = 0.010  # sleep between slices when the bench is ahead of the wall clock
MAX_LAG_S = 0.25  # wall seconds of backlog kept; beyond it the bench drops time rather than race to catch up
MAX_SAMPLES = 20_000


class BenchPacer:
    def __init__(self, advance: Callable[[float], Any], read: Callable[[], dict], step_s: float = 0.05,
                 speed: float = 1.0, sample_every_s: float = 1.0) -> None:
        self._advance = advance
        self._read = read
        self.step_s = float(step_s)
        self._speed = float(speed)
        self.sample_every_s = float(sample_every_s)  # simulated seconds between chart samples at 1x
        self._lock = threading.RLock()
        self._stop = threading.Event()
        self._paused = threading.Event()
        self._thread: threading.Thread | None = None
        self._latest: dict | None = None
        self._samples: deque = deque(maxlen=MAX_SAMPLES)
        self._sim_time = 0.0
        self._next_sample = 0.0
        self.error: BaseException | None = None  # what stopped the thread, if anything did
        self.behind = False  # True while the bench cannot keep up with the speed factor

    # -- control (any thread) ----------------------------------------------------------------------
    @property
    def speed(self) -> float:
        return self._speed

    def set_speed(self, factor: float) -> None:
        if not factor > 0:
            raise ValueError(f"a speed factor is positive (1, 60, 600), not {factor:g}")
        self._speed = float(factor)

    def command(self, action: Callable[..., Any], *args: Any) -> Any:
        """Run ``action`` on the bench between two steps and refresh the readings at once."""
        with self._lock:
            result = action(*args)
            self._latest = self._read()
        return result

    def read_now(self) -> dict:
        with self._lock:
            self._latest = self._read()
            return self._latest

    def step_now(self, seconds: float) -> None:
        """Advance by ``seconds`` of simulated time on the calling thread (tests; a paused bench)."""
        with self._lock:
            self._run_steps(max(1, round(seconds / self.step_s)))

    def pause(self) -> None:
        self._paused.set()

    def resume(self) -> None:
        self._paused.clear()

    @property
    def paused(self) -> bool:
        return self._paused.is_set()

    @property
    def sim_time(self) -> float:
        return self._sim_time

    def reset_time(self) -> None:
        with self._lock:
            self._sim_time = 0.0
            self._next_sample = 0.0
            self._samples.clear()

    def start(self) -> None:
        if self._thread is not None:
            return
        self._stop.clear()
        self._thread = threading.Thread(target=self._loop, name="microgrid bench", daemon=True)
        self._thread.start()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None:
            self._thread.join(timeout=2.0)
            self._thread = None

    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    # -- the GUI's frame ----------------------------------------------------------------------------
    def take(self) -> tuple[dict | None, list[tuple[float, dict]]]:
        """The latest readings and the (time s, readings) samples since the last call."""
        with self._lock:
            samples = list(self._samples)
            self._samples.clear()
            return self._latest, samples

    # -- the thread ---------------------------------------------------------------------------------
    def _run_steps(self, count: int) -> None:
        for _ in range(count):
            self._one_step()
        self._latest = self._read()

    def _one_step(self) -> None:
        self._advance(self.step_s)
        self._sim_time += self.step_s
        if self._sim_time >= self._next_sample - 1e-9:
            self._samples.append((self._sim_time, self._read()))
            # Faster time, sparser samples: the chart gets about the same number per wall second.
            self._next_sample = self._sim_time + self.sample_every_s * max(1.0, self._speed / 60.0)

    def _loop(self) -> None:
        owed = 0.0  # simulated seconds due but not yet stepped
        wall = time.perf_counter()
        try:
            while not self._stop.is_set():
                now = time.perf_counter()
                elapsed, wall = now - wall, now
                if self._paused.is_set():
                    owed = 0.0
                    time.sleep(IDLE_S)
                    continue
                owed = min(owed + elapsed * self._speed, MAX_LAG_S * self._speed + self.step_s)
                self.behind = owed >= MAX_LAG_S * self._speed
                if owed < self.step_s:
                    time.sleep(IDLE_S)
                    continue
                with self._lock:
                    deadline = time.perf_counter() + SLICE_S
                    while owed >= self.step_s and time.perf_counter() < deadline:
                        self._one_step()
                        owed -= self.step_s
                    self._latest = self._read()
                time.sleep(0)  # let the GUI thread take the GIL between slices
        except Exception as exc:  # noqa: BLE001: shown to the student by the window, not lost on a thread
            self.error = exc
