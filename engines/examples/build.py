"""Builds the built-in VIs from blocks, as the manual's LabVIEW steps do. Run to rewrite the files:

    python -m engines.examples.build
"""
from __future__ import annotations

from pathlib import Path

from engines.diagram import VI, Block, Diagram, Panel, PanelItem, dumps
from engines.plants.dc_motor import MANUAL
from engines.sim.params import SimulationParams

FOLDER = Path(__file__).resolve().parent
ORDER = ["dc_motor", "dc_motor_load_step", "electrical_subsystem", "mechanical_subsystem"]

VAPP = 6.0  # volts; see the dc_motor description for why
LOAD_TORQUE = 0.01  # N·m
LOAD_TIME = 0.05  # s

MANUAL_LOOP = SimulationParams(final_time=0.1, solver="Runge-Kutta 1 (Euler)", step_size=1e-5)


def _chart(block_id: str, trace: str, y_range: list[float], units: str, position) -> Block:
    return Block(block_id, "Chart", {
        "traces": [trace], "history_length": 50000, "x_range": [0.0, 0.1], "y_range": y_range,
        "autoscale_x": False, "autoscale_y": False, "y_label": trace, "units": units,
    }, position, label=trace)


def electrical_subsystem() -> VI:
    d = Diagram()
    for k, (name, value, unit) in enumerate((("Vapp", VAPP, "V"), ("Kemf", MANUAL.Kemf, "V·s/rad"),
                                             ("R", MANUAL.R, "Ω"), ("L", MANUAL.L, "H"))):
        d.add(Block(name, "Constant", {"value": value, "unit": unit}, (60.0, 60.0 + 70 * k), label=name))
    d.add(Block("Theta_dot", "Control", {"value": 0.0, "unit": "rad/s"}, (60.0, 340.0), label="Theta dot"))
    d.add(Block("R_i", "Multiplication", {"operations": "**"}, (240.0, 200.0), label="R·i"))
    d.add(Block("Kemf_w", "Multiplication", {"operations": "**"}, (240.0, 100.0), label="Kemf·θ̇"))
    d.add(Block("sum", "Summation", {"signs": "+--"}, (380.0, 120.0), label="Vapp − R·i − Kemf·θ̇"))
    d.add(Block("over_L", "Multiplication", {"operations": "*/"}, (500.0, 150.0), label="÷ L"))
    d.add(Block("integrator", "Integrator", {"initial_condition": 0.0}, (620.0, 150.0), label="∫ di/dt"))
    d.add(Block("i", "Indicator", {"unit": "A"}, (740.0, 150.0), label="i"))
    for src, dst in (("Kemf.out", "Kemf_w.in1"), ("Theta_dot.value", "Kemf_w.in2"), ("R.out", "R_i.in1"),
                     ("integrator.out", "R_i.in2"), ("Vapp.out", "sum.in1"), ("R_i.out", "sum.in2"),
                     ("Kemf_w.out", "sum.in3"), ("sum.out", "over_L.in1"), ("L.out", "over_L.in2"),
                     ("over_L.out", "integrator.in"), ("integrator.out", "i.in")):
        d.connect(src, dst)
    return VI("Electrical subsystem", (
        "di/dt = (Vapp − R·i − Kemf·θ̇) / L, as in the manual's Steps 4–6: constants Vapp, Kemf, R and L, "
        "the control 'Theta dot' (the subsystem's input) and the current i (its output)."),
        d, _panel(d), MANUAL_LOOP)


def mechanical_subsystem() -> VI:
    d = Diagram()
    for k, (name, value, unit) in enumerate((("Kt", MANUAL.Kt, "N·m/A"), ("B", MANUAL.B, "N·m·s/rad"),
                                             ("J", MANUAL.J, "kg·m²"))):
        d.add(Block(name, "Constant", {"value": value, "unit": unit}, (60.0, 60.0 + 70 * k), label=name))
    d.add(Block("i", "Control", {"value": 0.0, "unit": "A"}, (60.0, 280.0), label="i"))
    d.add(Block("T_load", "Control", {"value": 0.0, "unit": "N·m"}, (60.0, 350.0), label="T_load"))
    d.add(Block("Kt_i", "Multiplication", {"operations": "**"}, (240.0, 80.0), label="Kt·i"))
    d.add(Block("B_w", "Multiplication", {"operations": "**"}, (240.0, 180.0), label="B·ω"))
    d.add(Block("sum", "Summation", {"signs": "+--"}, (380.0, 120.0), label="Kt·i − B·ω − T_load"))
    d.add(Block("over_J", "Multiplication", {"operations": "*/"}, (500.0, 150.0), label="÷ J"))
    d.add(Block("integrator", "Integrator", {"initial_condition": 0.0}, (620.0, 150.0), label="∫ dω/dt"))
    d.add(Block("Theta_dot", "Indicator", {"unit": "rad/s"}, (740.0, 150.0), label="Theta dot"))
    for src, dst in (("Kt.out", "Kt_i.in1"), ("i.value", "Kt_i.in2"), ("B.out", "B_w.in1"),
                     ("integrator.out", "B_w.in2"), ("Kt_i.out", "sum.in1"), ("B_w.out", "sum.in2"),
                     ("T_load.value", "sum.in3"), ("sum.out", "over_J.in1"), ("J.out", "over_J.in2"),
                     ("over_J.out", "integrator.in"), ("integrator.out", "Theta_dot.in")):
        d.connect(src, dst)
    return VI("Mechanical subsystem", (
        "dω/dt = (Kt·i − B·ω − T_load) / J, as in the manual's Step 7: constants Kt, B and J, the control i "
        "(input), the load torque T_load (input; 0 when unwired, so the manual's motor runs unloaded) and the "
        "speed 'Theta dot' (output)."), d, _panel(d), MANUAL_LOOP)


def _motor_diagram() -> Diagram:
    d = Diagram()
    d.add(Block("electrical", "Subsystem", {"path": "electrical_subsystem.lpvi"}, (120.0, 120.0), label="Electrical"))
    d.add(Block("mechanical", "Subsystem", {"path": "mechanical_subsystem.lpvi"}, (340.0, 120.0), label="Mechanical"))
    d.add(_chart("i_chart", "i(t)", [0.0, 5.0], "A", (560.0, 60.0)))
    d.add(_chart("omega_chart", "omega", [0.0, 150.0], "rad/s", (560.0, 220.0)))
    d.connect("electrical.i", "mechanical.i")
    d.connect("mechanical.Theta dot", "electrical.Theta dot")
    d.connect("electrical.i", "i_chart.i(t)")
    d.connect("mechanical.Theta dot", "omega_chart.omega")
    return d


def dc_motor() -> VI:
    d = _motor_diagram()
    w_ss = MANUAL.steady_speed(VAPP)
    return VI("DC motor", (
        "The manual's Step 8: the electrical and mechanical subsystems interconnected, charted as i(t) and "
        "omega. Simulation Loop: Runge-Kutta 1 (Euler), step 1e-5 s, final time 0.1 s; charts hold 50000 "
        f"points, i(t) on 0–5 A and omega on 0–150 rad/s with autoscale off. Vapp = {VAPP:g} V because the "
        f"steady speed is Kt·V/(R·B + Kt·Kemf) ≈ {w_ss / VAPP:.1f} rad/s per volt, so {VAPP:g} V settles at "
        f"{w_ss:.0f} rad/s, just inside the 0–150 axis, while the current stays below V/R = {VAPP / MANUAL.R:.1f} A, "
        "inside 0–5 A; the motor settles (time constants about 1.2 ms and 7.5 ms) well inside 0.1 s."),
        d, _panel(d), MANUAL_LOOP)


def dc_motor_load_step() -> VI:
    d = _motor_diagram()
    d.add(Block("load", "Step", {"step_time": LOAD_TIME, "initial_value": 0.0, "final_value": LOAD_TORQUE},
                (120.0, 320.0), label="Load torque"))
    d.connect("load.out", "mechanical.T_load")
    drop = MANUAL.steady_speed(VAPP) - MANUAL.steady_speed(VAPP, LOAD_TORQUE)
    return VI("DC motor with a load-torque step", (
        f"The Simulink part: the same motor at Vapp = {VAPP:g} V with a load torque stepping from 0 to "
        f"{LOAD_TORQUE:g} N·m at t = {LOAD_TIME:g} s, J·dω/dt = Kt·i − B·ω − T_load. The speed falls by "
        f"R·T/(R·B + Kt·Kemf) ≈ {drop:.1f} rad/s to a new steady state and the current rises to carry the load."),
        d, _panel(d), MANUAL_LOOP)


def _panel(d: Diagram) -> Panel:
    """Front-panel placements for every terminal, top to bottom."""
    items = []
    y = 20.0
    for block in d.blocks:
        if block.type in ("Control", "Indicator"):
            items.append(PanelItem(block.id, (20.0, y), (160.0, 50.0)))
            y += 70
        elif block.type == "Chart":
            items.append(PanelItem(block.id, (200.0, 20.0 + 290 * sum(i.size == (560.0, 270.0) for i in items)),
                                   (560.0, 270.0)))
    return Panel(items=items, size=(800.0, max(600.0, 20.0 + 290 * sum(b.type == "Chart" for b in d.blocks))))


BUILDERS = {"dc_motor": dc_motor, "dc_motor_load_step": dc_motor_load_step,
            "electrical_subsystem": electrical_subsystem, "mechanical_subsystem": mechanical_subsystem}


def texts() -> dict[str, str]:
    """Each example's file text, as the builders make it."""
    return {name: dumps(build()) for name, build in BUILDERS.items()}


def main() -> None:
    for name, text in texts().items():
        (FOLDER / f"{name}.lpvi").write_text(text, encoding="utf-8")
        print(f"wrote {FOLDER / name}.lpvi")


if __name__ == "__main__":
    main()
