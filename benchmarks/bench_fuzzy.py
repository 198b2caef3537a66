"""Fuzzy inference speed: our engine beside scikit-fuzzy's ControlSystemSimulation.

On the built-in 7x7 Mamdani speed controller (centroid, 101 output samples):
* single evaluation: compiled ``evaluate_packed`` (called from an njit loop, as the simulation
  kernel calls it, and from Python), ``FIS.evaluate`` for one vector, scikit-fuzzy ``compute()``;
* batch: ``FIS.evaluate`` on an (N, 2) array, compiled over the rows, scikit-fuzzy with array inputs;
and ``evaluate_packed`` on the 2-input / 3-output fuzzy-PID scheduler, against the budget of
10,000 evaluations in 16 ms (one 0.1 s run at a 1e-5 s step).

Run: ``make bench`` or ``.venv/bin/python -m benchmarks fuzzy``.
"""
from __future__ import annotations

import time
import warnings

import numpy as np
from numba import njit

from labpanel.engines.fuzzy import fuzzy_pid, speed_controller
from labpanel.engines.fuzzy.compiled import evaluate_packed, evaluate_packed_batch, pack, work_size

TARGET_RATIO = 10_000
PID_BUDGET_S = 0.016
PID_CALLS = 10_000


@njit   # not cached: a cached caller would keep an old evaluate_packed (see compiled.ABI_TAG)
def _kernel_loop(packed, X, x, y, work):
    """The simulation kernel's pattern: fixed buffers, one evaluate_packed per step."""
    acc = 0.0
    for n in range(X.shape[0]):
        for i in range(x.shape[0]):
            x[i] = X[n, i]
        evaluate_packed(packed, x, y, work)
        acc += y[0]
    return acc


def _best(fn, repeat: int = 5) -> float:
    """Best wall time of ``repeat`` runs (the least disturbed by other processes)."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def _per_second(seconds: float, count: int) -> str:
    return f"{count / seconds:>14,.0f} /s   {seconds / count * 1e6:>10.3f} us each"


def _kernel_seconds(fis, X) -> float:
    packed = pack(fis)
    work = np.zeros(work_size(packed))
    x, y = np.zeros(fis.n_inputs), np.zeros(fis.n_outputs)
    _kernel_loop(packed, X[:10], x, y, work)            # compile / load from cache
    return _best(lambda: _kernel_loop(packed, X, x, y, work), repeat=9)


def _skfuzzy_single(fis, X):
    from labpanel.engines.fuzzy.skfuzzy_ref import to_skfuzzy
    from skfuzzy import control as ctrl

    sim = ctrl.ControlSystemSimulation(to_skfuzzy(fis), cache=False)
    names = [v.name for v in fis.inputs]

    def run():
        for row in X:
            for name, value in zip(names, row):
                sim.input[name] = float(value)
            sim.compute()
            sim.output[fis.outputs[0].name]

    return _best(run, repeat=3)


def _skfuzzy_batch(fis, X):
    from labpanel.engines.fuzzy.skfuzzy_ref import to_skfuzzy
    from skfuzzy import control as ctrl

    system = to_skfuzzy(fis)

    def run():
        sim = ctrl.ControlSystemSimulation(system, cache=False)
        for k, var in enumerate(fis.inputs):
            sim.input[var.name] = X[:, k].copy()
        sim.compute()
        sim.output[fis.outputs[0].name]

    return _best(run, repeat=2)


def main() -> None:
    warnings.filterwarnings("ignore", category=DeprecationWarning)     # scikit-fuzzy's np.maximum call
    rng = np.random.default_rng(2024)
    fis = speed_controller()
    n_kernel, n_single, n_batch, n_sk, n_sk_batch = 200_000, 2_000, 100_000, 30, 300
    X = rng.uniform(-1.0, 1.0, (n_kernel, 2))

    kernel = _kernel_seconds(fis, X)
    packed = pack(fis)
    work, x, y = np.zeros(work_size(packed)), np.zeros(2), np.zeros(1)
    evaluate_packed(packed, x, y, work)
    py_call = _best(lambda: [evaluate_packed(packed, row, y, work) for row in X[:n_single]])
    fis.evaluate(X[0])
    single = _best(lambda: [fis.evaluate(row) for row in X[:n_single]], repeat=3)
    batch = _best(lambda: fis.evaluate(X[:n_batch]), repeat=3)
    Y = np.zeros((n_batch, 1))
    evaluate_packed_batch(packed, X[:10], Y[:10], work)
    compiled_batch = _best(lambda: evaluate_packed_batch(packed, X[:n_batch], Y, work), repeat=5)
    sk = _skfuzzy_single(fis, X[:n_sk])
    sk_batch = _skfuzzy_batch(fis, X[:n_sk_batch])

    print("7x7 Mamdani speed controller (e, de -> u), centroid, 101 output samples")
    print(f"  compiled evaluate_packed, from njit    {_per_second(kernel, n_kernel)}")
    print(f"  compiled evaluate_packed, from Python  {_per_second(py_call, n_single)}")
    print(f"  FIS.evaluate, one vector               {_per_second(single, n_single)}")
    print(f"  scikit-fuzzy compute(), one vector     {_per_second(sk, n_sk)}")
    print(f"  FIS.evaluate, batch of {n_batch:,}       {_per_second(batch, n_batch)}")
    print(f"  compiled, batch of {n_batch:,}           {_per_second(compiled_batch, n_batch)}")
    print(f"  scikit-fuzzy, array input of {n_sk_batch}      {_per_second(sk_batch, n_sk_batch)}")
    sk_each, kernel_each = sk / n_sk, kernel / n_kernel
    sk_batch_each = sk_batch / n_sk_batch
    ratio = sk_each / kernel_each
    verdict = "meets" if ratio >= TARGET_RATIO else "MISSES"
    # The target compares with scikit-fuzzy's one-vector compute(), its slowest way; its array input is
    # its fastest, so both ratios are given, each against the same run's scikit-fuzzy figure.
    print(f"  ratio against scikit-fuzzy one vector at a time (its slowest way): compiled from njit {ratio:,.0f}x "
          f"({verdict} the {TARGET_RATIO:,}x target), FIS.evaluate {sk_each / (single / n_single):,.0f}x")
    print(f"  ratio against scikit-fuzzy array input (its fastest way, {sk_batch_each * 1e6:.1f} us each): "
          f"compiled from njit {sk_batch_each / kernel_each:,.0f}x, compiled batch "
          f"{sk_batch_each / (compiled_batch / n_batch):,.0f}x, FIS.evaluate batch {sk_batch_each / (batch / n_batch):,.0f}x")

    pid = fuzzy_pid()
    pid_seconds = _kernel_seconds(pid, rng.uniform(-1.0, 1.0, (n_kernel, 2)))
    per_call = pid_seconds / n_kernel
    total = per_call * PID_CALLS
    verdict = "within" if total <= PID_BUDGET_S else "OVER"
    print("fuzzy-PID scheduler (e, de -> dKp, dKi, dKd), 49 rules, 101 output samples")
    print(f"  compiled evaluate_packed, from njit    {_per_second(pid_seconds, n_kernel)}")
    print(f"  {PID_CALLS:,} evaluations (one 0.1 s run): {total * 1e3:.2f} ms ({verdict} the "
          f"{PID_BUDGET_S * 1e3:.0f} ms budget for the whole run)")


if __name__ == "__main__":
    main()
