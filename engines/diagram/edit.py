"""Editing a VI's diagram as pure model operations (no Qt), so every edit is testable headless.

The block-diagram editor (`widgets/diagram/editor.py`) calls only these functions on the one model;
its undo commands snapshot the VI around each call (`snapshot` / `restore`).

Rules kept here:
- a wire always joins two endpoints; a wire whose end names no block (block id "") is a *dangling*
  wire, drawn to its last routing point;
- a wire that breaks a rule (output to output, input to input, two sources on one input, a port
  the block does not have, a dangling end) is *broken*: `broken_wires` lists them, and
  `remove_broken_wires` (Ctrl+B) deletes exactly those;
- `create_subsystem` turns a selection into a Subsystem block whose ports are the wires that
  crossed the selection's boundary, writing the sub-VI beside the parent.
"""
from __future__ import annotations

import copy
import json
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Iterable

from labpanel.engines.blocks import get_block_type
from labpanel.engines.diagram.flatten import resolve_subsystem, subsystem_ports
from labpanel.engines.diagram.model import VI, Block, Diagram, Endpoint, Panel, PanelItem, Wire

FRAGMENT_FORMAT = "labpanel-diagram-fragment"
MIME_TYPE = "application/x-labpanel-diagram"


class EditError(ValueError):
    """An edit that cannot be done; the message says why and what to do."""


# -- snapshots (for undo) -----------------------------------------------------------------------------
def snapshot(vi: VI) -> dict[str, Any]:
    """The editable state of a VI (diagram, panel and Simulation Loop settings) as plain data."""
    from labpanel.engines.diagram.vifile import to_json

    data = to_json(vi)
    return copy.deepcopy({"diagram": data["diagram"], "panel": data["panel"], "simulation": data["simulation"],
                          "name": vi.name})


def restore(vi: VI, state: dict[str, Any]) -> None:
    """Put a snapshot back into the same VI object (everyone holding the VI sees the change)."""
    from labpanel.engines.diagram.vifile import from_json, FORMAT, VERSION

    other = from_json({"format": FORMAT, "version": VERSION, "name": state["name"],
                       "diagram": copy.deepcopy(state["diagram"]), "panel": copy.deepcopy(state["panel"]),
                       "simulation": copy.deepcopy(state["simulation"])})
    vi.diagram.blocks[:] = other.diagram.blocks
    vi.diagram.wires[:] = other.diagram.wires
    vi.diagram.loop_bounds = other.diagram.loop_bounds
    vi.panel.items[:] = other.panel.items
    vi.panel.size = other.panel.size
    vi.simulation = other.simulation


# -- ports ---------------------------------------------------------------------------------------------
def ports(vi: VI, block: Block) -> tuple[list[str], list[str]]:
    """(inputs, outputs) of a block; a subsystem's come from its VI; ([], []) when unknown or broken."""
    kind = get_block_type(block.type)
    if kind is None:
        return [], []
    if block.type == "Subsystem":
        sub, _problem = resolve_subsystem(block, vi.folder)
        return subsystem_ports(sub) if sub is not None else ([], [])
    try:
        params = kind.resolved(block.params)
        return list(kind.inputs(params)), list(kind.outputs(params))
    except Exception:  # bad parameters: the block still draws; the Error List says why
        return [], []


# -- blocks -------------------------------------------------------------------------------------------
def _stem(block_type: str) -> str:
    return {"Multiplication": "mul", "Summation": "sum", "Constant": "const", "Control": "control",
            "Indicator": "indicator", "Chart": "chart", "Subsystem": "subsystem"}.get(block_type, block_type.lower())


def add_block(vi: VI, block_type: str, position: tuple[float, float] = (100.0, 100.0),
              params: dict[str, Any] | None = None, label: str = "", block_id: str | None = None) -> Block:
    """Place a new block of a registered type; terminals (controls, indicators, charts) also get their
    front-panel item, as a control is one object seen on both views."""
    kind = get_block_type(block_type)
    if kind is None:
        raise EditError(f"there is no block type {block_type!r}; pick one from the palette")
    d = vi.diagram
    if block_id is None or d.block(block_id) is not None:
        block_id = d.new_id(_stem(block_type))
    block = Block(block_id, block_type, dict(params or {}), (float(position[0]), float(position[1])), label)
    d.add(block)
    if kind.panel_kind:
        _add_panel_item(vi, block)
    return block


def _add_panel_item(vi: VI, block: Block) -> None:
    if vi.panel.item(block.id) is not None:
        return
    kind = get_block_type(block.type)
    chart = kind is not None and kind.panel_kind == "chart"
    taken = [i for i in vi.panel.items]
    y = max([i.position[1] + (i.size[1] if i.size else 50.0) for i in taken], default=0.0) + 20.0
    vi.panel.items.append(PanelItem(block.id, (20.0, y), (560.0, 270.0) if chart else (160.0, 50.0)))


def remove_blocks(vi: VI, block_ids: Iterable[str]) -> None:
    """Delete blocks with the wires attached to them (and their panel items)."""
    ids = set(block_ids)
    d = vi.diagram
    d.blocks[:] = [b for b in d.blocks if b.id not in ids]
    d.wires[:] = [w for w in d.wires if w.source.block not in ids and w.target.block not in ids]
    vi.panel.items[:] = [i for i in vi.panel.items if i.id not in ids]


def move_blocks(vi: VI, positions: dict[str, tuple[float, float]]) -> None:
    for block in vi.diagram.blocks:
        if block.id in positions:
            x, y = positions[block.id]
            block.position = (float(x), float(y))


def set_params(vi: VI, block_id: str, params: dict[str, Any], label: str | None = None) -> None:
    """Replace a block's parameters (and label); wires to ports that no longer exist become broken."""
    block = vi.diagram.block(block_id)
    if block is None:
        raise EditError(f"there is no block {block_id!r}")
    block.params = copy.deepcopy(params)
    if label is not None:
        block.label = label


# -- align and distribute (LabVIEW's Align Objects / Distribute Objects) ------------------------------------
# A block's size comes from how it is drawn (its icon text widens it), so the editor passes it in:
# here a rect is (x, y, width, height) with (x, y) the block's position, its top-left corner.
Rect = tuple[float, float, float, float]

ALIGNMENTS = ("Left Edges", "Top Edges", "Vertical Centers", "Horizontal Centers")
DISTRIBUTIONS = ("Horizontally", "Vertically")


def aligned_positions(rects: dict[str, Rect], how: str) -> dict[str, tuple[float, float]]:
    """Each block's new position when the blocks are aligned `how` to their common bounding box:
    Left Edges / Top Edges to its left / top side; Vertical Centers puts every block's centre on
    the box's middle height (a row), Horizontal Centers on its middle width (a column)."""
    if how not in ALIGNMENTS:
        raise EditError(f"there is no alignment {how!r}; choose one of {', '.join(ALIGNMENTS)}")
    left = min(x for x, _y, _w, _h in rects.values())
    top = min(y for _x, y, _w, _h in rects.values())
    right = max(x + w for x, _y, w, _h in rects.values())
    bottom = max(y + h for _x, y, _w, h in rects.values())
    out = {}
    for block_id, (x, y, w, h) in rects.items():
        if how == "Left Edges":
            x = left
        elif how == "Top Edges":
            y = top
        elif how == "Vertical Centers":
            y = (top + bottom) / 2 - h / 2
        else:  # Horizontal Centers
            x = (left + right) / 2 - w / 2
        out[block_id] = (x, y)
    return out


def distributed_positions(rects: dict[str, Rect], how: str) -> dict[str, tuple[float, float]]:
    """Each block's new position when the blocks are spread `how` (Horizontally or Vertically) with
    equal gaps between neighbours; the first and the last block stay where they are. Blocks that
    overlap too much for any gap get equally spaced centres instead."""
    if how not in DISTRIBUTIONS:
        raise EditError(f"there is no distribution {how!r}; choose Horizontally or Vertically")
    along = 0 if how == "Horizontally" else 1  # which coordinate moves: x or y

    def start(block_id: str) -> float:
        return rects[block_id][along]

    def size(block_id: str) -> float:
        return rects[block_id][2 + along]

    order = sorted(rects, key=lambda b: (start(b), rects[b][1 - along], b))
    first, last = order[0], order[-1]
    span = start(last) + size(last) - start(first)
    gap = (span - sum(size(b) for b in order)) / (len(order) - 1)
    out = {}
    if gap >= 0:
        edge = start(first)
        for block_id in order:
            out[block_id] = edge
            edge += size(block_id) + gap
    else:
        c0, c1 = start(first) + size(first) / 2, start(last) + size(last) / 2
        for k, block_id in enumerate(order):
            out[block_id] = c0 + (c1 - c0) * k / (len(order) - 1) - size(block_id) / 2
    # Rounded, so distributing blocks that are already spread evenly changes nothing (no empty undo step).
    out = {b: round(v, 3) for b, v in out.items()}
    return {b: ((v, rects[b][1]) if along == 0 else (rects[b][0], v)) for b, v in out.items()}


def _block_rects(vi: VI, sizes: dict[str, tuple[float, float]]) -> dict[str, Rect]:
    blocks = (vi.diagram.block(block_id) for block_id in sizes)
    return {b.id: (b.position[0], b.position[1], *sizes[b.id]) for b in blocks if b is not None}


def align_blocks(vi: VI, sizes: dict[str, tuple[float, float]], how: str) -> None:
    """Align the blocks named in `sizes` (block id -> drawn width, height) as `aligned_positions`."""
    rects = _block_rects(vi, sizes)
    if len(rects) < 2:
        raise EditError("select two or more blocks to align (drag a box round them, or Ctrl-click each)")
    move_blocks(vi, aligned_positions(rects, how))


def distribute_blocks(vi: VI, sizes: dict[str, tuple[float, float]], how: str) -> None:
    """Spread the blocks named in `sizes` (block id -> drawn width, height) as `distributed_positions`."""
    rects = _block_rects(vi, sizes)
    if len(rects) < 3:
        raise EditError("select three or more blocks to distribute: the outer two stay, the ones between move")
    move_blocks(vi, distributed_positions(rects, how))


# -- the Simulation Loop's frame ---------------------------------------------------------------------------
MIN_LOOP_SIZE = (200.0, 120.0)  # px: room for the loop's parameter node and a block or two


def clamped_loop_bounds(requested: Rect, must_hold: Rect | None) -> tuple[Rect, bool]:
    """The loop frame nearest `requested` (x, y, width, height; its top-left corner stays) that still
    holds `must_hold` (the blocks inside it with their margin, as x, y, width, height) and is no
    smaller than MIN_LOOP_SIZE; and whether it had to be made larger than asked."""
    x, y, width, height = requested
    least_w, least_h = MIN_LOOP_SIZE
    if must_hold is not None:
        hx, hy, hw, hh = must_hold
        least_w, least_h = max(least_w, hx + hw - x), max(least_h, hy + hh - y)
    clamped = (x, y, max(width, least_w), max(height, least_h))
    return clamped, clamped != (x, y, width, height)


DEFAULT_LOOP_SIZE = (560.0, 340.0)  # px: a new Simulation Loop, as LabVIEW's click-placed one


def place_loop(vi: VI, corner: tuple[float, float], must_hold: Rect | None = None) -> Rect:
    """Place the VI's Simulation Loop with its top-left corner at `corner`, grown to enclose
    `must_hold` (the blocks already on the diagram: they run in it). One loop per VI."""
    if vi.diagram.loop_bounds is not None:
        raise EditError("this VI has its Simulation Loop already (a VI runs one loop): resize it by dragging its "
                        "bottom-right corner, or right-click its border for its settings")
    x, y = float(corner[0]), float(corner[1])
    right, bottom = x + DEFAULT_LOOP_SIZE[0], y + DEFAULT_LOOP_SIZE[1]
    if must_hold is not None:
        hx, hy, hw, hh = must_hold
        x, y = min(x, hx), min(y, hy)
        right, bottom = max(right, hx + hw), max(bottom, hy + hh)
    bounds = tuple(round(v, 1) for v in (x, y, right - x, bottom - y))
    vi.diagram.loop_bounds = bounds  # type: ignore[assignment]
    return bounds  # type: ignore[return-value]


def resize_loop(vi: VI, bounds: Rect) -> None:
    """Store the Simulation Loop frame's new bounds (x, y, width, height)."""
    if len(bounds) != 4 or not all(isinstance(v, (int, float)) and v == v and abs(v) != float("inf") for v in bounds):
        raise EditError("the Simulation Loop needs a position and a size in pixels")
    if bounds[2] <= 0 or bounds[3] <= 0:
        raise EditError("the Simulation Loop needs a positive width and height; drag its corner outwards")
    vi.diagram.loop_bounds = tuple(round(float(v), 1) for v in bounds)


# -- wires --------------------------------------------------------------------------------------------
def connect(vi: VI, a: Endpoint, b: Endpoint, points: list[tuple[float, float]] | None = None) -> Wire:
    """Wire two terminals, as a drag from one to the other: from an output to an input whichever end
    the drag started at. Two outputs or two inputs still make a wire, drawn broken, as LabVIEW does."""
    first_is_input = _is_input(vi, a)
    second_is_output = _is_output(vi, b)
    if first_is_input and second_is_output:
        a, b = b, a
    if any({w.source, w.target} == {a, b} for w in vi.diagram.wires):
        raise EditError(f"{_end_name(vi, a)} and {_end_name(vi, b)} are wired together already; a second wire "
                        "between the same two terminals adds nothing (LabVIEW draws none), so wire another terminal")
    wire = Wire(a, b, list(points or []))
    vi.diagram.wires.append(wire)
    return wire


def _end_name(vi: VI, end: Endpoint) -> str:
    block = vi.diagram.block(end.block)
    return f"{block.name if block is not None else end.block}.{end.port}"


def connect_dangling(vi: VI, start: Endpoint, end_point: tuple[float, float]) -> Wire:
    """A wire dropped on empty diagram: it ends nowhere (broken), at that point."""
    if _is_input(vi, start):
        wire = Wire(Endpoint("", ""), start, [(float(end_point[0]), float(end_point[1]))])
    else:
        wire = Wire(start, Endpoint("", ""), [(float(end_point[0]), float(end_point[1]))])
    vi.diagram.wires.append(wire)
    return wire


def _is_input(vi: VI, end: Endpoint) -> bool:
    block = vi.diagram.block(end.block)
    return block is not None and end.port in ports(vi, block)[0]


def _is_output(vi: VI, end: Endpoint) -> bool:
    block = vi.diagram.block(end.block)
    return block is not None and end.port in ports(vi, block)[1]


def disconnect(vi: VI, indices: Iterable[int]) -> None:
    drop = set(indices)
    vi.diagram.wires[:] = [w for k, w in enumerate(vi.diagram.wires) if k not in drop]


def broken_wires(vi: VI) -> list[int]:
    """Indices of the wires that break a rule: a dangling end, a port the block lacks, a wire from
    an input or into an output, or a second source on an input (every wire into that input)."""
    d = vi.diagram
    port_cache: dict[str, tuple[list[str], list[str]]] = {}

    def block_ports(block_id: str) -> tuple[list[str], list[str]] | None:
        if block_id not in port_cache:
            block = d.block(block_id)
            if block is None:
                return None
            port_cache[block_id] = ports(vi, block)
        return port_cache[block_id]

    sources_of: dict[Endpoint, set[Endpoint]] = {}
    for w in d.wires:
        sources_of.setdefault(w.target, set()).add(w.source)
    broken = []
    for k, w in enumerate(d.wires):
        src, dst = block_ports(w.source.block), block_ports(w.target.block)
        if src is None or dst is None or w.source.port not in src[1] or w.target.port not in dst[0] \
                or len(sources_of[w.target]) > 1:
            broken.append(k)
    return broken


def remove_broken_wires(vi: VI) -> int:
    """Ctrl+B: delete every broken wire; how many went."""
    broken = broken_wires(vi)
    disconnect(vi, broken)
    return len(broken)


# -- adjusting a wire's route -----------------------------------------------------------------------------------
# A wire's `points` are its bends, between the output port and the input port; a wire without any is
# routed automatically. Dragging one segment of a drawn wire (the full polyline, ports included)
# moves it sideways, as LabVIEW does, and the result becomes the wire's own bends.
Point = tuple[float, float]
WIRE_STUB = 12.0  # px: a wire still leaves (and enters) its port straight for this long after a drag


def moved_segment(polyline: list[Point], segment: int, delta: Point) -> list[Point]:
    """The bends of `polyline` (port to port) after its segment number `segment` (from point
    `segment` to the next) is dragged by `delta`: a horizontal segment moves only up or down, a
    vertical one only left or right. A segment at a port gets a short stub so the port end stays."""
    pts = [(float(x), float(y)) for x, y in polyline]
    if len(pts) < 2 or not 0 <= segment < len(pts) - 1:
        raise EditError("there is no such wire segment; drag the wire itself")
    (x0, y0), (x1, y1) = pts[segment], pts[segment + 1]
    horizontal = abs(x1 - x0) >= abs(y1 - y0)
    if segment == 0:  # keep the start at its port: a stub, then a step to the moved segment
        stub = _toward(pts[0], pts[1])
        pts[1:1] = [stub, stub]
        segment = 2
    if segment + 1 == len(pts) - 1:  # the same at the input's end
        stub = _toward(pts[-1], pts[-2])
        pts[-1:-1] = [stub, stub]
    for k in (segment, segment + 1):
        x, y = pts[k]
        pts[k] = (x, round(y + delta[1], 1)) if horizontal else (round(x + delta[0], 1), y)
    return tidy_polyline(pts)[1:-1]


def _toward(port: Point, other: Point) -> Point:
    """The point a stub's length from `port` along the segment towards `other` (at most a third of it)."""
    dx, dy = other[0] - port[0], other[1] - port[1]
    length = abs(dx) + abs(dy)  # segments are horizontal or vertical
    if length == 0:
        return port
    step = min(WIRE_STUB, length / 3) / length
    return (round(port[0] + dx * step, 1), round(port[1] + dy * step, 1))


def tidy_polyline(points: list[Point]) -> list[Point]:
    """Drop repeated points and the middle one of three on a line (the ends stay); the wire router
    (widgets/diagram/routing.py) uses it too."""
    out: list[Point] = []
    for p in points:
        if out and p == out[-1]:
            continue
        if len(out) >= 2 and (out[-2][0] == out[-1][0] == p[0] or out[-2][1] == out[-1][1] == p[1]):
            out[-1] = p
        else:
            out.append(p)
    return out


def _routable_wire(vi: VI, index: int) -> Wire:
    """The wire at `index`, if it joins two blocks (a dangling wire's points hold its loose end)."""
    if not 0 <= index < len(vi.diagram.wires):
        raise EditError("that wire is gone; click a wire on the diagram")
    wire = vi.diagram.wires[index]
    if vi.diagram.block(wire.source.block) is None or vi.diagram.block(wire.target.block) is None:
        raise EditError("this wire ends nowhere, so it has no route to adjust: wire its loose end to a terminal, "
                        "or press Ctrl+B to remove it")
    return wire


def set_wire_points(vi: VI, index: int, points: list[Point]) -> None:
    """Give the wire at `index` its own bends (the router then leaves it alone)."""
    _routable_wire(vi, index).points = [(float(x), float(y)) for x, y in points]


def clean_up_wire(vi: VI, index: int) -> None:
    """Right-click > Clean Up Wire: forget the wire's own bends, so it is routed automatically again."""
    _routable_wire(vi, index).points = []


# -- terminals created from a port (right-click > Create) ---------------------------------------------------
def create_terminal(vi: VI, end: Endpoint, kind: str) -> Block:
    """Create > Constant / Control / Indicator on a terminal: a new block wired to it, named after it."""
    block = vi.diagram.block(end.block)
    if block is None:
        raise EditError(f"there is no block {end.block!r}")
    inputs, outputs = ports(vi, block)
    x, y = block.position
    if end.port in inputs:
        if kind not in ("Constant", "Control"):
            raise EditError("an input terminal takes a constant or a control; an indicator shows an output")
        params = {"value": 0.0} if kind == "Control" else {}
        new = add_block(vi, kind, (x - 170.0, y), params, label=unique_label(vi, end.port))
        vi.diagram.wires.append(Wire(Endpoint(new.id, ports(vi, new)[1][0]), end))
    elif end.port in outputs:
        if kind != "Indicator":
            raise EditError("an output terminal shows on an indicator; constants and controls feed inputs")
        new = add_block(vi, kind, (x + 170.0, y), {}, label=unique_label(vi, end.port))
        vi.diagram.wires.append(Wire(end, Endpoint(new.id, "in")))
    else:
        raise EditError(f"{block.name} has no terminal {end.port!r}")
    return new


def unique_label(vi: VI, name: str) -> str:
    """`name`, or `name 2`, `name 3`... whichever no block of the VI is labelled yet."""
    taken = {b.name for b in vi.diagram.blocks}
    if name not in taken:
        return name
    n = 2
    while f"{name} {n}" in taken:
        n += 1
    return f"{name} {n}"


# -- copy and paste ----------------------------------------------------------------------------------------------
def copy_fragment(vi: VI, block_ids: Iterable[str]) -> str:
    """The selected blocks and the wires between them, as JSON text for the clipboard."""
    from labpanel.engines.diagram.vifile import _block_json, _wire_json

    ids = set(block_ids)
    blocks = [_block_json(b) for b in vi.diagram.blocks if b.id in ids]
    wires = [_wire_json(w) for w in vi.diagram.wires if w.source.block in ids and w.target.block in ids]
    # The folder that relative file paths (a subsystem's VI, a controller's .fis) are relative to,
    # so a paste into a VI in another folder can rebase them.
    return json.dumps({"format": FRAGMENT_FORMAT, "folder": str(vi.folder.resolve()), "blocks": blocks,
                       "wires": wires}, ensure_ascii=False)


def _file_param_names(block_type: str) -> list[str]:
    """The parameters of a block type holding a file path relative to its VI's folder."""
    kind = get_block_type(block_type)
    names = list(kind.file_params) if kind is not None else []
    if block_type == "Subsystem" and "path" not in names:
        names.append("path")
    return names


def _moved_path(value: Any, old_folder: Path, new_folder: Path | None) -> Any:
    """A relative file path from `old_folder`, rewritten to reach the same file from `new_folder`
    (absolute when there is no new folder yet, an unsaved VI, or no relative path leads there)."""
    if not isinstance(value, str) or not value or Path(value).is_absolute():
        return value
    target = (old_folder / value).resolve()
    if new_folder is None:
        return str(target)
    try:
        return os.path.relpath(target, new_folder.resolve()).replace(os.sep, "/")
    except ValueError:  # another drive (Windows): no relative path leads there
        return str(target)


def _rebase_files(vi: VI, block: Block, source_folder: Path) -> None:
    """Make a pasted block's relative file paths point, from `vi`'s folder, at the files they named from
    the folder it was copied in."""
    for name in _file_param_names(block.type):
        if name in block.params:
            block.params[name] = _moved_path(block.params[name], source_folder, vi.folder if vi.path else None)


def relocate_files(vi: VI, new_folder: Path) -> None:
    """Save As into another folder: every relative file path of the VI's blocks (subsystems, .fis
    files) re-pointed so it reaches the same file from `new_folder`."""
    old_folder = vi.folder
    for block in vi.diagram.blocks:
        for name in _file_param_names(block.type):
            if name in block.params:
                block.params[name] = _moved_path(block.params[name], old_folder, new_folder)


def relocate_snapshot(state: dict[str, Any], old_folder: Path, new_folder: Path) -> None:
    """`relocate_files` for a snapshot (undo history), in place."""
    for data in state["diagram"].get("blocks", []):
        params = data.get("params") or {}
        for name in _file_param_names(data.get("type", "")):
            if name in params:
                params[name] = _moved_path(params[name], old_folder, new_folder)


def paste_fragment(vi: VI, text: str, offset: tuple[float, float] = (30.0, 30.0)) -> list[str]:
    """Paste blocks copied by `copy_fragment` (new ids, shifted by `offset`); the new ids. Anything that
    is not such a fragment raises EditError and changes nothing."""
    from labpanel.engines.diagram.vifile import VIFormatError, fragment_from_json

    try:
        data = json.loads(text)
    except (ValueError, RecursionError):
        raise EditError("the clipboard holds no LabPanel blocks") from None
    if not isinstance(data, dict) or data.get("format") != FRAGMENT_FORMAT:
        raise EditError("the clipboard holds no LabPanel blocks")
    try:
        blocks, wires = fragment_from_json(data.get("blocks"), data.get("wires", []), "clipboard")
    except VIFormatError as exc:
        raise EditError(f"the clipboard's blocks cannot be pasted: {exc}") from None
    if any(get_block_type(b.type) is None for b in blocks):
        raise EditError("the clipboard names a block type this LabPanel does not have")
    folder = data.get("folder")
    if isinstance(folder, str) and folder and Path(folder).is_absolute():
        for b in blocks:
            _rebase_files(vi, b, Path(folder))
    renamed: dict[str, str] = {}
    for b in blocks:
        new = add_block(vi, b.type, (b.position[0] + offset[0], b.position[1] + offset[1]), b.params, b.label)
        if new.type in ("Control", "Indicator", "Chart") and b.label:
            new.label = _unique_label_except(vi, b.label, new.id)
        renamed[b.id] = new.id
    for w in wires:
        if w.source.block in renamed and w.target.block in renamed:
            vi.diagram.wires.append(Wire(Endpoint(renamed[w.source.block], w.source.port),
                                         Endpoint(renamed[w.target.block], w.target.port),
                                         [(x + offset[0], y + offset[1]) for x, y in w.points]))
    return list(renamed.values())


def _unique_label_except(vi: VI, name: str, own: str) -> str:
    taken = {b.name for b in vi.diagram.blocks if b.id != own}
    if name not in taken:
        return name
    n = 2
    while f"{name} {n}" in taken:
        n += 1
    return f"{name} {n}"


# -- Create Simulation Subsystem ---------------------------------------------------------------------------------
@dataclass
class SubsystemResult:
    block: Block  # the new Subsystem block in the parent
    sub_vi: VI  # the new sub-VI (already written to its path)
    inputs: list[str]
    outputs: list[str]


def check_subsystem_selection(vi: VI, block_ids: Iterable[str]) -> list[str]:
    """The selected block ids, in diagram order, if they can become a subsystem; EditError says why not."""
    ids = [b.id for b in vi.diagram.blocks if b.id in set(block_ids)]
    if not ids:
        raise EditError("select the blocks to put into the subsystem first (drag a box around them)")
    inside = set(ids)
    d = vi.diagram
    # A broken wire at the selection (a dangling end, output to output, input to input, two sources)
    # carries no signal, so it cannot be a port: made one, it invents a control or indicator the
    # student never asked for, named after nothing ("signal"); moved inside, it hides the error in a
    # file the student is not looking at. A LabVIEW user expects the edit to leave the diagram as it
    # was and say what to fix, so it is refused; Ctrl+B removes broken wires in one keystroke.
    attached = [k for k in broken_wires(vi) if d.wires[k].source.block in inside or d.wires[k].target.block in inside]
    if attached:
        many = len(attached) != 1
        raise EditError(f"the selection has {len(attached)} broken wire{'s' if many else ''} attached (shown "
                        f"dashed red) and a broken wire cannot become a subsystem terminal: press Ctrl+B to remove "
                        f"broken wires (or wire {'their' if many else 'its'} loose ends to terminals), then create "
                        "the subsystem again")
    return ids


def create_subsystem(vi: VI, block_ids: Iterable[str], path: str | os.PathLike[str], name: str = "",
                     write: bool = True) -> SubsystemResult:
    """Move the selected blocks into a new VI saved at `path` and put a Subsystem block in their place.

    Wires that entered the selection become Controls of the sub-VI (one per outside source, named
    after it), wires that left it become Indicators (one per inside source); the parent's wires are
    re-attached to the new block's ports of those names. Controls and Indicators inside the
    selection stay what they are, so they too are ports. The parent refers to the sub-VI by a path
    relative to its own folder. Flattening gives the same diagram, so a run gives the same result.
    """
    from labpanel.engines.diagram.vifile import save

    ids = check_subsystem_selection(vi, block_ids)
    inside = set(ids)
    d = vi.diagram
    path = Path(path)
    sub_blocks = [copy.deepcopy(b) for b in d.blocks if b.id in inside]
    xs = [b.position[0] for b in sub_blocks]
    ys = [b.position[1] for b in sub_blocks]
    left, top = min(xs), min(ys)
    shift_x, shift_y = 200.0 - left, 80.0 - top  # inside the sub-VI's loop, right of the new controls
    for b in sub_blocks:
        b.position = (b.position[0] + shift_x, b.position[1] + shift_y)
        if b.type == "Subsystem" and isinstance(b.params.get("path"), str) and b.params["path"]:
            # nested: keep pointing at the same file from the sub-VI's folder
            target = (vi.folder / b.params["path"]).resolve()
            b.params["path"] = os.path.relpath(target, path.parent.resolve()).replace(os.sep, "/")
    sub = VI(name=name or path.stem, diagram=Diagram(blocks=sub_blocks), simulation=copy.deepcopy(vi.simulation))
    taken = {b.name for b in sub_blocks}

    def fresh(label: str, suffix: str = "") -> str:
        label = label.replace(".", " ").strip() or "signal"
        out, n = label, 2
        if out in taken and suffix:
            out = f"{label} {suffix}"
        while out in taken:
            out, n = f"{label} {n}", n + 1
        taken.add(out)
        return out

    def source_name(end: Endpoint) -> str:
        block = d.block(end.block)
        if block is None:
            return end.port
        outs = ports(vi, block)[1]
        return block.name if len(outs) <= 1 else f"{block.name} {end.port}"

    in_names: dict[Endpoint, str] = {}
    out_names: dict[Endpoint, str] = {}
    parent_wires: list[Wire] = []
    sub_wires: list[Wire] = []
    n_in = n_out = 0
    for w in d.wires:
        s_in, t_in = w.source.block in inside, w.target.block in inside
        if s_in and t_in:
            sub_wires.append(Wire(w.source, w.target, [(x + shift_x, y + shift_y) for x, y in w.points]))
        elif t_in:  # entering: a control in the sub-VI
            if w.source not in in_names:
                label = fresh(source_name(w.source))
                in_names[w.source] = label
                cid = sub.diagram.new_id("in")
                sub.diagram.add(Block(cid, "Control", {"value": 0.0}, (40.0, 80.0 + 70.0 * n_in), label))
                n_in += 1
            control = next(b for b in sub.diagram.blocks if b.type == "Control" and b.label == in_names[w.source])
            sub_wires.append(Wire(Endpoint(control.id, "value"), w.target))
        elif s_in:  # leaving: an indicator in the sub-VI
            if w.source not in out_names:
                label = fresh(source_name(w.source), "out")
                out_names[w.source] = label
                iid = sub.diagram.new_id("out")
                right = max(b.position[0] for b in sub_blocks) + 180.0
                sub.diagram.add(Block(iid, "Indicator", {}, (right, 80.0 + 70.0 * n_out), label))
                n_out += 1
                sub_wires.append(Wire(w.source, Endpoint(iid, "in")))
        else:
            parent_wires.append(w)
    sub.diagram.wires = sub_wires
    width = max(b.position[0] for b in sub.diagram.blocks) + 200.0
    height = max(b.position[1] for b in sub.diagram.blocks) + 120.0
    sub.diagram.loop_bounds = (20.0, 20.0, max(760.0, width), max(420.0, height))
    y = 20.0
    for b in sub.diagram.blocks:
        kind = get_block_type(b.type)
        if kind is not None and kind.panel_kind:
            chart = kind.panel_kind == "chart"
            sub.panel.items.append(PanelItem(b.id, (20.0 if not chart else 200.0, y),
                                             (560.0, 270.0) if chart else (160.0, 50.0)))
            y += 290.0 if chart else 70.0
    if write:
        save(sub, path)
    else:
        sub.path = path.resolve()
    # the parent: the Subsystem block in place of the selection
    rel = os.path.relpath(path.resolve(), vi.folder.resolve()).replace(os.sep, "/")
    block = Block(d.new_id("subsystem"), "Subsystem", {"path": rel}, (left, top), name or path.stem)
    vi.panel.items[:] = [i for i in vi.panel.items if i.id not in inside]
    d.blocks[:] = [b for b in d.blocks if b.id not in inside]
    d.blocks.append(block)
    # A crossing wire now ends at the new block's port, not where its bends led: it is routed afresh.
    for w in d.wires:
        s_in, t_in = w.source.block in inside, w.target.block in inside
        if t_in and not s_in:
            wire = Wire(w.source, Endpoint(block.id, in_names[w.source]))
            if not any(p.source == wire.source and p.target == wire.target for p in parent_wires):
                parent_wires.append(wire)
        elif s_in and not t_in:
            parent_wires.append(Wire(Endpoint(block.id, out_names[w.source]), w.target))
    d.wires[:] = parent_wires
    inputs, outputs = subsystem_ports(sub)
    return SubsystemResult(block, sub, inputs, outputs)


def subsystem_path_for(vi: VI, stem: str = "subsystem") -> Path:
    """A free file name beside the VI for a new subsystem: '<vi> subsystem N.lpvi'."""
    base = vi.path.stem if vi.path else vi.name
    n = 1
    while True:
        candidate = vi.folder / f"{base} {stem} {n}.lpvi"
        if not candidate.exists():
            return candidate
        n += 1


__all__ = ["ALIGNMENTS", "DISTRIBUTIONS", "MIME_TYPE", "MIN_LOOP_SIZE", "add_block", "align_blocks",
           "aligned_positions", "broken_wires", "check_subsystem_selection", "clamped_loop_bounds", "clean_up_wire", "connect",
           "connect_dangling", "copy_fragment", "create_subsystem", "create_terminal", "disconnect",
           "distribute_blocks", "distributed_positions", "EditError", "move_blocks", "moved_segment",
           "paste_fragment", "place_loop", "ports", "relocate_files", "relocate_snapshot", "remove_blocks", "remove_broken_wires", "resize_loop", "restore", "set_params",
           "set_wire_points", "snapshot", "tidy_polyline", "subsystem_path_for", "SubsystemResult"]
