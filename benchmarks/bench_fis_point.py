"""FIS.evaluate on one input vector, as a script calls it in a loop (goal: under 20 us).

Beside it, its reference in the same run: the vectorised path on a batch of one (what
FIS.evaluate did for a single point before it ran the compiled evaluator). Built-in systems:
the 7x7 Mamdani speed controller (2 inputs, 1 output) and the fuzzy-PID scheduler (2 in, 3 out).

Run: ``.venv/bin/python -m benchmarks fis_point``.
"""
from __future__ import annotations

import time

import numpy as np

from labpanel.engines.fuzzy import fuzzy_pid, speed_controller

GOAL_US = 20.0


def _per_call(fn, calls: int, repeat: int = 5) -> float:
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - start) / calls)
    return best


def main() -> None:
    rng = np.random.default_rng(0)
    for fis in (speed_controller(), fuzzy_pid()):
        points = rng.uniform(-1, 1, size=(64, 2))
        fis.evaluate(points[0])  # compiled evaluator loaded (numba cache) outside the timing
        one = iter(np.tile(points, (10_000, 1)))
        single = _per_call(lambda: fis.evaluate(next(one)), 2_000)
        batch_of_one = points[:1]
        reference = _per_call(lambda: fis.evaluate(batch_of_one), 300)
        print(f"FIS.evaluate one point, {fis.name:<16} {single * 1e6:8.2f} us "
              f"(goal {GOAL_US:g} us; the batch path on one point: {reference * 1e6:8.2f} us, "
              f"{reference / single:5.1f}x slower)")


if __name__ == "__main__":
    main()
