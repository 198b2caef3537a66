"""The simulated battery-charging bench of the hybrid microgrid (spec 1.6, 5, 7.2-7.3), Qt-free.

What the student operates, as on the rig:

- `bench.wiring`: the solar-wind wiring panel and the patch leads (`WiringPanel`, terminals P1±…P5±,
  W±, OUT±, CHG IN±, CHG OUT±, A±, BAT±);
- `bench.charger`: the hybrid power controller's front: power switch, protection lamp and reset, the
  charger MCB, the dsPIC PWM generator (on/off, duty up/down in 1 %), the MPPT switch, the DC rail
  voltmeter and the ammeter in the battery lead;
- `bench.bank_meter`: the battery bank's V, I (+ charging) and state of charge;
- `bench.wind_simulator`: the wind-speed knob (0-14 m/s);
- `bench.dc_loads`: five 100 W switches on the 300 V DC bus;
- `bench.instructor`: irradiance, ambient temperature, per-panel shading, starting SOC, furling, the
  charger's limits;
- `bench.dc_bus`: the 300 V bus as the FACTS benches see it: `voltage()` and `draw(power_w, seconds)`.

Time: `bench.step(seconds)` advances the physics (the loop's 0.05 s steps); `bench.start(speed)` runs a
background clock at 1x, 60x or 600x and `bench.stop()` ends it. Every method is thread-safe: a GUI
presses keys while the clock thread steps. Readings come as one immutable snapshot (`bench.readings()`).
"""
from __future__ import annotations

import math
import threading
import time
from collections import deque
from dataclasses import dataclass

import numpy as np

from labpanel.engines.plants.microgrid.charger import CHARGER, Trip
from labpanel.engines.plants.microgrid.model import (DC_LOAD_STEP_W, LOOP_STEP_S, SPEED_FACTORS, MicrogridModel,
                                                     MicrogridReadings)
from labpanel.engines.plants.microgrid.observations import ChargingObservation
from labpanel.engines.plants.microgrid.pv import (PanelConditions, PanelInString, PVArray, cell_temperature)
from labpanel.hardware.errors import ConfigurationError
from labpanel.hardware.sim.microgrid_wiring import PANEL_COUNT, WiringPanel, WiringReport

DC_LOAD_SWITCHES = 5
HISTORY_LENGTH = 200_000


class DCBreaker:
    """The charger's DC MCB (2-pole C10): on, off or tripped; a tripped handle is reset by off, then on."""

    def __init__(self, lock: threading.RLock, changed) -> None:
        self._lock = lock
        self._changed = changed
        self._state = "off"

    @property
    def state(self) -> str:
        with self._lock:
            return self._state

    @property
    def closed(self) -> bool:
        return self.state == "on"

    def switch_on(self) -> None:
        with self._lock:
            if self._state == "tripped":
                raise ConfigurationError("the charger MCB has tripped: push its handle to OFF first, then ON")
            self._state = "on"
        self._changed()

    def switch_off(self) -> None:
        with self._lock:
            self._state = "off"
        self._changed()

    def trip(self) -> None:
        with self._lock:
            self._state = "tripped"


class ChargerFront:
    """The hybrid power controller (battery charger) as the student operates it."""

    def __init__(self, bench: "MicrogridBench") -> None:
        self._bench = bench
        self._lock = bench._lock
        self.mcb = DCBreaker(bench._lock, bench._sync)
        self._on = False
        self._pwm = False
        self._duty_percent = 0
        self._mppt = False

    # power switch and protection
    @property
    def is_on(self) -> bool:
        with self._lock:
            return self._on

    def switch_on(self) -> None:
        with self._lock:
            if not self._on:
                self._on = True
                self._bench._model.set_trip(Trip.SWITCH_ON)
        self._bench._sync()

    def switch_off(self) -> None:
        with self._lock:
            self._on = False
            self._pwm = False
            self._bench._model.reset_protection()
        self._bench._sync()

    @property
    def protection_lit(self) -> bool:
        """The protection lamp: lit while a trip is latched (and the charger is on)."""
        return self.trip is not Trip.NONE

    @property
    def trip(self) -> Trip:
        with self._lock:
            return self._bench._model.trip if self._on else Trip.NONE

    def reset_protection(self) -> None:
        """The reset button: clears the latch; a cause still present trips it again at once."""
        with self._lock:
            if self._on:
                self._bench._model.reset_protection()
        self._bench._sync()

    # dsPIC PWM generator
    @property
    def pwm_on(self) -> bool:
        with self._lock:
            return self._pwm

    def set_pwm(self, on: bool) -> None:
        with self._lock:
            if on and not self._on:
                raise ConfigurationError("the PWM generator is powered by the charger: switch the charger on first")
            self._pwm = bool(on)
        self._bench._sync()

    @property
    def duty_percent(self) -> int:
        """The duty ratio the PWM generator's display shows, 0-95 %."""
        with self._lock:
            return self._duty_percent

    def duty_up(self, presses: int = 1) -> int:
        return self._press(+int(presses))

    def duty_down(self, presses: int = 1) -> int:
        return self._press(-int(presses))

    def set_duty_percent(self, percent: int) -> int:
        with self._lock:
            return self._press(int(percent) - self._duty_percent)

    def _press(self, delta: int) -> int:
        with self._lock:
            if not self._on:
                raise ConfigurationError("the charger is off: switch it on before setting the duty ratio")
            top = round(CHARGER.duty_max * 100)
            self._duty_percent = min(max(self._duty_percent + delta, 0), top)
            self._bench._model.duty = self._duty_percent / 100.0
            return self._duty_percent

    @property
    def mppt(self) -> bool:
        with self._lock:
            return self._mppt

    def set_mppt(self, on: bool) -> None:
        """The MPPT switch: perturb and observe takes over the duty (from the present setting)."""
        with self._lock:
            self._mppt = bool(on)
        self._bench._sync()

    # meters
    def dc_rail_voltage(self) -> float:
        """The DC rail voltmeter (charger input); reads only while the charger is on, negative if reversed."""
        with self._lock:
            if not self._on:
                return 0.0
            sign = -1.0 if self._bench._report.input_polarity < 0 else 1.0
            return sign * self._bench._model.readings().dc_rail_voltage

    def ammeter(self) -> float:
        """The DC ammeter in the battery lead (A, + while charging), 0 when it is not in the lead."""
        with self._lock:
            report = self._bench._report
            if report.output_path != "ammeter" or not self.mcb.closed:
                return 0.0
            return report.ammeter_sign * self._bench._model.readings().charger_current


class BankMeter:
    """The battery bank's meter: terminal voltage, current (+ into the bank) and state of charge."""

    rating = "300 V, 42 Ah (25 × 12 V, 42 Ah in series)"  # the nameplate of procedure step 1
    nominal_voltage = 300.0

    def __init__(self, bench: "MicrogridBench") -> None:
        self._bench = bench

    def voltage(self) -> float:
        with self._bench._lock:
            return self._bench._model.bank_voltage()

    def current(self) -> float:
        with self._bench._lock:
            return self._bench._model.readings().bank_current

    def soc(self) -> float:
        with self._bench._lock:
            return self._bench._model.soc


class WindSimulator:
    """The wind simulator's knob; the turbine, rectifier and boost are wired to W+ and W- on the panel.

    Instead of the knob, the chain may follow a wind record (the rooftop turbine, spec 5.3):
    `set_wind_profile(times_s, speeds)` from now on, repeating; `set_wind_speed` returns to the knob.
    """

    PROFILE_STEP_S = 1.0  # the wind changes at most once a second of the bench's time

    def __init__(self, bench: "MicrogridBench") -> None:
        self._bench = bench
        self._profile: tuple[np.ndarray, np.ndarray, float] | None = None

    @property
    def following_profile(self) -> bool:
        with self._bench._lock:
            return self._profile is not None

    def set_wind_profile(self, times_s, speeds) -> None:
        """Follow a wind record: speeds (m/s) at times (s, increasing, from 0), linear between, repeating."""
        t = np.asarray(times_s, dtype=float)
        v = np.asarray(speeds, dtype=float)
        if t.ndim != 1 or t.shape != v.shape or t.size < 2:
            raise ConfigurationError("a wind record needs two or more (time, speed) pairs of equal length")
        if not (np.all(np.isfinite(t)) and np.all(np.isfinite(v))) or t[0] != 0.0 or np.any(np.diff(t) <= 0):
            raise ConfigurationError("a wind record's times must start at 0 s and increase")
        top = self._bench._model.wind_params.knob_max
        if v.min() < 0.0 or v.max() > top:
            raise ConfigurationError(f"a wind record's speeds must be within 0 to {top:g} m/s")
        with self._bench._lock:
            self._profile = (t, v, self._bench._model.readings().t)
            self._apply(self._profile[2])

    def _apply(self, now: float) -> None:
        if self._profile is not None:
            t, v, start = self._profile
            self._bench._model.wind_speed = float(np.interp((now - start) % t[-1], t, v))

    @property
    def wind_speed(self) -> float:
        with self._bench._lock:
            return self._bench._model.wind_speed

    def set_wind_speed(self, metres_per_second: float) -> None:
        with self._bench._lock:
            self._profile = None
            try:
                self._bench._model.wind_speed = float(metres_per_second)
            except ValueError as exc:
                raise ConfigurationError(str(exc)) from None


class DCLoads:
    """Five 100 W resistive loads (rated at 300 V) on the DC bus."""

    def __init__(self, bench: "MicrogridBench") -> None:
        self._bench = bench
        self._on = [False] * DC_LOAD_SWITCHES

    def switches(self) -> list[bool]:
        with self._bench._lock:
            return list(self._on)

    def set(self, index: int, on: bool) -> None:
        if not 0 <= int(index) < DC_LOAD_SWITCHES:
            raise ConfigurationError(f"there is no DC load switch {index}; they are numbered 0 to {DC_LOAD_SWITCHES - 1}")
        with self._bench._lock:
            self._on[int(index)] = bool(on)
            self._bench._model.dc_load_power = DC_LOAD_STEP_W * sum(self._on)


PRESETS = {
    # name: (irradiance W/m², ambient °C, cell temperature °C or None for the NOCT rule)  (spec 5.1)
    "STC": (1000.0, 25.0, 25.0),
    "rooftop noon": (800.0, 30.0, None),
}


class Instructor:
    """The instructor's page: the sky, the starting state of charge and what the rig permits.

    The bench starts at the STC preset (1000 W/m², cells at 25 °C), where spec 6.8's numbers hold.
    """

    def __init__(self, bench: "MicrogridBench") -> None:
        self._bench = bench
        self.irradiance, self.ambient, self.cell_temp_override = PRESETS["STC"]
        self.panel_irradiance: dict[int, float] = {}

    def preset(self, name: str) -> None:
        """"STC" or "rooftop noon" (spec 5.1)."""
        if name not in PRESETS:
            raise ConfigurationError(f"there is no preset {name!r}; choose " + " or ".join(PRESETS))
        g, ambient, cell = PRESETS[name]
        self.set_conditions(g, ambient, cell)

    def set_conditions(self, irradiance: float | None = None, ambient: float | None = None,
                       cell_temp: float | None = None) -> None:
        """Irradiance (W/m²) and ambient temperature (°C), the cells following by the NOCT rule; or
        cell_temp (°C) to fix the cells' temperature instead (as the STC preset does)."""
        with self._bench._lock:
            if irradiance is not None:
                if not (math.isfinite(irradiance) and 0.0 <= irradiance <= 1500.0):
                    raise ConfigurationError(f"irradiance {irradiance:g} W/m² is outside 0 to 1500 W/m²")
                self.irradiance = float(irradiance)
            if ambient is not None:
                if not (math.isfinite(ambient) and -40.0 <= ambient <= 60.0):
                    raise ConfigurationError(f"ambient temperature {ambient:g} °C is outside −40 to 60 °C")
                self.ambient = float(ambient)
            self.cell_temp_override = None if cell_temp is None else float(cell_temp)
        self._bench._sync(force_array=True)

    def set_panel_irradiance(self, panel: int, irradiance: float | None) -> None:
        """Shade one panel (1-5): its own irradiance, or None to follow the sky again."""
        if not 1 <= int(panel) <= self._bench.wiring.panel_count:
            raise ConfigurationError(f"there is no panel {panel}; the panels are 1 to {self._bench.wiring.panel_count}")
        with self._bench._lock:
            if irradiance is None:
                self.panel_irradiance.pop(int(panel), None)
            else:
                if not (math.isfinite(irradiance) and irradiance >= 0.0):
                    raise ConfigurationError(f"irradiance {irradiance:g} W/m² is not possible; give 0 or more")
                self.panel_irradiance[int(panel)] = float(irradiance)
        self._bench._sync(force_array=True)

    def set_soc(self, soc: float) -> None:
        """Put the bank at rest at this state of charge (0..1)."""
        with self._bench._lock:
            try:
                self._bench._model.set_soc(float(soc))
            except ValueError as exc:
                raise ConfigurationError(str(exc)) from None

    @property
    def furling(self) -> bool:
        with self._bench._lock:
            return self._bench._model.furling

    @property
    def charger_limits(self) -> bool:
        with self._bench._lock:
            return self._bench._model.stage_control

    def set_furling(self, on: bool) -> None:
        with self._bench._lock:
            self._bench._model.furling = bool(on)

    def set_charger_limits(self, on: bool) -> None:
        """The charger's current and voltage limits (on in the rig; off to show its protections act)."""
        with self._bench._lock:
            self._bench._model.stage_control = bool(on)

    def conditions_for(self, panel: int) -> PanelConditions:
        g = self.panel_irradiance.get(panel, self.irradiance)
        t = self.cell_temp_override if self.cell_temp_override is not None else cell_temperature(g, self.ambient)
        return PanelConditions(g, t)


class DCBus:
    """The 300 V DC bus as the FACTS benches' inverters see it (the bank's terminals).

    `voltage()` is the bank's terminal voltage now (0 V while the low-voltage disconnect is open);
    `draw(power_w, seconds)` takes the inverters' energy. While the bench's clock runs, the energy is
    spread over its next step; otherwise `draw` steps the bench itself by `seconds`.
    """

    def __init__(self, bench: "MicrogridBench") -> None:
        self._bench = bench
        self._pending_j = 0.0
        self._last_power = 0.0

    def voltage(self) -> float:
        with self._bench._lock:
            model = self._bench._model
            return 0.0 if model.readings().loads_disconnected else model.bank_voltage()

    def draw(self, power_w: float, seconds: float) -> None:
        if not (math.isfinite(power_w) and math.isfinite(seconds)) or seconds < 0.0:
            raise ConfigurationError(f"draw({power_w!r}, {seconds!r}): give a finite power and a time of 0 s or more")
        with self._bench._lock:
            self._last_power = float(power_w)
            if self._bench.running:
                self._pending_j += power_w * seconds
                return
            self._bench._model.inverter_power = float(power_w)
            self._bench._advance_locked(seconds)

    def _take_power(self, seconds: float) -> float:
        """The inverters' mean power over the next `seconds` of the bench's clock (energy is kept)."""
        if seconds <= 0.0:
            return self._last_power
        power, self._pending_j = self._pending_j / seconds, 0.0
        return power


@dataclass(frozen=True)
class BenchReadings:
    """Everything the bench's meters and lamps show at one moment."""

    model: MicrogridReadings
    wiring: WiringReport
    charger_on: bool
    protection: Trip
    mcb_state: str
    pwm_on: bool
    mppt: bool
    duty_percent: int
    dc_rail_voltage: float  # the charger's voltmeter
    ammeter: float  # the ammeter in the battery lead
    bank_voltage: float
    bank_current: float
    soc: float
    wind_speed: float
    speed_factor: float


class MicrogridBench:
    """The battery-charging bench: wiring panel, charger, bank, wind simulator, DC loads and bus."""

    def __init__(self, soc: float = 0.5, panel_count: int = PANEL_COUNT, step: float = LOOP_STEP_S) -> None:
        self._lock = threading.RLock()
        self._model = MicrogridModel(soc=soc, step=step)
        self.wiring = WiringPanel(panel_count)
        self._wiring_version = -1
        self._report = WiringReport()
        self._array_key = None
        self.instructor = Instructor(self)
        self.charger = ChargerFront(self)
        self.bank_meter = BankMeter(self)
        self.wind_simulator = WindSimulator(self)
        self.dc_loads = DCLoads(self)
        self.dc_bus = DCBus(self)
        self._history: deque[tuple[float, ...]] = deque(maxlen=HISTORY_LENGTH)
        self._clock: threading.Thread | None = None
        self._stop = threading.Event()
        self._speed = 1.0
        self._sync()

    # ---- wiring and switch states into the model -------------------------------------------------
    def _array_from(self, report: WiringReport) -> PVArray | None:
        if not report.strings or not report.at_charger:
            return None
        strings = tuple(tuple(PanelInString(self.instructor.conditions_for(k), rev)
                              for k, rev in zip(s.panels, s.reversed)) for s in report.strings)
        return PVArray(strings=strings)

    def _sync(self, force_array: bool = False) -> None:
        """Carry the leads, switches and settings into the model (after every change)."""
        with self._lock:
            version = self.wiring.version
            if version != self._wiring_version:
                self._report = self.wiring.analyse()
                self._wiring_version = version
                force_array = True
            report = self._report
            if force_array:
                array = self._array_from(report)
                key = array
                if key != self._array_key:
                    self._array_key = key
                    self._model.set_array(array, connected=array is not None)
            model = self._model
            front = self.charger
            model.wind_connected = report.at_charger and report.wind_polarity > 0
            if front._on:
                if report.input_polarity < 0:
                    model.set_trip(Trip.REVERSE_INPUT)
                elif self._open_rail() > CHARGER.input_limit:
                    model.set_trip(Trip.INPUT_OVERVOLTAGE)
            if report.output_path == "reversed" and front.mcb.closed:
                front.mcb.trip()  # closing onto a reversed bank: the MCB's magnetic release opens it
            input_ok = report.input_polarity > 0
            model.converting = front._on and front._pwm and input_ok and model.trip is Trip.NONE
            model.output_open = not (front.mcb.closed and report.output_path in ("ammeter", "direct"))
            model.mppt = front._mppt

    def _open_rail(self) -> float:
        """The DC rail with no current drawn: the array's open-circuit voltage, or the wind's."""
        return self._model.open_rail_voltage()

    # ---- time ------------------------------------------------------------------------------------
    def step(self, seconds: float = LOOP_STEP_S) -> MicrogridReadings:
        """Advance the bench by `seconds` of simulated time (in loop steps)."""
        with self._lock:
            self._advance_locked(seconds)
            return self._model.readings()

    def _advance_locked(self, seconds: float) -> None:
        if self.running:
            self._model.inverter_power = self.dc_bus._take_power(seconds)
        wind = self.wind_simulator
        if wind._profile is None:
            self._model.advance(seconds)
        else:  # a wind record: the speed is updated every PROFILE_STEP_S of the bench's time
            left = seconds
            while left > 1e-9:
                chunk = min(wind.PROFILE_STEP_S, left)
                wind._apply(self._model.readings().t)
                self._model.advance(chunk)
                left -= chunk
        self._sync()  # a trip in the loop stops the conversion at once
        r = self._model.readings()
        self._history.append((r.t, r.bank_voltage, r.charger_current, r.charger_current * r.bank_voltage,
                              r.soc, r.pv_power, r.wind_power, float(r.stage)))

    @property
    def running(self) -> bool:
        return self._clock is not None and self._clock.is_alive()

    @property
    def speed(self) -> float:
        return self._speed

    def set_speed(self, factor: float) -> None:
        if factor not in SPEED_FACTORS:
            raise ConfigurationError(f"speed {factor:g}x is not offered; choose " + ", ".join(f"{s:g}x" for s in SPEED_FACTORS))
        self._speed = float(factor)

    def start(self, speed: float | None = None, tick: float = 0.05) -> None:
        """Run the clock in a background thread: every `tick` s of wall time, speed × tick s of simulation."""
        if speed is not None:
            self.set_speed(speed)
        if self.running:
            return
        self._stop.clear()
        self._clock = threading.Thread(target=self._run, args=(tick,), name="microgrid-bench-clock", daemon=True)
        self._clock.start()

    def stop(self) -> None:
        self._stop.set()
        if self._clock is not None:
            self._clock.join(timeout=2.0)
        self._clock = None

    def _run(self, tick: float) -> None:
        next_time = time.monotonic()
        while not self._stop.is_set():
            with self._lock:
                self._advance_locked(self._speed * tick)
            next_time += tick
            delay = next_time - time.monotonic()
            if delay < -1.0:  # fell behind (a busy machine): do not try to catch up in a burst
                next_time = time.monotonic()
            self._stop.wait(max(delay, 0.0))

    # ---- what the windows read -------------------------------------------------------------------
    def readings(self) -> BenchReadings:
        with self._lock:
            r = self._model.readings()
            return BenchReadings(model=r, wiring=self._report, charger_on=self.charger.is_on,
                                 protection=self.charger.trip, mcb_state=self.charger.mcb.state,
                                 pwm_on=self.charger.pwm_on, mppt=self.charger.mppt,
                                 duty_percent=self.charger.duty_percent,
                                 dc_rail_voltage=self.charger.dc_rail_voltage(), ammeter=self.charger.ammeter(),
                                 bank_voltage=r.bank_voltage, bank_current=r.bank_current, soc=r.soc,
                                 wind_speed=self._model.wind_speed, speed_factor=self._speed)

    def observation(self) -> ChargingObservation:
        """One row of the battery-charging table (G26) from the meters now: the PWM display, the DC rail
        voltmeter, the PV current, the bank's voltmeter and the ammeter in the battery lead."""
        with self._lock:
            r = self._model.readings()
            return ChargingObservation.from_meters(self.charger.duty_percent, self.charger.dc_rail_voltage(),
                                                   r.pv_current, r.bank_voltage, self.charger.ammeter(),
                                                   pv_power=r.pv_power)

    def wiring_report(self) -> WiringReport:
        with self._lock:
            self._sync()
            return self._report

    def pv_curve(self, points: int = 200) -> tuple[np.ndarray, np.ndarray]:
        """The patched array's I-V curve now (V, A), 0 V to its open-circuit voltage; empty when none."""
        with self._lock:
            self._sync()
            array = self._array_key
        if array is None:
            return np.zeros(0), np.zeros(0)
        return array.iv_curve(points)

    def patched_array(self) -> PVArray | None:
        with self._lock:
            self._sync()
            return self._array_key

    def history(self) -> dict[str, np.ndarray]:
        """The charge so far, one row per step call: t (s), V (bank), I (charger → bank), P (charging), SOC,
        PV power, wind power, stage."""
        with self._lock:
            rows = np.array(self._history, dtype=float).reshape(-1, 8)
        names = ("t", "bank_voltage", "charging_current", "charging_power", "soc", "pv_power", "wind_power", "stage")
        return {name: rows[:, k] for k, name in enumerate(names)}
