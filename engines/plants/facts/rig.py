"""One rig in time: the network solve plus its slow states (rigs/SPEC.md section 3).

The states are the MCB bimetals and handles, the converters' protection latches and the meters'
display filter; the network itself is algebraic (solved anew each step). A step of any length is
exact for piecewise-constant inputs: when a breaker or a protection trips inside the step, time
stops at that instant, the network is solved again with it open, and the step goes on.

The bench (hardware) owns the switches and kits and calls `FactsRig.step(knobs, dt)` every
0.05 s; `knobs` is a RigSettings whose `*_running` flags mean "powered and selected by the kit's
mode" and whose `closed` is ignored: the MCB handles here decide what is closed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

from labpanel.engines.plants.facts.network import network_for
from labpanel.engines.plants.facts.params import RigParams
from labpanel.engines.plants.facts.protection import ConverterProtection
from labpanel.engines.plants.facts.readings import EndReading, Readings, power_factor
from labpanel.engines.plants.facts.settings import RigSettings
from labpanel.engines.plants.mcb import MCB, MCBRating

STEP_S = 0.05  # the bench's quasi-static step (spec 3)
DISPLAY_TAU_S = 0.5  # the meters' display filter (spec 3)
CONVERTERS = ("source", "statcom", "sssc")


@dataclass(frozen=True)
class TripEvent:
    """A protection operated: `device` is 'MCB 1' ... or 'source', 'statcom', 'sssc'."""
    device: str
    cause: str
    at_s: float  # rig time of the trip
    current_a: float


@dataclass(frozen=True)
class StepResult:
    readings: Readings  # the instant values at the end of the step
    displayed: Readings  # what the meters show (display filter applied)
    trips: tuple[TripEvent, ...]


class DisplayFilter:
    """First-order filter of the meters' V, I, P, Q (PF from the filtered P and Q), time constant tau."""

    def __init__(self, tau_s: float = DISPLAY_TAU_S):
        self.tau_s = tau_s
        self._state: dict[str, float] | None = None

    def reset(self) -> None:
        self._state = None

    def __call__(self, r: Readings, dt: float) -> Readings:
        values = {"sV": r.sending.V, "sI": r.sending.I, "sP": r.sending.P_kW, "sQ": r.sending.Q_kVAR,
                  "rV": r.receiving.V, "rI": r.receiving.I, "rP": r.receiving.P_kW, "rQ": r.receiving.Q_kVAR,
                  "tI": r.statcom.I, "tP": r.statcom.P_kW, "tQ": r.statcom.Q_kVAR,
                  "eA": r.sssc.amplitude_V, "eP": r.sssc.P_kW, "eQ": r.sssc.Q_kVAR}
        if self._state is None or self.tau_s <= 0:
            self._state = values
        else:
            k = 1.0 - math.exp(-dt / self.tau_s)
            state = self._state
            for key, x in values.items():
                state[key] += (x - state[key]) * k
        f = self._state
        return replace(
            r, sending=_end(r.sending, f["sV"], f["sI"], f["sP"], f["sQ"]),
            receiving=_end(r.receiving, f["rV"], f["rI"], f["rP"], f["rQ"]),
            statcom=replace(r.statcom, I=f["tI"], P_kW=f["tP"], Q_kVAR=f["tQ"]),
            sssc=replace(r.sssc, amplitude_V=f["eA"], P_kW=f["eP"], Q_kVAR=f["eQ"]))


def _end(raw: EndReading, v, i, p, q) -> EndReading:
    return EndReading(V=v, I=i, P_kW=p, Q_kVAR=q, PF=power_factor(p, q), v_phasor=raw.v_phasor, i_phasor=raw.i_phasor)


class FactsRig:
    """The rig's breakers, protections and display filter around its network. Not thread-safe:
    the bench serialises calls (it holds its lock around `step` and the handle operations)."""

    def __init__(self, params: RigParams, mcb_rating: MCBRating | None = None, display_tau_s: float = DISPLAY_TAU_S):
        self.params = params
        self.network = network_for(params)
        rating = mcb_rating or MCBRating()
        self.mcbs = {n: MCB(rating, name=f"MCB {n}") for n in params.breakers.numbers}
        self.protections = {name: ConverterProtection(name) for name in CONVERTERS
                            if name != "sssc" or params.has_sssc}
        self.display = DisplayFilter(display_tau_s)
        self.time_s = 0.0
        self.last: StepResult | None = None

    def effective_settings(self, knobs: RigSettings) -> RigSettings:
        """The knobs with the breakers as their handles stand and tripped converters stopped."""
        closed = frozenset(n for n, mcb in self.mcbs.items() if mcb.closed)
        prot = self.protections
        return knobs.replace(
            closed=closed,
            source_running=knobs.source_running and not prot["source"].tripped,
            statcom_running=knobs.statcom_running and not prot["statcom"].tripped,
            sssc_running=knobs.sssc_running and "sssc" in prot and not prot["sssc"].tripped)

    def breaker_currents(self, r: Readings) -> dict[int, float]:
        """The rms current through each closed breaker in the solved state."""
        b = self.params.breakers
        state, i_line = r.sssc.state, r.sending.I
        out = {n: 0.0 for n in self.mcbs}
        out[b.bypass] = i_line if state == "bypassed" else 0.0
        if state in ("injecting", "open winding"):
            out[b.series_source_side] = out[b.series_line_side] = i_line
        if state == "injecting" and self.params.sssc is not None:
            out[b.sssc] = i_line / self.params.sssc.ratio
        out[b.statcom] = r.statcom.I
        return out

    def step(self, knobs: RigSettings, dt: float = STEP_S, powered: dict[str, bool] | None = None) -> StepResult:
        """Advance dt seconds; `powered` says which converters' power switches are on (default: those
        running in knobs), for the DC-voltage protections of an inverter that is on but idle."""
        powered = powered or {"source": knobs.source_running, "statcom": knobs.statcom_running,
                              "sssc": knobs.sssc_running}
        trips: list[TripEvent] = []
        remaining = dt
        for _ in range(16):  # at most one trip per device per step
            settings = self.effective_settings(knobs)
            r = self.network.solve(settings)
            mcb_i = self.breaker_currents(r)
            conv_i = r.converter_currents
            active = {n: p for n, p in self.protections.items() if powered.get(n) and not p.tripped}
            t_next = min([mcb.time_to_trip(mcb_i[n]) for n, mcb in self.mcbs.items()] +
                         [p.time_to_trip(conv_i[n], knobs.v_dc) for n, p in active.items()])
            run = min(t_next, remaining)
            # advancing to the earliest trip instant, a hair past it so that rounding cannot leave
            # the device that sets it just short of tripping
            reach = run + (1e-12 if run == t_next else 0.0)
            for n, mcb in self.mcbs.items():
                if mcb.advance(mcb_i[n], reach) is not None:
                    trips.append(TripEvent(mcb.name, mcb.trip_cause or "", self.time_s + run, mcb_i[n]))
            for n, p in active.items():
                if p.advance(conv_i[n], knobs.v_dc, reach) is not None:
                    trips.append(TripEvent(n, p.cause or "", self.time_s + run, conv_i[n]))
            self.time_s += run
            remaining -= run
            if remaining <= 1e-12:
                break
        if trips:
            r = self.network.solve(self.effective_settings(knobs))
        result = StepResult(readings=r, displayed=self.display(r, dt), trips=tuple(trips))
        self.last = result
        return result
