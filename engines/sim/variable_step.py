"""Variable-step runs: scipy's RK23, RK45 and BDF, and our Rosenbrock, driven step by step.

Signals are recorded on the grid initial time + k·step size·decimation, from each step's dense
output. The solver restarts at every breakpoint (a Step's edge), so no edge is stepped over.
"""
from __future__ import annotations

import math
import time
from typing import Any, Iterator

import numpy as np
from scipy.integrate import BDF, RK23, RK45

from labpanel.engines.sim.params import CHUNK_SECONDS, STATE_LIMIT
from labpanel.engines.sim.results import Chunk, SimulationError
from labpanel.engines.sim.rosenbrock import Rosenbrock

METHODS = {"Runge-Kutta 23": RK23, "Runge-Kutta 45": RK45, "BDF": BDF, "Rosenbrock": Rosenbrock}
HORIZON_STEPS = 10_000  # an Inf run restarts the solver every this many output steps


def variable_chunks(sim: Any) -> Iterator[Chunk]:
    """The chunks of a variable-step run of `sim` (an engines.sim.run.Simulation: its params,
    model, aborted, apply_pending, diverged, pace and stability_hint)."""
    prm, model = sim.params, sim.model
    kernel = model.kernel
    method = METHODS[prm.solver]
    t0, tf = prm.initial_time, prm.final_time
    dt_out = prm.step_size * prm.every
    t_last = tf + 1e-9 * dt_out  # the final sample counts even when k·dt lands a rounding hair past tf
    x = model.x0.copy()
    z, p = model.z0.copy(), model.p
    s = np.zeros(max(1, model.layout.n_signals))
    rec = model.record_slots
    names = model.record_names
    tm = t0
    k_out = 0  # next output index: time t0 + k_out*dt_out
    rows_t: list[float] = []
    rows_y: list[np.ndarray] = []
    last_yield = time.perf_counter()
    wall0 = last_yield

    def rates(t: float, y: np.ndarray) -> np.ndarray:
        dx = np.empty(y.size)
        kernel.derivatives(t, tm, y, z, p, s, dx)
        return dx

    def record(t: float, y: np.ndarray) -> None:
        kernel.outputs(t, tm, y.copy(), z, p, s)
        rows_t.append(t)
        rows_y.append(s[rec].copy())

    def after_step(t: float, y: np.ndarray, h: float) -> np.ndarray:
        """Memories (Derivative, Rate Limiter) and limits (Integrator) act once per accepted step,
        whatever the output grid; returns the state, held at any limit it crossed."""
        held = y.copy()
        kernel.outputs(t, tm, held, z, p, s)
        kernel.update(t, h, held, z, p, s)
        return held

    def flush() -> Chunk:
        chunk = Chunk(np.array(rows_t), np.array(rows_y).reshape(len(rows_t), len(rec)), names)
        rows_t.clear()
        rows_y.clear()
        return chunk

    seg_start = t0
    started = False
    while not sim.aborted:
        sim.apply_pending()
        horizon = tf if math.isfinite(tf) else seg_start + HORIZON_STEPS * dt_out
        bps = model.breakpoints(seg_start, horizon)
        seg_end = float(bps[0]) if bps.size and bps[0] < horizon else horizon
        tm = seg_start
        # Samples due exactly at the segment's start take the value after any edge there.
        while k_out * dt_out + t0 <= seg_start + 1e-12 * max(1.0, abs(seg_start)) and (
                t0 + k_out * dt_out <= t_last):
            record(t0 + k_out * dt_out, x)
            k_out += 1
        if not started:
            x = after_step(t0, x, 0.0)
            started = True
        restart_at = None
        if x.size == 0:
            held = x
            while t0 + k_out * dt_out < seg_end or (seg_end == tf and t0 + k_out * dt_out <= t_last):
                record(t0 + k_out * dt_out, x)
                k_out += 1
        else:
            solver = method(rates, seg_start, x, seg_end, rtol=prm.relative_tolerance, atol=prm.absolute_tolerance,
                            first_step=min(prm.step_size, seg_end - seg_start), max_step=prm.maximum_step_size)
            while solver.status == "running" and not sim.aborted:
                message = solver.step()
                if solver.status == "failed":
                    raise SimulationError(f"the {prm.solver} solver failed at t = {solver.t:.6g} s ({message}); "
                                          f"{sim.stability_hint()}")
                taken = solver.t - solver.t_old
                if taken < prm.minimum_step_size and solver.t < seg_end:
                    raise SimulationError(f"the {prm.solver} solver needed a step of {taken:.3g} s at "
                                          f"t = {solver.t:.6g} s, below the minimum step size "
                                          f"({prm.minimum_step_size:g} s): lower the minimum step size, loosen the "
                                          "tolerances, or choose BDF or Rosenbrock for a stiff model")
                if prm.nan_inf_check and (not np.all(np.isfinite(solver.y)) or np.any(np.abs(solver.y) > STATE_LIMIT)):
                    raise sim.diverged(1 if not np.all(np.isfinite(solver.y)) else 2, solver.t, solver.y)
                dense = None
                at_end = solver.t >= seg_end
                while True:
                    tk = t0 + k_out * dt_out
                    if tk > t_last or (tk > solver.t and not (at_end and seg_end == tf)) or (
                            at_end and tk >= seg_end and seg_end < tf):
                        break
                    tk = min(tk, solver.t)
                    dense = dense or solver.dense_output()
                    record(tk, dense(tk))
                    k_out += 1
                held = after_step(solver.t, solver.y, taken)
                if time.perf_counter() - last_yield > CHUNK_SECONDS and rows_t:
                    yield flush()
                    last_yield = time.perf_counter()
                    if prm.synchronize_to_timing_source:
                        sim.pace(wall0, (rows_t[-1] if rows_t else solver.t - t0) / prm.speed_factor)
                if not np.array_equal(held, solver.y) and solver.t < seg_end:
                    restart_at = solver.t  # a state was held at a limit: go on from there
                    break
                x = held
            x = held if restart_at is not None else solver.y.copy()
        seg_start = seg_end if restart_at is None else restart_at
        if seg_start >= tf:
            break
    if rows_t:
        yield flush()
