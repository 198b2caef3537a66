"""Procedure in Simulink (manual, DC motor speed control with PID, fuzzy and fuzzy-PID, steps 1-12)."""
from __future__ import annotations

from labpanel.engines.procedures.model import Procedure, Step, Verdict, not_yet, verdict
from labpanel.engines.procedures.vi_checks import (ELECTRICAL, MECHANICAL, blocks_of, equation_problem, subsystems,
                                                  _norm)
from labpanel.engines.procedures.workbench import Workbench


def _holds(vi, equation) -> bool:
    return not equation_problem(vi, equation) or any(not equation_problem(sub, equation) for _, sub in subsystems(vi))


def _motor_vis(w: Workbench):
    return [o.vi for o in w.vis if _holds(o.vi, ELECTRICAL) and _holds(o.vi, MECHANICAL)]


def _step1(w: Workbench) -> Verdict:
    return verdict(bool(_motor_vis(w)), "open a VI that holds both motor equations (the DC motor of the LabVIEW "
                   "part, or the dc_motor example) and work in it")


def _feeds_port(vi, source_types: tuple[str, ...], port: str) -> list:
    kinds = {b.id: b.type for b in vi.diagram.blocks}
    return [x for x in vi.diagram.wires if kinds.get(x.source.block) in source_types and _norm(x.target.port) == _norm(port)]


def _step2(w: Workbench) -> Verdict:
    if any(_feeds_port(vi, ("Step",), "T_load") for vi in _motor_vis(w)):
        return Verdict(True)
    return not_yet("place a Step block (Signal Generation) and wire it to the mechanical subsystem's T_load input")


def _wired_into_motor(vi, block_type: str) -> list:
    motor_inputs = {b.id for b, sub in subsystems(vi) if not equation_problem(sub, ELECTRICAL)}
    controllers = {b.id for b in blocks_of(vi, block_type)}
    return [x for x in vi.diagram.wires if x.source.block in controllers and x.target.block in motor_inputs]


def _runs_with_other_gains(w: Workbench, vi, block_type: str, keys: tuple[str, ...]) -> int:
    ids = [b.id for b in blocks_of(vi, block_type)]
    seen = {tuple(r.params.get(i, {}).get(k) for i in ids for k in keys) for r in w.runs if r.vi_name == vi.name}
    seen.discard(tuple(None for _ in ids for _ in keys))
    return len(seen)


def _step3(w: Workbench) -> Verdict:
    for vi in _motor_vis(w):
        if _wired_into_motor(vi, "PID"):
            n = _runs_with_other_gains(w, vi, "PID", ("Kp", "Ki", "Kd"))
            return verdict(n >= 2, "run it, then change Kp, Ki or Kd (PID Tuning panel) and compare the responses")
    return not_yet("place a PID block: setpoint from a Control, process variable the speed, output to Vapp")


def _step4(w: Workbench) -> Verdict:
    return verdict(w.fuzzy.open, "open the fuzzy designer: Tools > Fuzzy Logic Designer (MATLAB's `fuzzy`)")


def _variables_with_mfs(fis) -> tuple[int, int, int]:
    ins = sum(1 for v in fis.inputs if len(v.mfs) >= 2)
    outs = sum(1 for v in fis.outputs if len(v.mfs) >= 2)
    return ins, outs, len(fis.rules)


def _step5(w: Workbench) -> Verdict:
    fis = w.fuzzy.fis
    if fis is None:
        return not_yet("open the fuzzy designer on a system")
    ins, outs, _ = _variables_with_mfs(fis)
    return verdict(ins >= 2 and outs >= 1, "give both inputs (e and de) and the output membership functions "
                   "(Membership Function Editor: Edit > Add MFs, 3, 5 or 7)")


def _step6(w: Workbench) -> Verdict:
    fis = w.fuzzy.fis
    if fis is None or not fis.rules:
        return not_yet("write the rule base in the Rule Editor (the e × de grid)")
    return verdict(bool(w.fuzzy.exported_to), "export the system: File > Export to block")


def _error_and_change(vi):
    """(error summation, derivative of it) when the VI makes e = setpoint − ω and de/dt."""
    kinds = {b.id: b.type for b in vi.diagram.blocks}
    for summation in blocks_of(vi, "Summation"):
        feeds = [x for x in vi.diagram.wires if x.target.block == summation.id]
        from_control = any(kinds.get(x.source.block) == "Control" for x in feeds)
        from_speed = any(_norm(x.source.port) == "thetadot" for x in feeds)
        if not (from_control and from_speed):
            continue
        for x in vi.diagram.wires:
            if x.source.block == summation.id and kinds.get(x.target.block) == "Derivative":
                return summation, vi.diagram.block(x.target.block)
    return None


def _step7(w: Workbench) -> Verdict:
    return verdict(any(_error_and_change(o.vi) for o in w.vis),
                   "make e = setpoint − speed with a Summation (+-) and its change with a Derivative")


def _step8(w: Workbench) -> Verdict:
    for o in w.vis:
        found = _error_and_change(o.vi)
        if not found:
            continue
        summation, derivative = found
        kinds = {b.id: b.type for b in o.vi.diagram.blocks}
        for mux in blocks_of(o.vi, "Mux"):
            sources = {x.source.block for x in o.vi.diagram.wires if x.target.block == mux.id}
            if {summation.id, derivative.id} <= sources:
                for x in o.vi.diagram.wires:
                    if x.source.block == mux.id and kinds.get(x.target.block) == "Fuzzy Logic Controller":
                        flc = o.vi.diagram.block(x.target.block)
                        return verdict(bool(flc.params.get("fis_file") or flc.params.get("fis")),
                                       "name the FIS in the Fuzzy Logic Controller's parameters (or export to it)")
                return not_yet("wire the Mux's output to a Fuzzy Logic Controller")
    return not_yet("multiplex e and de with a Mux (two inputs) into a Fuzzy Logic Controller")


def _ran_with(w: Workbench, block_type: str) -> bool:
    names = {o.vi.name for o in w.vis if blocks_of(o.vi, block_type) and _wired_into_motor(o.vi, block_type) or
             any(x for x in _feeds_motor_through_integrator(o.vi, block_type))}
    return any(r.vi_name in names and r.finished for r in w.runs)


def _feeds_motor_through_integrator(vi, block_type: str) -> list:
    # the fuzzy controller is of PI type: its output is integrated before it reaches Vapp
    controllers = {b.id for b in blocks_of(vi, block_type)}
    integrators = {x.target.block for x in vi.diagram.wires if x.source.block in controllers}
    motor = {b.id for b, sub in subsystems(vi) if not equation_problem(sub, ELECTRICAL)}
    return [x for x in vi.diagram.wires if x.source.block in integrators and x.target.block in motor]


def _step9(w: Workbench) -> Verdict:
    return verdict(_ran_with(w, "Fuzzy Logic Controller"), "run the fuzzy VI (Ctrl+R) and look at the speed")


def _three_gain_fis(w: Workbench) -> bool:
    fis = w.fuzzy.fis
    if fis is not None and len(fis.outputs) >= 3 and fis.rules:
        return True
    return any(blocks_of(o.vi, "Fuzzy PID") for o in w.vis)


def _step10(w: Workbench) -> Verdict:
    return verdict(_three_gain_fis(w), "design a FIS with outputs for Kp, Ki and Kd (dKp, dKi, dKd) and its rules; "
                   "the built-in fuzzy_pid system is one")


def _step11(w: Workbench) -> Verdict:
    return verdict(any(_wired_into_motor(o.vi, "Fuzzy PID") for o in w.vis),
                   "place a Fuzzy PID block (it conditions the gains into the PID signal) and wire it to Vapp")


def _step12(w: Workbench) -> Verdict:
    return verdict(_ran_with(w, "Fuzzy PID"), "run the fuzzy-PID VI and compare it (Operate > Compare)")


PROCEDURE = Procedure(
    id="simulink_speed_control",
    title="Procedure in Simulink: DC motor speed control (PID, fuzzy, fuzzy-PID)",
    experiment="DC motor speed control in Simulink",
    state_kind="workbench",
    extra={"aim": 'To use LabVIEW and Simulink to simulate the response of a dc motor based on a mathematical model derived from the physical model of the actual system, and then its speed control using PID, Fuzzy and Fuzzy PID Controller.'},
    source="Procedure in Simulink, steps 1-12",
    steps=(
        Step("1", "Model the DC motor according to the above equations.", _step1,
             "Open the dc_motor example, or your VI from the LabVIEW part."),
        Step("2", "Give the load torque in the form of a STEP input.", _step2,
             "Signal Generation > Step, wired to T_load; set its step time and final value."),
        Step("3", "Add a PID block, condition the error from the reference, try different Kp, Ki and Kd.", _step3,
             "Controllers > PID; the PID Tuning panel reruns the response as you move a gain."),
        Step("4", "Open the fuzzy editor (type fuzzy in MATLAB).", _step4, "Tools > Fuzzy Logic Designer."),
        Step("5", "Set up the membership functions of the input and output variables.", _step5,
             "Membership Function Editor: pick a variable, Edit > Add MFs."),
        Step("6", "Design a rule base and export the editor file to the workspace.", _step6,
             "Rule Editor, then File > Export to block."),
        Step("7", "Generate two input signals for the fuzzy controller: the error and the change in error.", _step7,
             "Summation (+-) of setpoint and speed; a Derivative of it."),
        Step("8", "Pass them through a multiplexer into the fuzzy controller, naming the editor file.", _step8,
             "Utilities > Mux (2 inputs) into Controllers > Fuzzy Logic Controller."),
        Step("9", "Observe the response of the fuzzy speed control of the DC motor.", _step9, "Run (Ctrl+R)."),
        Step("10", "Design the membership functions and rule base for Kp, Ki and Kd (fuzzy-PID).", _step10,
             "A FIS with three outputs; the designer opens the built-in fuzzy_pid system."),
        Step("11", "Condition the fuzzy outputs into a PID control signal.", _step11, "Controllers > Fuzzy PID."),
        Step("12", "Observe the response of the fuzzy-PID speed control.", _step12,
             "Run, then Operate > Compare to see PID, fuzzy and fuzzy-PID together."),
    ),
)
