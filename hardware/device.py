"""What a DAQ device offers: the plain description discovery returns and tasks validate against.

Names follow NI-DAQmx: timing modes as the DAQ Assistant shows them ("1 Sample (On Demand)",
"N Samples", ...), terminal configurations as in MAX, physical channels as `myDAQ1/ai0`.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from labpanel.hardware.errors import ConfigurationError


class _Choice(str, Enum):
    """A string enum that parses the user's spelling and lists the valid choices when it cannot."""

    @classmethod
    def parse(cls, value: "str | _Choice") -> "_Choice":
        if isinstance(value, cls):
            return value
        wanted = str(value).strip().casefold()
        for member in cls:
            if wanted in (member.value.casefold(), member.name.casefold(), *member.aliases()):
                return member
        choices = ", ".join(f'"{m.value}"' for m in cls)
        raise ConfigurationError(f"{cls.label()} {value!r} is not known; choose one of {choices}")

    def aliases(self) -> tuple[str, ...]:
        return ()

    @classmethod
    def label(cls) -> str:
        return cls.__name__


class SampleMode(_Choice):
    """The DAQ Assistant's acquisition modes."""

    ON_DEMAND = "1 Sample (On Demand)"
    HW_TIMED_SINGLE_POINT = "1 Sample (HW Timed)"
    FINITE = "N Samples"
    CONTINUOUS = "Continuous Samples"

    def aliases(self) -> tuple[str, ...]:
        return {
            "ON_DEMAND": ("on demand", "on-demand"),
            "HW_TIMED_SINGLE_POINT": ("hw timed", "hw_timed_single_point"),
            "FINITE": ("finite", "n"),
            "CONTINUOUS": ("continuous",),
        }[self.name]

    @property
    def hardware_timed(self) -> bool:
        return self is not SampleMode.ON_DEMAND

    @property
    def buffered(self) -> bool:
        return self in (SampleMode.FINITE, SampleMode.CONTINUOUS)

    @classmethod
    def label(cls) -> str:
        return "timing mode"


class TerminalConfig(_Choice):
    """Analog-input terminal configurations, as MAX names them."""

    DEFAULT = "Default"
    DIFFERENTIAL = "Differential"
    RSE = "RSE"
    NRSE = "NRSE"
    PSEUDO_DIFFERENTIAL = "Pseudodifferential"

    def aliases(self) -> tuple[str, ...]:
        return {"DIFFERENTIAL": ("diff",), "PSEUDO_DIFFERENTIAL": ("pseudo_diff",)}.get(self.name, ())

    @classmethod
    def label(cls) -> str:
        return "terminal configuration"


class ChannelKind(str, Enum):
    """The four channel types a task can hold (one type per task, as in DAQmx)."""

    AI = "analog input"
    AO = "analog output"
    DI = "digital input"
    DO = "digital output"


VoltageRange = tuple[float, float]


def format_range(voltage_range: VoltageRange) -> str:
    low, high = voltage_range
    if low == -high:
        return f"±{high:g} V"
    return f"{low:g} to {high:g} V"


@dataclass(frozen=True)
class DeviceInfo:
    """A device and its capabilities, as discovery lists it."""

    name: str
    product_type: str
    backend: str  # "sim" or "nidaqmx"
    ai_channels: tuple[str, ...] = ()
    ao_channels: tuple[str, ...] = ()
    dio_lines: tuple[str, ...] = ()
    ai_ranges: tuple[VoltageRange, ...] = ()
    ao_ranges: tuple[VoltageRange, ...] = ()
    ai_terminal_configs: tuple[TerminalConfig, ...] = (TerminalConfig.DIFFERENTIAL,)
    ai_max_rate: float = 0.0  # samples/s per channel
    ai_max_aggregate_rate: float = 0.0  # samples/s summed over channels
    ao_max_rate: float = 0.0
    ai_resolution_bits: int = 16
    dio_hardware_timed: bool = False
    notes: tuple[str, ...] = field(default=())

    @property
    def simulated(self) -> bool:
        return self.backend == "sim"

    def summary_lines(self) -> list[str]:
        """Human-readable capability lines for `labpanel daq list` and the app's device dialog."""
        kind = "simulated" if self.simulated else "NI-DAQmx"
        lines = [f"{self.name}  {self.product_type} ({kind})"]
        if self.ai_channels:
            ranges = ", ".join(format_range(r) for r in self.ai_ranges)
            configs = ", ".join(c.value for c in self.ai_terminal_configs)
            lines.append(
                f"  analog in : {', '.join(self.ai_channels)}; ranges {ranges}; "
                f"{self.ai_resolution_bits}-bit; up to {self.ai_max_rate:g} S/s per channel "
                f"({self.ai_max_aggregate_rate:g} S/s total); {configs}"
            )
        if self.ao_channels:
            ranges = ", ".join(format_range(r) for r in self.ao_ranges)
            lines.append(f"  analog out: {', '.join(self.ao_channels)}; ranges {ranges}; up to {self.ao_max_rate:g} S/s")
        if self.dio_lines:
            timing = "hardware-timed" if self.dio_hardware_timed else "software-timed"
            lines.append(f"  digital   : {self.dio_lines[0]} .. {self.dio_lines[-1].rsplit('/', 1)[-1]} ({len(self.dio_lines)} lines, {timing})")
        lines.extend(f"  note      : {note}" for note in self.notes)
        return lines
