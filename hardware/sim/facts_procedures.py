"""The manual's FACTS procedures as a student works them on the simulated bench: key presses,
switches and breaker operations, step by step with the manual's numbers (rigs/SPEC.md 1.2, 1.3).

Each step is data: its number, the manual's words and what the student does. The adjustments
are done as a student does them, watching a meter: taps of SW1 until the sending-end meter reads
110 V, taps of the angle keys while the power factor still improves (the best in 1-degree steps
with every current within its 2.5 A rating, as spec 6.3/6.4 define "With"), taps of SW3/SW4 until
the receiving-end voltage crosses the sending end's. `run_procedure` returns the readings noted
at the "note down" steps, so tests, screenshots and the README's walk-through share one script.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

from labpanel.engines.plants.facts import Readings, RigParams, RigSettings
from labpanel.engines.plants.facts.procedure import best_statcom_angle, sssc_crossing_angle
from labpanel.hardware.sim.facts_bench import BenchSnapshot, FactsBench
from labpanel.hardware.sim.facts_controls import MAGNITUDE_STEP

SENDING_VOLTS = 110.0  # step 4 / step 14: "110 V (line to neutral)"
RATING_A = 2.5
SETTLE_S = 8.0  # 16 display time constants: the meters have settled to 0.0001 %


Check = Callable[["StepContext"], bool]


@dataclass(frozen=True)
class Step:
    number: int
    text: str  # the manual's words
    do: Callable[[FactsBench, dict], None]  # what the student does (the scripted replay)
    done: Check | None = None  # has the student done it? (the window's step list marks the current step)


@dataclass(frozen=True)
class StepContext:
    """What a step's check looks at: the bench as it shows now and what has been noted down."""
    snapshot: BenchSnapshot
    noted: frozenset[str]  # "without" / "with": the columns already noted for this loading
    params: RigParams


def settled(bench: FactsBench) -> Readings:
    """The readings once the meters have settled (what the student notes down)."""
    bench.advance(SETTLE_S)
    return bench.snapshot().displayed


def _now(bench: FactsBench) -> Readings:
    bench.step()  # a key press takes effect at the next step
    return bench.snapshot().solved


def set_sending_voltage(bench: FactsBench, volts: float = SENDING_VOLTS) -> None:
    """SW1 (hold, then taps) until the sending-end meter is nearest `volts`; the source magnitude keys
    are SW1/SW2 on both rigs (rig 1 with the select switch up)."""
    if bench.rig == 1:
        bench.set_select(True)
    if _now(bench).sending.V < volts - 5.0:
        bench.press("board", "SW1")
        while _now(bench).sending.V < volts - 3.0 and bench.snapshot().kit.m_src < 1.0:
            pass
        bench.release("board", "SW1")
    key, sign = ("SW1", 1) if _now(bench).sending.V < volts else ("SW2", -1)
    before = _now(bench).sending.V
    for _ in range(1000):
        bench.tap("board", key)
        after = _now(bench).sending.V
        if sign * (after - volts) >= 0 or after == before:
            if abs(before - volts) < abs(after - volts):
                bench.tap("board", "SW2" if key == "SW1" else "SW1")
            return
        before = after


def set_statcom_magnitude(bench: FactsBench, m: float) -> None:
    """Taps of the STATCOM magnitude keys (rig 1: SW1/SW2 with the select switch down; rig 2:
    SW3/SW4) until the kit shows `m`."""
    if bench.rig == 1:
        bench.set_select(False)
    up, down = ("SW1", "SW2") if bench.rig == 1 else ("SW3", "SW4")
    presses = round((m - bench.snapshot().kit.m_st) / MAGNITUDE_STEP)
    bench.tap("board", up if presses > 0 else down, abs(presses))
    if bench.rig == 1:
        bench.set_select(True)


def _pf_goal(bench: FactsBench) -> Callable[[Readings], float]:
    """What the student maximises with the STATCOM angle: rig 1 both PFs (step 6 'both unity'),
    rig 2 the sending end's (step 17); a setting that overloads something does not count."""
    def goal(r: Readings) -> float:
        currents = (r.sending.I, r.receiving.I, r.statcom.I)
        if max(currents) > RATING_A + 1e-9:
            return -1.0
        return min(r.sending.PF, r.receiving.PF) if bench.rig == 1 else r.sending.PF
    return goal


def adjust_statcom_angle(bench: FactsBench) -> None:
    """The angle keys (rig 1: SW5 up / SW6 down on the FPGA kit; rig 2: SW2 up / SW3 down on the DSP
    kit), one tap at a time, in the direction that improves the PF, until it no longer improves."""
    up, down = ("SW5", "SW6") if bench.rig == 1 else ("SW2", "SW3")
    goal = _pf_goal(bench)
    best = goal(_now(bench))
    for key, back in ((down, up), (up, down)):
        moved = False
        while True:
            bench.tap("kit", key)
            value = goal(_now(bench))
            if value <= best:
                bench.tap("kit", back)
                _now(bench)
                break
            best, moved = value, True
        if moved:
            return


def adjust_sssc_angle(bench: FactsBench) -> None:
    """SW3 (up) / SW4 (down) from the reset angle until the receiving-end voltage crosses the sending
    end's, then the nearer of the last two angles (step 6: 'make ... voltage equal')."""
    r = _now(bench)
    key, back = ("SW4", "SW3") if r.receiving.V < r.sending.V else ("SW3", "SW4")
    gap = r.receiving.V - r.sending.V
    for _ in range(360):
        bench.tap("board", key)
        r = _now(bench)
        new_gap = r.receiving.V - r.sending.V
        if new_gap * gap <= 0:
            if abs(gap) < abs(new_gap):
                bench.tap("board", back)
                _now(bench)
            return
        gap = new_gap


def _power_on(*units: str) -> Callable[[FactsBench, dict], None]:
    def do(bench: FactsBench, notes: dict) -> None:
        for unit in units:
            bench.set_power(unit, True)
    return do


def _reset_protections(bench: FactsBench, notes: dict) -> None:
    for c in bench.snapshot().converters:
        if c.tripped:
            bench.reset_protection(c.name)


def _kit_on(mode: str) -> Callable[[FactsBench, dict], None]:
    def do(bench: FactsBench, notes: dict) -> None:
        bench.set_power("kit", True)
        if bench.rig == 1:
            bench.set_mode(mode)
        else:
            bench.tap("kit", "SW2")  # the DSP kit's menu: SW2 selects STATCOM operation
    return do


def _mcbs(*operations: tuple[int, str]) -> Callable[[FactsBench, dict], None]:
    def do(bench: FactsBench, notes: dict) -> None:
        for number, position in operations:
            bench.operate_mcb(number, position)
            bench.step()
    return do


def _note(name: str) -> Callable[[FactsBench, dict], None]:
    def do(bench: FactsBench, notes: dict) -> None:
        notes[name] = settled(bench)
    return do


def _then(*actions: Callable[[FactsBench, dict], None]) -> Callable[[FactsBench, dict], None]:
    def do(bench: FactsBench, notes: dict) -> None:
        for action in actions:
            action(bench, notes)
    return do


def _all_off(bench: FactsBench, notes: dict) -> None:
    for b in bench.snapshot().breakers:
        bench.operate_mcb(b.number, "off")
    bench.kit_reset()


def _with(adjust: Callable[..., None], *args) -> Callable[[FactsBench, dict], None]:
    return lambda bench, notes: adjust(bench, *args)


# -- the checks: has the student done the step? -------------------------------------------------------
def _is_powered(*units: str) -> Check:
    return lambda c: all(c.snapshot.converter(u).power_on for u in units)


def _no_protection_lit(c: StepContext) -> bool:
    return not any(x.tripped for x in c.snapshot.converters)


def _kit_in(mode: str) -> Check:
    return lambda c: c.snapshot.kit.powered and c.snapshot.kit.mode == mode


def _breakers(on: tuple[int, ...] = (), off: tuple[int, ...] = ()) -> Check:
    return lambda c: (all(c.snapshot.breaker(n).handle == "on" for n in on)
                      and all(c.snapshot.breaker(n).handle != "on" for n in off))


def _sending_at_110(c: StepContext) -> bool:
    return abs(c.snapshot.sending.V - SENDING_VOLTS) < 0.15


def _noted(column: str) -> Check:
    return lambda c: column in c.noted


def _statcom_index(m: float) -> Check:
    return lambda c: abs(c.snapshot.kit.m_st - m) < MAGNITUDE_STEP / 2


def _all(*checks: Check) -> Check:
    return lambda c: all(check(c) for check in checks)


@lru_cache(maxsize=64)
def _best_angle(params: RigParams, settings: RigSettings) -> float:
    return best_statcom_angle(params, settings)


@lru_cache(maxsize=64)
def _crossing(params: RigParams, settings: RigSettings) -> float | None:
    return sssc_crossing_angle(params, settings)


def _cache_key(settings: RigSettings, **fixed) -> RigSettings:
    """The settings with the angle being tuned fixed and the DC voltage to 0.5 V, so that a search
    runs once per state, not every frame while a battery's voltage drifts."""
    return settings.replace(v_dc=round(settings.v_dc * 2.0) / 2.0, **fixed)


def _statcom_angle_best(c: StepContext) -> bool:
    """The angle the PF meters lead to (the engine's search; cached while only the angle moves)."""
    settings = c.snapshot.solved.settings
    if not settings.statcom_running:
        return False
    return abs(c.snapshot.kit.delta_st_deg - _best_angle(c.params, _cache_key(settings, delta_st_deg=0.0))) < 0.5


def _sssc_at_crossing(c: StepContext) -> bool:
    settings = c.snapshot.solved.settings
    if c.snapshot.solved.sssc.state != "injecting":
        return False
    crossing = _crossing(c.params, _cache_key(settings, theta_se_deg=90.0))
    return crossing is not None and abs(c.snapshot.kit.theta_se_deg - crossing) <= 0.5 + 1e-9


def _reset_and_open(c: StepContext) -> bool:
    s = c.snapshot
    return all(b.handle != "on" for b in s.breakers) and s.kit.m_src == 0.0 and s.kit.m_st == 0.0


_STEP4 = ("Switch on MCB 1 and adjust the sending end voltage to 110 V (line to neutral) using switches SW1 and SW2 "
          "(select-switch upwards) on the interface board and note down ... for the applied load.")
_STEP4_DO = _then(_mcbs((1, "on")), _with(set_sending_voltage), _note("without"))
_STEP4_DONE = _all(_sending_at_110, _noted("without"))
_STEP5 = ("Increase the STATCOM modulation index to 95% using switches SW1 and SW2 (select switch downwards) on the "
          "interface board and Switch on MCB 4.")
_STEP5_DO = _then(_with(set_statcom_magnitude, 0.95), _mcbs((4, "on")))
_STEP5_DONE = _all(_statcom_index(0.95), _breakers(on=(4,)))
_STATCOM_ANGLE = ("Adjust the angle of STATCOM using the switches SW5 and SW6 on the FPGA kit to make the sending and "
                  "receiving end power factor to unity.")
_SSSC_SEQUENCE = "Switch on MCB 2 and MCB 3, switch off MCB 1 and then switch on MCB 5."
_SSSC_ANGLE = ("Adjust the angle of SSSC using the switches SW3 and SW4 on the interface board to make the sending "
               "and receiving end voltage equal.")
_NOTE_BOTH = "Note down the voltage, current, power factor, active power and reactive power at the sending end"
_ALL_OFF = "Switch off all the MCBs and reset the FPGA kit and repeat the procedure for different loading conditions."
_SSSC_DO = _mcbs((2, "on"), (3, "on"), (1, "off"), (5, "on"))
_SSSC_DONE = _breakers(on=(2, 3, 5), off=(1,))

_REPEAT_STATCOM = ("Switch off MCB 1 and MCB 4, reset the FPGA kit and repeat the procedure for different loading "
                   "conditions.")
_POWER = "Check whether any protection circuit is activated, and reset it."

PROCEDURES: dict[tuple[int, str], list[Step]] = {
    (1, "statcom"): [
        Step(1, "Turn on the power switch of source inverter and STATCOM inverter.", _power_on("source", "statcom"),
             _is_powered("source", "statcom")),
        Step(2, _POWER, _reset_protections, _no_protection_lit),
        Step(3, "Turn on the FPGA kit and select STATCOM operation.", _kit_on("STATCOM"), _kit_in("STATCOM")),
        Step(4, _STEP4, _STEP4_DO, _STEP4_DONE),
        Step(5, _STEP5, _STEP5_DO, _STEP5_DONE),
        Step(6, _STATCOM_ANGLE, _with(adjust_statcom_angle), _statcom_angle_best),
        Step(7, f"{_NOTE_BOTH} and receiving end and the STATCOM angle.", _note("with"), _noted("with")),
        Step(8, _REPEAT_STATCOM, _then(_mcbs((1, "off"), (4, "off")), lambda b, n: b.kit_reset()), _reset_and_open),
    ],
    (1, "sssc"): [
        Step(1, "Turn on the power switch of source inverter and SSSC inverter.", _power_on("source", "sssc"),
             _is_powered("source", "sssc")),
        Step(2, _POWER, _reset_protections, _no_protection_lit),
        Step(3, "Turn on the FPGA kit and select SSSC operation.", _kit_on("SSSC"), _kit_in("SSSC")),
        Step(4, _STEP4, _STEP4_DO, _STEP4_DONE),
        Step(5, _SSSC_SEQUENCE, _SSSC_DO, _SSSC_DONE),
        Step(6, _SSSC_ANGLE, _with(adjust_sssc_angle), _sssc_at_crossing),
        Step(7, f"{_NOTE_BOTH} and the receiving end and the SSSC angle.", _note("with"), _noted("with")),
        Step(8, _ALL_OFF, _all_off, _reset_and_open),
    ],
    (1, "upfc"): [
        Step(1, "Turn on the power switch of source inverter, STATCOM inverter and SSSC inverter.",
             _power_on("source", "statcom", "sssc"), _is_powered("source", "statcom", "sssc")),
        Step(2, _POWER, _reset_protections, _no_protection_lit),
        Step(3, "Turn on the FPGA kit and select UPFC operation.", _kit_on("UPFC"), _kit_in("UPFC")),
        Step(4, _STEP4, _STEP4_DO, _STEP4_DONE),
        Step(5, _STEP5, _STEP5_DO, _STEP5_DONE),
        Step(6, _STATCOM_ANGLE, _with(adjust_statcom_angle), _statcom_angle_best),
        Step(7, _SSSC_SEQUENCE, _SSSC_DO, _SSSC_DONE),
        Step(8, _SSSC_ANGLE.replace("switches SW3 and SW4", "switches S3 and S4 (SW3, SW4)"),
             _with(adjust_sssc_angle), _sssc_at_crossing),
        Step(9, f"{_NOTE_BOTH} and the receiving end, STATCOM angle and the SSSC angle.", _note("with"),
             _noted("with")),
        Step(10, _ALL_OFF, _all_off, _reset_and_open),
    ],
    (2, "statcom"): [
        Step(9, "Turn on the power supply to source, battery charger and STATCOM.", _power_on("source", "statcom"),
             _is_powered("source", "statcom")),
        Step(10, _POWER, _reset_protections, _no_protection_lit),
        Step(11, "Check the DC rail voltage for the battery charger.", lambda b, n: n.update(dc=b.dc_source.voltage()),
             lambda c: c.snapshot.dc_voltage > 0.0),
        Step(12, "Turn on the DSP kit and select STATCOM operation using the switch SW2 on it.", _kit_on("STATCOM"),
             _kit_in("STATCOM")),
        Step(13, "Switch on MCB 1.", _mcbs((1, "on")), _breakers(on=(1,))),
        Step(14, "Adjust the sending end voltage to 110 V (line to neutral) using switches SW1 and SW2 on the "
                 "interface board and note down ... at the receiving end for the applied load.",
             _then(_with(set_sending_voltage), _note("without")), _STEP4_DONE),
        Step(15, "Increase the STATCOM modulation index to 80% using switches SW3 and SW4 on the interface board.",
             _with(set_statcom_magnitude, 0.80), _statcom_index(0.80)),
        Step(16, "Switch on MCB 2 and note down the sending end and receiving end parameters.",
             _then(_mcbs((2, "on")), _note("on closing MCB 2")), _breakers(on=(2,))),
        Step(17, "Adjust the angle of STATCOM using the switches SW2 and SW3 on the DSP kit to improve the sending "
                 "end and receiving end power factor.", _with(adjust_statcom_angle), _statcom_angle_best),
        Step(18, "Note down the voltage, current, power factor, active power and reactive power at both the ends.",
             _note("with"), _noted("with")),
        Step(19, "Switch off MCB 2 and MCB 1.", _mcbs((2, "off"), (1, "off")), _breakers(off=(1, 2))),
        Step(20, "Reset the DSP kit and repeat the procedure for different loading conditions.",
             lambda b, n: b.kit_reset(), lambda c: c.snapshot.kit.mode == "MENU" and c.snapshot.kit.m_src == 0.0),
    ],
}
# Where "repeat the procedure for different loading conditions" starts again.
REPEAT_FROM = {(1, "statcom"): 4, (1, "sssc"): 4, (1, "upfc"): 4, (2, "statcom"): 12}


class ProcedureTracker:
    """Which step of a procedure the student is at: a step is done when its check first holds, in
    the manual's order (later steps may undo an earlier one's state, as SSSC step 5 opens MCB 1).
    After the last step ("repeat ... for different loading conditions") it starts again at the
    step the repeat begins with. Plain state, no Qt: the window shows it as its step list."""

    def __init__(self, params: RigParams, name: str) -> None:
        self.params = params
        self.name = name
        self.steps = procedure(params.rig, name)
        self.current = 0  # index into steps
        self.rounds = 0  # loadings completed

    def update(self, snapshot: BenchSnapshot, noted: frozenset[str]) -> int:
        context = StepContext(snapshot, noted, self.params)
        for _ in range(len(self.steps)):
            step = self.steps[self.current]
            if step.done is None or not step.done(context):
                break
            if self.current == len(self.steps) - 1:
                self.rounds += 1
                self.current = next(k for k, s in enumerate(self.steps)
                                    if s.number == REPEAT_FROM[(self.params.rig, self.name)])
                break
            self.current += 1
        return self.current

    @property
    def current_step(self) -> Step:
        return self.steps[self.current]


# The step that notes the compensated readings ("With ..." columns): where a procedure's work ends.
NOTE_WITH_STEP = {(1, "statcom"): 7, (1, "sssc"): 7, (1, "upfc"): 9, (2, "statcom"): 18}


def procedure(rig: int, name: str) -> list[Step]:
    try:
        return PROCEDURES[(rig, name)]
    except KeyError:
        names = ", ".join(f"rig {r} {n}" for r, n in PROCEDURES)
        raise ValueError(f"there is no procedure {name!r} on rig {rig}; the procedures are {names}") from None


def run_procedure(bench: FactsBench, name: str, load_pct: float = 100.0, load_kind: str = "RL",
                  through_step: int | None = None) -> dict:
    """Set the load bank, then do the procedure's steps up to `through_step` (default: the step that
    notes the compensated readings); returns the notes: "without", "with" (Readings), ..."""
    steps = procedure(bench.rig, name)
    last = through_step if through_step is not None else NOTE_WITH_STEP[(bench.rig, name)]
    bench.set_load(load_pct)
    bench.set_load_kind(load_kind)
    notes: dict = {}
    for step in steps:
        if step.number > last:
            break
        step.do(bench, notes)
    return notes
