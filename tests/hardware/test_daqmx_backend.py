"""The real NI-DAQmx backend, exercised against a stand-in `nidaqmx` module (no NI driver here).

The stand-in keeps the real `nidaqmx.constants` and `nidaqmx.errors` (they import without the
driver) and replaces only `Task` and `system`, recording every call the backend makes.
"""
from __future__ import annotations

import sys
import types
from types import SimpleNamespace

import nidaqmx.constants as ni_constants
import nidaqmx.errors as ni_errors
import numpy as np
import pytest

from labpanel.hardware.daqmx.backend import NO_DRIVER_NOTE, NO_PACKAGE_NOTE
from labpanel.hardware.daqmx.errors import STUDENT_MESSAGES, explain
from labpanel.hardware.discovery import driver_note, list_devices
from labpanel.hardware.errors import DaqError
from labpanel.hardware.task import Task


class FakeChannels:
    def __init__(self, log: list, kind: str) -> None:
        self._log, self._kind = log, kind

    def __getattr__(self, method):
        return lambda *args, **kwargs: self._log.append((f"{self._kind}.{method}", args, kwargs))


class FakeTask:
    instances: list["FakeTask"] = []
    read_result: object = None
    read_error: Exception | None = None

    def __init__(self, name: str = "") -> None:
        self.name, self.log = name, []
        self.ai_channels = FakeChannels(self.log, "ai")
        self.ao_channels = FakeChannels(self.log, "ao")
        self.di_channels = FakeChannels(self.log, "di")
        self.do_channels = FakeChannels(self.log, "do")
        self.timing = FakeChannels(self.log, "timing")
        self.in_stream = SimpleNamespace(input_buf_size=None, total_samp_per_chan_acquired=0, curr_read_pos=0)
        FakeTask.instances.append(self)

    def start(self):
        self.log.append(("start", (), {}))

    def stop(self):
        self.log.append(("stop", (), {}))

    def close(self):
        self.log.append(("close", (), {}))

    def is_task_done(self):
        return False

    def read(self, number_of_samples_per_channel=None, timeout=10.0):
        self.log.append(("read", (), {"number_of_samples_per_channel": number_of_samples_per_channel, "timeout": timeout}))
        if FakeTask.read_error is not None:
            raise FakeTask.read_error
        return FakeTask.read_result

    def write(self, data, timeout=10.0):
        self.log.append(("write", (data,), {"timeout": timeout}))
        return 1

    def register_every_n_samples_acquired_into_buffer_event(self, n, callback):
        self.log.append(("every_n", (n,), {}))
        self.every_n_callback = callback


def fake_device():
    return SimpleNamespace(
        name="Dev1", product_type="NI myDAQ",
        ai_physical_chans=SimpleNamespace(channel_names=["Dev1/ai0", "Dev1/ai1"]),
        ao_physical_chans=SimpleNamespace(channel_names=["Dev1/ao0", "Dev1/ao1"]),
        di_lines=SimpleNamespace(channel_names=[f"Dev1/port0/line{i}" for i in range(8)]),
        ai_voltage_rngs=[-10.0, 10.0, -2.0, 2.0], ao_voltage_rngs=[-10.0, 10.0],
        ai_max_single_chan_rate=200000.0, ai_max_multi_chan_rate=200000.0,
        ai_simultaneous_sampling_supported=True, ao_max_rate=200000.0, do_max_rate=0.0,
    )


@pytest.fixture
def fake_nidaqmx(monkeypatch, mydaq):
    module = types.ModuleType("nidaqmx")
    module.errors, module.constants = ni_errors, ni_constants
    module.Task = FakeTask
    module.system = SimpleNamespace(System=SimpleNamespace(local=lambda: SimpleNamespace(devices=[fake_device()])))
    FakeTask.instances, FakeTask.read_result, FakeTask.read_error = [], None, None
    monkeypatch.setitem(sys.modules, "nidaqmx", module)
    return module


def test_without_driver_discovery_says_so_in_one_line_and_keeps_the_simulator(mydaq):
    assert driver_note() == NO_DRIVER_NOTE and "\n" not in NO_DRIVER_NOTE
    assert [d.name for d in list_devices()] == ["myDAQ1"]


def test_without_the_package_discovery_says_so(monkeypatch, mydaq):
    monkeypatch.setitem(sys.modules, "nidaqmx", None)  # import then raises ImportError
    assert driver_note() == NO_PACKAGE_NOTE
    assert [d.name for d in list_devices()] == ["myDAQ1"]


def test_real_devices_are_listed_with_capabilities(fake_nidaqmx):
    devices = {d.name: d for d in list_devices()}
    assert set(devices) == {"myDAQ1", "Dev1"} and driver_note() is None
    real = devices["Dev1"]
    assert real.backend == "nidaqmx" and real.ai_ranges == ((-10.0, 10.0), (-2.0, 2.0))
    assert real.ai_max_rate == 200000.0 and real.ai_max_aggregate_rate == 400000.0
    assert "Dev1  NI myDAQ (NI-DAQmx)" in real.summary_lines()[0]


def test_analog_input_task_builds_the_daqmx_calls(fake_nidaqmx):
    FakeTask.read_result = [[0.1, 0.2, 0.3], [1.1, 1.2, 1.3]]
    with Task("rps") as task:
        task.ai_channels.add_ai_voltage_chan("Dev1/ai0:1", terminal_config="Differential", min_val=-2, max_val=2)
        task.timing.cfg_samp_clk_timing(1000, sample_mode="Continuous Samples", samps_per_chan=500)
        task.input_buffer_size = 5000
        task.start()
        data = task.read(3, timeout=2.0)
    fake = FakeTask.instances[0]
    assert fake.name == "rps"
    calls = [c for c in fake.log if c[0].startswith(("ai.", "timing."))]
    assert calls[0] == ("ai.add_ai_voltage_chan", ("Dev1/ai0",), {
        "name_to_assign_to_channel": "Dev1/ai0", "terminal_config": ni_constants.TerminalConfiguration.DIFF,
        "min_val": -2.0, "max_val": 2.0})
    assert calls[1][1] == ("Dev1/ai1",)
    assert calls[2] == ("timing.cfg_samp_clk_timing", (1000.0,), {
        "sample_mode": ni_constants.AcquisitionType.CONTINUOUS, "samps_per_chan": 500})
    assert fake.in_stream.input_buf_size == 5000
    assert ("read", (), {"number_of_samples_per_channel": 3, "timeout": 2.0}) in fake.log
    assert [c[0] for c in fake.log][-2:] == ["stop", "close"]
    np.testing.assert_allclose(data, [[0.1, 0.2, 0.3], [1.1, 1.2, 1.3]])


def test_on_demand_read_of_one_channel_gives_a_float_and_flags_the_rail(fake_nidaqmx):
    FakeTask.read_result = [10.0]
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("Dev1/ai0")
        assert task.read() == 10.0
        assert task.overrange == ["Dev1/ai0"]
    assert ("timing.cfg_samp_clk_timing" not in [c[0] for c in FakeTask.instances[0].log])


def test_digital_and_analog_output_calls(fake_nidaqmx):
    with Task() as out:
        out.do_channels.add_do_chan("Dev1/port0/line0:2")
        out.write(0b101)
    fake = FakeTask.instances[0]
    assert fake.log[0] == ("do.add_do_chan", ("Dev1/port0/line0,Dev1/port0/line1,Dev1/port0/line2",),
                           {"line_grouping": ni_constants.LineGrouping.CHAN_PER_LINE})
    assert ("write", ([True, False, True],), {"timeout": 10.0}) in fake.log
    with Task() as ao:
        ao.ao_channels.add_ao_voltage_chan("Dev1/ao1", min_val=0, max_val=5)
        ao.write(2.5)
    fake = FakeTask.instances[1]
    assert fake.log[0] == ("ao.add_ao_voltage_chan", ("Dev1/ao1",), {"name_to_assign_to_channel": "Dev1/ao1", "min_val": 0.0, "max_val": 5.0})
    assert ("write", (2.5,), {"timeout": 10.0}) in fake.log


def test_every_n_callback_is_passed_through(fake_nidaqmx):
    seen = []
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("Dev1/ai0")
        task.timing.cfg_samp_clk_timing(1000, sample_mode="Continuous Samples")
        task.register_every_n_samples_acquired_into_buffer_event(100, lambda t, n: seen.append((t, n)))
        task.start()
        fake = FakeTask.instances[0]
        assert ("every_n", (100,), {}) in fake.log
        assert fake.every_n_callback(None, None, 100, None) == 0
    assert seen == [(task, 100)]


@pytest.mark.parametrize("code, words", [
    (-200279, "reads too slowly"),
    (-201003, "unplugged, or another program"),
    (-200077, "does not accept"),
    (-200431, "cannot make that measurement"),
    (-50103, "in use by another task"),
    (-200284, "timeout"),
])
def test_driver_errors_reach_the_user_in_plain_words(fake_nidaqmx, code, words):
    FakeTask.read_error = ni_errors.DaqError("Some long NI text.\nStatus Code: %d" % code, code)
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("Dev1/ai0")
        with pytest.raises(DaqError, match=words) as info:
            task.read()
    assert info.value.code == code and str(code) in str(info.value)
    assert isinstance(info.value.__cause__, ni_errors.DaqError)


def test_unknown_codes_keep_the_drivers_first_line():
    assert explain(-123456, "Something odd happened.\nStatus Code: -123456") == "NI-DAQmx error -123456: Something odd happened."


def test_every_mapped_code_tells_what_to_do():
    assert len(STUDENT_MESSAGES) >= 20
    for code, message in STUDENT_MESSAGES.items():
        assert code < 0 and len(message) > 30
