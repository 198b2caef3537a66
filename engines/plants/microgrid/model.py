"""`MicrogridModel`: the time-stepped microgrid (PV, wind chain, charger, bank, DC bus) as a Python object.

It owns the state, inputs and parameter arrays of `kernel.run_steps` and gives them names. Not
thread-safe by itself: the simulated bench (`hardware/sim/microgrid_bench.py`) wraps it in a lock.

    model = MicrogridModel(soc=0.5)
    model.set_array(PVArray.uniform(4), connected=True)
    model.switch_on(); model.mppt = True
    records = model.advance(3600.0, record_every_s=60.0)   # one hour, a record a minute
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from labpanel.engines.plants.microgrid import kernel as k
from labpanel.engines.plants.microgrid.battery import BANK, BLOCK, BankRatings, BankState, LeadAcidBlock
from labpanel.engines.plants.microgrid.charger import CHARGER, ChargerParams, Stage, Trip
from labpanel.engines.plants.microgrid.pv import PVArray
from labpanel.engines.plants.microgrid.wind import WIND, WIND_CURVE_STEP, WindChainParams, mppt_power_curve

LOOP_STEP_S = 0.05  # the Simulation Loop's step for the slow states (spec 3)
SPEED_FACTORS = (1.0, 60.0, 600.0)  # real time, a minute per second, ten minutes per second
PV_TABLE_POINTS = 2049
DC_LOAD_STEP_W = 100.0  # DC loads switch in 100 W steps at 300 V (spec 5.8)
DC_LOAD_RATED_V = 300.0


@dataclass(frozen=True)
class MicrogridReadings:
    """What the meters show after the last step (SI units: V, A, W, s; fractions for SOC and duty)."""

    t: float
    soc: float
    bank_voltage: float  # V at the bank's terminals (= the 300 V DC bus)
    bank_current: float  # A, + into the bank (charging), − out of it
    charger_current: float  # A from the charger into the bank (the ammeter of the procedure)
    dc_rail_voltage: float  # V at the charger's input (spec G18)
    pv_voltage: float
    pv_current: float
    pv_power: float
    wind_power: float  # W the wind chain's boost puts on the input bus
    duty: float  # the duty ratio the PWM generator applies
    stage: Stage
    current_limited: bool  # the charger's own limit is holding the power back
    trip: Trip
    load_power: float  # W into the DC loads
    inverter_power: float  # W drawn by the inverters
    loads_disconnected: bool  # the low-voltage disconnect is open
    rotor_speed: float  # rad/s
    wind_dc_voltage: float  # V at the rectifier
    wind_dc_current: float
    aero_power: float  # W of shaft power

    @property
    def rotor_rpm(self) -> float:
        return self.rotor_speed * 30.0 / math.pi


def _parameter_vector(block: LeadAcidBlock, bank: BankRatings, charger: ChargerParams, wind: WindChainParams) -> np.ndarray:
    p = np.zeros(k.N_PARAM)
    p[k.P_E0], p[k.P_R], p[k.P_K], p[k.P_KCH] = block.e0, block.r, block.k, block.k_charge
    p[k.P_A], p[k.P_B], p[k.P_Q], p[k.P_TAU] = block.a, block.b, block.q, block.filter_tau_s
    p[k.P_ETA_C], p[k.P_BLOCKS], p[k.P_NOMINAL_AH] = block.coulombic_efficiency, bank.blocks, block.nominal_ah
    p[k.P_LVD], p[k.P_RECONNECT] = bank.low_voltage_disconnect, bank.reconnect_voltage
    p[k.P_ETA], p[k.P_DUTY_MAX] = charger.efficiency, charger.duty_max
    p[k.P_MPPT_PERIOD], p[k.P_MPPT_STEP] = charger.mppt_period_s, charger.mppt_step
    p[k.P_IN_LIMIT], p[k.P_OUT_LIMIT], p[k.P_I_LIMIT] = charger.input_limit, charger.output_limit, charger.current_limit
    p[k.P_V_ABS], p[k.P_V_FLOAT], p[k.P_BULK_SOC] = charger.absorption_voltage, charger.float_voltage, charger.bulk_end_soc
    p[k.P_ABS_END_I], p[k.P_ABS_MAX_S], p[k.P_REBULK_SOC] = (charger.absorption_end_current, charger.absorption_max_s,
                                                             charger.rebulk_soc)
    p[k.P_RHO], p[k.P_RADIUS], p[k.P_ETA_MECH], p[k.P_BETA] = wind.rho, wind.radius, wind.eta_mech, wind.pitch_deg
    p[k.P_J], p[k.P_KE], p[k.P_POLES], p[k.P_RS], p[k.P_LS] = wind.inertia, wind.k_e, wind.pole_pairs, wind.r_s, wind.l_s
    p[k.P_VD], p[k.P_RL], p[k.P_VSW], p[k.P_DB_MAX] = wind.diode_drop, wind.r_l, wind.v_sw, wind.d_max
    p[k.P_FURL] = wind.furl_speed
    return p


class MicrogridModel:
    """PV array and wind chain → charger → 300 V bank and DC bus, stepped at `step` seconds."""

    def __init__(self, soc: float = 0.5, *, step: float = LOOP_STEP_S, block: LeadAcidBlock = BLOCK,
                 bank: BankRatings = BANK, charger: ChargerParams = CHARGER, wind: WindChainParams = WIND) -> None:
        if not (math.isfinite(step) and 0.0 < step <= 1.0):
            raise ValueError(f"step {step:g} s is outside (0, 1] s; the loop's step is {LOOP_STEP_S} s")
        self.step = float(step)
        self.block, self.bank, self.charger_params, self.wind_params = block, bank, charger, wind
        self._p = _parameter_vector(block, bank, charger, wind)
        self._s = np.zeros(k.N_STATE)
        self._u = np.zeros(k.N_INPUT)
        self._u[k.U_STAGE_CONTROL] = 1.0
        self._u[k.U_BATTERY_CONNECTED] = 1.0
        self._s[k.S_MPPT_DIR] = 1.0
        self._wind_curve = mppt_power_curve(wind)
        self._pv_i = np.zeros(2)
        self._dv = 1.0
        self.array: PVArray | None = None
        self.set_soc(soc)

    # ---- instructor settings and wiring ----------------------------------------------------------
    def set_soc(self, soc: float) -> None:
        """Put the bank at rest at `soc` (0..1), as a C10 discharge from full leaves it."""
        state = BankState.at_soc(soc, self.block)
        self._s[k.S_IT], self._s[k.S_ISTAR], self._s[k.S_EXP] = state.it, state.i_star, state.exp_zone
        self._s[k.S_VBAT] = 0.0
        self._s[k.S_STAGE] = float(Stage.BULK)

    def set_array(self, array: PVArray | None, connected: bool = True) -> None:
        """The array patched to the charger's input (None or connected=False: no PV on the input)."""
        self.array = array
        if array is None or not connected or array.panel_count == 0:
            self._pv_i = np.zeros(2)
            self._dv = 1.0
            self._u[k.U_PV_CONNECTED] = 0.0
            return
        volts, amps = array.iv_curve(PV_TABLE_POINTS)
        self._dv = float(volts[1] - volts[0]) if volts[-1] > 0 else 1.0
        self._pv_i = np.maximum(amps, 0.0)
        self._u[k.U_PV_CONNECTED] = 1.0 if volts[-1] > 0 else 0.0

    def array_voc(self) -> float:
        """Open-circuit voltage (V) of the array on the charger's input (0 when none)."""
        return self._dv * (self._pv_i.size - 1) if self._u[k.U_PV_CONNECTED] > 0.5 else 0.0

    def open_rail_voltage(self) -> float:
        """The charger's input with no current drawn: the array's Voc, or the wind rectifier's open voltage."""
        v = self.array_voc()
        if self.wind_connected:
            w = self.wind_params
            v = max(v, 3.0 * math.sqrt(6.0) / math.pi * w.k_e * float(self._s[k.S_OMEGA]) - 2.0 * w.diode_drop)
        return v

    # ---- inputs ----------------------------------------------------------------------------------
    def _flag(self, index: int) -> bool:
        return bool(self._u[index] > 0.5)

    converting = property(lambda self: self._flag(k.U_CONVERTING),
                          lambda self, on: self._u.__setitem__(k.U_CONVERTING, float(bool(on))),
                          doc="The charger converts: on, PWM on, MCB closed, input and output patched.")
    mppt = property(lambda self: self._flag(k.U_MPPT), lambda self, on: self._set_mppt(on),
                    doc="The MPPT switch: perturb and observe sets the duty.")
    stage_control = property(lambda self: self._flag(k.U_STAGE_CONTROL),
                             lambda self, on: self._u.__setitem__(k.U_STAGE_CONTROL, float(bool(on))),
                             doc="The charger's current and voltage limits (an instructor may switch them off).")
    wind_connected = property(lambda self: self._flag(k.U_WIND_CONNECTED),
                              lambda self, on: self._u.__setitem__(k.U_WIND_CONNECTED, float(bool(on))))
    furling = property(lambda self: self._flag(k.U_FURLING),
                       lambda self, on: self._u.__setitem__(k.U_FURLING, float(bool(on))))
    output_open = property(lambda self: self._flag(k.U_OUTPUT_OPEN),
                           lambda self, on: self._u.__setitem__(k.U_OUTPUT_OPEN, float(bool(on))),
                           doc="The charger's output is not patched to the bank (or its MCB opened under load).")

    def _set_mppt(self, on: bool) -> None:
        if on and not self._flag(k.U_MPPT):
            self._s[k.S_DUTY] = max(self._u[k.U_DUTY], self.charger_params.mppt_step)  # P&O starts from the knob
        self._u[k.U_MPPT] = float(bool(on))

    @property
    def duty(self) -> float:
        return float(self._u[k.U_DUTY])

    @duty.setter
    def duty(self, value: float) -> None:
        if not (math.isfinite(value) and 0.0 <= value <= self.charger_params.duty_max):
            raise ValueError(f"duty ratio {value:g} is outside 0 to {self.charger_params.duty_max:g}")
        self._u[k.U_DUTY] = float(value)

    @property
    def wind_speed(self) -> float:
        return float(self._u[k.U_WIND_SPEED])

    @wind_speed.setter
    def wind_speed(self, value: float) -> None:
        if not (math.isfinite(value) and 0.0 <= value <= self.wind_params.knob_max):
            raise ValueError(f"wind speed {value:g} m/s is outside the wind simulator's 0 to {self.wind_params.knob_max:g} m/s")
        self._u[k.U_WIND_SPEED] = float(value)

    @property
    def dc_load_power(self) -> float:
        """Rated power (W at 300 V) of the resistive DC loads switched on."""
        return float(self._u[k.U_LOAD_CONDUCTANCE] * DC_LOAD_RATED_V ** 2)

    @dc_load_power.setter
    def dc_load_power(self, watts: float) -> None:
        if not (math.isfinite(watts) and watts >= 0.0):
            raise ValueError(f"DC load {watts:g} W is not possible; give 0 W or more")
        self._u[k.U_LOAD_CONDUCTANCE] = float(watts) / DC_LOAD_RATED_V ** 2

    @property
    def inverter_power(self) -> float:
        return float(self._u[k.U_INVERTER_POWER])

    @inverter_power.setter
    def inverter_power(self, watts: float) -> None:
        self._u[k.U_INVERTER_POWER] = float(watts)

    # ---- protection ------------------------------------------------------------------------------
    @property
    def trip(self) -> Trip:
        return Trip(int(self._s[k.S_TRIP]))

    def set_trip(self, trip: Trip) -> None:
        """Latch a trip found outside the loop (a reversed input, an overvoltage seen at switch-on)."""
        if self._s[k.S_TRIP] == 0.0:
            self._s[k.S_TRIP] = float(int(trip))

    def reset_protection(self) -> None:
        self._s[k.S_TRIP] = 0.0

    # ---- time ------------------------------------------------------------------------------------
    def advance(self, seconds: float, record_every_s: float | None = None) -> np.ndarray:
        """Step the model through `seconds`; returns the records (columns kernel.R_*), one per record_every_s."""
        n = int(round(seconds / self.step))
        every = 0 if not record_every_s else max(int(round(record_every_s / self.step)), 1)
        records = np.zeros((n // every if every else 0, k.N_RECORD))
        if n <= 0:
            return records
        written = k.run_steps(self._s, self._u, self._p, self._pv_i, self._dv, self._wind_curve, WIND_CURVE_STEP, n,
                               self.step, every, records)
        return records[:written]

    def advance_steps(self, n_steps: int, record_every: int, records: np.ndarray) -> int:
        """The kernel itself, for callers that keep their own record buffer (the CLI's progress bar)."""
        return int(k.run_steps(self._s, self._u, self._p, self._pv_i, self._dv, self._wind_curve, WIND_CURVE_STEP,
                               int(n_steps), self.step,
                               int(record_every), records))

    # ---- meters ----------------------------------------------------------------------------------
    @property
    def soc(self) -> float:
        return 1.0 - float(self._s[k.S_IT]) / self.block.nominal_ah

    @property
    def stage(self) -> Stage:
        return Stage(int(self._s[k.S_STAGE]))

    def bank_voltage(self) -> float:
        """Volts at the bank's terminals now (the last step's, or at rest before any step)."""
        v = float(self._s[k.S_VBAT])
        return v if v > 0.0 else float(k.bank_voltage(0.0, self._s, self._p))

    def readings(self) -> MicrogridReadings:
        s = self._s
        return MicrogridReadings(
            t=float(s[k.S_T]), soc=self.soc, bank_voltage=self.bank_voltage(), bank_current=-float(s[k.S_IBANK]),
            charger_current=float(s[k.S_ICH]),
            dc_rail_voltage=float(s[k.S_VIN]) if self.converting and s[k.S_T] > 0 else self.open_rail_voltage(),
            pv_voltage=float(s[k.S_VIN]) if self._u[k.U_PV_CONNECTED] > 0.5 else 0.0,
            pv_current=float(s[k.S_IPV]), pv_power=float(s[k.S_PPV]), wind_power=float(s[k.S_PWIND]),
            duty=float(s[k.S_DUTY_APPLIED]), stage=self.stage, current_limited=bool(s[k.S_LIMITED] > 0.5),
            trip=self.trip, load_power=float(s[k.S_PLOAD]), inverter_power=float(s[k.S_PINV]),
            loads_disconnected=bool(s[k.S_LVD] > 0.5), rotor_speed=float(s[k.S_OMEGA]),
            wind_dc_voltage=float(s[k.S_VDC_WIND]), wind_dc_current=float(s[k.S_IDC_WIND]),
            aero_power=float(s[k.S_PAERO]))
