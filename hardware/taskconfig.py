"""A task's configuration as plain data, and the session protocol every backend implements.

`hardware.task.Task` builds and validates a `TaskConfig`; at start it hands it to the backend
that owns the device (`sim` or `nidaqmx`), which returns a `Session` doing the actual I/O.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Protocol

import numpy as np

from labpanel.hardware.device import ChannelKind, DeviceInfo, SampleMode, TerminalConfig, VoltageRange


@dataclass(frozen=True)
class ChannelConfig:
    """One virtual channel: an analog channel, or one or more digital lines read as one."""

    kind: ChannelKind
    physical: tuple[str, ...]
    name: str
    min_val: float = -10.0
    max_val: float = 10.0
    device_range: VoltageRange | None = None  # the hardware range that covers min..max
    terminal_config: TerminalConfig = TerminalConfig.DEFAULT


@dataclass
class TimingConfig:
    mode: SampleMode = SampleMode.ON_DEMAND
    rate: float = 1000.0
    samples_per_channel: int = 1000


@dataclass
class TaskConfig:
    name: str
    device: DeviceInfo
    kind: ChannelKind
    channels: list[ChannelConfig] = field(default_factory=list)
    timing: TimingConfig = field(default_factory=TimingConfig)
    input_buffer_size: int | None = None

    @property
    def physical_channels(self) -> list[str]:
        return [p for ch in self.channels for p in ch.physical]

    def default_buffer_size(self) -> int:
        """DAQmx's automatic input buffer per channel, by rate; never smaller than a finite run."""
        if self.input_buffer_size:
            return self.input_buffer_size
        if self.timing.mode is SampleMode.FINITE:
            return self.timing.samples_per_channel
        rate = self.timing.rate
        automatic = 1_000 if rate <= 100 else 10_000 if rate <= 10_000 else 100_000 if rate <= 1_000_000 else 1_000_000
        return max(automatic, self.timing.samples_per_channel)


class Session(Protocol):
    """What a backend does for a started task. Arrays are (physical channels or lines, samples)."""

    warnings: list[str]
    overrange: set[str]

    def start(self) -> None: ...
    def stop(self) -> None: ...
    def close(self) -> None: ...
    def read(self, samples_per_channel: int, timeout: float) -> np.ndarray: ...
    def write(self, data: np.ndarray, timeout: float) -> int: ...
    def is_done(self) -> bool: ...
    def set_every_n(self, n: int, callback: Callable[[int], None]) -> None: ...

    @property
    def samples_acquired(self) -> int: ...
