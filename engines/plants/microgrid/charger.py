"""The hybrid power controller (battery charger): buck-boost with a dsPIC PWM generator (spec 5.6, G18, G19).

Averaged CCM buck-boost: the input (PV/wind) bus sits at V_in = V_bat·(1 − D)/D, and power goes through
with η = 0.95. D = 0 leaves the array at its open-circuit voltage; raising D pulls the input voltage down
the I-V curve to the maximum power point at D_mpp = V_bat/(V_bat + V_mp). The manual's "modulation index
of the PWM signal" is this duty ratio, set in 1 % steps (0-95 %); an optional MPPT switch hands it to
perturb and observe (0.5 % every 0.5 s).

The charger's own limits act on top of the duty, as on any stage charger: bulk (the duty's operating
point, at most 10.5 A) until the bank reaches 360 V or 99.5 % SOC; absorption (constant 360 V) until the
current falls below 0.84 A or 2 h pass; float (341.25 V). A limit only ever lowers the power, so the
array's operating point slides from the duty's point towards its open-circuit voltage.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from enum import IntEnum

from labpanel.engines.plants.microgrid.pv import OperatingPoint, PVArray


class Stage(IntEnum):
    """Charging stage (spec 5.6)."""

    BULK = 0
    ABSORPTION = 1
    FLOAT = 2

    @property
    def label(self) -> str:
        return self.name.lower()


class Trip(IntEnum):
    """Why the charger's protection lamp is lit (spec 5.6, 7.2); NONE when it is not."""

    NONE = 0
    INPUT_OVERVOLTAGE = 1
    OUTPUT_OVERVOLTAGE = 2
    OUTPUT_OVERCURRENT = 3
    REVERSE_INPUT = 4
    SWITCH_ON = 5  # the latch is set at switch-on until the first reset (manual: "reset the protection circuit")

    @property
    def message(self) -> str:
        return {Trip.NONE: "",
                Trip.INPUT_OVERVOLTAGE: "input overvoltage: the DC rail is above 600 V (too many panels in series, or a cold array)",
                Trip.OUTPUT_OVERVOLTAGE: "output overvoltage: the charger's output rose above 370 V (battery disconnected while charging?)",
                Trip.OUTPUT_OVERCURRENT: "output overcurrent: more than 10.5 A into the battery",
                Trip.REVERSE_INPUT: "reverse input: the array is patched with + and − swapped",
                Trip.SWITCH_ON: "latched at switch-on: press the protection reset"}[self]


@dataclass(frozen=True)
class ChargerParams:
    efficiency: float = 0.95
    duty_step: float = 0.01  # the PWM generator's up/down keys
    duty_max: float = 0.95
    mppt_period_s: float = 0.5
    mppt_step: float = 0.005
    input_limit: float = 600.0  # V
    output_limit: float = 370.0  # V
    current_limit: float = 10.5  # A (0.25 C)
    absorption_voltage: float = 360.0
    float_voltage: float = 341.25
    bulk_end_soc: float = 0.995
    absorption_end_current: float = 0.84  # A (0.02 C)
    absorption_max_s: float = 2 * 3600.0
    rebulk_soc: float = 0.90  # float returns to bulk when loads pull the bank below this


CHARGER = ChargerParams()


def input_voltage(v_bat: float, duty: float) -> float:
    """The input bus voltage the buck-boost imposes: V_bat·(1 − D)/D (infinite at D = 0)."""
    return math.inf if duty <= 0.0 else v_bat * (1.0 - duty) / duty


def duty_for_input(v_bat: float, v_in: float) -> float:
    """The duty ratio that puts the input at v_in: D = V_bat/(V_bat + V_in)."""
    return v_bat / (v_bat + v_in)


def check_duty(duty: float, params: ChargerParams = CHARGER) -> float:
    if not math.isfinite(duty) or not 0.0 <= duty <= params.duty_max:
        raise ValueError(f"duty ratio {duty:g} is outside 0 to {params.duty_max:g} (0 to {params.duty_max:.0%}); "
                         "give a fraction such as 0.48")
    return float(duty)


@dataclass(frozen=True)
class ChargerPoint:
    """The charger's steady operating point into a battery held at a fixed voltage."""

    pv: OperatingPoint
    battery_v: float
    battery_i: float  # A into the bank
    dc_rail_v: float
    duty: float
    current_limited: bool
    trip: Trip = Trip.NONE

    def as_dict(self) -> dict:
        return {"pv": {"V": self.pv.v, "I": self.pv.i, "P_W": self.pv.p},
                "battery": {"V": self.battery_v, "I": self.battery_i},
                "dc_rail_V": self.dc_rail_v, "duty": self.duty, "current_limited": self.current_limited,
                "protection": self.trip.name.lower() if self.trip else None}


def steady_point(array: PVArray, battery_voltage: float, duty: float, params: ChargerParams = CHARGER,
                 extra_input_power: float = 0.0) -> ChargerPoint:
    """Where the array settles with the charger at `duty` into a stiff battery at `battery_voltage`.

    `extra_input_power` (W) is what the wind chain's boost adds to the input bus.
    """
    check_duty(duty, params)
    if not math.isfinite(battery_voltage) or battery_voltage <= 0.0:
        raise ValueError(f"battery voltage {battery_voltage:g} V is not possible; give the bank's voltage, e.g. 330")
    voc = array.voc()
    if voc > params.input_limit:
        return ChargerPoint(OperatingPoint(voc, 0.0), battery_voltage, 0.0, voc, duty, False, Trip.INPUT_OVERVOLTAGE)
    if battery_voltage > params.output_limit:
        return ChargerPoint(array.at_voltage(voc), battery_voltage, 0.0, voc, duty, False, Trip.OUTPUT_OVERVOLTAGE)
    v_in = input_voltage(battery_voltage, duty)
    pv = OperatingPoint(voc, 0.0) if v_in >= voc else array.at_voltage(v_in)
    p_in = pv.p + extra_input_power
    current = params.efficiency * p_in / battery_voltage
    limited = current > params.current_limit
    if limited:  # the charger's current loop lowers the power: the array slides towards Voc
        p_pv = params.current_limit * battery_voltage / params.efficiency - extra_input_power
        v_lo = pv.v if math.isfinite(v_in) and v_in < voc else array.mpp().v
        v = _voltage_for_power(array, max(p_pv, 0.0), max(v_lo, array.mpp().v), voc)
        pv = array.at_voltage(v)
        current = params.current_limit
    return ChargerPoint(pv, battery_voltage, current, pv.v, duty, limited)


def _voltage_for_power(array: PVArray, power: float, v_lo: float, v_hi: float) -> float:
    """On the Voc side of the MPP P(V) falls: bisect for the voltage that gives `power`."""
    for _ in range(100):
        mid = 0.5 * (v_lo + v_hi)
        if mid * array.current(mid) > power:
            v_lo = mid
        else:
            v_hi = mid
    return 0.5 * (v_lo + v_hi)
