"""Background compile benchmark: the editor's generated 500-block diagram under kernel "auto".

In a fresh process with a kernel cache that holds only the interpreter (as after `labpanel
precompile`, once per install): the time to the first chunk (the tape interpreter runs at once)
beside numba's cold compile of the model's own kernel on a background thread, which
the run switches to between chunks; and whether the switched run equals the compiled kernel's run
bit for bit. Reference: the same compile done in the foreground (kernel "compiled"), in the same run.

    .venv/bin/python -m benchmarks background
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile

PROBE = r"""
import json, time
import numba, numpy as np
from benchmarks.bench_editor import generated_vi
from labpanel.engines.sim import Simulation, simulate
vi = generated_vi(500)
settings = dict(step_size=1e-5, solver="Runge-Kutta 1 (Euler)", decimation=10)
t0 = time.perf_counter()
sim = Simulation(vi, kernel="auto", final_time=float("inf"), **settings)  # runs until aborted
got, first, switched_at = [], None, None
for chunk in sim.chunks():
    got.append(chunk)
    first = first or time.perf_counter() - t0
    if switched_at is None and not sim.model.interpreted:
        switched_at = time.perf_counter() - t0
        after = len(got)
    if switched_at is not None and len(got) >= after + 5 or time.perf_counter() - t0 > 600:
        sim.abort()
t = np.concatenate([c.t for c in got]); y = np.concatenate([c.values for c in got])
ref = simulate(vi, kernel="compiled", final_time=float(t[-1]), **settings)
same = bool(np.array_equal(t, ref.t) and all(np.array_equal(y[:, k], ref.signals[n]) for k, n in enumerate(got[0].names)))
print(json.dumps({"first_chunk_s": first, "switched_s": switched_at, "samples": int(t.size), "bit_identical": same}))
"""

FOREGROUND = r"""
import json, time
import numba
from benchmarks.bench_editor import generated_vi
from labpanel.engines.sim import Simulation
vi = generated_vi(500)
t0 = time.perf_counter()
Simulation(vi, kernel="compiled", final_time=2e-5, step_size=1e-5, solver="Runge-Kutta 1 (Euler)").run()
print(json.dumps({"ready_s": time.perf_counter() - t0}))
"""


WARM_INTERPRETER = r"""
from labpanel.engines.examples import example_path
from labpanel.engines.sim import Simulation
Simulation(example_path("dc_motor"), kernel="interpreted", final_time=2e-5, step_size=1e-5).run()
"""


def _fresh(script: str, *, warm: bool = False) -> dict:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, LABPANEL_CACHE_DIR=cache)
        if warm:
            subprocess.run([sys.executable, "-c", WARM_INTERPRETER], env=env, capture_output=True, check=True)
        out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    background = _fresh(PROBE, warm=True)
    foreground = _fresh(FOREGROUND)
    print("500-block diagram, Euler 1e-5 s, kernel auto, fresh process, kernel cache with the interpreter only:")
    print(f"  first chunk after            {background['first_chunk_s']:7.2f} s (tape interpreter)   "
          f"reference: numba compile in the foreground {foreground['ready_s']:7.2f} s")
    switched = background["switched_s"]
    print(f"  switched to the compiled kernel after {switched:7.2f} s" if switched is not None else
          "  NOT switched within 600 s", end="")
    print(f"; {background['samples']} samples, {'bit-identical' if background['bit_identical'] else 'DIFFERENT'} "
          "to the compiled kernel's run of the same span")


if __name__ == "__main__":
    main()
