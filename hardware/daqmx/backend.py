"""Tasks on real NI-DAQmx devices (a real myDAQ or any DAQmx device) through `nidaqmx`.

`nidaqmx` is imported only when discovery or a task needs it. Without the NI-DAQmx driver the
package raises `DaqNotFoundError`; discovery turns that into one plain line and lists no real
device, so the simulated myDAQ stays the one in use.
"""
from __future__ import annotations

import importlib
from contextlib import contextmanager
from typing import Any, Callable, Iterator

import numpy as np

from labpanel.hardware.daqmx.errors import translate
from labpanel.hardware.device import ChannelKind, DeviceInfo, SampleMode, TerminalConfig
from labpanel.hardware.errors import HardwareError
from labpanel.hardware.taskconfig import TaskConfig

NO_DRIVER_NOTE = ("NI-DAQmx driver not installed: real devices are unavailable, the simulated myDAQ1 is ready "
                  "(install NI-DAQmx from ni.com to use a real myDAQ)")
NO_PACKAGE_NOTE = "the nidaqmx Python package is not installed: real devices are unavailable, the simulated myDAQ1 is ready"


def _import_nidaqmx() -> Any | None:
    try:
        return importlib.import_module("nidaqmx")
    except ImportError:
        return None


@contextmanager
def _driver_errors(nidaqmx: Any) -> Iterator[None]:
    """Re-raise the driver's errors as our `DaqError` with a plain message."""
    try:
        yield
    except nidaqmx.errors.DaqError as exc:
        raise translate(exc) from exc
    except nidaqmx.errors.DaqNotFoundError as exc:
        raise HardwareError(NO_DRIVER_NOTE) from exc
    except nidaqmx.errors.Error as exc:  # e.g. platform not supported
        raise HardwareError(f"NI-DAQmx cannot be used here: {str(exc).splitlines()[0]}") from exc


def _flat_ranges(values: Any) -> tuple[tuple[float, float], ...]:
    flat = [float(v) for v in (values or [])]
    return tuple((flat[i], flat[i + 1]) for i in range(0, len(flat) - 1, 2))


def _safe(read: Callable[[], Any], default: Any) -> Any:
    """A device property, or `default` where this device does not have it."""
    try:
        return read()
    except Exception:
        return default


_TERMINALS = {"RSE": TerminalConfig.RSE, "NRSE": TerminalConfig.NRSE, "DIFF": TerminalConfig.DIFFERENTIAL,
              "PSEUDO_DIFF": TerminalConfig.PSEUDO_DIFFERENTIAL}


def device_info(device: Any) -> DeviceInfo:
    """Describe an `nidaqmx.system.Device` in the device layer's terms."""
    ai = tuple(_safe(lambda: device.ai_physical_chans.channel_names, []))
    terminals: tuple[TerminalConfig, ...] = (TerminalConfig.DIFFERENTIAL,)
    if ai:
        configs = _safe(lambda: device.ai_physical_chans[0].ai_term_cfgs, [])
        terminals = tuple(_TERMINALS[c.name] for c in configs if getattr(c, "name", "") in _TERMINALS) or terminals
    return DeviceInfo(
        name=device.name, product_type=_safe(lambda: device.product_type, "DAQmx device"), backend="nidaqmx",
        ai_channels=ai,
        ao_channels=tuple(_safe(lambda: device.ao_physical_chans.channel_names, [])),
        dio_lines=tuple(_safe(lambda: device.di_lines.channel_names, [])),
        ai_ranges=_flat_ranges(_safe(lambda: device.ai_voltage_rngs, [])),
        ao_ranges=_flat_ranges(_safe(lambda: device.ao_voltage_rngs, [])),
        ai_terminal_configs=terminals,
        ai_max_rate=float(_safe(lambda: device.ai_max_single_chan_rate, 0.0)),
        ai_max_aggregate_rate=float(_safe(lambda: device.ai_max_multi_chan_rate, 0.0)) * max(1, len(ai))
        if _safe(lambda: device.ai_simultaneous_sampling_supported, False)
        else float(_safe(lambda: device.ai_max_multi_chan_rate, 0.0)),
        ao_max_rate=float(_safe(lambda: device.ao_max_rate, 0.0)),
        dio_hardware_timed=bool(_safe(lambda: device.do_max_rate, 0.0)),
    )


class DaqmxBackend:
    """Discovery and sessions through the installed NI-DAQmx driver."""

    name = "nidaqmx"

    def _probe(self) -> tuple[list[DeviceInfo], str | None]:
        nidaqmx = _import_nidaqmx()
        if nidaqmx is None:
            return [], NO_PACKAGE_NOTE
        try:
            system = nidaqmx.system.System.local()
            return [device_info(d) for d in system.devices], None
        except nidaqmx.errors.DaqNotFoundError:
            return [], NO_DRIVER_NOTE
        except nidaqmx.errors.DaqNotSupportedError:
            return [], "NI-DAQmx does not support this operating system: real devices are unavailable, the simulated myDAQ1 is ready"
        except nidaqmx.errors.DaqError as exc:
            return [], f"NI-DAQmx could not list devices: {translate(exc)}"

    def devices(self) -> list[DeviceInfo]:
        return self._probe()[0]

    def status_note(self) -> str | None:
        return self._probe()[1]

    def open_session(self, config: TaskConfig) -> "DaqmxSession":
        nidaqmx = _import_nidaqmx()
        if nidaqmx is None:
            raise HardwareError(NO_PACKAGE_NOTE)
        return DaqmxSession(nidaqmx, config)


_backend = DaqmxBackend()


def daqmx_backend() -> DaqmxBackend:
    return _backend


class DaqmxSession:
    """A real `nidaqmx.Task` built from a `TaskConfig`."""

    def __init__(self, nidaqmx: Any, config: TaskConfig) -> None:
        self._nidaqmx = nidaqmx
        self.config = config
        self.warnings: list[str] = []
        self.overrange: set[str] = set()
        with _driver_errors(nidaqmx):
            self._task = nidaqmx.Task(config.name)
            try:
                self._build()
            except Exception:
                self._task.close()
                raise

    def _build(self) -> None:
        constants = self._nidaqmx.constants
        task, config = self._task, self.config
        for ch in config.channels:
            if ch.kind is ChannelKind.AI:
                terminal = {
                    TerminalConfig.DEFAULT: constants.TerminalConfiguration.DEFAULT,
                    TerminalConfig.DIFFERENTIAL: constants.TerminalConfiguration.DIFF,
                    TerminalConfig.RSE: constants.TerminalConfiguration.RSE,
                    TerminalConfig.NRSE: constants.TerminalConfiguration.NRSE,
                    TerminalConfig.PSEUDO_DIFFERENTIAL: constants.TerminalConfiguration.PSEUDO_DIFF,
                }[ch.terminal_config]
                task.ai_channels.add_ai_voltage_chan(ch.physical[0], name_to_assign_to_channel=ch.name,
                                                     terminal_config=terminal, min_val=ch.min_val, max_val=ch.max_val)
            elif ch.kind is ChannelKind.AO:
                task.ao_channels.add_ao_voltage_chan(ch.physical[0], name_to_assign_to_channel=ch.name,
                                                     min_val=ch.min_val, max_val=ch.max_val)
            else:
                # One DAQmx channel per line, so reads and writes are plain booleans whatever the port layout.
                add = task.di_channels.add_di_chan if ch.kind is ChannelKind.DI else task.do_channels.add_do_chan
                add(",".join(ch.physical), line_grouping=constants.LineGrouping.CHAN_PER_LINE)
        mode = config.timing.mode
        if mode.hardware_timed:
            sample_mode = {
                SampleMode.HW_TIMED_SINGLE_POINT: constants.AcquisitionType.HW_TIMED_SINGLE_POINT,
                SampleMode.FINITE: constants.AcquisitionType.FINITE,
                SampleMode.CONTINUOUS: constants.AcquisitionType.CONTINUOUS,
            }[mode]
            task.timing.cfg_samp_clk_timing(config.timing.rate, sample_mode=sample_mode,
                                            samps_per_chan=config.timing.samples_per_channel)
        if config.input_buffer_size and config.kind is ChannelKind.AI and mode.buffered:
            task.in_stream.input_buf_size = config.input_buffer_size

    def set_every_n(self, n: int, callback: Callable[[int], None]) -> None:
        def on_samples(task_handle: Any, event_type: Any, number_of_samples: int, callback_data: Any) -> int:
            callback(number_of_samples)
            return 0

        with _driver_errors(self._nidaqmx):
            self._task.register_every_n_samples_acquired_into_buffer_event(n, on_samples)

    def start(self) -> None:
        with _driver_errors(self._nidaqmx):
            self._task.start()

    def stop(self) -> None:
        with _driver_errors(self._nidaqmx):
            self._task.stop()

    def close(self) -> None:
        with _driver_errors(self._nidaqmx):
            self._task.close()

    def is_done(self) -> bool:
        with _driver_errors(self._nidaqmx):
            return bool(self._task.is_task_done())

    @property
    def samples_acquired(self) -> int:
        return int(_safe(lambda: self._task.in_stream.total_samp_per_chan_acquired, 0))

    @property
    def read_position(self) -> int:
        return int(_safe(lambda: self._task.in_stream.curr_read_pos, 0))

    def read(self, samples_per_channel: int, timeout: float) -> np.ndarray:
        rows = len(self.config.physical_channels)
        count = samples_per_channel if samples_per_channel >= 0 else self._nidaqmx.constants.READ_ALL_AVAILABLE
        with _driver_errors(self._nidaqmx):
            data = self._task.read(number_of_samples_per_channel=count, timeout=timeout)
        if self.config.kind in (ChannelKind.DI, ChannelKind.DO):
            return np.asarray(data, dtype=bool).reshape(rows, -1)
        block = np.asarray(data, dtype=float).reshape(rows, -1)
        self._flag_rails(block)
        return block

    def _flag_rails(self, block: np.ndarray) -> None:
        """A reading at the edge of its range is most likely clipped; say so once per channel."""
        for row, ch in enumerate(self.config.channels):
            low, high = ch.device_range or (ch.min_val, ch.max_val)
            margin = 2 * (high - low) / 65536
            if ch.name not in self.overrange and ((block[row] >= high - margin) | (block[row] <= low + margin)).any():
                self.overrange.add(ch.name)
                self.warnings.append(f"{ch.name}: readings reached the edge of the {low:g} to {high:g} V range and are "
                                     "probably clipped; lower the signal or choose a wider range")

    def write(self, data: np.ndarray, timeout: float) -> int:
        rows, samples = data.shape
        if self.config.kind is ChannelKind.DO:
            payload: Any = [bool(v) for v in data[:, -1]]
        elif samples == 1:
            payload = float(data[0, 0]) if rows == 1 else [float(v) for v in data[:, 0]]
        else:
            payload = data[0].tolist() if rows == 1 else data.tolist()
        with _driver_errors(self._nidaqmx):
            written = self._task.write(payload, timeout=timeout)
        return int(written) if written is not None else samples
