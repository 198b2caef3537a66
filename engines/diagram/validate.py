"""Check a VI and work out what the compiler needs: the flat blocks, their wiring, widths and order.

`validate(vi)` returns the Error List; it never raises on a student's mistake. `analyse(vi)`
returns the same errors together with the analysis the compiler builds on, so the work is done
once.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labpanel.engines.blocks import BlockType, WidthError, get_block_type
from labpanel.engines.diagram.errors import DiagramError
from labpanel.engines.diagram.flatten import FlatDiagram, flatten
from labpanel.engines.diagram.model import VI, Block, Endpoint, valid_block_id


@dataclass
class Node:
    """One flat block, resolved: its type, parameters with defaults, and its connections."""

    block: Block
    kind: BlockType
    params: dict[str, Any]
    inputs: list[str]
    outputs: list[str]
    # For each input port: (source node id, source output index), or None when unwired.
    sources: list[tuple[str, int] | None] = field(default_factory=list)
    in_widths: list[int] = field(default_factory=list)
    out_widths: list[int] | None = None

    @property
    def id(self) -> str:
        return self.block.id


@dataclass
class Analysis:
    nodes: dict[str, Node]
    order: list[str]  # output computation order (direct-feedthrough dependencies first)
    errors: list[DiagramError]
    files: list[Path] = field(default_factory=list)  # the subsystem files it read (a cache checks their stamps)

    @property
    def ok(self) -> bool:
        return not self.errors


def validate(vi: VI) -> list[DiagramError]:
    """The Error List of a VI: empty when it can run."""
    return analyse(vi).errors


NO_LOOP = "Simulation Loop"  # the Error List's name for a diagram without its loop


def analyse(vi: VI) -> Analysis:
    flat = flatten(vi)
    errors = list(flat.errors)
    if vi.diagram.loop_bounds is None:  # only the VI that runs needs one; a subsystem runs in its parent's
        errors.insert(0, DiagramError(NO_LOOP, None, "the diagram has no Simulation Loop to run the blocks in",
                                      "place one: Functions > Control Design & Simulation > Simulation > "
                                      "Simulation Loop in the palette, then click the diagram", kind="no loop"))
    nodes = _resolve_nodes(flat, errors)
    _connect(flat, nodes, errors)
    order: list[str] = []
    if not errors:
        order = _order(nodes, errors)
    if not errors:
        _propagate_widths(nodes, errors)
    if not errors:
        errors.extend(_duplicate_names(nodes))
    return Analysis(nodes, order, errors, list(flat.files))


def _resolve_nodes(flat: FlatDiagram, errors: list[DiagramError]) -> dict[str, Node]:
    nodes: dict[str, Node] = {}
    for block in flat.blocks:
        if block.id in flat.broken:
            continue
        if not all(valid_block_id(part) for part in block.id.split("/")):
            errors.append(DiagramError(block.id, None, "the block's id may hold only letters, digits, '_' and '-'",
                                       "rename the block", kind="bad block id"))
            continue
        kind = get_block_type(block.type)
        if kind is None or block.type == "Subsystem":
            from labpanel.engines.blocks import REGISTRY

            errors.append(DiagramError(block.id, None, f"unknown block type {block.type!r}",
                                       "replace it with a block from the palette "
                                       f"(types: {', '.join(sorted(t for t in REGISTRY if t != 'Subsystem'))})",
                                       kind="unknown block type"))
            continue
        problems = kind.check_params(block.params)
        for name, problem in problems:
            errors.append(DiagramError(block.id, None, f"parameter {name!r} {problem}",
                                       f"open the {kind.name} block's parameters and correct {name!r}",
                                       kind="bad parameter"))
        if problems:
            continue
        params = kind.resolved(block.params)
        inputs, outputs = kind.inputs(params), kind.outputs(params)
        nodes[block.id] = Node(block, kind, params, inputs, outputs, sources=[None] * len(inputs))
    return nodes


def _missing_end(end: Endpoint, other: Endpoint, role: str, names: dict[str, str]) -> DiagramError:
    """The Error List entry of a wire end at no block: a dangling end (the block id is empty, as a wire
    let go on empty diagram leaves it) or a block that is gone. It names, and so selects, the block
    at the wire's other end when there is one."""
    dangling = end.block == "" or end.block.endswith("/")  # '' inside a subsystem is 'subsystem/'
    if other.block in names:
        where = f"{names[other.block]}.{other.port}"
        if dangling:
            return DiagramError(other.block, other.port, f"a wire from {where} ends nowhere: its loose end is on "
                                "no terminal", "drag its loose end onto a terminal, or press Ctrl+B to remove "
                                "broken wires", kind="broken wire")
        return DiagramError(other.block, other.port, f"a wire from {where} {role} at a block {end.block!r} that "
                            "does not exist", "delete the wire (Ctrl+B removes broken wires)", kind="broken wire")
    what = "a wire ends nowhere at both ends" if dangling else f"a wire {role} at a block that does not exist"
    return DiagramError(end.block, end.port, what, "delete the wire (Ctrl+B removes broken wires)", kind="broken wire")


def _connect(flat: FlatDiagram, nodes: dict[str, Node], errors: list[DiagramError]) -> None:
    known_ids = {b.id for b in flat.blocks}
    names = {b.id: b.name for b in flat.blocks}
    skip = known_ids - set(nodes)  # unknown types, bad parameters, broken subsystems: already reported
    fed_by_skipped: set[tuple[str, str]] = set()
    for wire in flat.wires:
        src, dst = wire.source, wire.target
        if src.block in skip or dst.block in skip:
            fed_by_skipped.add((dst.block, dst.port))
            continue
        for end, other, role in ((src, dst, "starts"), (dst, src, "ends")):
            if end.block not in known_ids:
                errors.append(_missing_end(end, other, role, names))
        if src.block not in nodes or dst.block not in nodes:
            continue
        s_node, d_node = nodes[src.block], nodes[dst.block]
        if src.port not in s_node.outputs:
            if src.port in s_node.inputs and dst.port in d_node.inputs:
                msg = f"a wire starts at input {src.port!r}; wires run from an output to an input"
            else:
                msg = f"{s_node.kind.name} has no output {src.port!r} (outputs: {', '.join(s_node.outputs) or 'none'})"
            errors.append(DiagramError(src.block, src.port, msg, "rewire it from an output terminal",
                                       kind="bad wire"))
            continue
        if dst.port not in d_node.inputs:
            if dst.port in d_node.outputs:
                msg = (f"output wired to output: {src.block}.{src.port} is wired to output {dst.block}.{dst.port}; "
                       "a wire runs from an output to an input")
                kind = "output wired to output"
            else:
                msg = f"{d_node.kind.name} has no input {dst.port!r} (inputs: {', '.join(d_node.inputs) or 'none'})"
                kind = "bad wire"
            errors.append(DiagramError(dst.block, dst.port, msg, "rewire it to an input terminal", kind=kind))
            continue
        k = d_node.inputs.index(dst.port)
        new = (src.block, s_node.outputs.index(src.port))
        old = d_node.sources[k]
        if old is not None and old != new:
            first = f"{old[0]}.{nodes[old[0]].outputs[old[1]]}"
            errors.append(DiagramError(dst.block, dst.port, f"two sources are wired to one input "
                                       f"({first} and {src.block}.{src.port})",
                                       "delete one of the two wires", kind="two sources on one input"))
            continue
        d_node.sources[k] = new
    for node in nodes.values():
        for k, source in enumerate(node.sources):
            if source is None and (node.id, node.inputs[k]) not in fed_by_skipped:
                errors.append(DiagramError(node.id, node.inputs[k], f"input {node.inputs[k]!r} of this "
                                           f"{node.kind.name} is not wired",
                                           "wire a signal to it, or delete the block", kind="unwired input"))


def _propagate_widths(nodes: dict[str, Node], errors: list[DiagramError]) -> None:
    """Work out every signal's width; feedback loops start from the states' default widths."""
    pending = dict(nodes)
    while pending:
        progressed = False
        for node_id, node in list(pending.items()):
            widths = [_width_of(nodes, s) for s in node.sources]
            if any(w is None for w in widths):
                continue
            node.in_widths = widths  # type: ignore[assignment]
            try:
                out = node.kind.output_widths(node.params, node.in_widths)
            except WidthError as exc:
                errors.append(DiagramError(node_id, None, str(exc).split(";")[0],
                                           (str(exc).split(";", 1)[1:] or ["wire signals of matching widths"])[0].strip(),
                                           kind="width mismatch"))
                return
            if node.out_widths is not None and node.out_widths != out:
                errors.append(DiagramError(node_id, None, f"its output width {out} differs from the width "
                                           f"{node.out_widths} assumed around its feedback loop",
                                           "make the signals in the loop one width", kind="width mismatch"))
                return
            node.out_widths = out
            del pending[node_id]
            progressed = True
        if not progressed:
            # A feedback loop: seed one non-feedthrough block (an integrator, say) with its default.
            seed = next((n for n in pending.values() if n.out_widths is None and
                         not n.kind.has_feedthrough(n.params) and n.kind.default_output_widths(n.params)), None)
            if seed is None:
                stuck = next(iter(pending.values()))
                errors.append(DiagramError(stuck.id, None, "the width of its input cannot be worked out",
                                           "break the loop with an Integrator or give a source", kind="width mismatch"))
                return
            seed.out_widths = seed.kind.default_output_widths(seed.params)


def _width_of(nodes: dict[str, Node], source: tuple[str, int] | None) -> int | None:
    if source is None:
        return None
    widths = nodes[source[0]].out_widths
    return None if widths is None else widths[source[1]]


def _order(nodes: dict[str, Node], errors: list[DiagramError]) -> list[str]:
    """Topological order of output computation; a cycle through feedthrough blocks is an algebraic loop."""
    deps: dict[str, set[str]] = {n: set() for n in nodes}
    for node in nodes.values():
        if node.kind.has_feedthrough(node.params):
            deps[node.id] = {s[0] for s in node.sources if s is not None}
    order: list[str] = []
    done: set[str] = set()
    remaining = list(nodes)  # keep the diagram's order among independent blocks
    while remaining:
        ready = [n for n in remaining if deps[n] <= done]
        if not ready:
            for loop in _cycles(deps, set(remaining)):
                names = " → ".join(loop + [loop[0]])
                errors.append(DiagramError(loop[0], None, f"algebraic loop: {names} (each block's output "
                                           "depends on its own input at the same instant)",
                                           "break the loop with an Integrator, a Transfer Function with more "
                                           "poles than zeros, or a delay", kind="algebraic loop", blocks=tuple(loop)))
            return []
        for n in ready:
            order.append(n)
            done.add(n)
        remaining = [n for n in remaining if n not in done]
    return order


def _cycles(deps: dict[str, set[str]], among: set[str]) -> list[list[str]]:
    """The strongly connected components with a cycle (Tarjan), each in loop order."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    found: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on_stack.add(v)
        for w in sorted(deps[v] & among):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            component = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                component.append(w)
                if w == v:
                    break
            if len(component) > 1 or v in deps[v]:
                found.append(list(reversed(component)))

    for v in sorted(among):
        if v not in index:
            visit(v)
    return found


def _duplicate_names(nodes: dict[str, Node]) -> list[DiagramError]:
    """Recorded signals (chart traces, indicators) need unique names: they are the CSV's columns."""
    seen: dict[str, str] = {}
    errors = []
    for node in nodes.values():
        if node.kind.panel_kind == "chart":
            names = node.inputs
        elif node.kind.panel_kind == "indicator":
            names = [node.block.name]
        else:
            continue
        for name in names:
            if name == "t":
                errors.append(DiagramError(node.id, None, "a recorded signal is named 't', the time column's name",
                                           "rename the trace or indicator", kind="duplicate name"))
            elif name in seen and seen[name] != node.id:
                errors.append(DiagramError(node.id, None, f"the recorded signal {name!r} is also recorded by {seen[name]}",
                                           "rename one of them", kind="duplicate name"))
            seen.setdefault(name, node.id)
    return errors
