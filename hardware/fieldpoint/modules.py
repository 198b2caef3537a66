"""The cFP I/O modules LabPanel simulates and names, and the `--modules` spec that fills a backplane.

Ranges follow NI's module data: each module's channels select one range from its list, by
index (the range code of the address map). Inputs read up to 5 % beyond a range's ends, as the
modules' over-ranging allows; past that the reading clips and the status says over/under range.
"""
from __future__ import annotations

from dataclasses import dataclass

from labpanel.hardware.errors import ConfigurationError


@dataclass(frozen=True)
class Range:
    name: str
    low: float
    high: float
    unit: str


@dataclass(frozen=True)
class ModuleType:
    model: str  # e.g. "cFP-AI-110"
    code: int  # the number in the model name, as the module-code register holds it
    kind: str  # "ai", "ao", "di", "do", "tc"
    channels: int
    ranges: tuple[Range, ...]
    default_range: int = 0
    description: str = ""

    @property
    def is_input(self) -> bool:
        return self.kind in ("ai", "di", "tc")

    @property
    def analog(self) -> bool:
        return self.kind in ("ai", "ao", "tc")


_V, _MA, _C = "V", "mA", "°C"
AI_110 = ModuleType("cFP-AI-110", 110, "ai", 8, (
    Range("±10 V", -10.0, 10.0, _V), Range("±5 V", -5.0, 5.0, _V), Range("±1 V", -1.0, 1.0, _V),
    Range("±300 mV", -0.3, 0.3, _V), Range("±60 mV", -0.06, 0.06, _V), Range("0-10 V", 0.0, 10.0, _V),
    Range("0-5 V", 0.0, 5.0, _V), Range("0-1 V", 0.0, 1.0, _V), Range("0-20 mA", 0.0, 20.0, _MA),
    Range("4-20 mA", 4.0, 20.0, _MA), Range("±20 mA", -20.0, 20.0, _MA),
), description="8-channel 16-bit analog input")
AO_210 = ModuleType("cFP-AO-210", 210, "ao", 4, (Range("0-10 V", 0.0, 10.2, _V),),
                    description="4-channel 12-bit voltage output, 0 to 10.2 V")
DI_300 = ModuleType("cFP-DI-300", 300, "di", 8, (Range("24 V sinking", 0.0, 1.0, ""),),
                    description="8-channel 24 V sinking digital input")
DO_400 = ModuleType("cFP-DO-400", 400, "do", 8, (Range("24 V sourcing", 0.0, 1.0, ""),),
                    description="8-channel 2 A sourcing digital output")
TC_120 = ModuleType("cFP-TC-120", 120, "tc", 8, (
    Range("J", -210.0, 1200.0, _C), Range("K", -270.0, 1372.0, _C), Range("T", -270.0, 400.0, _C),
    Range("E", -270.0, 1000.0, _C), Range("N", -270.0, 1300.0, _C), Range("R", -50.0, 1768.0, _C),
    Range("S", -50.0, 1768.0, _C), Range("B", 0.0, 1820.0, _C),
), default_range=1, description="8-channel thermocouple input with open-thermocouple detection")

MODULE_TYPES = {m.model: m for m in (AI_110, AO_210, DI_300, DO_400, TC_120)}
MODULES_BY_CODE = {m.code: m for m in MODULE_TYPES.values()}
OVERRANGE_FRACTION = 0.05
DEFAULT_SPEC = "AI-110,AO-210,DI-300,DO-400,TC-120"


def module_type(name: str) -> ModuleType:
    """'cFP-AI-110', 'AI-110' or 'ai110' -> the module type; unknown names list the known ones."""
    key = name.strip().upper().replace("_", "-")
    key = key if key.startswith("CFP-") else f"CFP-{key}"
    for model, module in MODULE_TYPES.items():
        if model.upper() == key or model.upper().replace("-", "") == key.replace("-", ""):
            return module
    raise ConfigurationError(f"module {name!r} is not simulated; choose from {', '.join(MODULE_TYPES)}")


def parse_modules(spec: str) -> dict[int, ModuleType]:
    """`"AI-110,AO-210"` fills slots 1, 2; `"1:AI-110,3:TC-120"` places modules in given slots."""
    from labpanel.hardware.fieldpoint.address_map import MAX_SLOTS

    slots: dict[int, ModuleType] = {}
    next_slot = 1
    items = [item.strip() for item in spec.split(",") if item.strip()]
    if not items:
        raise ConfigurationError(f"module spec {spec!r} names no module; e.g. {DEFAULT_SPEC!r} or '1:AI-110,2:TC-120'")
    for item in items:
        if ":" in item:
            slot_text, name = (part.strip() for part in item.split(":", 1))
            if not slot_text.isdigit():
                raise ConfigurationError(f"slot {slot_text!r} in {item!r} is not a number; write SLOT:MODULE, e.g. '2:AO-210'")
            slot = int(slot_text)
        else:
            slot, name = next_slot, item
        if not 1 <= slot <= MAX_SLOTS:
            raise ConfigurationError(f"slot {slot} in {item!r} does not exist; a cFP-1808 backplane has slots 1 to {MAX_SLOTS}")
        if slot in slots:
            raise ConfigurationError(f"slot {slot} is given twice in {spec!r}; put one module per slot")
        slots[slot] = module_type(name)
        next_slot = slot + 1
    return dict(sorted(slots.items()))
