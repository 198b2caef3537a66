"""Replace every Subsystem block by the blocks of its VI, so the compiler sees one flat diagram.

A subsystem VI's controls are the subsystem block's inputs and its indicators the outputs, named
by their labels (as LabVIEW does). A wire into an input reaches every block the control fed; an
unwired input keeps the control's own value, as an unwired subVI input keeps its default. Blocks
inside a subsystem get ids of the form 'subsystem/block'.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labpanel.engines.diagram.errors import DiagramError
from labpanel.engines.diagram.model import VI, Block, Endpoint, Wire


@dataclass
class FlatDiagram:
    blocks: list[Block] = field(default_factory=list)
    wires: list[Wire] = field(default_factory=list)
    errors: list[DiagramError] = field(default_factory=list)
    # ids of blocks that stand for something broken (a missing subsystem); not compiled
    broken: set[str] = field(default_factory=set)
    files: list[Path] = field(default_factory=list)  # the subsystem files read, nested ones included


def subsystem_ports(vi: VI) -> tuple[list[str], list[str]]:
    """A subsystem VI's (input names, output names): its controls' and indicators' labels."""
    inputs = [b.name for b in vi.diagram.blocks if b.type == "Control"]
    outputs = [b.name for b in vi.diagram.blocks if b.type == "Indicator"]
    return inputs, outputs


def resolve_subsystem(block: Block, folder: Path) -> tuple[VI | None, str | None]:
    """The VI a Subsystem block names (by relative path or embedded), or (None, "what is wrong; what to do")."""
    from labpanel.engines.diagram.vifile import VIFormatError, from_json, load

    params = block.params
    embedded: Any = params.get("vi")
    if embedded is not None:
        try:
            vi = from_json(embedded, source=f"subsystem {block.id} (embedded)")
        except VIFormatError as exc:
            return None, str(exc)
        vi.path = folder / f"{block.id}.lpvi"
        return vi, None
    rel = params.get("path")
    if not isinstance(rel, str) or not rel:
        return None, "the subsystem block names no VI; set its path to a .lpvi file or embed one"
    path = (folder / rel).resolve()
    if not path.is_file():
        return None, f"the subsystem file {rel!r} is missing (looked in {folder}); put the file there or fix the path"
    try:
        return load(path), None
    except VIFormatError as exc:
        return None, str(exc)


def _with_files_located(block: Block, folder: Path) -> dict[str, Any]:
    """The block's parameters with its relative file paths (its type's `file_params`) made absolute
    against the folder of the VI it sits in, as a subsystem's path is."""
    from labpanel.engines.blocks import get_block_type

    kind = get_block_type(block.type)
    names = [n for n in (kind.file_params if kind else ()) if isinstance(block.params.get(n), str)
             and block.params[n] and not Path(block.params[n]).is_absolute()]
    if not names:
        return block.params
    return {**block.params, **{n: str((folder / block.params[n]).resolve()) for n in names}}


def flatten(vi: VI) -> FlatDiagram:
    """The VI's diagram with every subsystem expanded; problems found on the way are listed."""
    flat = FlatDiagram()
    _expand(vi, "", flat, ancestry=(vi.path.resolve(),) if vi.path else ())
    return flat


def _expand(vi: VI, prefix: str, flat: FlatDiagram, ancestry: tuple[Path, ...]) -> None:
    d = vi.diagram
    # A subsystem's input/output bridges: (subsystem id, port) -> endpoints in the flat diagram.
    feeds_into: dict[Endpoint, list[Endpoint]] = {}  # parent-side input port -> child consumers
    comes_from: dict[Endpoint, Endpoint] = {}  # parent-side output port -> child source
    subsystems: set[str] = set()
    for block in d.blocks:
        full = prefix + block.id
        if block.type != "Subsystem":
            flat.blocks.append(Block(full, block.type, _with_files_located(block, vi.folder), block.position,
                                     block.label))
            continue
        child, problem = resolve_subsystem(block, vi.folder)
        if child is not None and child.path is not None and child.path.resolve() in ancestry:
            child, problem = None, ("the subsystem includes itself (directly or through another subsystem); "
                                    "point it at another VI")
        if child is None:
            what, _, fix = problem.partition("; ")
            flat.errors.append(DiagramError(full, None, what, fix or "fix the subsystem VI and reload",
                                            kind="missing subsystem file"))
            flat.broken.add(full)
            flat.blocks.append(Block(full, block.type, block.params, block.position, block.label))
            continue
        subsystems.add(block.id)
        if child.path is not None and block.params.get("vi") is None:
            flat.files.append(child.path)
        inner = FlatDiagram()
        child_ancestry = ancestry + ((child.path.resolve(),) if child.path else ())
        _expand(child, full + "/", inner, child_ancestry)
        flat.errors.extend(inner.errors)
        flat.broken |= inner.broken
        flat.files.extend(inner.files)
        inputs, outputs = subsystem_ports(child)
        terminals = {b.id: b for b in child.diagram.blocks if b.type in ("Control", "Indicator")}
        wired_inputs = {w.target.port for w in d.wires if w.target.block == block.id}
        for w in d.wires:
            if w.target.block == block.id and w.target.port not in inputs:
                flat.errors.append(DiagramError(full, w.target.port, f"the subsystem has no input {w.target.port!r} "
                                                f"(its inputs are: {', '.join(inputs) or 'none'})",
                                                "rewire to one of its inputs, or add that control to the subsystem VI",
                                                kind="subsystem port mismatch"))
            if w.source.block == block.id and w.source.port not in outputs:
                flat.errors.append(DiagramError(full, w.source.port, f"the subsystem has no output {w.source.port!r} "
                                                f"(its outputs are: {', '.join(outputs) or 'none'})",
                                                "rewire from one of its outputs, or add that indicator to the subsystem VI",
                                                kind="subsystem port mismatch"))
        # Controls whose port is wired in the parent disappear; their consumers get the parent's source.
        dropped = {full + "/" + t.id for t in terminals.values()
                   if t.type == "Indicator" or t.name in wired_inputs}
        control_of = {full + "/" + t.id: t.name for t in terminals.values() if t.type == "Control"}
        indicator_of = {full + "/" + t.id: t.name for t in terminals.values() if t.type == "Indicator"}
        flat.blocks.extend(b for b in inner.blocks if b.id not in dropped)
        for w in inner.wires:
            if w.source.block in control_of and w.source.block in dropped:
                feeds_into.setdefault(Endpoint(block.id, control_of[w.source.block]), []).append(w.target)
            elif w.target.block in indicator_of:
                comes_from[Endpoint(block.id, indicator_of[w.target.block])] = w.source
            else:
                flat.wires.append(w)
    for w in d.wires:
        sources = [comes_from.get(w.source, Endpoint(prefix + w.source.block, w.source.port))]
        if w.source.block in subsystems and w.source not in comes_from:
            continue  # reported above (no such output), or the output's indicator is unwired inside
        if w.target.block in subsystems:
            targets = feeds_into.get(w.target, [])
        else:
            targets = [Endpoint(prefix + w.target.block, w.target.port)]
        for source in sources:
            for target in targets:
                flat.wires.append(Wire(source, target, w.points))
