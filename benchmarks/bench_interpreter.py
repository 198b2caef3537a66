"""Interpreter benchmark: what a large diagram costs compiled by numba and interpreted from its tape.

Prints, for the editor benchmark's generated 500-block diagram and for the manual's DC motor: the
time from a valid diagram to a model ready to run (a cold kernel cache: what a student waits the
first time), and steps per second once running, at Euler 1e-5 s whatever solver the VI was saved
with (the generated diagram's own is Runge-Kutta 23, a variable-step solver driven from Python,
which would time scipy's per-step overhead instead of the kernels). Each line gives the compiled
kernel beside the interpreted one and their ratio, measured in the same run. Also the interpreter's
own one-time compile (per install, then served from the disk cache).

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
sim = Simulation(vi, kernel=kernel, final_time=2e-3, step_size=1e-3, solver="Runge-Kutta 1 (Euler)")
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
    euler = "Runge-Kutta 1 (Euler)"  # what the line says, not the VI's own solver
    Simulation(vi, kernel=kernel, final_time=10 * h, step_size=h, solver=euler).run()  # compiled or loaded already
    best = float("inf")
    for _ in range(3):
        sim = Simulation(vi, kernel=kernel, final_time=steps * h, step_size=h, solver=euler)
        assert sim.model.interpreted == (kernel == "interpreted"), "the kernel asked for is the one timed"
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
    print("time to a model ready to run, fresh process, empty kernel cache (Euler, 2 steps):")
    print(f"  interpreter's own first compile (once per install)  {interpreter_once:7.2f} s")
    print(f"  500 blocks, interpreted   {big_interpreted:7.2f} s    compiled by numba {big_compiled:7.2f} s"
          f"    (numba / interpreted {big_compiled / big_interpreted:5.1f}x)")
    print(f"  dc_motor,   interpreted   {motor_interpreted:7.2f} s    compiled by numba {motor_compiled:7.2f} s"
          f"    (numba / interpreted {motor_compiled / motor_interpreted:5.1f}x)")
    print("steps per second, Euler 1e-5 s (Simulation.run, kernel warm):")
    for label, vi, steps in (("500 blocks,", big, (20_000, 20_000)), ("dc_motor,  ", motor, (200_000, 1_000_000))):
        slow, fast = _steps_per_second(vi, "interpreted", steps[0]), _steps_per_second(vi, "compiled", steps[1])
        print(f"  {label} interpreted   {slow:10.3e}    compiled {fast:10.3e}    (compiled / interpreted "
              f"{fast / slow:5.1f}x)")


if __name__ == "__main__":
    main()
