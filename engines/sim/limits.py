"""Settings that would make a run absurd, found before it starts, with the time or space they'd take.

A speed factor of 1e-300 makes a paced run wait longer than the universe is old; 1e11 steps
recorded into a file fill any disk. `check_run_limits(sim, out_file=...)` raises RunLimitError for
a run that cannot finish (saying what it would take and what to change) and returns warnings for
one that is merely long. A run collected in memory is checked by `Simulation.check_memory`.
"""
from __future__ import annotations

import math
import shutil
from pathlib import Path
from typing import Any

# A paced run longer than this is refused: nobody watches a run for longer than a day.
MAX_PACED_SECONDS = 24 * 3600.0
WARN_PACED_SECONDS = 10 * 60.0
# A file beyond this many rows gets a warning with its size; beyond the free disk space, a refusal.
WARN_ROWS = 50_000_000
BYTES_PER_NUMBER = 24  # '%.17g' and a comma, on average for simulation data


class RunLimitError(Exception):
    """A run that could not finish as set up; the message says what it would take and what to do."""


def _duration(seconds: float) -> str:
    for unit, size in (("years", 365.25 * 86400), ("days", 86400), ("hours", 3600), ("minutes", 60)):
        if seconds >= size:
            return f"{seconds / size:.3g} {unit}"
    return f"{seconds:.3g} s"


def _size(n_bytes: float) -> str:
    for unit, size in (("TB", 1e12), ("GB", 1e9), ("MB", 1e6), ("kB", 1e3)):
        if n_bytes >= size:
            return f"{n_bytes / size:.3g} {unit}"
    return f"{n_bytes:.0f} bytes"


def check_run_limits(sim: Any, *, out_file: str | Path | None = None, in_memory: bool = True) -> list[str]:
    """Warnings for a long run; RunLimitError for one that cannot finish (see the module docstring)."""
    prm = sim.params
    warnings: list[str] = []
    span = prm.final_time - prm.initial_time
    if prm.synchronize_to_timing_source:
        per_step = prm.step_size / prm.speed_factor
        wall = span / prm.speed_factor
        if per_step > MAX_PACED_SECONDS or (math.isfinite(wall) and wall > MAX_PACED_SECONDS):
            what = f"{_duration(wall)} of real time" if math.isfinite(wall) else f"{_duration(per_step)} per step"
            raise RunLimitError(f"at the speed factor {prm.speed_factor:g} this paced run would take {what}; "
                                "choose a speed factor near 1 (1 runs in real time), or turn off "
                                "'synchronize loop to timing source'")
        if math.isfinite(wall) and wall > WARN_PACED_SECONDS:
            warnings.append(f"this paced run takes {_duration(wall)} of real time (speed factor "
                            f"{prm.speed_factor:g}); Ctrl+C stops it and keeps what was simulated")
    if in_memory:
        sim.check_memory()
    if out_file is None or not math.isfinite(span):
        return warnings
    rows = span / prm.step_size / prm.every + 1
    n_bytes = rows * (len(sim.model.records) + 1) * BYTES_PER_NUMBER
    folder = Path(out_file).parent
    try:
        free = shutil.disk_usage(folder).free
    except OSError:
        free = math.inf
    if n_bytes > free:
        raise RunLimitError(f"this run would write {rows:.3g} rows, about {_size(n_bytes)} of CSV, and {folder} has "
                            f"{_size(free)} free; set a decimation (record every n-th step), shorten the final time "
                            "or enlarge the step")
    if rows > WARN_ROWS:
        warnings.append(f"this run writes {rows:.3g} rows, about {_size(n_bytes)} of CSV; a decimation (record every "
                        "n-th step) makes the file smaller")
    return warnings
