"""Run a VI: the one run path of the CLI, the app's run and tuning workers and scripts.

    sim = Simulation(vi, final_time=0.1, values={"Vapp": 2.0})   # validates, compiles, finds devices
    for chunk in sim.chunks():      # the GUI worker streams these into charts
        ...
    result = simulate(vi)           # the command line, scripts and the tests collect them

Everything that decides whether and how a VI runs is here, so every caller runs it the same way:
the Error List (the diagram's errors and the Simulation Loop's settings: `InvalidModel`), the
kernel, and the devices of DAQ and FieldPoint blocks (engines.sim.devices: opened, read before and
written after every chunk inside `chunks()`; a VI whose device is not there is refused with
`DeviceUnavailable`, never run on zeros). Abort (`sim.abort()`) and live value changes
(`sim.set(name, value)`) are honoured between chunks; chunks are sized to take about 25 ms each,
so both act within that.
"""
from __future__ import annotations

import math
import os
import threading
import time
from dataclasses import fields
from pathlib import Path
from typing import Any, Callable, Iterator, Mapping

import numpy as np

from labpanel.engines.diagram import VI, DiagramError, Node, analyse, load
from labpanel.engines.sim.compiler import CompiledModel, KernelUpgrade, compile_model, default_kernel
from labpanel.engines.sim.devices import DeviceProvider, DeviceSession, device_nodes, providers_for
from labpanel.engines.sim.model_cache import prepare
from labpanel.engines.sim.params import (CHUNK_SECONDS, FIXED_STEP, SOLVERS, STATE_LIMIT, SimulationParams,
                                         canonical_solver)
from labpanel.engines.sim.results import (Chunk, DeviceUnavailable, Diverged, InvalidModel, Result,
                                          SimulationError)
from labpanel.engines.sim.tape import TapeUnsupported
from labpanel.engines.sim.variable_step import variable_chunks

__all__ = ["CHUNK_SECONDS", "STATE_LIMIT", "Chunk", "DeviceUnavailable", "Diverged", "InvalidModel", "Result",
           "Simulation", "SimulationError", "loop_errors", "run_errors", "simulate"]

CHUNK_BYTES = 8 << 20  # at most this much recorded data in one chunk
DEFAULT_MEMORY_BUDGET = int(os.environ.get("LABPANEL_MEMORY_BUDGET", 1 << 30))
LOOP = "Simulation Loop"  # the Error List's name for the loop's settings
# How far along the negative real axis each fixed-step method stays stable (|h*lambda| below this).
_STABILITY_REACH = {1: 2.0, 2: 2.0, 3: 2.51, 4: 2.785}


def simulate(vi_or_path: VI | str | os.PathLike[str], *, values: dict[str, float] | None = None,
             memory_budget: int | None = None, kernel: str | None = None,
             devices: Mapping[str, DeviceProvider] | None = None, on_warning: Callable[[str], None] | None = None,
             **overrides: Any) -> Result:
    """Run a VI to its final time and collect every chunk: `Simulation(...).run()`, the same run as
    `labpanel run` and the app's Run arrow, device blocks included. See `Simulation` for the arguments."""
    sim = Simulation(vi_or_path, values=values, memory_budget=memory_budget, kernel=kernel, devices=devices,
                     on_warning=on_warning, **overrides)
    return sim.run()


def loop_errors(params: SimulationParams) -> list[DiagramError]:
    """The Simulation Loop's invalid settings as Error List entries (the GUI shows them with the diagram's)."""
    return [DiagramError(LOOP, None, f"{name.replace('_', ' ')} {message}",
                         "right-click the Simulation Loop border and choose Configure Simulation Parameters",
                         "simulation parameter") for name, message in params.problems()]


def run_errors(vi: VI) -> list[DiagramError]:
    """Everything that keeps a VI from running as it is: the diagram's Error List and the loop's
    settings. Empty exactly when `Simulation(vi)` gets past validation (the broken Run arrow)."""
    return analyse(vi).errors + loop_errors(vi.simulation)


class Simulation:
    """One VI ready to run: validated, compiled, its devices found. The entry point of every run.

    vi_or_path  a VI (run as it is now: its values, structure and loop settings) or a .lpvi path
    values      control or constant values by label, id or BLOCK_ID.PARAMETER, applied before the run
    overrides   Simulation Loop fields (final_time=..., step_size=..., solver="rk4", ...)
    kernel      "auto", "compiled" or "interpreted" (engines.sim.compiler.compile_model; None:
                $LABPANEL_KERNEL, else auto)
    devices     family -> device provider for DAQ / FieldPoint blocks (engines.sim.devices); None
                takes the installed ones (the simulated or real myDAQ and FieldPoint)
    on_warning  called on the run's thread with each device warning as it happens (an overrange, a
                stale link); every warning also lands in `warnings` and the Result

    Raises, before anything runs: InvalidModel (the Error List, `.errors`), DeviceUnavailable (a
    device block without its device), SimulationError (a bad override or value). Then `run()`
    collects a Result, `chunks()` streams chunks (devices opened at the first and closed after the
    last), `set()` changes a value between chunks, `abort()` stops at the next chunk.
    """

    def __init__(self, vi_or_path: VI | str | os.PathLike[str], *, values: dict[str, float] | None = None,
                 memory_budget: int | None = None, kernel: str | None = None,
                 devices: Mapping[str, DeviceProvider] | None = None,
                 on_warning: Callable[[str], None] | None = None, **overrides: Any):
        vi = vi_or_path if isinstance(vi_or_path, VI) else load(Path(vi_or_path))
        self.vi = vi
        self.params = _with_overrides(vi.simulation, overrides)
        self.memory_budget = DEFAULT_MEMORY_BUDGET if memory_budget is None else memory_budget
        try:
            analysis, model = prepare(vi, kernel)  # the structure's analysis and kernel, cached
        except (TapeUnsupported, ValueError) as exc:  # a model beyond the tape, an unknown kernel name
            raise SimulationError(str(exc)) from None
        errors = analysis.errors + loop_errors(self.params)
        if errors or model is None:
            raise InvalidModel(errors)
        self.analysis = analysis
        self.model: CompiledModel = model
        values = dict(values or {})
        if any(node.kind.param(param).structural for node, param in (self._check(n, v) for n, v in values.items())):
            # A value that changes the structure (rare: --set of a structural parameter) is compiled in.
            self.analysis = analysis = analyse(vi)
            for name, value in values.items():
                self._assign(name, value)
            try:
                self.model = compile_model(analysis, kernel)
            except (TapeUnsupported, ValueError) as exc:
                raise SimulationError(str(exc)) from None
        else:
            for name, value in values.items():
                self.model.reset_node(self._assign(name, value)[0])
        #: numba compiling this model's own kernel while its tape runs (a large model under "auto"):
        #: started after the first chunk, switched to between chunks when ready; None otherwise.
        self.kernel_upgrade: KernelUpgrade | None = None
        self._upgrade_wanted = (self.model.interpreted and self.params.fixed_step
                                and (kernel or default_kernel()) == "auto"
                                and os.environ.get("LABPANEL_BACKGROUND_COMPILE", "1") != "0")
        #: The device blocks by family, and the provider that opens each family's devices for a run.
        self.device_nodes = device_nodes(analysis)
        self._providers = providers_for(self.device_nodes, self.device_nodes, devices)
        self.on_warning = on_warning
        #: Things a student should know before trusting the result (an unstable step, a clipped
        #: output); the run goes on.
        self.warnings: list[str] = self._step_warnings()
        self._abort = threading.Event()
        self.flag_names: list[str] = []  # the device sessions' flag columns of the last run (see chunks)
        self._pending: list[tuple[Node, dict[str, Any]]] = []
        self._lock = threading.Lock()

    @property
    def needs_devices(self) -> bool:
        """Whether a run trades values with devices (the VI holds DAQ or FieldPoint blocks)."""
        return bool(self.device_nodes)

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
        from labpanel.engines.sim.compiler import generate
        from labpanel.engines.sim.lowering import lower, plan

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
            same = generate(lower(self.analysis, plan(self.analysis))) == self.model.source
        finally:
            node.params = before
        if not same:
            raise SimulationError(f"the change to {block_id} alters the model's structure; stop the run and run again "
                                  "to recompile it")
        with self._lock:
            self._pending.append((node, dict(changes)))

    def apply_pending(self) -> None:
        """Apply the value changes asked for since the last chunk (solvers call it between chunks)."""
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
        names = list(self.model.record_names) + self.flag_names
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
        """Run, yielding the recorded signals chunk by chunk; raises Diverged after the last good chunk.

        The device blocks' devices are opened before the first step (DeviceUnavailable if one
        refuses), their inputs read before and outputs written after every chunk, and closed at the end.
        """
        self.check_memory()
        sessions = self._open_devices()
        # A session may flag its inputs per chunk (a FieldPoint link down: 'NAME stale'), as columns after the model's.
        flagged = [s for s in sessions if getattr(s, "flag_names", None)]
        self.flag_names = [name for s in flagged for name in s.flag_names]
        names = list(self.model.record_names) + self.flag_names
        try:
            for session in sessions:
                session.read_inputs()
            for chunk in self._fixed_chunks() if self.params.fixed_step else variable_chunks(self):
                for session in sessions:
                    session.write_outputs(chunk)
                if flagged:  # the flags of the reads this chunk was computed with (they came just before it)
                    flags = np.array([f for s in flagged for f in s.flags()], dtype=np.float64)
                    chunk = Chunk(chunk.t, np.hstack([chunk.values, np.tile(flags, (len(chunk.t), 1))]), names)
                yield chunk
                for session in sessions:
                    session.read_inputs()
        finally:
            for session in sessions:
                session.close()

    def _open_devices(self) -> list[DeviceSession]:
        sessions: list[DeviceSession] = []
        try:
            for family, provider in self._providers.items():
                session = provider(self, self.device_nodes[family], self._device_warning)
                sessions.append(session)
                session.open()
        except BaseException:
            for session in sessions:
                session.close()
            raise
        return sessions

    def _device_warning(self, message: str) -> None:
        if message not in self.warnings:
            self.warnings.append(message)
        if self.on_warning is not None:
            self.on_warning(message)

    def _fixed_chunks(self) -> Iterator[Chunk]:
        prm, model = self.params, self.model
        order, h, t0, every = FIXED_STEP[prm.solver], prm.step_size, prm.initial_time, prm.every
        n_total = -1 if math.isinf(prm.final_time) else int(math.floor((prm.final_time - t0) / h + 1e-9))
        x, z, p = model.x0.copy(), model.z0.copy(), model.p
        n_records = len(model.records)
        run_fixed = getattr(model.kernel, f"run_fixed_{order}")
        steps = 1000
        # A chunk's rows stay within CHUNK_BYTES, so an endless run streams in constant memory.
        max_steps = max(100, CHUNK_BYTES // (8 * (n_records + 1)) * every)
        k = 0
        wall0 = time.perf_counter()
        while not self._abort.is_set():
            self.apply_pending()
            upgrade = self.kernel_upgrade
            if upgrade is not None and upgrade.ready:
                self.kernel_upgrade = None
                if upgrade.module is not None:  # the compiled loop carries on from the same state
                    model.kernel = upgrade.module
                    run_fixed = getattr(model.kernel, f"run_fixed_{order}")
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
            if self._upgrade_wanted:
                # Only now: numba compiles under one lock, and the tape's loop had to be loaded first.
                self._upgrade_wanted = False
                self.kernel_upgrade = KernelUpgrade(model, order)
            if n_rec:
                yield Chunk(out_t[:n_rec], out_y[:n_rec], model.record_names)
            if status:
                raise self.diverged(status, t0 + k_next * h, x)
            k = k_next
            if n_total >= 0 and k > n_total:
                return
            steps = int(min(max(steps * CHUNK_SECONDS / max(elapsed, 1e-6), 100), 5_000_000, max_steps))
            if prm.synchronize_to_timing_source:
                self.pace(wall0, (k * h) / prm.speed_factor)

    def pace(self, wall0: float, due: float) -> None:
        """Wait until the wall clock catches up with simulated time (synchronize to timing source)."""
        while not self._abort.is_set():
            ahead = due - (time.perf_counter() - wall0)
            if ahead <= 0:
                return
            time.sleep(min(ahead, 0.02))

    def diverged(self, status: int, t: float, x: np.ndarray) -> Diverged:
        """The Diverged error of a kernel status (1 NaN/Inf, 2 a state beyond STATE_LIMIT) at t."""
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


_time_constants: dict[tuple, float | None] = {}  # by structure and values: a re-run asks again


def fastest_time_constant(model: CompiledModel) -> float | None:
    """1/max|λ| of the model's rate function linearised at its initial state (None without states).

    It runs the kernel's Python source (`py_func`), so asking costs no machine-code compile.
    """
    n = model.x0.size
    if n == 0:
        return None
    key = (model.key, model.p.tobytes(), model.x0.tobytes(), model.z0.tobytes())
    if key not in _time_constants:
        if len(_time_constants) > 256:
            _time_constants.clear()
        _time_constants[key] = _linearised_time_constant(model)
    return _time_constants[key]


def _linearised_time_constant(model: CompiledModel) -> float | None:
    n = model.x0.size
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
    # A bad override is the caller's mistake, said as such; the VI's own bad settings are its Error List.
    problems = [(name, what) for name, what in params.problems() if name in overrides]
    if problems:
        raise SimulationError("; ".join(f"{name.replace('_', ' ')} {what}" for name, what in problems))
    return params
