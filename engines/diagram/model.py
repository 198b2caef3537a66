"""The VI as plain data: blocks, wires, the Simulation Loop, and the front panel's placements.

A control, indicator or chart is one object seen twice: a terminal block on the diagram (its
parameters hold the value, the data range, the chart's history and axis ranges) and a panel item
with the same id holding where it sits on the front panel.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from labpanel.engines.sim.params import SimulationParams


# A block id: letters, digits, '_' and '-' (no '.', which separates the port, nor '/', which
# separates subsystem levels; nothing that could break the generated kernel's text).
BLOCK_ID = re.compile(r"^\w[\w-]*$")


def valid_block_id(block_id: object) -> bool:
    return isinstance(block_id, str) and BLOCK_ID.fullmatch(block_id) is not None


@dataclass
class Block:
    id: str
    type: str
    params: dict[str, Any] = field(default_factory=dict)
    position: tuple[float, float] = (0.0, 0.0)
    label: str = ""  # the name shown; for controls, indicators and charts, the panel label

    @property
    def name(self) -> str:
        return self.label or self.id


@dataclass(frozen=True)
class Endpoint:
    block: str
    port: str

    def __str__(self) -> str:
        return f"{self.block}.{self.port}"


@dataclass
class Wire:
    source: Endpoint  # an output port
    target: Endpoint  # an input port
    points: list[tuple[float, float]] = field(default_factory=list)  # routing bends, for the editor


@dataclass
class Diagram:
    blocks: list[Block] = field(default_factory=list)
    wires: list[Wire] = field(default_factory=list)
    # The Simulation Loop frame on the diagram: x, y, width, height; None before one is placed
    # (a new VI, as in LabVIEW, where the student places the loop first: manual Step 3).
    loop_bounds: tuple[float, float, float, float] | None = (20.0, 20.0, 760.0, 420.0)

    def block(self, block_id: str) -> Block | None:
        return next((b for b in self.blocks if b.id == block_id), None)

    def add(self, block: Block) -> Block:
        self.blocks.append(block)
        return block

    def connect(self, source: str, target: str) -> Wire:
        """Wire 'block.port' to 'block.port' (the port name may itself contain dots)."""
        wire = Wire(_endpoint(source), _endpoint(target))
        self.wires.append(wire)
        return wire

    def new_id(self, stem: str) -> str:
        taken = {b.id for b in self.blocks}
        stem = "".join(c if c.isalnum() or c == "_" else "_" for c in stem) or "block"
        n = 1
        while f"{stem}{n}" in taken:
            n += 1
        return f"{stem}{n}"


def _endpoint(text: str) -> Endpoint:
    block, _, port = text.partition(".")
    return Endpoint(block, port)


@dataclass
class PanelItem:
    id: str  # the id of the terminal block it shows
    position: tuple[float, float] = (0.0, 0.0)
    size: tuple[float, float] | None = None


@dataclass
class Panel:
    items: list[PanelItem] = field(default_factory=list)
    size: tuple[float, float] = (800.0, 600.0)

    def item(self, item_id: str) -> PanelItem | None:
        return next((i for i in self.items if i.id == item_id), None)


@dataclass
class VI:
    name: str = "Untitled"
    description: str = ""
    diagram: Diagram = field(default_factory=Diagram)
    panel: Panel = field(default_factory=Panel)
    simulation: SimulationParams = field(default_factory=SimulationParams)
    # Where the VI was loaded from; subsystem paths are relative to its folder. Not saved.
    path: Path | None = field(default=None, compare=False)
    # Files and folders outside its folder that the user allowed it to read (engines.userfiles). Not saved.
    allowed_paths: tuple[Path, ...] = field(default=(), compare=False)
    # An embedded subsystem's VI (its path is only where its files resolve). Not saved.
    embedded: bool = field(default=False, compare=False)

    @property
    def folder(self) -> Path:
        return self.path.parent if self.path else Path.cwd()
