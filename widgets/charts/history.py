"""A chart's history: the last N samples of time and of every trace, kept contiguous in numpy.

The store is twice the history length. New chunks are copied in at the end; when the end
is reached, the newest N samples are moved to the front (once per N samples, so O(1) per
sample amortised). The visible history is then always one contiguous slice: drawing it
needs no copy and no Python loop per point.
"""
from __future__ import annotations

import numpy as np


class TraceHistory:
    """Last ``capacity`` samples of ``t`` and ``n_traces`` traces (rows of ``values``)."""

    def __init__(self, capacity: int, n_traces: int) -> None:
        if capacity < 1 or n_traces < 1:
            raise ValueError("A history needs capacity >= 1 and at least one trace.")
        self.capacity = capacity
        self.n_traces = n_traces
        self._t = np.empty(2 * capacity)
        self._values = np.empty((n_traces, 2 * capacity))
        self._start = 0
        self._end = 0

    def __len__(self) -> int:
        return self._end - self._start

    def append(self, t: np.ndarray, ys: np.ndarray) -> None:
        """Add samples ``t`` (n,) with values ``ys`` (n, n_traces); keep the newest ``capacity``."""
        t = np.asarray(t, dtype=np.float64).reshape(-1)
        ys = np.asarray(ys, dtype=np.float64)
        if ys.ndim == 1 and self.n_traces == 1:
            ys = ys[:, None]
        if ys.shape != (t.shape[0], self.n_traces):
            raise ValueError(
                f"Chart data must be ys of shape (n, {self.n_traces}) for t of length n={t.shape[0]}, got {ys.shape}."
            )
        if t.shape[0] >= self.capacity:
            # The chunk alone fills the history: keep its tail only.
            self._t[: self.capacity] = t[-self.capacity:]
            self._values[:, : self.capacity] = ys[-self.capacity:].T
            self._start, self._end = 0, self.capacity
            return
        n = t.shape[0]
        if self._end + n > self._t.shape[0]:
            keep = min(len(self), self.capacity - n)
            self._t[:keep] = self._t[self._end - keep: self._end]
            self._values[:, :keep] = self._values[:, self._end - keep: self._end]
            self._start, self._end = 0, keep
        self._t[self._end: self._end + n] = t
        self._values[:, self._end: self._end + n] = ys.T
        self._end += n
        self._start = max(self._start, self._end - self.capacity)

    def clear(self) -> None:
        self._start = self._end = 0

    def resize(self, capacity: int) -> None:
        """Change the history length, keeping the newest samples that still fit."""
        t, values = self.view()
        keep_t, keep_values = t[-capacity:].copy(), values[:, -capacity:].copy()
        self.__init__(capacity, self.n_traces)
        self.append(keep_t, keep_values.T)

    def view(self) -> tuple[np.ndarray, np.ndarray]:
        """The history as views (no copy): ``t`` (n,) and ``values`` (n_traces, n), oldest first."""
        return self._t[self._start: self._end], self._values[:, self._start: self._end]

    def latest_time(self) -> float | None:
        return float(self._t[self._end - 1]) if self._end > self._start else None
