"""The 300 V bank (spec 5.7) and whole charging sessions (spec 5.6, 6.8), stepped as the loop steps them."""
import numpy as np
import pytest
from scipy.optimize import brentq

from labpanel.engines.plants.microgrid import kernel as k
from labpanel.engines.plants.microgrid.battery import LeadAcidBank
from labpanel.engines.plants.microgrid.charger import Stage, Trip
from labpanel.engines.plants.microgrid.model import MicrogridModel
from labpanel.engines.plants.microgrid.pv import PanelConditions, PVArray
from labpanel.engines.plants.microgrid.wind import wind_mpp


def _discharge_curve(current=4.2, dt=10.0):
    """A C10 discharge from full, stepped: (SOC, terminal V) pairs."""
    bank = LeadAcidBank(soc=1.0)
    socs, volts = [], []
    while bank.soc > 0.0:
        bank.step(current, dt)
        socs.append(bank.soc)
        volts.append(bank.voltage(current))
    return np.array(socs[::-1]), np.array(volts[::-1])


def test_c10_discharge_voltages_of_spec_6_8():
    bank = LeadAcidBank(soc=1.0)
    bank.settle(4.2)  # a discharge just begun: i* has caught up with i
    assert bank.voltage(4.2) == pytest.approx(321.2, abs=0.1)
    socs, volts = _discharge_curve()
    at = lambda s: float(np.interp(s, socs, volts))
    assert at(0.76) == pytest.approx(313.6, abs=0.1)
    assert at(0.50) == pytest.approx(310.7, abs=0.1)
    assert at(0.20) == pytest.approx(300.0, abs=0.1)
    assert at(0.048) == pytest.approx(269.4, abs=0.3)
    assert at(0.0) == pytest.approx(221.7, abs=0.3)


def test_rest_voltages():
    assert LeadAcidBank(1.0).voltage() == pytest.approx(322.3, abs=0.05)
    assert LeadAcidBank(0.2).voltage() == pytest.approx(302.3, abs=0.05)


def test_charging_at_2_5_a_voltages_of_spec_6_8():
    bank = LeadAcidBank(soc=0.30)
    seen = {}
    for target in (0.40, 0.60, 0.80, 0.90, 0.95):
        while bank.soc < target:
            bank.step(-2.5, 10.0)
        seen[target] = bank.voltage(-2.5)
    for target, volts in zip((0.40, 0.60, 0.80, 0.90, 0.95), (323.5, 329.1, 336.7, 344.6, 352.0)):
        assert seen[target] == pytest.approx(volts, abs=0.15), target


def test_coulombic_efficiency_and_a_full_bank_takes_no_more_charge():
    bank = LeadAcidBank(soc=0.5)
    bank.step(-4.2, 3600.0)  # 4.2 Ah in
    assert bank.soc == pytest.approx(0.5 + 0.9 * 4.2 / 42.0, abs=1e-9)
    bank.step(-10.0, 10 * 3600.0)
    assert bank.soc == 1.0


def _charge(soc, conditions, hours, wind=0.0, panels=4, mppt=True, duty=0.30):
    model = MicrogridModel(soc=soc)
    model.set_array(PVArray.uniform(panels, 1, conditions))
    model.converting = True
    model.duty = duty
    model.mppt = mppt
    if wind:
        model.wind_connected = True
        model.wind_speed = wind
    return model, model.advance(hours * 3600.0, record_every_s=60.0)


def _first(records, condition):
    index = int(np.argmax(condition))
    assert condition[index], "never happened"
    return records[index]


def test_charging_at_800_w_from_50_percent():
    _, r = _charge(0.5, PanelConditions(1000, 25), 13)
    absorption = _first(r, r[:, k.R_STAGE] == Stage.ABSORPTION)
    assert absorption[k.R_T] / 3600 == pytest.approx(10.2, abs=0.1)
    assert absorption[k.R_SOC] == pytest.approx(0.995, abs=0.001)
    bulk = r[r[:, k.R_STAGE] == Stage.BULK]
    assert bulk[:, k.R_VBAT].max() == pytest.approx(358.0, abs=0.5)  # "bus reaches 358 V"
    assert bulk[:, k.R_PPV].mean() == pytest.approx(800.0, abs=5.0)  # the MPPT holds the MPP
    floating = _first(r, r[:, k.R_STAGE] == Stage.FLOAT)
    assert (floating[k.R_T] - absorption[k.R_T]) / 3600 == pytest.approx(2.0, abs=0.02)
    during = r[(r[:, k.R_STAGE] == Stage.ABSORPTION)]
    assert during[:, k.R_VBAT].max() <= 360.0 + 1e-6
    assert r[-1, k.R_VBAT] == pytest.approx(341.25, abs=0.05)  # float


def test_charging_from_80_percent_takes_4_1_h():
    _, r = _charge(0.8, PanelConditions(1000, 25), 5)
    assert _first(r, r[:, k.R_STAGE] == Stage.ABSORPTION)[k.R_T] / 3600 == pytest.approx(4.1, abs=0.1)


def test_rooftop_noon_553_w_takes_14_6_h():
    _, r = _charge(0.5, PanelConditions.from_ambient(800, 30), 15.5)
    assert r[:100, k.R_PPV].mean() == pytest.approx(553.0, abs=4.0)
    assert _first(r, r[:, k.R_STAGE] == Stage.ABSORPTION)[k.R_T] / 3600 == pytest.approx(14.6, abs=0.15)


def test_pv_and_wind_at_1600_w_reach_360_v_at_89_9_percent_after_4_2_h():
    wind = brentq(lambda v: wind_mpp(v, 358.0).p_out - 800.0, 8.0, 12.0)
    _, r = _charge(0.5, PanelConditions(1000, 25), 5, wind=wind)
    assert (r[100:200, k.R_PPV] + r[100:200, k.R_PWIND]).mean() == pytest.approx(1600.0, abs=15.0)
    absorption = _first(r, r[:, k.R_STAGE] == Stage.ABSORPTION)
    assert absorption[k.R_T] / 3600 == pytest.approx(4.2, abs=0.1)
    assert absorption[k.R_SOC] == pytest.approx(0.899, abs=0.005)


def test_absorption_ends_on_the_current_when_the_sun_gives_little():
    _, r = _charge(0.99, PanelConditions(150, 25), 3)
    absorption = _first(r, r[:, k.R_STAGE] == Stage.ABSORPTION)
    floating = _first(r, r[:, k.R_STAGE] == Stage.FLOAT)
    assert r[r[:, k.R_STAGE] == Stage.ABSORPTION][:, k.R_ICH].max() < 0.84
    assert floating[k.R_T] - absorption[k.R_T] < 180.0  # not the 2 h timer


def test_a_fixed_duty_drifts_off_the_mpp_as_the_bank_rises():
    _, r = _charge(0.5, PanelConditions(1000, 25), 11, mppt=False, duty=0.48)
    assert r[0, k.R_PPV] == pytest.approx(800.0, abs=12.0)
    late = r[np.argmax(r[:, k.R_VBAT])]  # V_in = V_bat(1-D)/D climbs towards Voc with the bank
    assert late[k.R_VIN] == pytest.approx(late[k.R_VBAT] * 0.52 / 0.48, rel=1e-3)
    assert late[k.R_PPV] < r[0, k.R_PPV] - 40.0


def test_output_overcurrent_trips_with_the_charger_limits_off():
    model = MicrogridModel(soc=0.05)
    model.set_array(PVArray.uniform(5, 5), connected=True)
    model.wind_connected = True
    model.wind_speed = 12.0
    model.converting = True
    model.duty = 0.40
    model.advance(60.0)
    assert model.trip is Trip.NONE and model.readings().charger_current <= 10.5 + 1e-9
    model.stage_control = False
    model.advance(60.0)
    assert model.trip is Trip.OUTPUT_OVERCURRENT


def test_low_voltage_disconnect_and_reconnect():
    model = MicrogridModel(soc=0.06)
    model.dc_load_power = 500.0
    model.advance(3 * 3600.0)
    r = model.readings()
    assert r.loads_disconnected and r.load_power == 0.0
    assert model.soc > 0.0
    model.set_array(PVArray.uniform(4))
    model.converting = True
    model.mppt = True
    model.advance(3 * 3600.0)
    assert not model.readings().loads_disconnected
