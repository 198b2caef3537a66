"""Compile an analysed VI into one numba kernel for the whole model.

The generated module holds `outputs` (every signal, in feedthrough order), `derivatives` (every
continuous state's rate), `update` (once per step: memories such as the Derivative block's last
input), used by the variable-step solvers, and `run_fixed_1` .. `run_fixed_4`, the fixed-step
Runge-Kutta loops with the model's code pasted into them (numba compiles only the one a run
uses). Parameter values live in the array `p`: a change of a value never
recompiles. The source depends only on the model's structure; its hash names the module, which is
written to the kernel cache folder so numba's on-disk cache serves any later process.
"""
from __future__ import annotations

import os
import re
import threading
import time
from dataclasses import dataclass, field
from types import ModuleType
from typing import Any

import numpy as np

from labpanel.engines.blocks import Emit
from labpanel.engines.diagram.validate import Analysis, Node
from labpanel.engines.sim.interpreter import TapeKernel
from labpanel.engines.sim.kernel_cache import CODEGEN_VERSION, helper_imports, kernel_key, load_kernel
from labpanel.engines.sim import tape as tape_translator
from labpanel.engines.sim.tape import TapeUnsupported

KERNELS = ("auto", "compiled", "interpreted")
# Lines of block code above which "auto" interprets: about twice the fuzzy-PID motor (46 lines),
# where numba's first compile would pass 4 s.
INTERPRET_ABOVE = 80


@dataclass
class Layout:
    """Where each node's outputs, states, memory and packed values sit in the kernel's arrays."""

    out_slots: dict[str, list[list[int]]] = field(default_factory=dict)
    in_slots: dict[str, list[list[int]]] = field(default_factory=dict)
    p_offset: dict[str, int] = field(default_factory=dict)
    x_offset: dict[str, int] = field(default_factory=dict)
    z_offset: dict[str, int] = field(default_factory=dict)
    n_signals: int = 0
    n_states: int = 0
    n_memory: int = 0
    n_params: int = 0


@dataclass
class CompiledModel:
    """A model ready to run: its kernel module and the arrays the kernel works on."""

    analysis: Analysis
    layout: Layout
    source: str
    key: str
    kernel: Any  # the generated module, or an interpreter.TapeKernel with the same functions
    p: np.ndarray
    x0: np.ndarray
    z0: np.ndarray
    records: list[tuple[str, int]]  # (signal name, slot) of every charted trace and indicator
    state_names: list[str]
    units: dict[str, str]

    @property
    def interpreted(self) -> bool:
        return not isinstance(self.kernel, ModuleType)

    @property
    def record_slots(self) -> np.ndarray:
        return np.array([slot for _, slot in self.records], dtype=np.int64)

    @property
    def record_names(self) -> list[str]:
        return [name for name, _ in self.records]

    def pack_node(self, node: Node) -> None:
        """Copy a node's current parameter values into `p` (after a live change of a value)."""
        values = node.kind.pack(node.params, node.in_widths)
        start = self.layout.p_offset[node.id]
        self.p[start:start + len(values)] = values

    def reset_node(self, node: Node) -> None:
        """Pack a node's values and its initial states and memory (before a run starts)."""
        self.pack_node(node)
        xs = node.kind.initial_states(node.params, node.in_widths)
        start = self.layout.x_offset[node.id]
        self.x0[start:start + len(xs)] = xs
        zs = node.kind.initial_memory(node.params, node.in_widths)
        start = self.layout.z_offset[node.id]
        self.z0[start:start + len(zs)] = zs

    def breakpoints(self, t0: float, t1: float) -> np.ndarray:
        times: set[float] = set()
        for node in self.analysis.nodes.values():
            times.update(node.kind.breakpoints(node.params, t0, t1))
        return np.array(sorted(times), dtype=np.float64)


def plan(analysis: Analysis) -> Layout:
    layout = Layout()
    nodes = analysis.nodes
    for node_id in analysis.order:
        node = nodes[node_id]
        slots = []
        for width in node.out_widths or []:
            slots.append(list(range(layout.n_signals, layout.n_signals + width)))
            layout.n_signals += width
        layout.out_slots[node_id] = slots
    for node_id in analysis.order:
        node = nodes[node_id]
        layout.in_slots[node_id] = [layout.out_slots[src][port] for src, port in node.sources]  # type: ignore[misc]
        layout.p_offset[node_id] = layout.n_params
        layout.n_params += len(node.kind.pack(node.params, node.in_widths))
        layout.x_offset[node_id] = layout.n_states
        layout.n_states += node.kind.n_states(node.params, node.in_widths)
        layout.z_offset[node_id] = layout.n_memory
        layout.n_memory += node.kind.n_memory(node.params, node.in_widths)
    return layout


@dataclass
class BlockCode:
    """The lines every block emitted, in feedthrough order, and the helpers they call."""

    outputs: list[str]
    derivatives: list[str]
    update: list[str]
    helpers: set[str]

    @property
    def n_lines(self) -> int:
        """Lines of code, without the '# Block 'id'' headers."""
        return sum(not line.lstrip().startswith("#") for part in (self.outputs, self.derivatives, self.update)
                   for line in part)


def block_code(analysis: Analysis, layout: Layout) -> BlockCode:
    nodes = analysis.nodes
    code = BlockCode([], [], [], set())
    for node_id in analysis.order:
        node = nodes[node_id]
        code.helpers.update(node.kind.kernel_helpers)
        for target, method in ((code.outputs, node.kind.emit_outputs), (code.derivatives, node.kind.emit_derivatives),
                               (code.update, node.kind.emit_update)):
            e = Emit(layout.in_slots[node_id], layout.out_slots[node_id], layout.p_offset[node_id],
                     layout.x_offset[node_id], layout.z_offset[node_id])
            method(e, node.params)
            if e.lines:
                target.append(f"# {node.kind.name} {node_id!r}")  # repr: never file text as code
                target.extend(e.lines)
    return code


def generate(analysis: Analysis, layout: Layout, code: BlockCode | None = None) -> str:
    """The kernel module's source for this model's structure."""
    nodes = analysis.nodes
    code = code or block_code(analysis, layout)
    outputs, derivs, update = code.outputs, code.derivatives, code.update
    imports = helper_imports(code.helpers)
    parts = [f"# LabPanel kernel (codegen {CODEGEN_VERSION}); generated from a model's structure, do not edit.\n"
             "import math\n\nimport numpy as np\nfrom numba import njit\n\n" + imports,
             _function("outputs(t, tm, x, z, p, s)", outputs),
             _function("rates(t, tm, x, z, p, s, dx)", derivs),
             _function("derivatives(t, tm, x, z, p, s, dx)", outputs + derivs),
             _function("update(t, h, x, z, p, s)", update)]
    record_slots = [slot for node_id in analysis.order for _, slot in _records_of(nodes[node_id], layout)]
    parts += [_run_fixed(order, outputs, derivs, update, record_slots) for order in (1, 2, 3, 4)]
    return "\n\n".join(parts) + "\n"


def _function(signature: str, lines: list[str]) -> str:
    return f"@njit(cache=True, error_model=\"numpy\")\ndef {signature}:\n" + _indent(lines or ["pass"], 1)


def _indent(lines: list[str], level: int) -> str:
    pad = "    " * level
    return "\n".join(pad + line for line in lines)


def _stage(outputs: list[str], derivs: list[str], t_expr: str, x_name: str, dx_name: str,
           compute_outputs: bool = True) -> list[str]:
    """Lines evaluating the rates at (t_expr, x_name) into dx_name, with the block code pasted in.

    The block code names `t`, `x[` and `dx[`; a stage rebinds them by name, so the whole model
    sits in one function: no calls, nothing for numba to reference-count per step.
    """
    sub = lambda line: re.sub(r"\bdx\[", f"{dx_name}[", re.sub(r"\bx\[", f"{x_name}[", line))  # noqa: E731
    lines = [f"t = {t_expr}"]
    if compute_outputs:
        lines += [sub(line) for line in outputs]
    lines += [sub(line) for line in derivs]
    return lines


def _advance(order: int, outputs: list[str], derivs: list[str]) -> list[str]:
    """Lines taking one (sub)step of length hh from (ta, x) by Runge-Kutta of this order."""
    lines = ["if fresh:"]
    lines += ["    " + l for l in _stage([], derivs, "ta", "x", "ka", compute_outputs=False)]
    lines += ["else:"]
    lines += ["    " + l for l in _stage(outputs, derivs, "ta", "x", "ka")]
    loop = lambda expr, target="xt": [f"for i in range(nx):", f"    {target}[i] = {expr}"]  # noqa: E731
    if order == 1:
        lines += loop("x[i] + hh * ka[i]", "x")
    elif order == 2:
        lines += loop("x[i] + hh * ka[i]")
        lines += _stage(outputs, derivs, "ta + hh", "xt", "kb")
        lines += loop("x[i] + 0.5 * hh * (ka[i] + kb[i])", "x")
    elif order == 3:
        lines += loop("x[i] + 0.5 * hh * ka[i]")
        lines += _stage(outputs, derivs, "ta + 0.5 * hh", "xt", "kb")
        lines += loop("x[i] - hh * ka[i] + 2.0 * hh * kb[i]")
        lines += _stage(outputs, derivs, "ta + hh", "xt", "kc")
        lines += loop("x[i] + hh * (ka[i] + 4.0 * kb[i] + kc[i]) / 6.0", "x")
    else:
        lines += loop("x[i] + 0.5 * hh * ka[i]")
        lines += _stage(outputs, derivs, "ta + 0.5 * hh", "xt", "kb")
        lines += loop("x[i] + 0.5 * hh * kb[i]")
        lines += _stage(outputs, derivs, "ta + 0.5 * hh", "xt", "kc")
        lines += loop("x[i] + hh * kc[i]")
        lines += _stage(outputs, derivs, "ta + hh", "xt", "kd")
        lines += loop("x[i] + hh * (ka[i] + 2.0 * kb[i] + 2.0 * kc[i] + kd[i]) / 6.0", "x")
    return lines


_SLOT = re.compile(r"\bs\[(\d+)\]")


def _localise(lines: list[str]) -> list[str]:
    """Signals as local variables (s_12) instead of array slots (s[12]) inside the loop: numba
    compiles that faster and LLVM keeps them in registers."""
    return [_SLOT.sub(r"s_\1", line) for line in lines]


def _record_lines(record_slots: list[int]) -> str:
    lines = ["out_t[n_rec] = tk"]
    for j, slot in enumerate(record_slots):
        lines.append(f"out_y[n_rec, {j}] = s_{slot}")
    if record_slots:
        finite = " and ".join(f"math.isfinite(s_{slot})" for slot in record_slots)
        lines += [f"if check and not ({finite}):", "    return k, n_rec + 1, 1"]
    return _indent(lines, 3)


def _run_fixed(order: int, outputs: list[str], derivs: list[str], update: list[str], record_slots: list[int]) -> str:
    """The fixed-step loop of one Runge-Kutta order, the model's code pasted in."""
    outputs, derivs, update = _localise(outputs), _localise(derivs), _localise(update)
    step_outputs = ["t = tk"] + outputs
    body = _indent(step_outputs, 2)
    upd = _indent(["t = tk"] + update, 2) if update else ""
    adv = _indent(_advance(order, outputs, derivs), 3)
    fresh = "False" if update else "True"
    n_signals = max([int(m) + 1 for line in outputs for m in re.findall(r"\bs_(\d+)", line)] or [0])
    # Every signal defined before the loop: a block that reads a signal computed after it (it has
    # no direct feedthrough) sees 0.0 on the very first step, as the zeroed array used to give.
    define = _indent([f"s_{k} = 0.0" for k in range(n_signals)], 1)
    return _RUN_FIXED_TEMPLATE.format(order=order, outputs=body, update=upd, advance=adv, fresh=fresh,
                                      record=_record_lines(record_slots), define=define)


# numba's "numpy" error model: x/0 gives Inf or NaN, as LabVIEW does, and the NaN/Inf check
# reports it, instead of an exception from inside the kernel.
# Steps k0 .. k1_end-1 from t0 + k*h, recording every `every`-th step. Returns (next k, samples
# recorded, status): status 1 NaN/Inf, 2 a state beyond 1e12. A step that a breakpoint (a Step's
# edge) falls inside is split there; `tm`, the time the (sub)step started, is what jumping
# signals read, so they are constant inside every (sub)step. `fresh` says the signals were just
# computed at the step's start, so the first stage need not compute them again.
_RUN_FIXED_TEMPLATE = """@njit(cache=True, error_model="numpy")
def run_fixed_{order}(t0, h, k0, k1_end, n_total, x, z, p, bps, every, out_t, out_y, check):
    nx = x.shape[0]
    ka = np.empty(nx)
    kb = np.empty(nx)
    kc = np.empty(nx)
    kd = np.empty(nx)
    xt = np.empty(nx)
    nb = bps.shape[0]
    eps = 1e-9 * h
{define}
    jb = 0
    n_rec = 0
    countdown = k0 % every
    if countdown:
        countdown = every - countdown
    for k in range(k0, k1_end):
        tk = t0 + k * h
        tm = tk
        while jb < nb and bps[jb] <= tk + eps:
            if bps[jb] > tm:
                tm = bps[jb]
            jb += 1
{outputs}
        if countdown == 0:
            countdown = every
{record}
            n_rec += 1
        countdown -= 1
        if k == n_total:
            return k + 1, n_rec, 0
{update}
        fresh = {fresh}
        t_end = t0 + (k + 1) * h
        ta = tk
        while True:
            split = jb < nb and bps[jb] < t_end - eps
            tb = bps[jb] if split else t_end
            hh = tb - ta
{advance}
            if not split:
                break
            jb += 1
            ta = tb
            tm = tb
            fresh = False
        if check:
            for i in range(nx):
                if not math.isfinite(x[i]):
                    return k + 1, n_rec, 1
                if abs(x[i]) > 1e12:
                    return k + 1, n_rec, 2
    return k1_end, n_rec, 0
"""


class KernelUpgrade:
    """numba's compile of a model's own kernel on a background thread while its tape runs.

    A run that started interpreted (a large diagram under "auto") checks `module` between chunks
    and carries on with the compiled loop once it is there: both kernels compute every step with
    the same operations in the same order, so the result is the same bit for bit.
    """

    def __init__(self, model: CompiledModel, order: int):
        self.module: ModuleType | None = None
        self.error: str = ""
        self.seconds = 0.0
        self._model, self._order = model, order
        self._done = threading.Event()
        self._thread = threading.Thread(target=self._compile, name="labpanel-kernel-compile", daemon=True)
        self._thread.start()

    def _compile(self) -> None:
        started = time.perf_counter()
        try:
            _, module = load_kernel(self._model.source)
            m = self._model
            # A call that takes no step compiles run_fixed for the argument types of every real call.
            getattr(module, f"run_fixed_{self._order}")(0.0, 1.0, 0, 0, 0, m.x0.copy(), m.z0.copy(), m.p.copy(),
                                                         np.zeros(0), 1, np.empty(0), np.empty((0, len(m.records))),
                                                         True)
            self.module = module
        except Exception as exc:  # noqa: BLE001 - the tape goes on; the reason is kept for whoever asks
            self.error = f"{type(exc).__name__}: {exc}"
        finally:
            self.seconds = time.perf_counter() - started
            self._done.set()

    @property
    def ready(self) -> bool:
        return self._done.is_set()

    def wait(self, timeout: float | None = None) -> bool:
        return self._done.wait(timeout)


def default_kernel() -> str:
    """$LABPANEL_KERNEL if set (auto, compiled or interpreted), else "auto"."""
    return os.environ.get("LABPANEL_KERNEL", "").strip().lower() or "auto"


def compile_model(analysis: Analysis, kernel: str | None = None) -> CompiledModel:
    """Lay out, generate and load the kernel of a valid analysed model.

    `kernel` is "compiled" (numba compiles this model's own kernel: fastest per step, about 35 ms
    of compile time per block the first time a structure runs), "interpreted" (the model's tape on
    the interpreter compiled once per install: no wait, a few times slower per step) or "auto":
    compiled up to INTERPRET_ABOVE lines of block code (headers not counted), interpreted above, where the compile would
    keep a student waiting longer than the run itself. None means `default_kernel()`.
    """
    if analysis.errors:
        raise ValueError("compile_model needs a valid analysis")
    kernel = kernel or default_kernel()
    if kernel not in KERNELS:
        raise ValueError(f"the kernel {kernel!r} is not one of {', '.join(KERNELS)}; "
                         "check --kernel or $LABPANEL_KERNEL")
    layout = plan(analysis)
    code = block_code(analysis, layout)
    source = generate(analysis, layout, code)
    key = kernel_key(source)
    records_all = [slot for node_id in analysis.order for _, slot in _records_of(analysis.nodes[node_id], layout)]
    backend: Any = None
    if kernel == "interpreted" or (kernel == "auto" and code.n_lines > INTERPRET_ABOVE):
        backend = _tape_kernel(code, layout, records_all, required=kernel == "interpreted")
    if backend is None:
        key, backend = load_kernel(source)
    nodes = analysis.nodes
    p = np.zeros(layout.n_params)
    x0 = np.zeros(layout.n_states)
    z0 = np.zeros(layout.n_memory)
    state_names: list[str] = []
    records: list[tuple[str, int]] = []
    units: dict[str, str] = {}
    for node_id in analysis.order:
        node = nodes[node_id]
        values = node.kind.pack(node.params, node.in_widths)
        p[layout.p_offset[node_id]:layout.p_offset[node_id] + len(values)] = values
        xs = node.kind.initial_states(node.params, node.in_widths)
        x0[layout.x_offset[node_id]:layout.x_offset[node_id] + len(xs)] = xs
        state_names += [node_id if len(xs) == 1 else f"{node_id}[{k}]" for k in range(len(xs))]
        zs = node.kind.initial_memory(node.params, node.in_widths)
        z0[layout.z_offset[node_id]:layout.z_offset[node_id] + len(zs)] = zs
        records += _records_of(node, layout)
        for name, _ in _records_of(node, layout):
            unit = node.params.get("units") or node.params.get("unit") or ""
            if unit:
                units[name] = unit
    return CompiledModel(analysis, layout, source, key, backend, p, x0, z0, records, state_names, units)


def _tape_kernel(code: BlockCode, layout: Layout, record_slots: list[int], required: bool):
    """The model's tape on the interpreter, or None when its code is beyond the tape (numba then)."""
    try:
        tape = tape_translator.translate(code.outputs, code.derivatives, code.update, n_signals=layout.n_signals,
                         n_params=layout.n_params, n_states=layout.n_states, n_memory=layout.n_memory)
    except TapeUnsupported as exc:
        if required:
            raise TapeUnsupported(f"this model cannot run interpreted (its block code has {exc}); "
                                  "run it with the compiled kernel") from None
        return None
    return TapeKernel(tape, record_slots)


def _records_of(node: Node, layout: Layout) -> list[tuple[str, int]]:
    kind = node.kind.panel_kind
    if kind not in ("chart", "indicator"):
        return []
    names = node.inputs if kind == "chart" else [node.block.name]
    out = []
    for name, slots in zip(names, layout.in_slots[node.id]):
        if len(slots) == 1:
            out.append((name, slots[0]))
        else:
            out += [(f"{name} {k}", slot) for k, slot in enumerate(slots)]
    return out


def structure_of(model: CompiledModel) -> dict[str, Any]:
    """A summary for people: sizes of the arrays and the kernel's key."""
    lay = model.layout
    return {"key": model.key, "signals": lay.n_signals, "states": lay.n_states, "memory": lay.n_memory,
            "parameters": lay.n_params}
