"""Real-time paced sample production into a bounded buffer, as a DAQ device's FIFO and DMA do.

A background thread wakes every few milliseconds, works out from a monotonic clock how many
sample-clock ticks have passed, produces exactly those samples (indices are never skipped or
repeated) and appends them to a ring buffer of fixed capacity. A reader that falls a whole buffer
behind gets DAQmx error -200279, as on the real driver.
"""
from __future__ import annotations

import math
import threading
import time
from typing import Callable

import numpy as np

from labpanel.hardware.errors import SAMPLES_NO_LONGER_AVAILABLE, SAMPLES_NOT_YET_AVAILABLE, DaqError

Producer = Callable[[int, int], np.ndarray]  # (first index, stop index) -> (channels, stop-first)


class PacedAcquisition:
    """Produce samples `[0, total)` (or forever) at `rate` against `clock`, into a ring buffer."""

    BLOCK_PERIOD = 0.01  # seconds between wake-ups; 100 blocks/s keeps latency low and CPU small

    def __init__(self, produce: Producer, n_channels: int, rate: float, capacity: int, *,
                 total: int | None = None, clock: Callable[[], float] = time.monotonic,
                 cutoff: Callable[[], float | None] = lambda: None,
                 cutoff_error: Callable[[], DaqError] | None = None,
                 every_n: tuple[int, Callable[[int], None]] | None = None,
                 on_warning: Callable[[str], None] = lambda message: None) -> None:
        self._produce = produce
        self._rate = float(rate)
        self._capacity = int(capacity)
        self._total = total
        self._clock = clock
        self._cutoff = cutoff
        self._cutoff_error = cutoff_error
        self._every_n = every_n
        self._on_warning = on_warning
        self._buffer = np.zeros((n_channels, self._capacity))
        self._cond = threading.Condition()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.produced = 0
        self.read_position = 0
        self.error: DaqError | None = None
        self._overflowed = False
        self._finished = False
        self.t0 = 0.0

    # --- producer side ---------------------------------------------------------------------
    def start(self) -> None:
        self.t0 = self._clock()
        self._thread = threading.Thread(target=self._run, name="sim-daq-acquisition", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        try:
            while not self._stop.is_set():
                due = math.floor((self._clock() - self.t0) * self._rate)
                cut = self._cutoff()
                if cut is not None:  # samples clocked before the cable came out were acquired
                    due = min(due, max(0, math.ceil((cut - self.t0) * self._rate)))
                if self._total is not None:
                    due = min(due, self._total)
                while due > self.produced and not self._overflowed:
                    stop = min(due, self.produced + self._capacity)
                    self._push(self._produce(self.produced, stop))
                if self._overflowed:
                    return
                if cut is not None:
                    self._finish(self._cutoff_error() if self._cutoff_error else None)
                    return
                if self._total is not None and self.produced >= self._total:
                    self._finish(None)
                    return
                self._stop.wait(self.BLOCK_PERIOD)
        except Exception as exc:  # a bug in a source must not leave the reader waiting forever
            self._finish(DaqError(-200000, f"the simulated acquisition failed: {exc}"))

    def _push(self, block: np.ndarray) -> None:
        count = block.shape[1]
        with self._cond:
            free = self._capacity - (self.produced - self.read_position)
            if count > free:
                self._overflowed = True
                self._finished = True
                self.error = DaqError(
                    SAMPLES_NO_LONGER_AVAILABLE,
                    f"samples were overwritten before they were read (NI error {SAMPLES_NO_LONGER_AVAILABLE}): "
                    f"the program reads too slowly for {self._rate:g} S/s with a {self._capacity}-sample buffer. "
                    "Read more samples per call or more often, lower the rate, or enlarge the buffer.",
                    samples_read=self.read_position,
                )
                self._cond.notify_all()
                return
            start = self.produced % self._capacity
            first = min(count, self._capacity - start)
            self._buffer[:, start:start + first] = block[:, :first]
            self._buffer[:, :count - first] = block[:, first:]
            before = self.produced
            self.produced += count
            self._cond.notify_all()
        if self._every_n:
            n, callback = self._every_n
            for _ in range(before // n, self.produced // n):
                try:
                    callback(n)
                except Exception as exc:  # the callback is user code; report, keep acquiring
                    self._on_warning(f"the every-{n}-samples callback raised {type(exc).__name__}: {exc}")

    def _finish(self, error: DaqError | None) -> None:
        with self._cond:
            self._finished = True
            if error is not None and self.error is None:
                self.error = error
            self._cond.notify_all()

    def stop(self) -> None:
        self._stop.set()
        if self._thread is not None and self._thread is not threading.current_thread():
            self._thread.join(timeout=2.0)
        self._finish(None)

    # --- reader side -----------------------------------------------------------------------
    @property
    def available(self) -> int:
        with self._cond:
            return self.produced - self.read_position

    @property
    def done(self) -> bool:
        with self._cond:
            return self._finished

    def read(self, samples_per_channel: int, timeout: float) -> np.ndarray:
        """`samples_per_channel` samples (-1: all available; for a finite run, all of it)."""
        deadline = time.monotonic() + timeout
        with self._cond:
            if samples_per_channel < 0:
                if self._total is None:
                    wanted = self.produced - self.read_position
                else:
                    wanted = self._total - self.read_position
            else:
                wanted = samples_per_channel
                if self._total is not None:
                    wanted = min(wanted, self._total - self.read_position)
            while True:
                if self._overflowed:
                    raise self.error
                available = self.produced - self.read_position
                if self._finished and available == 0 and self.error is not None:
                    raise self.error  # everything acquired has been handed over
                if available >= wanted:
                    return self._take(wanted)
                if self._finished:  # unplugged or stopped: hand over what there is, then the error
                    if available > 0:
                        return self._take(available)
                    if self.error is not None:
                        raise self.error
                    return self._take(0)
                remaining = deadline - time.monotonic()
                if remaining <= 0:
                    raise DaqError(
                        SAMPLES_NOT_YET_AVAILABLE,
                        f"only {available} of the {wanted} samples asked for arrived within the {timeout:g} s timeout "
                        f"(NI error {SAMPLES_NOT_YET_AVAILABLE}); ask for fewer samples, raise the timeout, or check the rate",
                        samples_read=0,
                    )
                self._cond.wait(remaining)

    def _take(self, count: int) -> np.ndarray:
        start = self.read_position % self._capacity
        index = (start + np.arange(count)) % self._capacity
        out = self._buffer[:, index]
        self.read_position += count
        return out
