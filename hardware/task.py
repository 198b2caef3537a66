"""`Task`: the one device interface, shaped after `nidaqmx.Task`, on any backend.

    with Task("rps") as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0", min_val=-10, max_val=10)
        volts = task.read()                      # 1 Sample (On Demand)

    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0:1")
        task.timing.cfg_samp_clk_timing(200_000, sample_mode="Continuous Samples")
        task.stream_to("run.tdms")               # every block read is on disk at once
        task.start()
        block = task.read(20_000)                # shape (2, 20000)

The device named in the first channel picks the backend: the simulated myDAQ or NI-DAQmx.
A task holds channels of one kind (AI, AO, DI or DO), as in DAQmx. Everything a user can get
wrong (names, ranges, rates, modes) is refused here, before any backend sees it, with the valid
choices in the message.
"""
from __future__ import annotations

import itertools
import os
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np

from labpanel.hardware import channels as channel_names
from labpanel.hardware.device import ChannelKind, DeviceInfo, SampleMode, TerminalConfig, VoltageRange, format_range
from labpanel.hardware.discovery import find_device
from labpanel.hardware.errors import INVALID_TASK, ConfigurationError, DaqError
from labpanel.hardware.streaming import open_stream
from labpanel.hardware.taskconfig import ChannelConfig, Session, TaskConfig, TimingConfig

READ_ALL_AVAILABLE = -1
_task_numbers = itertools.count(1)


def _pick_range(low: float, high: float, ranges: Sequence[VoltageRange], what: str) -> VoltageRange:
    """The narrowest device range holding [low, high], as DAQmx chooses it."""
    if not low < high:
        raise ConfigurationError(f"{what}: min_val {low:g} must be below max_val {high:g}")
    fitting = [r for r in ranges if r[0] <= low and high <= r[1]]
    if not fitting:
        offered = ", ".join(format_range(r) for r in ranges)
        raise ConfigurationError(f"{what}: {low:g} to {high:g} V is outside every range of the device; ranges: {offered}")
    return min(fitting, key=lambda r: r[1] - r[0])


class _ChannelCollection:
    def __init__(self, task: "Task", kind: ChannelKind) -> None:
        self._task, self._kind = task, kind

    @property
    def channel_names(self) -> list[str]:
        return [ch.name for ch in self._task._config_channels() if ch.kind is self._kind]


class AIChannels(_ChannelCollection):
    def add_ai_voltage_chan(self, physical_channel: str, name_to_assign_to_channel: str = "",
                            terminal_config: TerminalConfig | str = TerminalConfig.DEFAULT,
                            min_val: float = -10.0, max_val: float = 10.0) -> list[str]:
        """Add voltage channel(s); `physical_channel` may be a range such as "myDAQ1/ai0:1"."""
        return self._task._add_analog(ChannelKind.AI, physical_channel, name_to_assign_to_channel, min_val, max_val,
                                      TerminalConfig.parse(terminal_config))


class AOChannels(_ChannelCollection):
    def add_ao_voltage_chan(self, physical_channel: str, name_to_assign_to_channel: str = "",
                            min_val: float = -10.0, max_val: float = 10.0) -> list[str]:
        """Add voltage output channel(s), e.g. "myDAQ1/ao0" or "myDAQ1/ao0:1"."""
        return self._task._add_analog(ChannelKind.AO, physical_channel, name_to_assign_to_channel, min_val, max_val,
                                      TerminalConfig.DEFAULT)


class DIChannels(_ChannelCollection):
    def add_di_chan(self, lines: str, name_to_assign_to_lines: str = "", one_channel_per_line: bool = False) -> list[str]:
        """Add lines such as "myDAQ1/port0/line0:7"; by default all of them form one channel."""
        return self._task._add_digital(ChannelKind.DI, lines, name_to_assign_to_lines, one_channel_per_line)


class DOChannels(_ChannelCollection):
    def add_do_chan(self, lines: str, name_to_assign_to_lines: str = "", one_channel_per_line: bool = False) -> list[str]:
        """Add output lines such as "myDAQ1/port0/line0:3"."""
        return self._task._add_digital(ChannelKind.DO, lines, name_to_assign_to_lines, one_channel_per_line)


class Timing:
    def __init__(self, task: "Task") -> None:
        self._task = task

    def cfg_samp_clk_timing(self, rate: float, sample_mode: SampleMode | str = SampleMode.FINITE,
                            samps_per_chan: int = 1000) -> None:
        """Hardware timing: `rate` samples/s per channel; mode "N Samples", "Continuous Samples" or "1 Sample (HW Timed)"."""
        self._task.configure_timing(sample_mode, rate=rate, samples_per_channel=samps_per_chan)

    @property
    def samp_clk_rate(self) -> float:
        return self._task._config.timing.rate

    @property
    def samp_quant_samp_mode(self) -> SampleMode:
        return self._task._config.timing.mode


class Task:
    """A DAQ task: channels of one kind, timing, and read/write/start/stop/close."""

    def __init__(self, new_task_name: str = "") -> None:
        self.name = new_task_name or f"_labpanel_task{next(_task_numbers)}"
        self._config: TaskConfig | None = None
        self._backend: Any = None
        self._session: Session | None = None
        self._last_session: Session | None = None  # kept after stop for counts, warnings, overrange
        self._running = False
        self._closed = False
        self._every_n: tuple[int, Callable[["Task", int], None]] | None = None
        self._stream_path: Path | None = None
        self._stream: Any = None
        self._streamed = 0
        self._warnings_before: list[str] = []
        self.ai_channels = AIChannels(self, ChannelKind.AI)
        self.ao_channels = AOChannels(self, ChannelKind.AO)
        self.di_channels = DIChannels(self, ChannelKind.DI)
        self.do_channels = DOChannels(self, ChannelKind.DO)
        self.timing = Timing(self)
        self._pending_timing = TimingConfig()
        self._pending_buffer: int | None = None

    # --- configuration ---------------------------------------------------------------------
    def _check_open(self) -> None:
        if self._closed:
            raise DaqError(INVALID_TASK, f"task {self.name!r} is closed (NI error {INVALID_TASK}); create a new Task")

    def _check_idle(self, what: str) -> None:
        self._check_open()
        if self._running:
            raise ConfigurationError(f"cannot {what} while task {self.name!r} runs; stop it first")

    def _config_channels(self) -> list[ChannelConfig]:
        return self._config.channels if self._config else []

    def _bind(self, physical: str, kind: ChannelKind) -> DeviceInfo:
        device_name = channel_names.device_of(physical)
        if self._config is None:
            info, backend = find_device(device_name)
            self._config = TaskConfig(self.name, info, kind, timing=self._pending_timing, input_buffer_size=self._pending_buffer)
            self._backend = backend
            return info
        if self._config.kind is not kind:
            raise ConfigurationError(f"task {self.name!r} holds {self._config.kind.value} channels; "
                                     f"put {kind.value} channels in a task of their own")
        if device_name.casefold() != self._config.device.name.casefold():
            raise ConfigurationError(f"task {self.name!r} uses {self._config.device.name}; make another task for {device_name}")
        return self._config.device

    def _add_analog(self, kind: ChannelKind, physical: str, name: str, min_val: float, max_val: float,
                    terminal: TerminalConfig) -> list[str]:
        self._check_idle("add channels")
        info = self._bind(physical, kind)
        expanded = channel_names.expand(physical, kind, info)
        ranges = info.ai_ranges if kind is ChannelKind.AI else info.ao_ranges
        device_range = _pick_range(float(min_val), float(max_val), ranges, physical)
        if kind is ChannelKind.AI and terminal is not TerminalConfig.DEFAULT and terminal not in info.ai_terminal_configs:
            offered = ", ".join(c.value for c in info.ai_terminal_configs)
            raise ConfigurationError(f"{physical}: {info.product_type} inputs cannot be {terminal.value}; offered: {offered}")
        added = []
        for i, p in enumerate(expanded):
            label = (name if len(expanded) == 1 else f"{name}{i}") if name else p
            self._config.channels.append(ChannelConfig(kind, (p,), label, float(min_val), float(max_val), device_range, terminal))
            added.append(label)
        self._check_rate()
        return added

    def _add_digital(self, kind: ChannelKind, lines: str, name: str, per_line: bool) -> list[str]:
        self._check_idle("add channels")
        info = self._bind(lines, kind)
        expanded = channel_names.expand(lines, kind, info)
        groups = [(p,) for p in expanded] if per_line else [tuple(expanded)]
        added = []
        for i, group in enumerate(groups):
            label = (name if len(groups) == 1 else f"{name}{i}") if name else (group[0] if len(group) == 1 else lines.strip())
            self._config.channels.append(ChannelConfig(kind, group, label))
            added.append(label)
        self._check_rate()
        return added

    def configure_timing(self, mode: SampleMode | str, rate: float | None = None,
                         samples_per_channel: int | None = None) -> None:
        """Set the timing mode as the DAQ Assistant names it, and rate / samples for timed modes."""
        self._check_idle("change timing")
        timing = self._config.timing if self._config else self._pending_timing
        mode = SampleMode.parse(mode)
        if rate is not None:
            rate = float(rate)
            if not rate > 0:
                raise ConfigurationError(f"sample rate {rate:g} S/s must be above 0")
        if samples_per_channel is not None:
            samples_per_channel = int(samples_per_channel)
            if samples_per_channel < 1:
                raise ConfigurationError(f"samples per channel {samples_per_channel} must be at least 1")
        timing.mode = mode
        timing.rate = rate if rate is not None else timing.rate
        timing.samples_per_channel = samples_per_channel if samples_per_channel is not None else timing.samples_per_channel
        self._check_rate()

    def _check_rate(self) -> None:
        config = self._config
        if config is None or not config.channels:
            return
        timing, info = config.timing, config.device
        if not timing.mode.hardware_timed:
            return
        if config.kind in (ChannelKind.DI, ChannelKind.DO) and not info.dio_hardware_timed:
            raise ConfigurationError(f"{info.name}'s digital lines are software-timed; use timing mode \"{SampleMode.ON_DEMAND.value}\"")
        if config.kind is ChannelKind.AO and timing.mode is SampleMode.HW_TIMED_SINGLE_POINT:
            raise ConfigurationError(f"analog output supports \"{SampleMode.ON_DEMAND.value}\", \"{SampleMode.FINITE.value}\" "
                                     f"or \"{SampleMode.CONTINUOUS.value}\"")
        n = len(config.channels)
        limit = info.ai_max_rate if config.kind is ChannelKind.AI else info.ao_max_rate
        if config.kind is ChannelKind.AI and info.ai_max_aggregate_rate:
            limit = min(limit, info.ai_max_aggregate_rate / n) if limit else info.ai_max_aggregate_rate / n
        if limit and timing.rate > limit:
            raise ConfigurationError(f"sample rate {timing.rate:g} S/s is above the {info.name} maximum of {limit:g} S/s "
                                     f"per channel with {n} channel(s); choose {limit:g} S/s or less")

    @property
    def input_buffer_size(self) -> int:
        """Samples per channel the input buffer holds (DAQmx's automatic size unless set)."""
        if self._config is None:
            return self._pending_buffer or 0
        return self._config.default_buffer_size()

    @input_buffer_size.setter
    def input_buffer_size(self, samples: int) -> None:
        self._check_idle("resize the buffer")
        samples = int(samples)
        if samples < 2:
            raise ConfigurationError(f"input buffer of {samples} samples is too small; use at least 2")
        if self._config is None:
            self._pending_buffer = samples
        else:
            self._config.input_buffer_size = samples

    def register_every_n_samples_acquired_into_buffer_event(self, sample_interval: int,
                                                            callback: Callable[["Task", int], None]) -> None:
        """Call `callback(task, n)` from the acquisition thread each time n more samples are in the buffer."""
        self._check_idle("register a callback")
        if int(sample_interval) < 1:
            raise ConfigurationError(f"sample interval {sample_interval} must be at least 1")
        self._every_n = (int(sample_interval), callback)

    def stream_to(self, path: str | os.PathLike[str]) -> None:
        """Write every block read to `path` (.tdms or .csv) as it is read, flushed per block."""
        self._check_idle("choose a stream file")
        path = Path(path)
        if path.suffix.lower() not in (".tdms", ".csv"):
            raise ConfigurationError(f"stream file {str(path)!r} must end in .tdms or .csv")
        if not path.parent.is_dir():
            raise ConfigurationError(f"folder {str(path.parent)!r} does not exist; create it or choose another")
        self._stream_path = path

    # --- properties --------------------------------------------------------------------------
    @property
    def config(self) -> TaskConfig:
        if self._config is None:
            raise ConfigurationError(f"task {self.name!r} has no channels yet; add one, e.g. ai_channels.add_ai_voltage_chan('myDAQ1/ai0')")
        return self._config

    @property
    def channel_names(self) -> list[str]:
        return [ch.name for ch in self._config_channels()]

    @property
    def device(self) -> DeviceInfo:
        return self.config.device

    @property
    def _status_session(self) -> Session | None:
        return self._session or self._last_session

    @property
    def warnings(self) -> list[str]:
        """Warnings so far (overrange, missed clocks): plain sentences, oldest first."""
        current = list(self._status_session.warnings) if self._status_session else []
        return self._warnings_before + [w for w in current if w not in self._warnings_before]

    @property
    def overrange(self) -> list[str]:
        """Channels whose input went beyond the selected range (and were clipped)."""
        return sorted(self._status_session.overrange) if self._status_session else []

    @property
    def samples_acquired(self) -> int:
        """Samples per channel the device has acquired in the current (or last) run."""
        return self._status_session.samples_acquired if self._status_session else 0

    @property
    def samples_read(self) -> int:
        """Samples per channel read so far in the current (or last) run."""
        return getattr(self._status_session, "read_position", 0) if self._status_session else 0

    @property
    def running(self) -> bool:
        return self._running

    def is_task_done(self) -> bool:
        return self._session.is_done() if self._session else True

    # --- life cycle --------------------------------------------------------------------------
    def _ensure_session(self) -> Session:
        self._check_open()
        config = self.config
        if self._session is None:
            session = self._backend.open_session(config)
            if self._every_n:
                n, callback = self._every_n
                session.set_every_n(n, lambda count: callback(self, count))
            self._session = session
        return self._session

    def start(self) -> None:
        """Start acquiring or generating (on-demand tasks need no start; read and write start them)."""
        if self._running:
            return
        session = self._ensure_session()
        self._open_stream()
        session.start()
        self._running = True

    def stop(self) -> None:
        """Stop; the task keeps its settings and can start again."""
        if self._session is not None:
            if self._last_session is not None:
                self._warnings_before.extend(w for w in self._last_session.warnings if w not in self._warnings_before)
            try:
                self._session.stop()
            finally:
                self._running = False
                self._close_stream()
                self._session.close()
                self._last_session, self._session = self._session, None

    def close(self) -> None:
        """Stop and release the device; the task cannot be used again."""
        if self._closed:
            return
        try:
            self.stop()
        finally:
            self._closed = True

    def __enter__(self) -> "Task":
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def _open_stream(self) -> None:
        if self._stream_path is not None and self._stream is None and self.config.kind is ChannelKind.AI:
            timing = self.config.timing
            rate = timing.rate if timing.mode.hardware_timed else None
            self._stream = open_stream(self._stream_path, self.channel_names, "V", rate)
            self._streamed = 0

    def _close_stream(self) -> None:
        if self._stream is not None:
            self._stream.close()
            self._stream = None

    # --- I/O -----------------------------------------------------------------------------------
    def read(self, number_of_samples_per_channel: int | None = None, timeout: float = 10.0) -> Any:
        """Read as nidaqmx does: a float per channel on demand, an array per channel when buffered.

        One channel: float (on demand) or 1-D array; several: 1-D array of one value each or
        2-D array (channels, samples). Digital channels give a bool per line. Buffered tasks read
        all available samples (all samples of an N Samples task) when no count is given.
        """
        self._check_open()
        config = self.config
        if config.kind in (ChannelKind.AO, ChannelKind.DO):
            if config.kind is ChannelKind.AO:
                raise ConfigurationError(f"task {self.name!r} holds analog outputs; read from an analog-input task (wire AO to AI for loop-back)")
        mode = config.timing.mode
        if mode.hardware_timed and not self._running:
            self.start()
        session = self._ensure_session()
        if mode.buffered:
            count = READ_ALL_AVAILABLE if number_of_samples_per_channel is None else int(number_of_samples_per_channel)
        else:
            count = 1
        if not self._running and self._stream_path is not None:
            self._open_stream()
        block = session.read(count, timeout)
        if config.kind is ChannelKind.AI:
            self._write_stream(block, session)
            return self._shape_analog(block, mode.buffered)
        return self._shape_digital(block[:, -1])

    def _write_stream(self, block: np.ndarray, session: Session) -> None:
        if self._stream is None or block.shape[1] == 0:
            return
        self._stream.write_block(block, first_index=self._streamed)
        self._streamed += block.shape[1]

    def _shape_analog(self, block: np.ndarray, buffered: bool) -> Any:
        if buffered:
            return block[0].copy() if block.shape[0] == 1 else block
        values = block[:, -1]
        return float(values[0]) if len(values) == 1 else values.copy()

    def _shape_digital(self, levels: np.ndarray) -> Any:
        out, row = [], 0
        for ch in self.config.channels:
            width = len(ch.physical)
            part = levels[row:row + width]
            out.append(bool(part[0]) if width == 1 else [bool(v) for v in part])
            row += width
        return out[0] if len(out) == 1 else out

    def write(self, data: Any, auto_start: bool = True, timeout: float = 10.0) -> int:
        """Write samples: a value per channel (on demand) or a waveform per channel (timed AO).

        Digital lines take a bool, a list of bools per line, or an int whose bit i drives line i
        of the channel. Returns samples written per channel.
        """
        self._check_open()
        config = self.config
        if config.kind not in (ChannelKind.AO, ChannelKind.DO):
            raise ConfigurationError(f"task {self.name!r} holds {config.kind.value} channels; write to an analog- or digital-output task")
        array = self._digital_array(data) if config.kind is ChannelKind.DO else self._analog_array(data)
        session = self._ensure_session()
        written = session.write(array, timeout)
        if auto_start and config.timing.mode.hardware_timed and not self._running:
            self.start()
        return written

    def _analog_array(self, data: Any) -> np.ndarray:
        config = self.config
        n = len(config.channels)
        array = np.asarray(data, dtype=float)
        timed = config.timing.mode.hardware_timed
        if array.ndim == 0:
            array = array.reshape(1, 1)
        elif array.ndim == 1 and not timed:
            array = array.reshape(-1, 1)  # one value per channel
        elif array.ndim == 1 and n == 1:
            array = array.reshape(1, -1)  # one waveform
        elif array.ndim == 1:
            raise ConfigurationError(f"timed output to {n} channels needs a 2-D array (channels, samples)")
        if array.shape[0] != n:
            raise ConfigurationError(f"got data for {array.shape[0]} channel(s) but the task has {n}: {', '.join(self.channel_names)}")
        if not np.isfinite(array).all():
            raise ConfigurationError("output data contains NaN or infinity; write finite voltages")
        for row, ch in enumerate(config.channels):
            if array[row].min() < ch.min_val or array[row].max() > ch.max_val:
                bad = array[row][(array[row] < ch.min_val) | (array[row] > ch.max_val)][0]
                raise ConfigurationError(f"{ch.name}: {bad:g} V is outside its {ch.min_val:g} to {ch.max_val:g} V range; "
                                         "write a value inside it or widen min_val/max_val")
        return array

    def _digital_array(self, data: Any) -> np.ndarray:
        channels = self.config.channels
        values = data if len(channels) > 1 else [data]
        if not isinstance(values, (list, tuple)) or len(values) != len(channels):
            raise ConfigurationError(f"give one value per channel ({len(channels)}): {', '.join(self.channel_names)}")
        levels: list[bool] = []
        for ch, value in zip(channels, values):
            width = len(ch.physical)
            if isinstance(value, (bool, np.bool_)):
                bits = [bool(value)] * 1 if width == 1 else None
                if bits is None:
                    raise ConfigurationError(f"{ch.name} has {width} lines; write {width} bools or an int bit mask")
            elif isinstance(value, (int, np.integer)):
                if not 0 <= int(value) < (1 << width):
                    raise ConfigurationError(f"{ch.name}: {value} does not fit {width} line(s); use 0 to {(1 << width) - 1}")
                bits = [bool((int(value) >> i) & 1) for i in range(width)]
            else:
                bits = [bool(v) for v in value]
                if len(bits) != width:
                    raise ConfigurationError(f"{ch.name} has {width} line(s) but {len(bits)} value(s) were given")
            levels.extend(bits)
        return np.array(levels, dtype=bool).reshape(-1, 1)
