"""Which DAQ devices there are: the simulated myDAQ (always) and any NI-DAQmx device.

`list_devices()` lists both; `driver_note()` is the one plain line to show when the NI-DAQmx
driver is missing. `find_device(name)` resolves a task's device to its backend.
"""
from __future__ import annotations

from typing import Protocol

from labpanel.hardware.device import DeviceInfo
from labpanel.hardware.errors import ConfigurationError
from labpanel.hardware.taskconfig import Session, TaskConfig


class Backend(Protocol):
    name: str

    def devices(self) -> list[DeviceInfo]: ...
    def open_session(self, config: TaskConfig) -> Session: ...


def backends() -> list[Backend]:
    """The simulated backend first, then the real driver."""
    from labpanel.hardware.daqmx.backend import daqmx_backend
    from labpanel.hardware.sim.session import SimBackend

    return [SimBackend(), daqmx_backend()]


def list_devices() -> list[DeviceInfo]:
    """Every simulated and real device with its capabilities."""
    return [info for backend in backends() for info in backend.devices()]


def driver_note() -> str | None:
    """One plain line when the NI-DAQmx driver is not usable, else None."""
    from labpanel.hardware.daqmx.backend import daqmx_backend

    return daqmx_backend().status_note()


def find_device(name: str) -> tuple[DeviceInfo, Backend]:
    """The device called `name` (case-insensitive) and the backend that drives it."""
    seen: list[str] = []
    for backend in backends():
        for info in backend.devices():
            if info.name.casefold() == name.casefold():
                return info, backend
            seen.append(info.name)
    note = driver_note()
    hint = f" ({note})" if note else ""
    raise ConfigurationError(f"no device called {name!r}; devices here: {', '.join(seen)}{hint}")
