"""Runs a `TaskConfig` on a simulated myDAQ: on-demand, hardware-timed single point and buffered."""
from __future__ import annotations

import math
import time
from typing import Callable

import numpy as np

from labpanel.hardware.channels import channel_index, line_index
from labpanel.hardware.device import ChannelKind, SampleMode, format_range
from labpanel.hardware.errors import DEVICE_CANNOT_BE_ACCESSED, DaqError
from labpanel.hardware.sim.acquisition import PacedAcquisition
from labpanel.hardware.sim.mydaq import AO_RANGES, SimulatedMyDAQ, quantise, unplugged_message
from labpanel.hardware.taskconfig import TaskConfig

_SUBSYSTEM = {ChannelKind.AI: "analog inputs", ChannelKind.AO: "analog outputs",
              ChannelKind.DI: "digital lines (input)", ChannelKind.DO: "digital lines (output)"}


class SimSession:
    """One started task on the simulated device."""

    def __init__(self, device: SimulatedMyDAQ, config: TaskConfig) -> None:
        self.device = device
        self.config = config
        self.warnings: list[str] = []
        self.overrange: set[str] = set()
        self._every_n: tuple[int, Callable[[int], None]] | None = None
        self._acquisition: PacedAcquisition | None = None
        self._running = False
        self._hwtsp_tick = -1
        self._t0 = 0.0
        self._ao_buffer: np.ndarray | None = None
        self._points_read = 0
        kinds = config.kind
        if kinds in (ChannelKind.AI, ChannelKind.AO):
            self._indices = [channel_index(p) for p in config.physical_channels]
        else:
            self._indices = [line_index(p) for p in config.physical_channels]
        self._ranges = [ch.device_range or (ch.min_val, ch.max_val) for ch in config.channels]

    # --- life cycle ------------------------------------------------------------------------
    def set_every_n(self, n: int, callback: Callable[[int], None]) -> None:
        self._every_n = (n, callback)

    def start(self) -> None:
        self.device.check_plugged()
        mode = self.config.timing.mode
        self.device.reserve(_SUBSYSTEM[self.config.kind], self)
        self._running = True
        self._t0 = self.device.now()
        if self.config.kind is ChannelKind.AI and mode.buffered:
            timing = self.config.timing
            self._acquisition = PacedAcquisition(
                self._produce_ai, len(self._indices), timing.rate, self.config.default_buffer_size(),
                total=timing.samples_per_channel if mode is SampleMode.FINITE else None,
                clock=self.device.now, cutoff=lambda: self.device.unplugged_at,
                cutoff_error=lambda: DaqError(DEVICE_CANNOT_BE_ACCESSED, unplugged_message(self.device.name)),
                every_n=self._every_n, on_warning=self._warn,
            )
            self._acquisition.start()
        elif self.config.kind is ChannelKind.AI and mode is SampleMode.HW_TIMED_SINGLE_POINT:
            self._hwtsp_tick = -1
        elif self.config.kind is ChannelKind.AO and mode.hardware_timed and self._ao_buffer is not None:
            self._play_ao()

    def stop(self) -> None:
        if self._acquisition is not None:
            self._acquisition.stop()
        if self.config.kind is ChannelKind.AO and self.config.timing.mode.hardware_timed:
            now = self.device.now()
            for i in self._indices:
                self.device.analog_outputs[i].hold(now)
        self.device.release(_SUBSYSTEM[self.config.kind], self)
        self._running = False

    def close(self) -> None:
        self.stop()

    def is_done(self) -> bool:
        mode = self.config.timing.mode
        if self._acquisition is not None:
            return self._acquisition.done
        if self.config.kind is ChannelKind.AO and mode is SampleMode.FINITE and self._ao_buffer is not None:
            return self.device.now() >= self._t0 + self._ao_buffer.shape[1] / self.config.timing.rate
        return not self._running or mode is not SampleMode.CONTINUOUS

    @property
    def samples_acquired(self) -> int:
        if self._acquisition is not None:
            return self._acquisition.produced
        return self._points_read

    @property
    def read_position(self) -> int:
        return self._acquisition.read_position if self._acquisition is not None else self._points_read

    # --- input -----------------------------------------------------------------------------
    def _warn(self, message: str) -> None:
        if message not in self.warnings:
            self.warnings.append(message)

    def _convert(self, raw: np.ndarray) -> np.ndarray:
        out = np.empty_like(raw)
        for row, (ch, (low, high)) in enumerate(zip(self.config.channels, self._ranges)):
            out[row], over = quantise(raw[row], low, high)
            if over.any() and ch.name not in self.overrange:
                self.overrange.add(ch.name)
                peak = raw[row][over][np.argmax(np.abs(raw[row][over]))]
                self._warn(f"{ch.name}: input reached {peak:.3f} V, beyond the {format_range((low, high))} range; "
                           f"readings are clipped at {low:g}/{high:g} V. Lower the signal (a voltage divider) "
                           "or choose a wider range.")
        return out

    def _produce_ai(self, first: int, stop: int) -> np.ndarray:
        times = self._t0 + np.arange(first, stop) / self.config.timing.rate
        return self._convert(self.device.ai_voltages(self._indices, times))

    def read(self, samples_per_channel: int, timeout: float) -> np.ndarray:
        kind, mode = self.config.kind, self.config.timing.mode
        if kind is ChannelKind.DI or kind is ChannelKind.DO:
            self._points_read += 1
            return self.device.read_lines(self._indices).reshape(-1, 1)
        if self._acquisition is not None:
            return self._acquisition.read(samples_per_channel, timeout)
        self.device.check_plugged()
        if mode is SampleMode.HW_TIMED_SINGLE_POINT:
            return self._read_next_clock()
        self.device.reserve(_SUBSYSTEM[kind], self)  # on demand: held only for the conversion
        try:
            self._points_read += 1
            return self._convert(self.device.ai_voltages(self._indices, np.array([self.device.now()])))
        finally:
            if not self._running:
                self.device.release(_SUBSYSTEM[kind], self)

    def _read_next_clock(self) -> np.ndarray:
        rate = self.config.timing.rate
        tick = self._hwtsp_tick + 1
        now = self.device.now()
        tick_time = self._t0 + tick / rate
        if now < tick_time:
            time.sleep(tick_time - now)
        else:
            current = math.floor((now - self._t0) * rate)
            if current > tick:
                self._warn(f"the loop missed {current - tick} sample clock(s) at {rate:g} S/s (NI -209802 on a real "
                           "device); make the loop faster or lower the rate")
                tick = current
        self._hwtsp_tick = tick
        self._points_read += 1
        return self._convert(self.device.ai_voltages(self._indices, np.array([self._t0 + tick / rate])))

    # --- output ----------------------------------------------------------------------------
    def write(self, data: np.ndarray, timeout: float) -> int:
        self.device.check_plugged()
        kind, mode = self.config.kind, self.config.timing.mode
        if kind is ChannelKind.DO:
            self.device.drive_lines(self._indices, data[:, -1])
            return data.shape[1]
        low, high = AO_RANGES[0]
        volts = quantise(data, low, high)[0]
        if not mode.hardware_timed:
            for row, index in enumerate(self._indices):
                self.device.analog_outputs[index].set_level(float(volts[row, -1]))
            return data.shape[1]
        self._ao_buffer = volts
        if self._running:
            self._t0 = self.device.now()
            self._play_ao()
        return data.shape[1]

    def _play_ao(self) -> None:
        continuous = self.config.timing.mode is SampleMode.CONTINUOUS
        for row, index in enumerate(self._indices):
            self.device.analog_outputs[index].play(self._ao_buffer[row], self.config.timing.rate, self._t0, continuous)


class SimBackend:
    """The always-present simulated backend."""

    name = "sim"

    def devices(self) -> list:
        from labpanel.hardware.sim.mydaq import simulated_devices

        return [d.info for d in simulated_devices()]

    def owns(self, device_name: str) -> bool:
        from labpanel.hardware.sim.mydaq import simulated_devices

        return any(d.name.casefold() == device_name.casefold() for d in simulated_devices())

    def open_session(self, config: TaskConfig) -> SimSession:
        from labpanel.hardware.sim.mydaq import simulated_device

        return SimSession(simulated_device(config.device.name), config)
