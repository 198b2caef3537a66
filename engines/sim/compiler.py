"""The numba back end: a model's lowered form (engines.sim.lowering) as one kernel module.

The generated module holds `outputs` (every signal, in feedthrough order), `derivatives` (every
continuous state's rate), `update` (once per step: memories such as the Derivative block's last
input), used by the variable-step solvers, and `run_fixed_1` .. `run_fixed_4`, the fixed-step
Runge-Kutta loops (engines.sim.fixed_step, the same loop the tape interpreter runs) with the
model's statements pasted into them (numba compiles only the one a run uses). Arrays and signals
are renamed by rewriting the statements' trees, never their text. Parameter values live in the
array `p`: a change of a value never recompiles. The source depends only on the model's
structure; its hash names the module, which is written to the kernel cache folder
(engines.sim.kernel_cache) so numba's on-disk cache serves any later process.

`compile_model` lowers an analysed model once and hands the lowered form to the back end chosen:
this one, or the tape (engines.sim.tape) on the interpreter (engines.sim.interpreter).
"""
from __future__ import annotations

import ast
import os
import threading
import time
from dataclasses import dataclass
from types import ModuleType
from typing import Any

import numpy as np

from labpanel.engines.diagram.validate import Analysis, Node
from labpanel.engines.sim import tape as tape_translator
from labpanel.engines.sim.fixed_step import LoopHooks, Returning, fixed_step_source
from labpanel.engines.sim.interpreter import TapeKernel
from labpanel.engines.sim.kernel_cache import CODEGEN_VERSION, helper_imports, kernel_key, load_kernel
from labpanel.engines.sim.lowering import Layout, LoweredModel, Part, lower, plan, records_of
from labpanel.engines.sim.tape import TapeUnsupported

KERNELS = ("auto", "compiled", "interpreted")
# Lines of block code above which "auto" interprets: about twice the fuzzy-PID motor (46 lines),
# where numba's first compile would pass 4 s.
INTERPRET_ABOVE = 80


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


def generate(lowered: LoweredModel) -> str:
    """The kernel module's source for this model's structure."""
    outputs, derivs, update = lowered.outputs, lowered.derivatives, lowered.update
    parts = [f"# LabPanel kernel (codegen {CODEGEN_VERSION}); generated from a model's structure, do not edit.\n"
             "import math\n\nimport numpy as np\nfrom numba import njit\n\n" + helper_imports(set(lowered.helpers)),
             _function("outputs(t, tm, x, z, p, s)", _render(outputs)),
             _function("rates(t, tm, x, z, p, s, dx)", _render(derivs)),
             _function("derivatives(t, tm, x, z, p, s, dx)", _render(outputs + derivs)),
             _function("update(t, h, x, z, p, s)", _render(update))]
    hooks = _pasted_code(lowered)
    parts += [fixed_step_source(order, hooks) for order in (1, 2, 3, 4)]
    return "\n\n".join(p.rstrip("\n") for p in parts) + "\n"


def _function(signature: str, lines: list[str]) -> str:
    return f"@njit(cache=True, error_model=\"numpy\")\ndef {signature}:\n" + "\n".join(
        "    " + line for line in lines or ["pass"])


class _Rename(ast.NodeTransformer):
    """Inside the fixed-step loop: signal slots as locals (`s[12]` -> `s_12`: numba compiles that
    faster and LLVM keeps them in registers) and a stage's arrays by name (`x[` -> `xt[`)."""

    def __init__(self, arrays: dict[str, str]):
        self.arrays = arrays
        self.slots: set[int] = set()

    def visit_Subscript(self, node: ast.Subscript) -> ast.AST:
        self.generic_visit(node)
        if isinstance(node.value, ast.Name):
            name = node.value.id
            if name == "s" and isinstance(node.slice, ast.Constant) and type(node.slice.value) is int:
                self.slots.add(node.slice.value)
                return ast.copy_location(ast.Name(f"s_{node.slice.value}", node.ctx), node)
            if name in self.arrays:
                return ast.copy_location(ast.Subscript(ast.Name(self.arrays[name], ast.Load()), node.slice, node.ctx),
                                         node)
        return node


def _render(parts: list[Part], arrays: dict[str, str] | None = None, slots: set[int] | None = None) -> list[str]:
    """Source lines of the parts' statements, each block's under a comment naming it; with `arrays`
    the loop's renaming (signals as locals, arrays renamed), the slots it met added to `slots`."""
    lines: list[str] = []
    for part in parts:
        lines.append(f"# {part.block}")
        if arrays is None:
            lines += part.source.splitlines()
            continue
        # A fresh tree to rewrite: the lowered form is shared and never changes.
        rename = _Rename(arrays)
        lines += ast.unparse(rename.visit(ast.parse(part.source))).splitlines()
        if slots is not None:
            slots |= rename.slots
    return lines


def _pasted_code(lowered: LoweredModel) -> LoopHooks:
    """The hooks of the fixed-step loop with the model's statements pasted in."""
    local = {}  # the loop's own names for the arrays
    defined: set[int] = set()
    step_outputs = ["t = tk", *_render(lowered.outputs, local, defined)]
    records = lowered.record_slots

    def record(returning: Returning) -> list[str]:
        lines = ["out_t[n_rec] = tk", *(f"out_y[n_rec, {j}] = s_{slot}" for j, slot in enumerate(records))]
        if records:
            finite = " and ".join(f"math.isfinite(s_{slot})" for slot in records)
            lines += [f"if check and not ({finite}):", *("    " + line for line in returning("k, n_rec + 1, 1"))]
        return lines

    rendered: dict[tuple, list[str]] = {}  # each program once per renaming: a 500-block model has many stages

    def renamed(program: str, arrays: dict[str, str]) -> list[str]:
        arrays = {name: to for name, to in arrays.items() if name != to and name in named[program]}
        key = (program, tuple(sorted(arrays.items())))
        if key not in rendered:
            rendered[key] = _render(getattr(lowered, program), arrays)
        return rendered[key]

    named = {program: {n.id for part in getattr(lowered, program) for statement in part.statements
                       for n in ast.walk(statement) if isinstance(n, ast.Name)} for program in ("outputs", "derivatives")}

    def stage(t: str, x: str, k: str, with_outputs: bool) -> list[str]:
        arrays = {"x": x, "dx": k}
        return [f"t = {t}", *(renamed("outputs", arrays) if with_outputs else []), *renamed("derivatives", arrays)]

    update = ["t = tk", *_render(lowered.update, local)] if lowered.update else []
    # Every signal defined before the loop: a block that reads a signal computed after it (it has
    # no direct feedthrough) sees 0.0 on the very first step, as the zeroed array used to give.
    n_signals = max(defined) + 1 if defined else 0
    return LoopHooks(prologue=[f"s_{k} = 0.0" for k in range(n_signals)], step_outputs=step_outputs, record=record,
                     update=update, fresh="False" if lowered.update else "True", stage=stage, at_split=[], leave=[])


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
    lowered = lower(analysis, layout)
    source = generate(lowered)
    key = kernel_key(source)
    backend: Any = None
    if kernel == "interpreted" or (kernel == "auto" and lowered.n_lines > INTERPRET_ABOVE):
        backend = _tape_kernel(lowered, required=kernel == "interpreted")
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
        records += records_of(node, layout)
        for name, _ in records_of(node, layout):
            unit = node.params.get("units") or node.params.get("unit") or ""
            if unit:
                units[name] = unit
    return CompiledModel(analysis, layout, source, key, backend, p, x0, z0, records, state_names, units)


def _tape_kernel(lowered: LoweredModel, required: bool):
    """The model's tape on the interpreter, or None when its code is beyond the tape (numba then)."""
    try:
        tape = tape_translator.translate_lowered(lowered)
    except TapeUnsupported as exc:
        if required:
            raise TapeUnsupported(f"this model cannot run interpreted (its block code has {exc}); "
                                  "run it with the compiled kernel") from None
        return None
    return TapeKernel(tape, lowered.record_slots)


def structure_of(model: CompiledModel) -> dict[str, Any]:
    """A summary for people: sizes of the arrays and the kernel's key."""
    lay = model.layout
    return {"key": model.key, "signals": lay.n_signals, "states": lay.n_states, "memory": lay.n_memory,
            "parameters": lay.n_params}
