"""Speed-control benchmark: a 0.1 s run at Euler 1e-5 s (10,000 steps) of each controller example.

Times `Simulation.run()` after compilation (best of several, after a warm-up run), and splits it
into the kernel (`run_fixed`, the compiled loop) and the engine's per-run overhead around it
(chunking, result arrays). Targets: dc_motor_pid under 2 ms, dc_motor_fuzzy_pid under 16 ms.

    .venv/bin/python -m benchmarks.bench_control
"""
from __future__ import annotations

import time

import numpy as np

TARGETS_MS = {"dc_motor_pid": 2.0, "dc_motor_fuzzy_pid": 16.0}
VIS = ("dc_motor_pid", "dc_motor_fuzzy", "dc_motor_fuzzy_pid")
REPEATS = 15


def _best(fn, repeats: int = REPEATS) -> float:
    best = float("inf")
    for _ in range(repeats):
        started = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - started)
    return best


def measure(name: str) -> dict[str, float]:
    """Best wall times (s) of a whole run and of the bare kernel loop over the same 10,000 steps."""
    from labpanel.engines.examples import example_path
    from labpanel.engines.sim.params import FIXED_STEP
    from labpanel.engines.sim.run import Simulation

    sim = Simulation(example_path(name))
    sim.run()  # warm-up: compiles (or loads) the kernel
    run_s = _best(lambda: sim.run())
    model, prm = sim.model, sim.params
    n_total = int(round((prm.final_time - prm.initial_time) / prm.step_size))
    rec = model.record_slots
    bps = model.breakpoints(prm.initial_time - prm.step_size, prm.final_time)
    loop = getattr(model.kernel, f"run_fixed_{FIXED_STEP[prm.solver]}")

    def kernel_only() -> None:
        x, z = model.x0.copy(), model.z0.copy()
        out_t, out_y = np.empty(n_total + 1), np.empty((n_total + 1, rec.size))
        loop(prm.initial_time, prm.step_size, 0, n_total + 1, n_total, x, z, model.p, bps, 1, out_t, out_y, True)

    kernel_s = _best(kernel_only)
    from labpanel.engines.diagram import load
    from labpanel.engines.sim import simulate

    vi = load(example_path(name))
    simulate(vi)  # the structure is prepared once; later calls reuse it
    simulate_s = _best(lambda: simulate(vi))
    return {"run": run_s, "kernel": kernel_s, "simulate": simulate_s, "steps": n_total, **_fis_share(sim, n_total)}


def _fis_share(sim, n_total: int) -> dict[str, float]:
    """The time the model's FIS evaluations alone take over the run: each fuzzy block's FIS evaluated
    as often as the kernel does (once per Euler step, twice when a block with a memory update, such
    as the Derivative, makes the loop recompute the outputs after the update)."""
    from labpanel.engines.blocks.fuzzy_controller import load_block_fis
    from labpanel.engines.fuzzy.compiled import pack, work_size

    evaluate_all = _evaluate_all()
    per_step = 1 if "fresh = True" in sim.model.source else 2
    total, count = 0.0, 0
    for node in sim.analysis.nodes.values():
        if "fis_source" not in node.params:
            continue
        fis = load_block_fis(node.params)
        packed, work, y = pack(fis), np.empty(work_size(fis)), np.empty(fis.n_outputs)
        lo = np.array([v.range[0] for v in fis.inputs])
        hi = np.array([v.range[1] for v in fis.inputs])
        xs = np.random.default_rng(0).uniform(lo, hi, (per_step * n_total, fis.n_inputs))
        evaluate_all(packed, xs[:10], y, work)
        total += _best(lambda: evaluate_all(packed, xs, y, work))
        count += per_step * n_total
    return {"fis": total, "fis_evals": count}


def _evaluate_all():
    from numba import njit

    from labpanel.engines.fuzzy.compiled import evaluate_packed

    @njit
    def evaluate_all(packed, xs, y, work):
        for i in range(xs.shape[0]):
            evaluate_packed(packed, xs[i], y, work)

    return evaluate_all


def main() -> None:
    print("Speed-control examples, Euler 1e-5 s, 0.1 s simulated (10,000 steps); best of "
          f"{REPEATS} Simulation.run() after a warm-up")
    print("  run: Simulation.run(); kernel: the compiled loop alone; overhead: run − kernel (the engine's "
          "chunking and result arrays);\n  FIS: the model's FIS evaluations alone (evaluate_packed, as many as the "
          "kernel makes, on inputs spread over the universes)")
    print(f"  {'VI':<20} {'run':>9} {'kernel':>9} {'overhead':>9} {'FIS':>9} {'evals':>6} {'per step':>8}  target")
    results = {}
    for name in VIS:
        m = measure(name)
        target = TARGETS_MS.get(name)
        verdict = "" if target is None else f"< {target:g} ms {'met' if m['run'] * 1e3 < target else 'MISSED'}"
        fis = f"{m['fis'] * 1e3:6.2f} ms" if m["fis_evals"] else f"{'-':>9}"
        print(f"  {name:<20} {m['run'] * 1e3:6.2f} ms {m['kernel'] * 1e3:6.2f} ms {(m['run'] - m['kernel']) * 1e3:6.2f} ms "
              f"{fis} {m['fis_evals']:6d} {m['kernel'] / m['steps'] * 1e9:5.0f} ns  {verdict}")
        results[name] = m
    print("  simulate(vi) from a script, the VI object reused (values may change, the structure is cached):")
    for name, m in results.items():
        over = (m["simulate"] - m["kernel"]) * 1e3
        print(f"  {name:<20} simulate {m['simulate'] * 1e3:6.2f} ms, its kernel {m['kernel'] * 1e3:6.2f} ms: "
              f"{over:5.2f} ms over the kernel (goal < 0.5 ms {'met' if over < 0.5 else 'MISSED'})")


if __name__ == "__main__":
    main()
