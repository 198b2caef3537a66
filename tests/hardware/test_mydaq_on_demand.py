"""Simulated myDAQ, 1 Sample (On Demand): known sources, clipping, DIO, loop-back, refusals."""
from __future__ import annotations

import pytest

from labpanel.hardware.errors import ConfigurationError, DaqError
from labpanel.hardware.task import Task

LSB_10V = 20.0 / 65536
LSB_2V = 4.0 / 65536


def read_ai(channel: str, **kwargs) -> float:
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan(channel, **kwargs)
        return task.read()


@pytest.mark.parametrize("volts", [0.0, 1.0, 5.0, 9.5])
def test_power_supply_on_ai0_reads_within_half_an_lsb(mydaq, volts):
    mydaq.bench.power_supply.voltage = volts
    assert read_ai("myDAQ1/ai0") == pytest.approx(volts, abs=LSB_10V / 2)


def test_narrow_range_quantises_finer(mydaq):
    mydaq.bench.power_supply.voltage = 1.2345
    wide = read_ai("myDAQ1/ai0")
    narrow = read_ai("myDAQ1/ai0", min_val=-2, max_val=2)
    assert narrow == pytest.approx(1.2345, abs=LSB_2V / 2)
    assert abs(wide - 1.2345) <= LSB_10V / 2
    assert abs(narrow - 1.2345) < LSB_10V / 4  # the ±2 V range resolves what ±10 V cannot


def test_30_volts_into_the_10_volt_range_clips_and_warns(mydaq):
    mydaq.bench.power_supply.voltage = 30.0
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0")
        value = task.read()
        assert value == pytest.approx(10.0, abs=LSB_10V)
        assert task.overrange == ["myDAQ1/ai0"]
        assert "30.000 V" in task.warnings[0] and "±10 V" in task.warnings[0]


def test_in_range_signal_gives_no_warning(mydaq):
    mydaq.bench.power_supply.voltage = 9.0
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0")
        task.read()
        assert task.overrange == [] and task.warnings == []


def test_two_volt_range_clips_a_five_volt_input(mydaq):
    mydaq.bench.power_supply.voltage = 5.0
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0", min_val=-1, max_val=1)  # -> ±2 V range
        assert task.read() == pytest.approx(2.0, abs=LSB_2V)
        assert task.overrange == ["myDAQ1/ai0"]


def test_range_of_channels_reads_both(mydaq):
    mydaq.bench.power_supply.voltage = 3.0
    mydaq.bench.connect("ai1", "ground")
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0:1")
        values = task.read()
    assert values.shape == (2,)
    assert values[0] == pytest.approx(3.0, abs=LSB_10V) and values[1] == pytest.approx(0.0, abs=LSB_10V)


def test_ao_to_ai_loopback(mydaq):
    mydaq.bench.connect("ai1", "ao0")
    with Task() as out:
        out.ao_channels.add_ao_voltage_chan("myDAQ1/ao0")
        out.write(-3.3)
        assert read_ai("myDAQ1/ai1") == pytest.approx(-3.3, abs=LSB_10V)
        out.write(7.25)
        assert read_ai("myDAQ1/ai1") == pytest.approx(7.25, abs=LSB_10V)


def test_dio_round_trip(mydaq):
    with Task() as out, Task() as inp:
        out.do_channels.add_do_chan("myDAQ1/port0/line0:3")
        inp.di_channels.add_di_chan("myDAQ1/port0/line0:7")
        out.write(0b1010)
        mydaq.bench.set_digital_input(6, True)  # a switch on line 6, which no task drives
        assert inp.read() == [False, True, False, True, False, False, True, False]
        out.write([True, True, False, False])
        assert inp.read()[:4] == [True, True, False, False]


def test_single_line_reads_a_bool(mydaq):
    with Task() as out, Task() as inp:
        out.do_channels.add_do_chan("myDAQ1/port0/line5")
        inp.di_channels.add_di_chan("myDAQ1/port0/line5")
        out.write(True)
        assert inp.read() is True


def test_function_generator_settings_are_checked(mydaq):
    fgen = mydaq.bench.function_generator
    with pytest.raises(ConfigurationError, match="sine, square, triangle"):
        fgen.configure(waveform="sawtooth")
    with pytest.raises(ConfigurationError, match="100000 Hz"):
        fgen.configure(frequency=1e6)
    with pytest.raises(ConfigurationError, match="0 to 30 V"):
        mydaq.bench.power_supply.voltage = 31


@pytest.mark.parametrize("name, fragment", [
    ("myDAQ1/ai2", "valid channels: myDAQ1/ai0, myDAQ1/ai1"),
    ("myDAQ1/ao0", "valid channels: myDAQ1/ai0, myDAQ1/ai1"),
    ("ai0", "DEVICE/CHANNEL"),
    ("Dev9/ai0", "devices here: myDAQ1"),
    ("myDAQ1/ai1:0", "backwards"),
    ("myDAQ1/ai0,myDAQ1/ai0", "listed twice"),
])
def test_bad_analog_input_names_are_refused_with_choices(mydaq, name, fragment):
    with Task() as task, pytest.raises(ConfigurationError, match=fragment):
        task.ai_channels.add_ai_voltage_chan(name)


def test_bad_lines_are_refused_with_choices(mydaq):
    with Task() as task, pytest.raises(ConfigurationError, match=r"line0 \.\. line7|line0:7"):
        task.di_channels.add_di_chan("myDAQ1/port0/line0:8")


def test_range_beyond_the_device_is_refused_with_the_ranges(mydaq):
    with Task() as task, pytest.raises(ConfigurationError, match="±10 V, ±2 V"):
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0", min_val=-30, max_val=30)


def test_terminal_configuration_not_offered_is_refused(mydaq):
    with Task() as task, pytest.raises(ConfigurationError, match="Differential"):
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0", terminal_config="RSE")
    with Task() as task, pytest.raises(ConfigurationError, match='"Differential", "RSE"'):
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0", terminal_config="floating")


def test_rate_above_maximum_is_refused(mydaq):
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0:1")
        with pytest.raises(ConfigurationError, match="maximum of 200000 S/s"):
            task.timing.cfg_samp_clk_timing(250_000, sample_mode="Continuous Samples")


def test_unknown_timing_mode_lists_the_modes(mydaq):
    with Task() as task, pytest.raises(ConfigurationError, match='"1 Sample \\(On Demand\\)".*"Continuous Samples"'):
        task.configure_timing("Forever")


def test_digital_lines_are_software_timed(mydaq):
    with Task() as task:
        task.di_channels.add_di_chan("myDAQ1/port0/line0")
        with pytest.raises(ConfigurationError, match="software-timed"):
            task.timing.cfg_samp_clk_timing(1000, sample_mode="N Samples")


def test_one_kind_of_channel_per_task(mydaq):
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0")
        with pytest.raises(ConfigurationError, match="task of their own"):
            task.ao_channels.add_ao_voltage_chan("myDAQ1/ao0")


def test_output_beyond_channel_range_is_refused(mydaq):
    with Task() as task:
        task.ao_channels.add_ao_voltage_chan("myDAQ1/ao0", min_val=0, max_val=5)
        with pytest.raises(ConfigurationError, match="outside its 0 to 5 V range"):
            task.write(6.0)


def test_closed_task_is_refused(mydaq):
    task = Task()
    task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0")
    task.close()
    with pytest.raises(DaqError, match="closed") as info:
        task.read()
    assert info.value.code == -200088


def test_unplugged_device_refuses_on_demand_read(mydaq):
    mydaq.unplug()
    with Task() as task:
        task.ai_channels.add_ai_voltage_chan("myDAQ1/ai0")
        with pytest.raises(DaqError, match="unplugged") as info:
            task.read()
    assert info.value.code == -201003
