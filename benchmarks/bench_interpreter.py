"""Interpreter benchmark: what a large diagram costs compiled by numba and interpreted from its tape.

Prints, for the editor benchmark's generated 500-block diagram and for the manual's DC motor: the
time from a valid diagram to a model ready to run (a cold kernel cache: what a student waits the
first time), and steps per second once running. Also the interpreter's own one-time compile (per
install, then served from the disk cache).

    .venv/bin/python -m benchmarks interpreter
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time

PROBE = r"""
import json, sys, time
import numba, numpy
from labpanel.engines.diagram import analyse
from labpanel.engines.sim.compiler import compile_model
from labpanel.engines.sim.run import Simulation
from benchmarks.bench_editor import generated_vi
from labpanel.engines.examples import example_path
from labpanel.engines.diagram import load
blocks, kernel = int(sys.argv[1]), sys.argv[2]
vi = generated_vi(blocks) if blocks else load(example_path("dc_motor"))
t0 = time.perf_counter()
sim = Simulation(vi, kernel=kernel, final_time=2e-3, step_size=1e-3)
sim.run()  # the first run compiles (or loads) the machine code
print(json.dumps({"ready_s": time.perf_counter() - t0, "interpreted": sim.model.interpreted}))
"""


def _ready_in_fresh_process(cache: str, blocks: int, kernel: str) -> float:
    env = dict(os.environ, LABPANEL_CACHE_DIR=cache)
    out = subprocess.run([sys.executable, "-c", PROBE, str(blocks), kernel], env=env, capture_output=True,
                         text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])["ready_s"]


def _steps_per_second(vi, kernel: str, steps: int) -> float:
    from labpanel.engines.sim.run import Simulation

    h = 1e-5
    Simulation(vi, kernel=kernel, final_time=10 * h, step_size=h).run()  # compiled or loaded already
    best = float("inf")
    for _ in range(3):
        sim = Simulation(vi, kernel=kernel, final_time=steps * h, step_size=h)
        started = time.perf_counter()
        sim.run()
        best = min(best, time.perf_counter() - started)
    return steps / best


def main() -> None:
    from benchmarks.bench_editor import generated_vi
    from labpanel.engines.diagram import load
    from labpanel.engines.examples import example_path

    with tempfile.TemporaryDirectory() as cache:
        interpreter_once = _ready_in_fresh_process(cache, 0, "interpreted")
        big_interpreted = _ready_in_fresh_process(cache, 500, "interpreted")
        motor_interpreted = _ready_in_fresh_process(cache, 0, "interpreted")
    with tempfile.TemporaryDirectory() as cache:
        motor_compiled = _ready_in_fresh_process(cache, 0, "compiled")
        big_compiled = _ready_in_fresh_process(cache, 500, "compiled")
    big, motor = generated_vi(500), load(example_path("dc_motor"))
    print("time to a model ready to run, fresh process, empty kernel cache:")
    print(f"  interpreter's own first compile (once per install)  {interpreter_once:7.2f} s")
    print(f"  500 blocks, interpreted   {big_interpreted:7.2f} s    compiled by numba {big_compiled:7.2f} s")
    print(f"  dc_motor,   interpreted   {motor_interpreted:7.2f} s    compiled by numba {motor_compiled:7.2f} s")
    print("steps per second (Euler 1e-5 s):")
    print(f"  500 blocks, interpreted   {_steps_per_second(big, 'interpreted', 20_000):10.3e}"
          f"    compiled {_steps_per_second(big, 'compiled', 20_000):10.3e}")
    print(f"  dc_motor,   interpreted   {_steps_per_second(motor, 'interpreted', 200_000):10.3e}"
          f"    compiled {_steps_per_second(motor, 'compiled', 1_000_000):10.3e}")


if __name__ == "__main__":
    main()
