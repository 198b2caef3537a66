"""The simulated NI myDAQ: two AI, two AO, eight DIO lines, and the bench wired to them.

Figures follow the NI myDAQ user guide: AI 2 differential channels, 16-bit, ±10 V and ±2 V
ranges, 200 kS/s per channel (each input has its own ADC, so both channels sample together);
AO 2 channels, 16-bit, ±10 V, 200 kS/s; DIO 8 software-timed lines on port0. An input beyond its
range clips at the range edge, as the ADC does. `unplug()` pulls the USB cable.
"""
from __future__ import annotations

import threading
import time

import numpy as np

from labpanel.hardware.device import DeviceInfo, TerminalConfig
from labpanel.hardware.errors import DEVICE_CANNOT_BE_ACCESSED, RESOURCE_RESERVED, DaqError
from labpanel.hardware.sim.bench import VirtualBench

AI_RANGES = ((-10.0, 10.0), (-2.0, 2.0))
AO_RANGES = ((-10.0, 10.0),)
MAX_RATE = 200_000.0
RESOLUTION_BITS = 16
N_AI, N_AO, N_LINES = 2, 2, 8


def quantise(volts: np.ndarray, low: float, high: float, bits: int = RESOLUTION_BITS) -> tuple[np.ndarray, np.ndarray]:
    """Clip to [low, high] and round to the ADC's codes; returns (volts, overrange mask)."""
    lsb = (high - low) / (1 << bits)
    codes = np.rint((np.asarray(volts, dtype=float) - low) / lsb)
    over = (volts > high) | (volts < low)
    codes = np.clip(codes, 0, (1 << bits) - 1)
    return low + codes * lsb, over


class AnalogOutput:
    """One AO channel: a DC level, or a waveform played from a buffer on the device clock."""

    def __init__(self) -> None:
        self._lock = threading.Lock()
        self._level = 0.0
        self._buffer: np.ndarray | None = None
        self._rate = 0.0
        self._t_start = 0.0
        self._regenerate = True

    def set_level(self, volts: float) -> None:
        with self._lock:
            self._level, self._buffer = float(volts), None

    def play(self, samples: np.ndarray, rate: float, t_start: float, regenerate: bool) -> None:
        with self._lock:
            self._buffer = np.asarray(samples, dtype=float).copy()
            # _level stays the value before the waveform starts; a finite one then holds its last sample
            self._rate, self._t_start, self._regenerate = rate, t_start, regenerate

    def hold(self, t: float) -> None:
        """Stop a waveform; the output stays at the value it had at time t (as DAQmx leaves it)."""
        with self._lock:
            if self._buffer is not None:
                self._level = float(self._value_locked(np.array([t]))[0])
                self._buffer = None

    def voltage_at(self, times: np.ndarray) -> np.ndarray:
        with self._lock:
            return self._value_locked(np.asarray(times, dtype=float))

    def _value_locked(self, times: np.ndarray) -> np.ndarray:
        if self._buffer is None:
            return np.full(times.shape, self._level)
        index = np.floor((times - self._t_start) * self._rate).astype(np.int64)
        n = len(self._buffer)
        before = index < 0
        if self._regenerate:
            index = np.mod(index, n)
        else:
            index = np.clip(index, 0, n - 1)
        values = self._buffer[np.clip(index, 0, n - 1)]
        return np.where(before, self._level, values)


class SimulatedMyDAQ:
    """One simulated myDAQ. Thread-safe; its clock is `time.monotonic` from when it was made."""

    product_type = "NI myDAQ"

    def __init__(self, name: str = "myDAQ1") -> None:
        self.name = name
        self._epoch = time.monotonic()
        self.analog_outputs = [AnalogOutput() for _ in range(N_AO)]
        self.bench = VirtualBench(self.now, lambda i: self.analog_outputs[i], N_AI)
        self._lock = threading.Lock()
        self._plugged = True
        self._unplugged_at: float | None = None
        self._line_driven = np.zeros(N_LINES, dtype=bool)
        self._line_output = np.zeros(N_LINES, dtype=bool)
        self._reserved: dict[str, object] = {}

    def now(self) -> float:
        """Device time in seconds."""
        return time.monotonic() - self._epoch

    @property
    def info(self) -> DeviceInfo:
        return DeviceInfo(
            name=self.name, product_type=self.product_type, backend="sim",
            ai_channels=tuple(f"{self.name}/ai{i}" for i in range(N_AI)),
            ao_channels=tuple(f"{self.name}/ao{i}" for i in range(N_AO)),
            dio_lines=tuple(f"{self.name}/port0/line{i}" for i in range(N_LINES)),
            ai_ranges=AI_RANGES, ao_ranges=AO_RANGES,
            ai_terminal_configs=(TerminalConfig.DIFFERENTIAL,),
            ai_max_rate=MAX_RATE, ai_max_aggregate_rate=MAX_RATE * N_AI, ao_max_rate=MAX_RATE,
            ai_resolution_bits=RESOLUTION_BITS, dio_hardware_timed=False,
            notes=("AI0 wired to the 0-30 V power supply, AI1 to the function generator (virtual bench)",),
        )

    # --- the USB cable -------------------------------------------------------------------
    @property
    def plugged(self) -> bool:
        with self._lock:
            return self._plugged

    @property
    def unplugged_at(self) -> float | None:
        with self._lock:
            return self._unplugged_at

    def unplug(self) -> None:
        """Pull the cable: running tasks stop with -201003 and keep what they had acquired."""
        with self._lock:
            self._plugged, self._unplugged_at = False, self.now()

    def plug_in(self) -> None:
        with self._lock:
            self._plugged, self._unplugged_at = True, None

    def check_plugged(self) -> None:
        if not self.plugged:
            raise DaqError(DEVICE_CANNOT_BE_ACCESSED, unplugged_message(self.name))

    # --- resources: one timed task per subsystem, as on the real device --------------------
    def reserve(self, subsystem: str, owner: object) -> None:
        with self._lock:
            holder = self._reserved.get(subsystem)
            if holder is not None and holder is not owner:
                raise DaqError(RESOURCE_RESERVED, f"the {subsystem} of {self.name} are in use by another running task (NI error {RESOURCE_RESERVED}); stop or close that task first")
            self._reserved[subsystem] = owner

    def release(self, subsystem: str, owner: object) -> None:
        with self._lock:
            if self._reserved.get(subsystem) is owner:
                del self._reserved[subsystem]

    # --- signals ---------------------------------------------------------------------------
    def ai_voltages(self, channels: list[int], times: np.ndarray) -> np.ndarray:
        """True (unclipped) differential voltages at the inputs, shape (channels, times)."""
        return np.vstack([self.bench.source_of(ch).voltage_at(times) for ch in channels])

    def drive_lines(self, lines: list[int], levels: np.ndarray) -> None:
        self.check_plugged()
        with self._lock:
            self._line_driven[lines] = True
            self._line_output[lines] = np.asarray(levels, dtype=bool)

    def release_lines(self, lines: list[int]) -> None:
        with self._lock:
            self._line_driven[lines] = False

    def read_lines(self, lines: list[int]) -> np.ndarray:
        """Line levels: what a task drives, else what the bench's switches drive."""
        self.check_plugged()
        external = self.bench.digital_inputs()
        with self._lock:
            levels = np.where(self._line_driven, self._line_output, external)
        return levels[lines]


def unplugged_message(name: str) -> str:
    return (f"{name} cannot be accessed (NI error {DEVICE_CANNOT_BE_ACCESSED}): it was unplugged or is in use; "
            "reconnect the USB cable, then start the task again. Samples acquired before are kept.")


_registry_lock = threading.Lock()
_devices: dict[str, SimulatedMyDAQ] = {}


def simulated_device(name: str = "myDAQ1") -> SimulatedMyDAQ:
    """The process-wide simulated myDAQ of that name (made on first use)."""
    with _registry_lock:
        key = name.casefold()
        if key not in _devices:
            _devices[key] = SimulatedMyDAQ(name)
        return _devices[key]


def simulated_devices() -> list[SimulatedMyDAQ]:
    """Every simulated device; there is always at least `myDAQ1`."""
    simulated_device("myDAQ1")
    with _registry_lock:
        return list(_devices.values())


def forget_simulated_devices() -> None:
    """Drop every simulated device (tests use this for a fresh bench)."""
    with _registry_lock:
        _devices.clear()
