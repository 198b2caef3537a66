"""Speed-control benchmark: a 0.1 s run at Euler 1e-5 s (10,000 steps) of each controller example.

Times `Simulation.run()` after compilation (best of several, after a warm-up run) and splits that
same run into the time spent inside the compiled loop (`run_fixed`, timed around each of its calls
during the run) and the engine's overhead around it (chunking, result arrays): overhead = run −
kernel of one run, never a difference of two separately timed runs, so it cannot go negative.
The FIS column is the model's FIS evaluations alone: the inputs each fuzzy block's FIS received in
the run (replayed step by step through the kernel's own functions), evaluated again in a compiled
loop, so it is a share of the kernel (the "of kernel" column). Targets: dc_motor_pid under 2 ms,
dc_motor_fuzzy_pid under 16 ms.

    .venv/bin/python -m benchmarks.bench_control
"""
from __future__ import annotations

import re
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
    """Best wall time (s) of a whole run, and of the kernel's calls inside that same run."""
    from labpanel.engines.examples import example_path
    from labpanel.engines.sim.params import FIXED_STEP
    from labpanel.engines.sim.run import Simulation

    sim = Simulation(example_path(name))
    sim.run()  # warm-up: compiles (or loads) the kernel
    kernel, attribute = sim.model.kernel, f"run_fixed_{FIXED_STEP[sim.params.solver]}"
    loop = getattr(kernel, attribute)
    inside = [0.0]

    def timed_loop(*args):
        started = time.perf_counter()
        try:
            return loop(*args)
        finally:
            inside[0] += time.perf_counter() - started

    best_run, best_kernel = float("inf"), float("inf")
    setattr(kernel, attribute, timed_loop)
    try:
        for _ in range(REPEATS):
            inside[0] = 0.0
            started = time.perf_counter()
            sim.run()
            run_s = time.perf_counter() - started
            if run_s < best_run:
                best_run, best_kernel = run_s, inside[0]
    finally:
        setattr(kernel, attribute, loop)
    prm = sim.params
    n_total = int(round((prm.final_time - prm.initial_time) / prm.step_size))
    from labpanel.engines.diagram import load
    from labpanel.engines.sim import simulate

    vi = load(example_path(name))
    simulate(vi)  # the structure is prepared once; later calls reuse it
    simulate_s = _best(lambda: simulate(vi))
    return {"run": best_run, "kernel": best_kernel, "simulate": simulate_s, "steps": n_total,
            **_fis_share(sim, n_total)}


def _fis_inputs(sim, n_total: int) -> dict[tuple[int, int], list[np.ndarray]]:
    """The inputs every FIS call of the kernel saw over the run, by its (first, end) memory slots:
    the Euler loop of run_fixed_1 replayed with the kernel's outputs/update/derivatives."""
    model, prm = sim.model, sim.params
    calls = {(int(a), int(b)): [] for a, b in re.findall(r"evaluate_packed\(p\[\d+:\d+\], z\[(\d+):(\d+)\]",
                                                        model.source)}
    if not calls:
        return calls
    k = model.kernel
    x, z, p = model.x0.copy(), model.z0.copy(), model.p
    s, dx = np.zeros(max(1, model.layout.n_signals)), np.zeros(x.size)
    fresh = "fresh = True" in model.source  # no memory update: the stage reuses the step's outputs
    h, t0 = prm.step_size, prm.initial_time

    def seen():
        for (a, b), rows in calls.items():
            rows.append(z[a:b].copy())

    for n in range(n_total):
        t = t0 + n * h
        k.outputs(t, t, x, z, p, s)
        seen()
        if fresh:
            k.rates(t, t, x, z, p, s, dx)
        else:
            k.update(t, h, x, z, p, s)
            k.derivatives(t, t, x, z, p, s, dx)
            seen()
        x += h * dx
    return calls


def _fis_share(sim, n_total: int) -> dict[str, float]:
    """The time the model's FIS evaluations alone take over the run, on the inputs they had in it."""
    from labpanel.engines.blocks.fuzzy_controller import load_block_fis
    from labpanel.engines.fuzzy.compiled import pack, work_size

    inputs = _fis_inputs(sim, n_total)
    nodes = (sim.analysis.nodes[node_id] for node_id in sim.analysis.order)  # the kernel's order
    fis_nodes = [n for n in nodes if "fis_source" in n.params]
    evaluate_all = _evaluate_all()
    total, count = 0.0, 0
    for node, rows in zip(fis_nodes, inputs.values()):
        fis = load_block_fis(node.params)
        packed, work, y = pack(fis), np.empty(work_size(fis)), np.empty(fis.n_outputs)
        xs = np.array(rows)
        evaluate_all(packed, xs[:10], y, work)
        total += _best(lambda: evaluate_all(packed, xs, y, work))
        count += len(rows)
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
    print("  run: Simulation.run(); kernel: the time inside the compiled loop during that run; overhead: run − "
          "kernel (the engine's\n  chunking and result arrays); FIS: the model's FIS evaluations alone, on the "
          "inputs they had in the run; of kernel: FIS / kernel")
    print(f"  {'VI':<20} {'run':>9} {'kernel':>9} {'overhead':>9} {'FIS':>9} {'of kernel':>9} {'evals':>6} "
          f"{'per step':>8}  target")
    results = {}
    for name in VIS:
        m = measure(name)
        target = TARGETS_MS.get(name)
        verdict = "" if target is None else f"< {target:g} ms {'met' if m['run'] * 1e3 < target else 'MISSED'}"
        fis = f"{m['fis'] * 1e3:6.2f} ms" if m["fis_evals"] else f"{'-':>9}"
        share = f"{m['fis'] / m['kernel']:9.0%}" if m["fis_evals"] else f"{'-':>9}"
        print(f"  {name:<20} {m['run'] * 1e3:6.2f} ms {m['kernel'] * 1e3:6.2f} ms {(m['run'] - m['kernel']) * 1e3:6.2f} ms "
              f"{fis} {share} {m['fis_evals']:6d} {m['kernel'] / m['steps'] * 1e9:5.0f} ns  {verdict}")
        results[name] = m
    print("  simulate(vi) from a script, the VI object reused (values may change, the structure is cached):")
    for name, m in results.items():
        over = (m["simulate"] - m["kernel"]) * 1e3
        print(f"  {name:<20} simulate {m['simulate'] * 1e3:6.2f} ms, its kernel {m['kernel'] * 1e3:6.2f} ms: "
              f"{over:5.2f} ms over the kernel (goal < 0.5 ms {'met' if over < 0.5 else 'MISSED'})")


if __name__ == "__main__":
    main()
