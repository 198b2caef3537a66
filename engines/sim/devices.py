"""Device blocks in a run: the seam between the engine and the hardware layer.

A block whose class names a `device` family (the DAQ Assistant blocks: "DAQ"; the FieldPoint I/O
points: "FieldPoint") trades values with a device between chunks: inputs are read before each
chunk and pushed into the run (`Simulation.set`, no recompile), outputs are written after it.
The engine sits below hardware/ and never imports it, so it asks a *device provider* per family:

    provider(sim, nodes, on_warning) -> DeviceSession

Where the providers come from, first match wins:

1. `devices=` given to the run: a mapping family -> provider (a test's fake bench, a script's own
   device; `devices={}` runs no device at all, so a VI with device blocks is refused);
2. `register_device_provider(family, provider)` in this process;
3. the `labpanel.devices` entry points of the installed package: pyproject.toml declares
   hardware.hil's providers (the simulated myDAQ, NI-DAQmx when present, FieldPoint over Modbus/TCP),
   so `labpanel.engines.sim.simulate()` from a script runs a myDAQ VI as `labpanel run` does.

A VI whose family has no provider, or whose device refuses a channel, is refused before its first
step with a message naming the block (`DeviceUnavailable`): it never runs on zeros.
"""
from __future__ import annotations

import threading
from importlib.metadata import entry_points
from typing import TYPE_CHECKING, Any, Callable, Iterable, Mapping, Protocol

from labpanel.engines.sim.results import Chunk, DeviceUnavailable

if TYPE_CHECKING:
    from labpanel.engines.diagram import Analysis, Node

ENTRY_POINT_GROUP = "labpanel.devices"


class DeviceSession(Protocol):
    """One family's devices for one run (hardware.hil.HardwareLoop is the installed one)."""

    def open(self) -> None:
        """Connect every block's channel; raise DeviceUnavailable naming the block that cannot be."""

    def read_inputs(self) -> None:
        """Before each chunk: read every input once and hand it to the run (`sim.set(block_id, value)`)."""

    def write_outputs(self, chunk: Chunk) -> None:
        """After each chunk: write the last value each output block recorded in it."""

    def close(self) -> None:
        """Release every channel; called once, whatever ended the run."""


DeviceProvider = Callable[[Any, list["Node"], Callable[[str], None]], DeviceSession]

_registered: dict[str, DeviceProvider] = {}
_installed: dict[str, Any] | None = None
_lock = threading.Lock()


def register_device_provider(family: str, provider: DeviceProvider) -> None:
    """Provide `family`'s devices to every run of this process that is not given `devices=`."""
    with _lock:
        _registered[family] = provider


def device_nodes(analysis: "Analysis") -> dict[str, list["Node"]]:
    """The blocks that need a device, by family, in the model's order."""
    found: dict[str, list[Node]] = {}
    for node_id in analysis.order or list(analysis.nodes):
        node = analysis.nodes[node_id]
        if node.kind.device:
            found.setdefault(node.kind.device, []).append(node)
    return found


def _installed_entry_points() -> dict[str, Any]:
    global _installed
    with _lock:
        if _installed is None:
            _installed = {ep.name: ep for ep in entry_points(group=ENTRY_POINT_GROUP)}
        return _installed


def providers_for(families: Iterable[str], nodes: Mapping[str, list["Node"]],
                  devices: Mapping[str, DeviceProvider] | None) -> dict[str, DeviceProvider]:
    """The provider of each family, or DeviceUnavailable naming the blocks no provider serves."""
    chosen: dict[str, DeviceProvider] = {}
    for family in families:
        provider = _find(family, devices)
        if provider is None:
            blocks = nodes[family]
            named = ", ".join(repr(n.block.name) if n.block.name == n.kind.name else f"{n.block.name!r} ({n.kind.name})"
                              for n in blocks[:3]) + (f" and {len(blocks) - 3} more" if len(blocks) > 3 else "")
            how = ("this run was given no provider of them" if devices is not None else
                   "no provider of them is installed: reinstall LabPanel with its hardware layer "
                   "(pip install -e . in the repository)")
            raise DeviceUnavailable(f"the block{'s' if len(blocks) > 1 else ''} {named} read or write a {family} "
                                    f"device, and {how}; the VI is not run without them (remove the {family} "
                                    "blocks to run the model on its own)")
        chosen[family] = provider
    return chosen


def _find(family: str, devices: Mapping[str, DeviceProvider] | None) -> DeviceProvider | None:
    if devices is not None:
        return devices.get(family)
    with _lock:
        if family in _registered:
            return _registered[family]
    entry = _installed_entry_points().get(family)
    if entry is None:
        return None
    try:
        return entry.load()
    except ImportError as exc:  # a hardware layer that cannot load is as absent as none
        raise DeviceUnavailable(f"the {family} device provider ({entry.value}) cannot be loaded: {exc}") from None
