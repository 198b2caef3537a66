"""Engine benchmark: the manual's DC motor at Euler 1e-5 s over 10 s simulated (1e6 steps).

Prints steps per second, the first compile time (empty kernel cache) and the compile time in a
fresh process with the disk cache warm. Targets: ≥ 3e7 steps/s, first compile < 3 s, cached < 0.5 s.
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
import numba, numpy  # imported before the clock starts: we time the compile, not the imports
from labpanel.engines.diagram import analyse, load
from labpanel.engines.examples import example_path
from labpanel.engines.sim.compiler import compile_model
t0 = time.perf_counter()
vi = load(example_path("dc_motor"))
model = compile_model(analyse(vi))
from labpanel.engines.sim.run import Simulation
sim = Simulation(vi, final_time=1e-3)
sim.run()  # first call compiles (or loads) the machine code
print(json.dumps({"compile_s": time.perf_counter() - t0}))
"""


def _compile_in_fresh_process(cache: str) -> float:
    env = dict(os.environ, LABPANEL_CACHE_DIR=cache)
    out = subprocess.run([sys.executable, "-c", PROBE], env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])["compile_s"]


def main() -> None:
    with tempfile.TemporaryDirectory() as cache:
        first = _compile_in_fresh_process(cache)
        cached = min(_compile_in_fresh_process(cache) for _ in range(3))
    from labpanel.engines.examples import example_path
    from labpanel.engines.sim.run import Simulation

    sim = Simulation(example_path("dc_motor"), final_time=10.0)
    sim.run()
    best = float("inf")
    for _ in range(3):
        sim = Simulation(example_path("dc_motor"), final_time=10.0)
        started = time.perf_counter()
        result = sim.run()
        best = min(best, time.perf_counter() - started)
    steps = round(10.0 / 1e-5)
    print(f"dc_motor, Euler 1e-5 s, 10 s simulated ({steps:.0e} steps, {result.t.size} samples recorded)")
    print(f"  steps per second           {steps / best:12.3e}   (target >= 3e7)")
    print(f"  first compile (cold cache) {first:12.3f} s (target < 3 s)")
    print(f"  compile, fresh process, warm disk cache {cached:.3f} s (target < 0.5 s)")


if __name__ == "__main__":
    main()
