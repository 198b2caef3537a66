"""Lower an analysed model once into the structured form both back ends consume.

    layout = plan(analysis)                 # where every signal, state, memory and value sits
    lowered = lower(analysis, layout)       # each block's statements, parsed once, in order

A `LoweredModel` holds the three programs of the model (outputs, derivatives, update) as Python
`ast` statements over the kernel's arrays (`s[k]`, `p[k]`, `x[k]`, `dx[k]`, `z[k]`), grouped by
the block that emitted them (engines.blocks.base.Emit stays the one description of what a block
computes). The numba back end (engines.sim.compiler) renders it as source, renaming arrays and
signals by rewriting the tree, never the text; the tape back end (engines.sim.tape) translates the
same statements into instructions. Nothing here executes block code.

`events` is where per-block event functions (zero crossings of a limit, a switch, a relational
change) go for the variable-step solvers' event location: a lowered program like the others.
"""
from __future__ import annotations

import ast
from dataclasses import dataclass, field

from labpanel.engines.blocks import Emit
from labpanel.engines.diagram.validate import Analysis, Node

ARRAYS = ("s", "p", "x", "dx", "z")  # the kernel's arrays block code may index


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


@dataclass(frozen=True)
class Part:
    """One block's statements in one program."""

    block: str  # "Integrator 'integ'": the block's type and id, for the reader of generated code
    statements: tuple[ast.stmt, ...]
    source: str  # the statements as source (ast.unparse of them), for a back end that pastes them


@dataclass
class LoweredModel:
    """A model's programs, parsed once, and what both back ends need besides."""

    layout: Layout
    outputs: list[Part]  # every signal, in feedthrough order
    derivatives: list[Part]  # every state's rate (reads the signals `outputs` computed)
    update: list[Part]  # once per step: memories and integrator limits
    helpers: frozenset[str]  # the helper functions the statements call (engines.sim.kernel_lib names)
    record_slots: list[int]  # the signal slot of every recorded trace and indicator, in record order
    n_lines: int  # lines of block code, the size "auto" judges a compile by
    events: list[Part] = field(default_factory=list)  # per-block event functions (see the module's notes)

    @staticmethod
    def statements(parts: list[Part]) -> list[ast.stmt]:
        return [statement for part in parts for statement in part.statements]


def lower(analysis: Analysis, layout: Layout) -> LoweredModel:
    """Every block's emitted code, in feedthrough order, parsed into statements once."""
    nodes = analysis.nodes
    programs: tuple[list[Part], list[Part], list[Part]] = ([], [], [])
    helpers: set[str] = set()
    n_lines = 0
    for node_id in analysis.order:
        node = nodes[node_id]
        helpers.update(node.kind.kernel_helpers)
        for target, method in zip(programs, (node.kind.emit_outputs, node.kind.emit_derivatives,
                                             node.kind.emit_update)):
            e = Emit(layout.in_slots[node_id], layout.out_slots[node_id], layout.p_offset[node_id],
                     layout.x_offset[node_id], layout.z_offset[node_id])
            method(e, node.params)
            if e.lines:
                n_lines += sum(not line.lstrip().startswith("#") for line in e.lines)
                tree = ast.parse("\n".join(e.lines))
                # repr: never file text as code, even in a comment
                target.append(Part(f"{node.kind.name} {node_id!r}", tuple(tree.body), ast.unparse(tree)))
    records = [slot for node_id in analysis.order for _, slot in records_of(nodes[node_id], layout)]
    return LoweredModel(layout, *programs, frozenset(helpers), records, n_lines)


def records_of(node: Node, layout: Layout) -> list[tuple[str, int]]:
    """(signal name, slot) of each trace a chart or indicator records."""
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
