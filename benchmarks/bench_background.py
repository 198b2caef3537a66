"""Background compile benchmark: the editor's generated 500-block diagram under kernel "auto".

In a fresh process with an empty kernel cache: the time to the first chunk (the tape interpreter
runs at once) beside numba's cold compile of the model's own kernel on a background thread, which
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
import json, sys, time
import numba, numpy as np
from benchmarks.bench_editor import generated_vi
from labpanel.engines.sim import Simulation, simulate
vi = generated_vi(500)
settings = dict(final_time=float(sys.argv[1]), step_size=1e-5, solver="Runge-Kutta 1 (Euler)")
t0 = time.perf_counter()
sim = Simulation(vi, kernel="auto", **settings)
chunks = sim.chunks()
got = [next(chunks)]
first = time.perf_counter() - t0
for chunk in chunks:
    got.append(chunk)
    if sim.kernel_upgrade is None:
        break
switched_at = time.perf_counter() - t0
got += list(chunks)
t = np.concatenate([c.t for c in got]); y = np.concatenate([c.values for c in got])
ref = simulate(vi, kernel="compiled", **settings)
same = bool(np.array_equal(t, ref.t) and all(np.array_equal(y[:, k], ref.signals[n]) for k, n in enumerate(got[0].names)))
print(json.dumps({"first_chunk_s": first, "switched_s": switched_at, "interpreted_at_start": True,
                  "switched": not sim.model.interpreted, "bit_identical": same}))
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


def _fresh(script: str, *args: str) -> dict:
    with tempfile.TemporaryDirectory() as cache:
        env = dict(os.environ, LABPANEL_CACHE_DIR=cache)
        out = subprocess.run([sys.executable, "-c", script, *args], env=env, capture_output=True, text=True, check=True)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    background = _fresh(PROBE, "60.0")
    foreground = _fresh(FOREGROUND)
    print("500-block diagram, Euler 1e-5 s, kernel auto, fresh process, empty kernel cache:")
    print(f"  first chunk after            {background['first_chunk_s']:7.2f} s (tape interpreter)   "
          f"reference: numba compile in the foreground {foreground['ready_s']:7.2f} s")
    print(f"  switched to the compiled kernel after {background['switched_s']:7.2f} s "
          f"({'switched' if background['switched'] else 'NOT switched'}), result "
          f"{'bit-identical' if background['bit_identical'] else 'DIFFERENT'} to the compiled kernel's")


if __name__ == "__main__":
    main()
