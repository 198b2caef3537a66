"""Point names as LabPanel writes them: `cFP-AI-110@1/ch0` is channel 0 of the cFP-AI-110 in slot 1."""
from __future__ import annotations

import re
from dataclasses import dataclass

from labpanel.hardware.errors import FieldPointError
from labpanel.hardware.fieldpoint.modules import ModuleType

_POINT = re.compile(r"^(?P<model>[A-Za-z0-9-]+)@(?P<slot>\d+)/ch(?P<channel>\d+)$")


@dataclass(frozen=True)
class Point:
    slot: int
    channel: int
    module: ModuleType

    @property
    def name(self) -> str:
        return point_name(self.module, self.slot, self.channel)


def point_name(module: ModuleType, slot: int, channel: int) -> str:
    return f"{module.model}@{slot}/ch{channel}"


def resolve_point(name: str, slots: dict[int, ModuleType]) -> Point:
    """Check a point name against the backplane; the error lists what the slot does hold."""
    match = _POINT.match(name.strip())
    backplane = ", ".join(f"{m.model}@{s}" for s, m in slots.items()) or "no modules"
    if not match:
        raise FieldPointError(f"point {name!r} is not written MODULE@SLOT/chN, e.g. 'cFP-AI-110@1/ch0'; modules: {backplane}")
    slot, channel = int(match["slot"]), int(match["channel"])
    module = slots.get(slot)
    if module is None:
        raise FieldPointError(f"slot {slot} is empty; modules: {backplane}")
    if module.model.casefold() != match["model"].casefold():
        raise FieldPointError(f"slot {slot} holds {module.model}, not {match['model']}; write {module.model}@{slot}/ch{channel}")
    if channel >= module.channels:
        raise FieldPointError(f"{module.model}@{slot} has channels ch0 to ch{module.channels - 1}; got ch{channel}")
    return Point(slot, channel, module)
