"""Replace every Subsystem block by the blocks of its VI, so the compiler sees one flat diagram.

A subsystem VI's controls are the subsystem block's inputs and its indicators the outputs, named
by their labels (as LabVIEW does). A wire into an input reaches every block the control fed; an
unwired input keeps the control's own value, as an unwired subVI input keeps its default. Blocks
inside a subsystem get ids of the form 'subsystem/block'.

Files a VI names (subsystems, .fis files) are read only inside the top VI's folder, the built-in
examples and the paths the user allowed (`VI.allowed_paths`; engines.userfiles says why). The
expansion is bounded: at most MAX_EXPANDED_BLOCKS blocks in all and MAX_DEPTH levels, so a few
kilobytes of subsystems that each use the next one twice end in a message, not an explosion.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labpanel.engines.diagram.errors import DiagramError
from labpanel.engines.diagram.model import VI, Block, Endpoint, Wire
from labpanel.engines.userfiles import examples_folder, is_inside, outside_message, resolve_inside, shown_name

MAX_EXPANDED_BLOCKS = 20_000
MAX_DEPTH = 32


@dataclass
class FlatDiagram:
    blocks: list[Block] = field(default_factory=list)
    wires: list[Wire] = field(default_factory=list)
    errors: list[DiagramError] = field(default_factory=list)
    # ids of blocks that stand for something broken (a missing subsystem); not compiled
    broken: set[str] = field(default_factory=set)
    too_large: bool = False  # the expansion stopped at MAX_EXPANDED_BLOCKS
    files: list[Path] = field(default_factory=list)  # the subsystem files read, nested ones included
    refused: list[Path] = field(default_factory=list)  # files not read: outside the allowed folders


class _Expansion:
    """What every level of one flatten shares: the folders files may come from, and the block count."""

    def __init__(self, vi: VI) -> None:
        self.top_folder = vi.folder.resolve()
        self.roots = (self.top_folder, examples_folder(), *vi.allowed_paths)
        self.blocks = 0


def subsystem_ports(vi: VI) -> tuple[list[str], list[str]]:
    """A subsystem VI's (input names, output names): its controls' and indicators' labels."""
    inputs = [b.name for b in vi.diagram.blocks if _terminal(b) == "input"]
    outputs = [b.name for b in vi.diagram.blocks if _terminal(b) == "output"]
    return inputs, outputs


def _terminal(block: Block) -> str:
    """A subsystem terminal's role ("input": a Control, "output": an Indicator), else ""."""
    from labpanel.engines.blocks import get_block_type

    kind = get_block_type(block.type)
    return kind.terminal if kind is not None else ""


def _is_subsystem(block: Block) -> bool:
    from labpanel.engines.blocks import get_block_type

    kind = get_block_type(block.type)
    return kind is not None and kind.subsystem


def resolve_subsystem(block: Block, folder: Path, roots: tuple[Path, ...] | None = None
                      ) -> tuple[VI | None, str | None]:
    """The VI a Subsystem block names (by relative path or embedded), or (None, "what is wrong; what to do").

    With `roots` (a run's analysis), a file outside them is not read; without (the editor showing a
    block's ports), any regular VI file of bounded size is (engines.userfiles.read_bounded)."""
    from labpanel.engines.diagram.vifile import VIFormatError, from_json, load

    params = block.params
    embedded: Any = params.get("vi")
    if embedded is not None:
        try:
            vi = from_json(embedded, source=f"subsystem {block.id} (embedded)")
        except VIFormatError as exc:
            return None, str(exc)
        vi.path = folder / f"{block.id}.lpvi"
        vi.embedded = True
        return vi, None
    rel = params.get("path")
    if not isinstance(rel, str) or not rel:
        return None, "the subsystem block names no VI; set its path to a .lpvi file or embed one"
    path = resolve_inside(folder, rel)
    if path is None:
        return None, "the subsystem path is not a usable file name (it is empty or holds a NUL); give a .lpvi file"
    if roots is not None and not is_inside(path, roots):
        return None, outside_message("subsystem file", rel, folder)
    try:
        found = path.is_file()
    except OSError:
        found = False
    if not found:
        return None, (f"the subsystem file {shown_name(rel)} is missing (looked in {folder}); put the file there or "
                      "fix the path")
    try:
        return load(path), None
    except VIFormatError as exc:
        return None, str(exc)


def _with_files_located(block: Block, folder: Path, expansion: _Expansion, refused: list[Path]
                        ) -> tuple[dict[str, Any], str | None]:
    """The block's parameters with its relative file paths (its type's `file_params`) made absolute
    against the folder of the VI it sits in, as a subsystem's path is; and the problem, when one of
    them is outside the allowed folders (that parameter is then left empty: nothing reads it)."""
    from labpanel.engines.blocks import get_block_type

    kind = get_block_type(block.type)
    names = [n for n in (kind.file_params if kind else ()) if isinstance(block.params.get(n), str)
             and block.params[n]]
    if not names:
        return block.params, None
    located, problem = dict(block.params), None
    for n in names:
        path = resolve_inside(folder, block.params[n])
        if path is None or not is_inside(path, expansion.roots):
            problem = problem or outside_message("file", block.params[n], expansion.top_folder)
            located[n] = ""
            if path is not None:
                refused.append(path)
        else:
            located[n] = str(path)
    return located, problem


def refused_files(vi: VI) -> list[Path]:
    """The files this VI names outside its folder and the examples, not read until the user allows them."""
    return list(dict.fromkeys(flatten(vi).refused))


def flatten(vi: VI) -> FlatDiagram:
    """The VI's diagram with every subsystem expanded; problems found on the way are listed."""
    flat = FlatDiagram()
    _expand(vi, "", flat, ancestry=(vi.path.resolve(),) if vi.path else (), expansion=_Expansion(vi))
    return flat


def _expand(vi: VI, prefix: str, flat: FlatDiagram, ancestry: tuple[Path, ...], expansion: _Expansion) -> None:
    d = vi.diagram
    expansion.blocks += len(d.blocks)
    if expansion.blocks > MAX_EXPANDED_BLOCKS:
        if not flat.too_large:
            flat.errors.append(DiagramError(prefix.rstrip("/") or "diagram", None,
                                            f"the VI expands to more than {MAX_EXPANDED_BLOCKS:,} blocks with its "
                                            "subsystems (a subsystem used many times over, at many levels)",
                                            "use fewer nested copies of subsystems", kind="too many blocks"))
        flat.too_large = True
        return
    # A subsystem's input/output bridges: (subsystem id, port) -> endpoints in the flat diagram.
    feeds_into: dict[Endpoint, list[Endpoint]] = {}  # parent-side input port -> child consumers
    comes_from: dict[Endpoint, Endpoint] = {}  # parent-side output port -> child source
    subsystems: set[str] = set()
    for block in d.blocks:
        full = prefix + block.id
        if flat.too_large:
            return
        if not _is_subsystem(block):
            params, problem = _with_files_located(block, vi.folder, expansion, flat.refused)
            if problem:
                what, _, fix = problem.partition("; ")
                flat.errors.append(DiagramError(full, None, what, fix, kind="file outside the VI's folder"))
                flat.broken.add(full)
            flat.blocks.append(Block(full, block.type, params, block.position, block.label))
            continue
        child, problem = resolve_subsystem(block, vi.folder, expansion.roots)
        if child is None and block.params.get("vi") is None:
            refused = resolve_inside(vi.folder, block.params.get("path") or "")
            if refused is not None and not is_inside(refused, expansion.roots):
                flat.refused.append(refused)
        # An embedded subsystem has no file of its own, so it cannot include itself by one.
        if child is not None and not child.embedded and child.path is not None and child.path.resolve() in ancestry:
            child, problem = None, ("the subsystem includes itself (directly or through another subsystem); "
                                    "point it at another VI")
        elif child is not None and len(ancestry) >= MAX_DEPTH:
            child, problem = None, (f"subsystems are nested more than {MAX_DEPTH} levels deep here; "
                                    "use fewer levels of subsystems")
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
        child_ancestry = ancestry + ((child.path.resolve(),) if child.path and not child.embedded else (None,))
        child.allowed_paths = vi.allowed_paths
        _expand(child, full + "/", inner, child_ancestry, expansion)
        flat.errors.extend(inner.errors)
        flat.broken |= inner.broken
        flat.files.extend(inner.files)
        if inner.too_large:
            flat.too_large = True
            return
        inputs, outputs = subsystem_ports(child)
        terminals = {b.id: b for b in child.diagram.blocks if _terminal(b)}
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
                   if _terminal(t) == "output" or t.name in wired_inputs}
        control_of = {full + "/" + t.id: t.name for t in terminals.values() if _terminal(t) == "input"}
        indicator_of = {full + "/" + t.id: t.name for t in terminals.values() if _terminal(t) == "output"}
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
