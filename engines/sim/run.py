"""Run a VI: a generator of result chunks, collected by `simulate()`.

    sim = Simulation(vi, final_time=0.1, values={"Vapp": 2.0})
    for chunk in sim.chunks():      # the GUI worker streams these into charts
        ...
    result = simulate(vi)           # the command line and the tests collect them

Abort (`sim.abort()`) and live value changes (`sim.set(name, value)`) are honoured between
chunks; chunks are sized to take about 25 ms each, so both act within that.
"""
from __future__ import annotations

import math
import os
import threading
import time
from dataclasses import dataclass, field, fields
from pathlib import Path
from typing import Any, Iterator

import numpy as np

from labpanel.engines.diagram import VI, DiagramError, Node, analyse, load
from labpanel.engines.sim.compiler import CompiledModel, compile_model
from labpanel.engines.sim.tape import TapeUnsupported
from labpanel.engines.sim.params import FIXED_STEP, SOLVERS, SimulationParams, canonical_solver

CHUNK_SECONDS = 0.025
DEFAULT_MEMORY_BUDGET = int(os.environ.get("LABPANEL_MEMORY_BUDGET", 1 << 30))
STATE_LIMIT = 1e12
# How far along the negative real axis each fixed-step method stays stable (|h*lambda| below this).
_STABILITY_REACH = {1: 2.0, 2: 2.0, 3: 2.51, 4: 2.785}


class SimulationError(Exception):
    """A run that cannot start or could not finish; the message says why and what to do."""


class InvalidModel(SimulationError):
    def __init__(self, errors: list[DiagramError]):
        self.errors = errors
        lines = "; ".join(str(e) for e in errors[:5])
        more = f" (and {len(errors) - 5} more)" if len(errors) > 5 else ""
        super().__init__(f"the VI has {len(errors)} error(s): {lines}{more}")


class Diverged(SimulationError):
    def __init__(self, message: str, t: float, states: dict[str, float]):
        super().__init__(message)
        self.t = t
        self.states = states
        self.result: Result | None = None


@dataclass
class Chunk:
    t: np.ndarray
    values: np.ndarray  # (len(t), number of recorded signals)
    names: list[str]

    @property
    def signals(self) -> dict[str, np.ndarray]:
        return {name: self.values[:, k] for k, name in enumerate(self.names)}


@dataclass
class Result:
    t: np.ndarray
    signals: dict[str, np.ndarray]
    params: SimulationParams
    units: dict[str, str] = field(default_factory=dict)
    charts: list[dict[str, Any]] = field(default_factory=list)  # chart configurations, for plots
    aborted: bool = False
    vi: VI | None = None  # the VI that ran (its values as run), for analyses such as the load-step time
    warnings: list[str] = field(default_factory=list)  # what to know before trusting it (an unstable step)


def simulate(vi_or_path: VI | str | os.PathLike[str], *, values: dict[str, float] | None = None,
             memory_budget: int | None = None, kernel: str | None = None, **overrides: Any) -> Result:
    """Run a VI to its final time and collect every chunk. Overrides name Simulation Loop fields;
    `kernel` is "auto", "compiled" or "interpreted" (engines.sim.compiler.compile_model; None:
    $LABPANEL_KERNEL, else auto)."""
    sim = Simulation(vi_or_path, values=values, memory_budget=memory_budget, kernel=kernel, **overrides)
    return sim.run()


class Simulation:
    def __init__(self, vi_or_path: VI | str | os.PathLike[str], *, values: dict[str, float] | None = None,
                 memory_budget: int | None = None, kernel: str | None = None, **overrides: Any):
        vi = vi_or_path if isinstance(vi_or_path, VI) else load(Path(vi_or_path))
        self.vi = vi
        self.params = _with_overrides(vi.simulation, overrides)
        self.memory_budget = DEFAULT_MEMORY_BUDGET if memory_budget is None else memory_budget
        analysis = analyse(vi)
        if analysis.errors:
            raise InvalidModel(analysis.errors)
        self.analysis = analysis
        for name, value in (values or {}).items():
            self._assign(name, value)
        try:
            self.model: CompiledModel = compile_model(analysis, kernel)
        except (TapeUnsupported, ValueError) as exc:  # a model beyond the tape, an unknown kernel name
            raise SimulationError(str(exc)) from None
        #: Things a student should know before trusting the result (an unstable step); the run goes on.
        self.warnings: list[str] = self._step_warnings()
        self._abort = threading.Event()
        self._pending: list[tuple[Node, dict[str, Any]]] = []
        self._lock = threading.Lock()

    # -- values ----------------------------------------------------------------------------
    def settable(self) -> list[str]:
        """The names `set` and `--set` accept for a value: controls' and constants' labels or ids."""
        return sorted({n.block.name for n in self.analysis.nodes.values()
                       if "value" in n.params and not n.kind.device_input})

    def resolve(self, name: str) -> tuple[Node, str]:
        """The node and parameter a name refers to: 'label', 'block id', or 'block id.parameter'."""
        nodes = self.analysis.nodes
        if name in nodes and "value" in nodes[name].params:
            return nodes[name], "value"
        if "." in name:
            block_id, param = name.rsplit(".", 1)
            if block_id in nodes:
                if param in nodes[block_id].params:
                    return nodes[block_id], param
                raise SimulationError(f"block {block_id!r} has no parameter {param!r}; its parameters are: "
                                      f"{', '.join(nodes[block_id].params)}")
        matches = [n for n in nodes.values() if "value" in n.params and
                   (n.block.label == name or n.id.rsplit("/", 1)[-1] == name)]
        if len(matches) == 1:
            return matches[0], "value"
        if len(matches) > 1:
            raise SimulationError(f"{name!r} names {len(matches)} blocks ({', '.join(m.id for m in matches)}); "
                                  "give the full block id instead")
        raise SimulationError(f"nothing called {name!r} can be set; settable values are: "
                              f"{', '.join(self.settable()) or 'none'} (or use BLOCK_ID.PARAMETER)")

    def _check(self, name: str, value: Any) -> tuple[Node, str]:
        """The node and parameter `name` refers to, once `value` is known to suit it."""
        node, param = self.resolve(name)
        spec = node.kind.param(param)
        problem = spec.check(value)
        if problem is None:
            trial = dict(node.params, **{param: value})
            problem = next((p for n, p in node.kind.check_consistency(trial)), None)
        if problem:
            raise SimulationError(f"{name} = {value!r}: {param} {problem}")
        return node, param

    def _assign(self, name: str, value: Any) -> tuple[Node, str]:
        node, param = self._check(name, value)
        node.params[param] = value
        return node, param

    def set(self, name: str, value: Any) -> None:
        """Change a value while running; it takes effect from the next chunk on, without recompiling."""
        node, param = self.resolve(name)
        if node.kind.param(param).structural:
            raise SimulationError(f"{param} of {node.id} changes the model's structure; stop the run to change it")
        self._check(name, value)
        with self._lock:
            # Applied between chunks, so what the solver splits steps at (a Step's time) and what the
            # kernel compares against change together.
            self._pending.append((node, {param: value}))

    def replace_params(self, block_id: str, changes: dict[str, Any]) -> None:
        """Change parameters of one block while running, structural ones included, as long as the
        compiled kernel stays the same (a FIS swapped for one of the same shape); from the next chunk on.

        Raises SimulationError when the change is invalid or would need a recompile.
        """
        from labpanel.engines.sim.compiler import generate, plan

        node = self.analysis.nodes.get(block_id)
        if node is None:
            raise SimulationError(f"the running model has no block {block_id!r}")
        trial = dict(node.params, **changes)
        problems = node.kind.check_params({k: v for k, v in trial.items() if k in {p.name for p in node.kind.params}})
        if problems:
            name, problem = problems[0]
            raise SimulationError(f"{block_id}: {name} {problem}")
        before = node.params
        node.params = trial
        try:
            same = generate(self.analysis, plan(self.analysis)) == self.model.source
        finally:
            node.params = before
        if not same:
            raise SimulationError(f"the change to {block_id} alters the model's structure; stop the run and run again "
                                  "to recompile it")
        with self._lock:
            self._pending.append((node, dict(changes)))

    def _apply_pending(self) -> None:
        with self._lock:
            pending, self._pending = self._pending, []
        for node, changes in pending:
            node.params.update(changes)
            self.model.pack_node(node)

    def abort(self) -> None:
        self._abort.set()

    @property
    def aborted(self) -> bool:
        return self._abort.is_set()

    # -- running ----------------------------------------------------------------------------------
    def check_memory(self) -> None:
        """Refuse, before it starts, a run whose samples would not fit the memory budget."""
        prm = self.params
        if math.isinf(prm.final_time):
            return
        n_signals = len(self.model.records) + 1
        steps = (prm.final_time - prm.initial_time) / prm.step_size
        samples = steps / prm.every + 1
        need = samples * n_signals * 8
        if need > self.memory_budget:
            fit = math.ceil(steps * n_signals * 8 / self.memory_budget)
            raise SimulationError(f"this run would collect {need / 2**20:.0f} MiB of samples, more than the "
                                  f"{self.memory_budget / 2**20:.0f} MiB budget; set decimation to {fit} or more "
                                  "(record every n-th step), shorten the final time, or enlarge the step")

    def run(self) -> Result:
        """Run to the final time and collect the chunks into one Result."""
        if math.isinf(self.params.final_time):
            raise SimulationError("the final time is Inf (run until stopped); give a final time to collect a "
                                  "result, or consume Simulation.chunks() and abort")
        return self.collect(self.chunks())

    def collect(self, chunks: Iterator[Chunk]) -> Result:
        """One Result from chunks (this run's, or a hardware loop's around them). A KeyboardInterrupt
        ends the run there; a divergence re-raises with what ran before it as `exc.result`."""
        ts: list[np.ndarray] = []
        vs: list[np.ndarray] = []
        try:
            for chunk in chunks:
                ts.append(chunk.t)
                vs.append(chunk.values)
        except KeyboardInterrupt:
            self.abort()
        except Diverged as exc:
            exc.result = self.result_from(ts, vs)
            raise
        return self.result_from(ts, vs)

    def result_from(self, ts: list[np.ndarray], vs: list[np.ndarray]) -> Result:
        """A Result from collected chunk times and values."""
        names = self.model.record_names
        t = np.concatenate(ts) if ts else np.zeros(0)
        values = np.concatenate(vs) if vs else np.zeros((0, len(names)))
        return Result(t, {n: values[:, k].copy() for k, n in enumerate(names)}, self.params,
                      dict(self.model.units), self.chart_configs(), self.aborted, self.vi, list(self.warnings))

    def chart_configs(self) -> list[dict[str, Any]]:
        """Each top-level chart's configuration (label, traces, history, axis ranges...)."""
        out = []
        for node in self.analysis.nodes.values():
            if node.kind.panel_kind == "chart" and "/" not in node.id:
                out.append({"label": node.block.name, **node.params})
        return out

    def chunks(self) -> Iterator[Chunk]:
        """Run, yielding the recorded signals chunk by chunk; raises Diverged after the last good chunk."""
        self.check_memory()
        if self.params.fixed_step:
            yield from self._fixed_chunks()
        else:
            from labpanel.engines.sim.variable_step import variable_chunks

            yield from variable_chunks(self)

    def _fixed_chunks(self) -> Iterator[Chunk]:
        prm, model = self.params, self.model
        order, h, t0, every = FIXED_STEP[prm.solver], prm.step_size, prm.initial_time, prm.every
        n_total = -1 if math.isinf(prm.final_time) else int(math.floor((prm.final_time - t0) / h + 1e-9))
        x, z, p = model.x0.copy(), model.z0.copy(), model.p
        n_records = len(model.records)
        run_fixed = getattr(model.kernel, f"run_fixed_{order}")
        steps = 1000
        k = 0
        wall0 = time.perf_counter()
        while not self._abort.is_set():
            self._apply_pending()
            k_end = k + steps if n_total < 0 else min(k + steps, n_total + 1)
            if prm.synchronize_to_timing_source:
                # 10 ms of simulated time a chunk, so paced charts can redraw at 60 frames/s and more
                k_end = min(k_end, k + max(1, int(0.01 * prm.speed_factor / h)))
            n_rows = (k_end - 1) // every - (k - 1) // every
            out_t = np.empty(n_rows)
            out_y = np.empty((n_rows, n_records))
            bps = model.breakpoints(t0 + (k - 1) * h, t0 + k_end * h)
            started = time.perf_counter()
            k_next, n_rec, status = run_fixed(t0, h, k, k_end, n_total, x, z, p, bps, every, out_t, out_y,
                                              prm.nan_inf_check)
            elapsed = time.perf_counter() - started
            if n_rec:
                yield Chunk(out_t[:n_rec], out_y[:n_rec], model.record_names)
            if status:
                raise self._diverged(status, t0 + k_next * h, x)
            k = k_next
            if n_total >= 0 and k > n_total:
                return
            steps = int(min(max(steps * CHUNK_SECONDS / max(elapsed, 1e-6), 100), 5_000_000))
            if prm.synchronize_to_timing_source:
                self._pace(wall0, (k * h) / prm.speed_factor)

    def _pace(self, wall0: float, due: float) -> None:
        """Wait until the wall clock catches up with simulated time (synchronize to timing source)."""
        while not self._abort.is_set():
            ahead = due - (time.perf_counter() - wall0)
            if ahead <= 0:
                return
            time.sleep(min(ahead, 0.02))

    def _diverged(self, status: int, t: float, x: np.ndarray) -> Diverged:
        names = self.model.state_names
        states = {n: float(v) for n, v in zip(names, x)}
        bad = [n for n, v in states.items() if not math.isfinite(v) or abs(v) > STATE_LIMIT]
        what = "a signal or state became NaN or Inf" if status == 1 else f"a state grew beyond {STATE_LIMIT:g}"
        shown = ", ".join(f"{n} = {states[n]:.4g}" for n in (bad + [n for n in names if n not in bad])[:4])
        return Diverged(f"the simulation diverged at t = {t:.6g} s: {what} ({shown}); {self.stability_hint()}",
                        t, states)

    def _step_warnings(self) -> list[str]:
        """A fixed step beyond what the method keeps stable on this model, linearised at its start.

        A too-large Euler step on the manual's motor oscillates and grows for a while before any
        value reaches the divergence limit, so a short run would end 'successfully' with nonsense.
        """
        prm = self.params
        if not prm.fixed_step:
            return []
        tau = fastest_time_constant(self.model)
        if tau is None:
            return []
        bound = _STABILITY_REACH[FIXED_STEP[prm.solver]] * tau
        if prm.step_size <= bound:
            return []
        return [f"the step size {prm.step_size:g} s is above the stable step of {prm.solver} for this model "
                f"(about {bound:.3g} s, from its fastest time constant {tau * 1e3:.3g} ms): the result may "
                f"oscillate or grow; choose a step of {bound / 2:.2g} s or less"]

    def stability_hint(self) -> str:
        """What step would be stable, from the fastest time constant of the model at its start."""
        prm = self.params
        tau = fastest_time_constant(self.model)
        if tau is None:
            return "check the model's signs and gains, or choose a smaller step"
        text = f"the model's fastest time constant is {tau * 1e3:.3g} ms"
        if prm.fixed_step:
            bound = _STABILITY_REACH[FIXED_STEP[prm.solver]] * tau
            return (f"{text}, so {prm.solver} is stable only for steps below about {bound:.3g} s (the step is "
                    f"{prm.step_size:g} s): choose a smaller step such as {tau / 10:.2g} s, or a variable-step solver")
        if prm.solver in ("BDF", "Rosenbrock"):  # already a stiff solver: suggest what else can help
            return f"{text}; tighten the tolerances or lower the maximum step size"
        return f"{text}; tighten the tolerances or choose BDF or Rosenbrock for a stiff model"


def fastest_time_constant(model: CompiledModel) -> float | None:
    """1/max|λ| of the model's rate function linearised at its initial state (None without states).

    It runs the kernel's Python source (`py_func`), so asking costs no machine-code compile.
    """
    n = model.x0.size
    if n == 0:
        return None
    rates = getattr(model.kernel.derivatives, "py_func", model.kernel.derivatives)
    s = np.zeros(max(1, model.layout.n_signals))
    x0 = model.x0.copy()
    f0 = np.empty(n)
    jac = np.empty((n, n))
    try:
        with np.errstate(all="ignore"):
            rates(0.0, 0.0, x0, model.z0.copy(), model.p, s, f0)
            for j in range(n):
                xj = x0.copy()
                dxj = 1e-6 * max(1.0, abs(xj[j]))
                xj[j] += dxj
                fj = np.empty(n)
                rates(0.0, 0.0, xj, model.z0.copy(), model.p, s, fj)
                jac[:, j] = (fj - f0) / dxj
    except ArithmeticError:  # a division by zero at the start: the run itself will say so
        return None
    if not np.all(np.isfinite(jac)):
        return None
    rate = float(np.max(np.abs(np.linalg.eigvals(jac))))
    return None if rate == 0 else 1.0 / rate


def _with_overrides(params: SimulationParams, overrides: dict[str, Any]) -> SimulationParams:
    known = {f.name for f in fields(SimulationParams)}
    unknown = set(overrides) - known
    if unknown:
        raise SimulationError(f"unknown simulation setting(s) {', '.join(sorted(unknown))}; "
                              f"known ones are: {', '.join(sorted(known))}")
    if "solver" in overrides:
        name = overrides["solver"]
        solver = canonical_solver(name)
        if solver is None:
            raise SimulationError(f"unknown solver {name!r}; choose one of: {', '.join(SOLVERS)}")
        overrides = dict(overrides, solver=solver)
    params = params.with_changes(**overrides)
    problems = params.problems()
    if problems:
        raise SimulationError("; ".join(f"{name.replace('_', ' ')} {what}" for name, what in problems))
    return params
