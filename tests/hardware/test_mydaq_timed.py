"""Simulated myDAQ, hardware-timed: real-time pacing, continuity, overflow, unplug, streaming."""
from __future__ import annotations

import csv
import time

import numpy as np
import pytest
from nptdms import TdmsFile

from labpanel.hardware.errors import DaqError
from labpanel.hardware.task import Task

LSB_10V = 20.0 / 65536


def sine_recurrence_residual(x: np.ndarray, frequency: float, rate: float) -> np.ndarray:
    """For a sampled sine x[k+1] + x[k-1] = 2 cos(w) x[k]; a lost or repeated sample breaks it."""
    w = 2 * np.pi * frequency / rate
    return x[2:] + x[:-2] - 2 * np.cos(w) * x[1:-1]


def continuous_ai(rate: float, **timing) -> Task:
    task = Task()
    task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0:1")
    task.timing.cfg_samp_clk_timing(rate, sample_mode="Continuous Samples", **timing)
    return task


def test_continuous_acquisition_loses_and_repeats_no_sample(mydaq):
    mydaq.bench.power_supply.voltage = 4.0
    mydaq.bench.function_generator.configure(waveform="sine", frequency=997.0, amplitude=5.0, offset=0.0)
    rate = 50_000.0
    with continuous_ai(rate) as task:
        task.start()
        started = time.monotonic()
        blocks = []
        while time.monotonic() - started < 0.6:
            time.sleep(0.03)
            blocks.append(task.read())
        elapsed = time.monotonic() - started
        data = np.hstack(blocks)
        assert data.shape[1] == task.samples_read
    assert data.shape[1] == pytest.approx(rate * elapsed, rel=0.15)  # paced in real time
    assert np.abs(data[0] - 4.0).max() <= LSB_10V / 2
    residual = sine_recurrence_residual(data[1], 997.0, rate)
    assert np.abs(residual).max() < 4 * LSB_10V
    # the check has teeth: dropping one sample breaks the recurrence far beyond quantisation
    assert np.abs(sine_recurrence_residual(np.delete(data[1], 5000), 997.0, rate)).max() > 100 * LSB_10V


def test_every_n_samples_callback_delivers_consecutive_blocks(mydaq):
    mydaq.bench.function_generator.configure(frequency=311.0, amplitude=8.0)
    blocks: list[np.ndarray] = []
    with continuous_ai(20_000.0) as task:
        task.register_every_n_samples_acquired_into_buffer_event(1000, lambda t, n: blocks.append(t.read(n)))
        task.start()
        deadline = time.monotonic() + 5
        while len(blocks) < 10 and time.monotonic() < deadline:
            time.sleep(0.02)
    assert len(blocks) >= 10 and all(b.shape == (2, 1000) for b in blocks)
    signal = np.hstack(blocks[:10])[1]
    assert np.abs(sine_recurrence_residual(signal, 311.0, 20_000.0)).max() < 4 * LSB_10V


def test_reading_too_slowly_overflows_with_the_daqmx_error(mydaq):
    with continuous_ai(10_000.0) as task:
        task.input_buffer_size = 1000  # 0.1 s of samples
        task.start()
        time.sleep(0.3)
        with pytest.raises(DaqError, match="reads too slowly") as info:
            task.read(100)
    assert info.value.code == -200279


def test_finite_acquisition_returns_exactly_n_samples(mydaq):
    mydaq.bench.power_supply.voltage = 2.5
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0")
        task.timing.cfg_samp_clk_timing(10_000, sample_mode="N Samples", samps_per_chan=2000)
        started = time.monotonic()
        data = task.read()
        took = time.monotonic() - started
        assert data.shape == (2000,) and task.is_task_done()
    assert np.abs(data - 2.5).max() <= LSB_10V / 2
    assert took >= 0.15  # 2000 samples at 10 kS/s take 0.2 s of device time


def test_unplug_mid_acquisition_keeps_every_sample_acquired(mydaq):
    rate = 10_000.0
    with continuous_ai(rate) as task:
        before_start = mydaq.now()
        task.start()
        after_start = mydaq.now()
        time.sleep(0.1)
        first = task.read()
        time.sleep(0.1)
        mydaq.unplug()
        time.sleep(0.05)
        rest = task.read()
        total = first.shape[1] + rest.shape[1]
        assert total == task.samples_acquired
        # every sample clocked before the cable came out, and none after it
        assert (mydaq.unplugged_at - after_start) * rate - 1 <= total <= (mydaq.unplugged_at - before_start) * rate + 1
        with pytest.raises(DaqError, match="unplugged") as info:
            task.read()
    assert info.value.code == -201003


def test_a_second_running_ai_task_is_refused(mydaq):
    with continuous_ai(1000.0) as first, continuous_ai(1000.0) as second:
        first.start()
        with pytest.raises(DaqError, match="in use by another running task") as info:
            second.start()
    assert info.value.code == -50103


def test_hardware_timed_single_point_follows_the_clock(mydaq):
    mydaq.bench.power_supply.voltage = 1.5
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0")
        task.timing.cfg_samp_clk_timing(100, sample_mode="1 Sample (HW Timed)")
        started = time.monotonic()
        values = [task.read() for _ in range(6)]
        took = time.monotonic() - started
    assert all(v == pytest.approx(1.5, abs=LSB_10V) for v in values)
    assert 0.04 <= took < 1.0  # six clock ticks at 100 S/s


def test_power_supply_knob_turned_during_acquisition(mydaq):
    mydaq.bench.power_supply.voltage = 1.0
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0")
        task.timing.cfg_samp_clk_timing(10_000, sample_mode="Continuous Samples")
        task.start()
        time.sleep(0.1)
        mydaq.bench.power_supply.voltage = 6.0
        time.sleep(0.1)
        data = task.read()
    assert data[0] == pytest.approx(1.0, abs=LSB_10V) and data[-1] == pytest.approx(6.0, abs=LSB_10V)


def test_stream_to_tdms_holds_every_sample_read(mydaq, tmp_path):
    path = tmp_path / "run.tdms"
    blocks = []
    with continuous_ai(20_000.0) as task:
        task.stream_to(path)
        task.start()
        for _ in range(5):
            time.sleep(0.04)
            blocks.append(task.read())
        # flushed per block: readable while the task still runs
        assert len(TdmsFile.read(path)["Acquisition"]["myDAQ1_ai0"]) == sum(b.shape[1] for b in blocks)
    data = np.hstack(blocks)
    tdms = TdmsFile.read(path)
    group = tdms["Acquisition"]
    np.testing.assert_array_equal(group["myDAQ1_ai0"][:], data[0])
    np.testing.assert_array_equal(group["myDAQ1_ai1"][:], data[1])
    assert group["myDAQ1_ai1"].properties["wf_increment"] == pytest.approx(1 / 20_000)
    assert group["myDAQ1_ai1"].properties["unit_string"] == "V"


def test_stream_to_csv_names_signals_and_units(mydaq, tmp_path):
    path = tmp_path / "run.csv"
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0:1")
        task.timing.cfg_samp_clk_timing(1000, sample_mode="N Samples", samps_per_chan=100)
        task.stream_to(path)
        data = task.read()
    rows = list(csv.reader(path.open()))
    assert rows[0] == ["t", "myDAQ1/ai0", "myDAQ1/ai1"] and rows[1] == ["s", "V", "V"]
    assert len(rows) == 2 + 100
    assert float(rows[-1][0]) == pytest.approx(0.099)
    np.testing.assert_allclose([float(r[2]) for r in rows[2:]], data[1], atol=1e-6)


def test_ao_waveform_loops_back_sample_exact(mydaq):
    mydaq.bench.connect("ai1", "ao0")
    levels = np.array([-5.0, -2.5, 0.0, 2.5, 5.0] * 20)
    with Task() as out, Task() as inp:
        out.ao_channels.add_ao_voltage_chan("myDAQ1/ao0")
        out.timing.cfg_samp_clk_timing(1000, sample_mode="Continuous Samples")
        out.write(levels)  # auto-starts, regenerates
        inp.ai_channels.add_ai_voltage_chan("myDAQ1/ai1")
        inp.timing.cfg_samp_clk_timing(1000, sample_mode="N Samples", samps_per_chan=200)
        data = inp.read()
    # every reading is one of the written levels (no interpolation, nothing invented)
    assert np.min(np.abs(data[:, None] - levels[None, :5]), axis=1).max() <= LSB_10V
    assert len(set(np.round(data, 2))) == 5


def test_stream_folder_must_exist(mydaq, tmp_path):
    from labpanel.hardware.errors import ConfigurationError

    with continuous_ai(1000.0) as task, pytest.raises(ConfigurationError, match="does not exist"):
        task.stream_to(tmp_path / "missing" / "run.tdms")
