"""The simulated FACTS benches: rig 1 (FPGA kit, MCB 1-5, STATCOM at R, SSSC) and rig 2 (DSP kit,
MCB 1-2, STATCOM at the midpoint), as the student operates them (rigs/SPEC.md 1.6, 4.8, 7).

Everything a student touches is here: the power switches of the inverters with their protection
lamps and reset buttons, the interface board and the kit (facts_controls.py), the MCB handles, the
load-bank selector with its RL/RC switch and a fault switch. Time advances in quasi-static steps of
50 ms (spec 3): each step turns the switches and the kit's references into one `RigSettings` and
hands it to the engine's `FactsRig`, which solves the network, heats or cools the breakers, runs
the converter protections (trips at their exact instant) and moves the meters' display filter.
An action takes effect at the next step; the bench explains each trip where it happened.

Every public method is thread-safe (one lock), so a GUI may press keys while a timer or a thread
advances the bench. The DC link is any object with `voltage() -> float` and `draw(power_w,
seconds)`; by default a stiff, adjustable 300 V supply.
"""
from __future__ import annotations

import math
import threading
from dataclasses import dataclass

from labpanel.engines.plants.dc_source import DCSource, StiffDCSupply
from labpanel.engines.plants.facts import EndReading, Readings, RigParams, RigSettings, RigWarning, for_rig
from labpanel.engines.plants.facts.rig import STEP_S, FactsRig, TripEvent
from labpanel.engines.plants.mcb import TRIPPED
from labpanel.hardware.errors import ConfigurationError
from labpanel.hardware.sim.facts_controls import Controller, DspKit, FpgaKit, KeyTimer

LOAD_STEPS = tuple(range(0, 151, 10))  # the load-bank selector: 0-150 % in 10 % steps (spec 4.2)
FAULTS = (None, "R", "M")
EVENT_MEMORY = 50
MAX_DC_VOLTS = 600.0

CONVERTER_TITLES = {"source": "Source inverter", "statcom": "STATCOM inverter", "sssc": "SSSC inverter"}


def cause_help(cause: str, limits) -> str:
    """What a converter protection's cause means, in the limits it was set to (spec 7.2)."""
    return {"overcurrent": f"more than {limits.overcurrent_a:g} A for {limits.overcurrent_s * 1000:g} ms",
            "overload": f"more than {limits.overload_a:g} A for {limits.overload_s:g} s",
            "DC undervoltage": f"the DC link is below {limits.dc_min_v:g} V",
            "DC overvoltage": f"the DC link is above {limits.dc_max_v:g} V"}.get(cause, cause)


@dataclass(frozen=True)
class BreakerState:
    number: int
    name: str  # "MCB 1"
    caption: str  # what it switches on this rig
    handle: str  # "on", "off" or "tripped"
    heat: float  # bimetal state, 1 = trips
    current: float  # A rms through it this step
    trip_text: str  # why it tripped (empty if it has not)


@dataclass(frozen=True)
class ConverterState:
    name: str  # "source", "statcom", "sssc"
    title: str
    power_on: bool
    running: bool
    tripped: bool  # its protection lamp
    trip_text: str
    current: float


@dataclass(frozen=True)
class KitState:
    powered: bool
    mode: str  # FPGA: NONE/STATCOM/SSSC/UPFC; DSP: MENU/STATCOM
    display: str  # the seven-segment text
    caption: str  # the same in words
    select_up: bool  # rig 1's select switch on the interface board
    m_src: float
    m_st: float
    delta_st_deg: float
    theta_se_deg: float


@dataclass(frozen=True)
class Event:
    time_s: float
    where: str  # "MCB 1", "source", "kit", ...
    text: str


@dataclass(frozen=True)
class BenchSnapshot:
    """What the bench shows at one instant. `displayed` is what the meters and displays show (the
    0.5 s display filter applied); `solved` is this step's solve, unfiltered (the oscilloscope
    draws it, the tests read it)."""
    rig: int
    time_s: float
    displayed: Readings
    solved: Readings
    dc_voltage: float
    breakers: tuple[BreakerState, ...]
    converters: tuple[ConverterState, ...]
    kit: KitState
    load_pct: float
    load_kind: str
    fault: str | None
    warnings: tuple[RigWarning, ...]
    events: tuple[Event, ...]
    message: str  # the last thing a key or switch had to say ("" if nothing)

    @property
    def sending(self) -> EndReading:
        return self.displayed.sending

    @property
    def receiving(self) -> EndReading:
        return self.displayed.receiving

    @property
    def voltage_regulation_pct(self) -> float:
        v_s, v_r = self.sending.V, self.receiving.V
        return (v_s - v_r) / v_r * 100.0 if v_r > 1e-6 else math.nan

    def breaker(self, number: int) -> BreakerState:
        return next(b for b in self.breakers if b.number == number)

    def converter(self, name: str) -> ConverterState:
        return next(c for c in self.converters if c.name == name)

    def trips(self) -> list[str]:
        """Every latched trip now, explained: where it is and why."""
        found = [f"{b.name} tripped: {b.trip_text}" for b in self.breakers if b.handle == "tripped"]
        found += [f"{c.title} protection: {c.trip_text}" for c in self.converters if c.tripped]
        return found


class FactsBench:
    """One FACTS rig as a device. `FactsBench(1)` is rig 1, `FactsBench(2)` rig 2."""

    def __init__(self, rig: int = 1, dc_source: DCSource | None = None, params: RigParams | None = None) -> None:
        if rig not in (1, 2):
            raise ConfigurationError(f"there is no rig {rig}; the FACTS benches are rig 1 (FPGA kit) and rig 2 (DSP kit)")
        self.rig = rig
        self.params = params or for_rig(rig)
        self.dc_source: DCSource = dc_source if dc_source is not None else StiffDCSupply(300.0)
        self._lock = threading.RLock()
        self._rig = FactsRig(self.params)
        self.controller: Controller = FpgaKit() if rig == 1 else DspKit()
        self._keys = KeyTimer()
        self._power = {name: False for name in self._rig.protections}
        self._trip_text: dict[str, str] = {}  # device ("MCB 1", "source", ...) -> why it tripped
        self._load_pct = 100.0
        self._load_kind = "RL"
        self._fault: str | None = None
        self._events: list[Event] = []
        self._message = ""
        self._dc_voltage = self.dc_source.voltage()
        self._result = self._rig.step(self._knobs(self._dc_voltage), 0.0, self._power)

    # -- what the student does ------------------------------------------------------------------
    def set_power(self, unit: str, on: bool) -> None:
        """A power switch: "source", "statcom", "sssc" (rig 1) or "kit" (the FPGA / DSP kit)."""
        with self._lock:
            if unit == "kit":
                self.controller.set_power(on)
                if not on:
                    self._keys.release_all()
                self._message = ""
                return
            self._check_converter(unit)
            self._power[unit] = bool(on)

    def reset_protection(self, unit: str) -> None:
        """An inverter's protection reset button; a fault still present trips it again."""
        with self._lock:
            self._check_converter(unit)
            self._rig.protections[unit].reset()
            self._trip_text.pop(unit, None)

    def press(self, part: str, key: str) -> None:
        """Press and hold a key: part "board" (interface board) or "kit". It acts at once and
        repeats while held (after 0.5 s, 10 presses/s)."""
        with self._lock:
            self.controller.check_key(part, key)
            if self._keys.press(f"{part}:{key}", self._rig.time_s):
                self._act(part, key, 0)

    def release(self, part: str, key: str) -> None:
        with self._lock:
            self._keys.release(f"{part}:{key}")

    def release_all(self) -> None:
        """Let go of every held key (the window lost the keyboard, or closed)."""
        with self._lock:
            self._keys.release_all()

    def tap(self, part: str, key: str, times: int = 1) -> None:
        """`times` separate presses of a key, as a student taps it. Each tap is pressed and released
        under one hold of the lock: a bench stepping on another thread cannot fall between the two and
        turn a tap into a held, repeating key."""
        with self._lock:
            for _ in range(int(times)):
                self.press(part, key)
                self.release(part, key)

    def kit_reset(self) -> None:
        """The kit's RESET key: references to their reset values (the DSP kit back to its mode menu)."""
        with self._lock:
            self.controller.reset()

    def set_select(self, up: bool) -> None:
        """Rig 1's select switch on the interface board: up = source magnitude, down = STATCOM magnitude."""
        with self._lock:
            if self.rig != 1:
                raise ConfigurationError("rig 2's interface board has no select switch: SW1/SW2 set the source, "
                                         "SW3/SW4 the STATCOM")
            self.controller.select_up = bool(up)

    def set_mode(self, mode: str) -> None:
        """Rig 1's FPGA kit mode selector: NONE, STATCOM, SSSC or UPFC."""
        with self._lock:
            if self.rig != 1:
                raise ConfigurationError("the DSP kit has no mode selector: after RESET press SW2 on the kit to "
                                         "select STATCOM operation")
            self.controller.set_mode(mode)

    def operate_mcb(self, number: int, position: str) -> None:
        """Push MCB `number`'s handle to "on" or "off". A tripped handle must go to OFF before ON."""
        with self._lock:
            breaker = self._mcb(number)
            position = str(position).lower()
            if position not in ("on", "off"):
                raise ConfigurationError(f"an MCB handle goes to 'on' or 'off', not {position!r}")
            if position == "off":
                breaker.switch_off()
                self._message = ""
            elif breaker.switch_on():
                self._message = ""
            else:
                self._message = (f"MCB {number} has tripped and is trip-free: push its handle down to OFF first, "
                                 f"then up to ON ({self._trip_text.get(f'MCB {number}', 'tripped')})")

    def mcb_on(self, number: int) -> None:
        self.operate_mcb(number, "on")

    def mcb_off(self, number: int) -> None:
        self.operate_mcb(number, "off")

    def set_load(self, percent: float) -> None:
        """The load-bank selector: 0-150 % in 10 % steps (0 = open)."""
        with self._lock:
            try:
                value = float(percent)
            except (TypeError, ValueError):
                value = math.nan
            if value not in LOAD_STEPS:
                raise ConfigurationError(f"the load-bank selector has positions 0 to 150 % in 10 % steps, "
                                         f"not {percent!r}")
            self._load_pct = value

    def set_load_kind(self, kind: str) -> None:
        """The RL/RC switch: "RL" (inductive loading) or "RC" (capacitive)."""
        with self._lock:
            kind = str(kind).upper()
            if kind not in ("RL", "RC"):
                raise ConfigurationError(f"the load switch has positions RL and RC, not {kind!r}")
            self._load_kind = kind

    def set_fault(self, place: str | None) -> None:
        """The fault switch: None (off), "R" (bolted three-phase short at the load) or "M" (at the midpoint)."""
        with self._lock:
            if place not in FAULTS:
                raise ConfigurationError(f"the fault switch has positions off, R (receiving end) and M (midpoint), "
                                         f"not {place!r}")
            self._fault = place

    def set_dc_supply(self, volts: float) -> None:
        """Turn the default stiff DC supply to `volts` (a battery bank sets its own voltage)."""
        with self._lock:
            if not isinstance(self.dc_source, StiffDCSupply):
                raise ConfigurationError("the DC link is a battery bank here; its voltage follows its charge")
            volts = float(volts)
            if not 0.0 <= volts <= MAX_DC_VOLTS:
                raise ConfigurationError(f"the DC supply goes from 0 to {MAX_DC_VOLTS:g} V, not {volts:g} V")
            self.dc_source.volts = volts

    # -- time ---------------------------------------------------------------------------------
    def advance(self, seconds: float) -> int:
        """Run the bench for `seconds` of its time in 50 ms steps; returns the steps taken."""
        steps = max(0, int(round(seconds / STEP_S)))
        for _ in range(steps):
            self.step()
        return steps

    def step(self) -> None:
        """One quasi-static step: repeats of held keys, then the rig (one solve, breakers,
        protections, display filter), then the power drawn from the DC link."""
        with self._lock:
            end = self._rig.time_s + STEP_S
            for key, index in self._keys.due_repeats(end):
                part, name = key.split(":", 1)
                self._act(part, name, index)
            v_dc = self.dc_source.voltage()
            result = self._rig.step(self._knobs(v_dc), STEP_S, self._power)
            for trip in result.trips:
                self._explain(trip)
            self.dc_source.draw(result.readings.dc_power_w, STEP_S)
            self._result = result
            self._dc_voltage = v_dc

    @property
    def time_s(self) -> float:
        with self._lock:
            return self._rig.time_s

    # -- what the bench shows ---------------------------------------------------------------------
    def snapshot(self) -> BenchSnapshot:
        with self._lock:
            r = self._result.readings
            c = self.controller
            refs = c.references
            through = self._rig.breaker_currents(r)
            breakers = tuple(
                BreakerState(n, f"MCB {n}", self._breaker_caption(n), mcb.handle.lower(), mcb.theta,
                             through[n] if mcb.closed else 0.0,
                             self._trip_text.get(f"MCB {n}", "") if mcb.handle == TRIPPED else "")
                for n, mcb in sorted(self._rig.mcbs.items()))
            converters = tuple(
                ConverterState(name, CONVERTER_TITLES[name], self._power[name],
                               self._power[name] and c.runs(name) and not p.tripped, p.tripped,
                               self._trip_text.get(name, "") if p.tripped else "", r.converter_currents.get(name, 0.0))
                for name, p in self._rig.protections.items())
            kit = KitState(c.powered, c.mode, c.display(), c.display_caption(), c.select_up, refs.m_src, refs.m_st,
                           refs.delta_st_deg, refs.theta_se_deg)
            return BenchSnapshot(
                rig=self.rig, time_s=self._rig.time_s, displayed=self._result.displayed, solved=r,
                dc_voltage=self._dc_voltage, breakers=breakers, converters=converters, kit=kit,
                load_pct=self._load_pct, load_kind=self._load_kind, fault=self._fault, warnings=self._warnings(r),
                events=tuple(self._events), message=self._message)

    @property
    def kit_title(self) -> str:
        return "FPGA kit" if self.rig == 1 else "DSP kit"

    # -- inside ---------------------------------------------------------------------------------------
    def _act(self, part: str, key: str, repeat_index: int) -> None:
        self._message = self.controller.act(part, key, repeat_index) or ""

    def _knobs(self, v_dc: float) -> RigSettings:
        """The switches and references as the rig's knobs (FactsRig decides breakers and trips)."""
        refs = self.controller.references
        runs = {name: self._power[name] and self.controller.runs(name) for name in self._power}
        return RigSettings(
            load_pct=self._load_pct, load_kind=self._load_kind, m_src=refs.m_src, m_st=refs.m_st,
            delta_st_deg=refs.delta_st_deg, m_se=self.params.sssc.m_fixed if self.params.sssc else 0.0,
            theta_se_deg=refs.theta_se_deg, v_dc=v_dc, source_running=runs["source"],
            statcom_running=runs["statcom"], sssc_running=runs.get("sssc", False), fault=self._fault)

    def _explain(self, trip: TripEvent) -> None:
        """Log a trip with where it happened, why, and what the student does next."""
        if trip.device.startswith("MCB"):
            number = int(trip.device.split()[1])
            rating = self._rig.mcbs[number].rating
            if trip.cause == "magnetic":
                why = (f"magnetic release at {trip.current_a:.2f} A, above {rating.magnetic_threshold_a:g} A "
                       f"({rating.magnetic_threshold_a / rating.rating_a:g} x its {rating.rating_a:g} A rating)")
            else:
                why = (f"thermal release: {trip.current_a:.2f} A through a C{rating.rating_a:g} breaker (above "
                       f"{rating.thermal_multiple:g} x {rating.rating_a:g} A) heated its bimetal to the trip point")
            self._trip_text[trip.device] = why
            text = f"{trip.device} tripped ({why}). Remove the cause, then push the handle to OFF and back to ON."
        else:
            title = CONVERTER_TITLES[trip.device]
            limits = self._rig.protections[trip.device].limits
            why = f"{trip.cause} ({cause_help(trip.cause, limits)}; {trip.current_a:.2f} A)"
            why += self._likely_mistake(trip.device)
            self._trip_text[trip.device] = why
            text = f"{title} protection tripped: {why}. Remove the cause, then press its Reset."
        self._message = text
        self._events.append(Event(trip.at_s, trip.device, text))
        del self._events[:-EVENT_MEMORY]

    def _likely_mistake(self, device: str) -> str:
        """The student's mistake behind a converter trip, when the bench can tell (spec 7.3)."""
        if device not in ("source", "statcom") or not self._rig.mcbs[self.params.breakers.statcom].closed:
            return ""
        refs = self.controller.references
        if refs.m_st < 0.05:
            return ("; the STATCOM's breaker was closed with its modulation index at "
                    f"{refs.m_st * 100:.1f} %: its EMF is near 0 V and it shorts the line through its reactor. "
                    "Raise the index first (step 5 / step 15), then close the breaker")
        if device == "statcom" and abs(refs.delta_st_deg) > 45:
            return (f"; the STATCOM angle {refs.delta_st_deg:+.0f}° is far from the line voltage's, so its EMF "
                    "drives a large current through the reactor: bring the angle back toward 0° to -25°")
        return ""

    def _warnings(self, r: Readings) -> tuple[RigWarning, ...]:
        found = list(r.warnings)
        refs = self.controller.references
        if self._power["source"] and self.controller.runs("source") and refs.m_src >= 1.0:
            found.append(RigWarning("source_saturated", f"the source inverter is at 100 % modulation: with "
                                    f"{self._dc_voltage:.0f} V on the DC link it gives at most "
                                    f"{self._dc_voltage / math.sqrt(6):.1f} V"))
        return tuple(found)

    def _breaker_caption(self, n: int) -> str:
        b = self.params.breakers
        if self.rig == 2:
            return {b.bypass: "source inverter to line", b.statcom: "STATCOM to midpoint"}[n]
        return {b.bypass: "bypass S to S'", b.series_source_side: "series transformer, source side",
                b.series_line_side: "series transformer, line side", b.statcom: "STATCOM to receiving end",
                b.sssc: "SSSC inverter to series transformer"}[n]

    def _check_converter(self, unit: str) -> None:
        if unit not in self._power:
            raise ConfigurationError(f"rig {self.rig} has no {unit!r} power switch; its switches are "
                                     + ", ".join(list(self._power) + ["kit"]))

    def _mcb(self, number: int):
        if number not in self._rig.mcbs:
            raise ConfigurationError(f"rig {self.rig} has no MCB {number}; its breakers are "
                                     + ", ".join(f"MCB {n}" for n in sorted(self._rig.mcbs)))
        return self._rig.mcbs[number]
