"""PROCEDURE IN LABVIEW (manual, DC motor simulation, Steps 1-9), with a check per step."""
from __future__ import annotations

from labpanel.engines.procedures.model import Mistake, Procedure, Step, Verdict, not_yet, verdict
from labpanel.engines.procedures.vi_checks import (ELECTRICAL, EULER, MECHANICAL, blocks_of, chart_problems,
                                                  equation_problem, labelled, loop_problems, saved,
                                                  subsystem_holding, subsystems)
from labpanel.engines.procedures.workbench import Workbench

MANUAL_VALUES = {"Kemf": 4.24e-2, "R": 1.85, "L": 1.95e-3, "Kt": 4.24e-2, "B": 3.7e-6, "J": 8.5e-6}


def _a_vi_is_open(w: Workbench) -> Verdict:
    return verdict(bool(w.vis), "open a new VI: File > New VI (Ctrl+N)")


def _both_views(w: Workbench) -> Verdict:
    if not w.vis:
        return not_yet("open a VI first")
    if any(o.views >= {"panel", "diagram"} for o in w.vis):
        return Verdict(True)
    return not_yet("show the block diagram (Ctrl+E) and both windows side by side (Ctrl+T)")


def _loop_placed(w: Workbench) -> Verdict:
    return verdict(any(o.vi.diagram.loop_bounds is not None for o in w.vis),
                   "place a Simulation Loop: Functions > Control Design & Simulation > Simulation > Simulation Loop")


def _constant_problems(vi, names, controls=()) -> list[str]:
    out = []
    missing = [name for name in names if labelled(vi, name, "Constant") is None]
    if missing:
        out.append(f"create Constants labelled {', '.join(missing)}")
    for name in names:
        block = labelled(vi, name, "Constant")
        if block is None:
            continue
        value = block.params.get("value")
        if not isinstance(value, float):
            out.append(f"{name} holds {value!r}; make it a double (a number with a decimal point)")
        elif name in MANUAL_VALUES and abs(value - MANUAL_VALUES[name]) > 1e-9 * max(1.0, abs(MANUAL_VALUES[name])):
            out.append(f"{name} is {value:g}; the manual's table gives {MANUAL_VALUES[name]:g}")
    for name in controls:
        if labelled(vi, name, "Control") is None:
            out.append(f"create a Control labelled {name!r} (right-click an input > Create > Control)")
    return out


def _step4(w: Workbench) -> Verdict:
    best: list[str] | None = None
    for o in w.vis:
        problems = _constant_problems(o.vi, ("Vapp", "Kemf", "R", "L"), ("Theta dot",))
        if not saved(o.vi.path):
            problems.append("save the VI first (Ctrl+S), as Step 4 says")
        if not problems:
            return Verdict(True)
        if best is None or len(problems) < len(best):
            best = problems
    return not_yet("; ".join(best or ["open the VI you are building"]))


def _step5(w: Workbench) -> Verdict:
    problems = [equation_problem(o.vi, ELECTRICAL) for o in w.vis]
    if any(p == "" for p in problems):
        return Verdict(True)
    return not_yet(min(problems, key=len) if problems else "")


def _step6(w: Workbench) -> Verdict:
    found = subsystem_holding(w.all_vis(), ELECTRICAL)
    if found is None:
        return not_yet("select the electrical blocks with a box and choose Edit > Create Simulation Subsystem")
    return verdict(saved(found[1].path), "save the subsystem's VI (Ctrl+S)")


def _step7(w: Workbench) -> Verdict:
    found = subsystem_holding(w.all_vis(), MECHANICAL)
    if found is not None:
        return verdict(saved(found[1].path), "save the mechanical subsystem's VI (Ctrl+S)")
    for o in w.vis:
        missing = _constant_problems(o.vi, ("Kt", "B", "J"))
        if not missing:
            problem = equation_problem(o.vi, MECHANICAL)
            return not_yet(problem or "now make it a subsystem: select it and Edit > Create Simulation Subsystem")
    return not_yet("in a new VI, create the constants Kt, B and J and wire dω/dt = (Kt·i − B·ω)/J")


def _motor_vi(w: Workbench):
    """A VI with both subsystems, wired to each other; (VI, problem)."""
    best = None
    for o in w.vis:
        subs = subsystems(o.vi)
        electrical = [b for b, sub in subs if not equation_problem(sub, ELECTRICAL)]
        mechanical = [b for b, sub in subs if not equation_problem(sub, MECHANICAL)]
        if not electrical or not mechanical:
            continue
        e, m = electrical[0].id, mechanical[0].id
        wires = {(x.source.block, x.target.block) for x in o.vi.diagram.wires}
        if (e, m) not in wires or (m, e) not in wires:
            best = best or (o.vi, "wire the electrical subsystem's i to the mechanical one, and its Theta dot back")
            continue
        return o.vi, ""
    return (best or (None, "insert both subsystems into a new VI: palette Subsystems > Select a VI..."))


def _step8(w: Workbench) -> Verdict:
    vi, problem = _motor_vi(w)
    if vi is None or problem:
        return not_yet(problem)
    charts = blocks_of(vi, "Chart")
    current = [c for c in charts if _charts_signal(vi, c, "i")]
    speed = [c for c in charts if _charts_signal(vi, c, "Theta dot")]
    problems = loop_problems(vi)
    if not current:
        problems.append("chart i(t): wire the electrical subsystem's i to a Chart")
    if not speed:
        problems.append("chart omega: wire the mechanical subsystem's Theta dot to a Chart")
    for chart in current[:1]:
        problems += chart_problems(chart, (0.0, 5.0))
    for chart in speed[:1]:
        problems += chart_problems(chart, (0.0, 150.0))
    if problems:
        return not_yet("; ".join(problems))
    ran = any(r.vi_name == vi.name and r.finished for r in w.runs)
    return verdict(ran, "all set: click Run (Ctrl+R) to see i(t) and omega")


def _charts_signal(vi, chart, port_label: str) -> bool:
    """The chart is fed from an output port called `port_label` (case and spaces ignored)."""
    want = "".join(c for c in port_label.lower() if c.isalnum())
    for wire in vi.diagram.wires:
        if wire.target.block == chart.id and "".join(c for c in wire.source.port.lower() if c.isalnum()) == want:
            return True
    return False


def _step9(w: Workbench) -> Verdict:
    for o in w.vis:
        vi = o.vi
        pids = blocks_of(vi, "PID")
        subs = {b.id for b, sub in subsystems(vi) if not equation_problem(sub, ELECTRICAL)}
        driving = [p for p in pids if any(x.source.block == p.id and x.target.block in subs
                                          for x in vi.diagram.wires)]
        if not driving:
            continue
        gains = {tuple(r.params.get(p.id, {}).get(k) for k in ("Kp", "Ki", "Kd"))
                 for r in w.runs if r.vi_name == vi.name for p in driving}
        gains.discard((None, None, None))
        return verdict(len(gains) >= 2, "run it with a few different Kp, Ki and Kd (the PID Tuning panel redraws "
                       "the response as you move them)" if gains else "run it (Ctrl+R) and try other gains")
    return not_yet("delete the Vapp constant and wire a PID's output to the electrical subsystem's Vapp")


def _wrong_solver_in_run(w: Workbench) -> str:
    vi, problem = _motor_vi(w)
    if vi is None or problem:
        return ""
    if vi.simulation.solver != EULER and any(r.vi_name == vi.name for r in w.runs):
        return (f"the motor ran with {vi.simulation.solver}: the manual's charts are made with {EULER}, step 1e-5 s; "
                "set them in Configure Simulation Parameters before you compare")
    return ""


PROCEDURE = Procedure(
    id="labview_dc_motor",
    title="Procedure in LabVIEW: DC motor simulation",
    experiment="DC motor simulation in LabVIEW",
    state_kind="workbench",
    extra={"aim": 'To use LabVIEW and Simulink to simulate the response of a dc motor based on a mathematical model derived from the physical model of the actual system, and then its speed control using PID, Fuzzy and Fuzzy PID Controller.'},
    source="DC MOTOR SIMULATION ..., PROCEDURE IN LABVIEW, Steps 1-9",
    steps=(
        Step("1", "Open a new VI: a blank front panel and, behind it, an empty block diagram.", _a_vi_is_open,
             "File > New VI (Ctrl+N). LabPanel needs no project: the VI is the unit you save."),
        Step("2", "Select the block diagram window (Ctrl+E); press Ctrl+T to see both windows.", _both_views,
             "Ctrl+E switches window, Ctrl+T tiles the front panel and block diagram side by side."),
        Step("3", "Add a simulation loop, in which the equations will be implemented.", _loop_placed,
             "Functions palette > Control Design & Simulation > Simulation > Simulation Loop, then click the diagram."),
        Step("4", "Save the VI. Create 4 constant doubles Vapp, Kemf, R and L and one control \"Theta dot\".",
             _step4, "Ctrl+S; drag Constant from the palette, double-click it for its label and value (the "
             "manual's table: R = 1.85, L = 1.95e-3, Kemf = 4.24e-2)."),
        Step("5", "Implement the electrical subsystem di/dt = (Vapp − R·i − Kb·dθ/dt)/L with multiplications and "
             "additions, properly wired.", _step5,
             "Multiplication (×, ÷), Summation with signs +--, and an Integrator whose output is i."),
        Step("6", "Select all the blocks in the loop with a box, Edit > Create Simulation Subsystem, save the VI.",
             _step6, "Drag a box around the equation, then Edit > Create Simulation Subsystem and name its file."),
        Step("7", "In a new VI, create constants Kt, B, J and implement dω/dt = (Kt·i − B·dθ/dt)/J; make it the "
             "mechanical subsystem and save it.", _step7,
             "As Steps 3-6, in a new VI (Ctrl+N): three Multiplications, one Summation, an Integrator."),
        Step("8", "In a new VI, insert both subsystems and interconnect them; chart i(t) and omega; Euler, step "
             "1e-5 s, final time 0.1 s; chart history 50000; i(t) on 0-5, omega on 0-150, AutoScale Y off; run.",
             _step8, "Subsystems > Select a VI...; right-click the loop's border > Configure Simulation Parameters; "
             "right-click a chart > Chart History Length; double-click an axis end to type it."),
        Step("9", "Replace the input voltage by a PID control block and check the response for various gains.",
             _step9, "Delete Vapp, place a PID and a Control for its setpoint; wire PID output to Vapp; tune it in "
             "the PID Tuning panel."),
    ),
    mistakes=(Mistake(_wrong_solver_in_run, from_step="8", until_step="9"),),
)
