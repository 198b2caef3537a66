"""Questions the manual's VI steps ask of a diagram: does it hold the electrical equation, is the loop set up.

The equation checks look at what the diagram computes, not how it is drawn: each Integrator's input
is measured by running the diagram for one tiny Euler step from chosen states (the interpreted
kernel, so nothing is compiled) and compared with the manual's right-hand side built from the VI's
own constants. Any wiring that computes the equation passes; a wrong sign or a missing ÷ L fails, and
the message says at which state the diagram and the equation part. Results are cached per diagram.
"""
from __future__ import annotations

import copy
import hashlib
import json
import math
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

from labpanel.engines.diagram import VI, Block, resolve_subsystem
from labpanel.engines.sim.params import SimulationParams

EULER = "Runge-Kutta 1 (Euler)"
PROBE = "procedure_probe"
TINY_STEP = 1e-7


def blocks_of(vi: VI, *types: str) -> list[Block]:
    return [b for b in vi.diagram.blocks if b.type in types]


def _norm(text: str) -> str:
    return "".join(c for c in text.lower() if c.isalnum())


def labelled(vi: VI, label: str, *types: str) -> Block | None:
    """The block shown as `label` (case, spaces and '_' ignored: 'Theta dot' is 'theta_dot')."""
    want = _norm(label)
    for block in vi.diagram.blocks:
        if (not types or block.type in types) and want in (_norm(block.label), _norm(block.id)):
            return block
    return None


def number(block: Block | None, param: str = "value") -> float | None:
    if block is None:
        return None
    value = block.params.get(param)
    return float(value) if isinstance(value, (int, float)) and not isinstance(value, bool) else None


def subsystems(vi: VI) -> list[tuple[Block, VI]]:
    """The Subsystem blocks of `vi` with the VIs they hold (those that can be read; read once per file version)."""
    found = []
    for block in blocks_of(vi, "Subsystem"):
        sub = _subsystem_vi(block, vi.folder)
        if sub is not None:
            found.append((block, sub))
    return found


def _subsystem_vi(block: Block, folder: Path) -> VI | None:
    embedded = block.params.get("vi")
    if embedded is not None:
        key: tuple = ("embedded", block.id, json.dumps(embedded, sort_keys=True, default=str))
    else:
        rel = block.params.get("path")
        if not isinstance(rel, str) or not rel:
            return None
        path = folder / rel
        try:
            stat = path.stat()
        except OSError:
            return None
        key = ("file", str(path.resolve()), stat.st_mtime_ns, stat.st_size)
    return _read_subsystem(key, _Holder((block, folder)))


@lru_cache(maxsize=256)
def _read_subsystem(_key: tuple, holder: "_Holder") -> VI | None:
    block, folder = holder.vi
    sub, _problem = resolve_subsystem(block, folder)
    return sub


@dataclass(frozen=True)
class Equation:
    """A first-order equation the manual has the student wire: d(state)/dt = rhs(state, inputs, constants)."""
    name: str  # "the electrical equation"
    formula: str  # as the manual writes it
    constants: tuple[str, ...]  # labels of the constants it uses
    state: str  # what the Integrator integrates, for messages
    inputs: tuple[str, ...]  # labels of the controls it reads (set at each test point)
    points: tuple[tuple[float, ...], ...]  # (state, *inputs) test points

    def rhs(self, consts: dict[str, float], state: float, inputs: tuple[float, ...]) -> float:
        raise NotImplementedError


class ElectricalEquation(Equation):
    def rhs(self, c, i, inputs):
        (theta_dot,) = inputs
        return (c["Vapp"] - c["R"] * i - c["Kemf"] * theta_dot) / c["L"]


class MechanicalEquation(Equation):
    def rhs(self, c, omega, inputs):
        i = inputs[0]
        t_load = inputs[1] if len(inputs) > 1 else 0.0
        return (c["Kt"] * i - c["B"] * omega - t_load) / c["J"]


ELECTRICAL = ElectricalEquation(
    "the electrical equation", "di/dt = (Vapp − R·i − Kemf·θ̇)/L", ("Vapp", "Kemf", "R", "L"), "i",
    ("Theta dot",), ((0.5, 10.0), (1.2, -3.0), (0.0, 0.0), (-0.7, 40.0)))
MECHANICAL = MechanicalEquation(  # T_load is optional: the manual's Step 7 has none, the Simulink part adds it
    "the mechanical equation", "dω/dt = (Kt·i − B·ω − T_load)/J", ("Kt", "B", "J"), "ω",
    ("i", "T_load"), ((5.0, 0.3, 0.0), (-20.0, 1.5, 0.01), (0.0, 0.0, 0.0), (100.0, -0.4, -0.02)))


def equation_problem(vi: VI, equation: Equation) -> str:
    """"" when some Integrator of `vi` integrates `equation`, else what is missing or wrong."""
    return _equation_problem_cached(_fingerprint(vi), equation, _Holder(vi))


class _Holder:
    """Carries the VI into the cache without making it part of the key (the fingerprint is)."""
    def __init__(self, vi: VI) -> None:
        self.vi = vi

    def __hash__(self) -> int:
        return 0

    def __eq__(self, other) -> bool:
        return isinstance(other, _Holder)


def _fingerprint(vi: VI) -> str:
    """What an equation check depends on: the blocks, their parameters and the wires (repr is C-fast)."""
    d = vi.diagram
    text = repr((str(vi.folder), [(b.id, b.type, b.label, b.params) for b in d.blocks],
                 [(w.source.block, w.source.port, w.target.block, w.target.port) for w in d.wires]))
    return hashlib.sha1(text.encode()).hexdigest()


@lru_cache(maxsize=256)
def _equation_problem_cached(_key: str, equation: Equation, holder: _Holder) -> str:
    vi = holder.vi
    missing = [name for name in equation.constants if number(labelled(vi, name, "Constant", "Control")) is None]
    if missing:
        return f"{equation.name} needs the constants {', '.join(equation.constants)}; missing: {', '.join(missing)}"
    consts = {name: number(labelled(vi, name, "Constant", "Control")) for name in equation.constants}
    inputs = [labelled(vi, name, "Control") for name in equation.inputs]
    if inputs[0] is None:
        return f"{equation.name} reads the control \"{equation.inputs[0]}\"; create it (right-click > Create > Control)"
    integrators = blocks_of(vi, "Integrator")
    if not integrators:
        return f"{equation.name} ends in an Integrator that makes {equation.state} from d{equation.state}/dt; place one"
    worst = ""
    for integrator in integrators:
        problem = _integrator_problem(vi, integrator, equation, consts, inputs)
        if not problem:
            return ""
        worst = worst or problem
    return worst


def _integrator_problem(vi: VI, integrator: Block, equation: Equation, consts: dict[str, float],
                        inputs: list[Block | None]) -> str:
    for point in equation.points:
        state, values = point[0], point[1:]
        measured = _rate(vi, integrator, state, dict(zip([b.id if b else None for b in inputs], values)))
        if isinstance(measured, str):
            return f"the diagram does not run yet: {measured}"
        expected = equation.rhs(consts, state, tuple(v for b, v in zip(inputs, values) if b is not None))
        if not math.isclose(measured, expected, rel_tol=1e-6, abs_tol=1e-9 * max(1.0, abs(expected))):
            shown = ", ".join(f"{label} = {v:g}" for label, v in zip(equation.inputs, values))
            return (f"at {equation.state} = {state:g}, {shown} the Integrator {integrator.name!r} receives "
                    f"{measured:.6g} but {equation.formula} gives {expected:.6g}: check the wiring, the "
                    "Summation's signs and the division")
    return ""


def _rate(vi: VI, integrator: Block, state: float, control_values: dict[str | None, float]) -> float | str:
    """The Integrator's input at `state` with the controls at `control_values`, from one Euler step."""
    from labpanel.engines.sim import SimulationError, simulate

    trial = copy.deepcopy(vi)
    trial.path = vi.path  # subsystem paths resolve from the same folder
    for block in trial.diagram.blocks:
        if block.id == integrator.id:
            block.params.update(initial_condition=state, limited=False)
        elif block.id in control_values:
            block.params["value"] = control_values[block.id]
    trial.diagram.add(Block(PROBE, "Indicator", {}, (0.0, 0.0), PROBE))
    trial.diagram.connect(f"{integrator.id}.out", f"{PROBE}.in")
    trial.simulation = SimulationParams(initial_time=0.0, final_time=TINY_STEP, solver=EULER, step_size=TINY_STEP)
    try:
        result = simulate(trial, kernel="interpreted")
    except SimulationError as exc:
        return str(exc)
    trace = result.signals.get(PROBE)
    if trace is None or len(trace) < 2:
        return "the Integrator's output could not be read"
    return float((trace[-1] - trace[0]) / (result.t[-1] - result.t[0]))


def subsystem_holding(vis: list[VI], equation: Equation) -> tuple[Block, VI] | None:
    """A Subsystem block in any of `vis` whose VI holds `equation`."""
    for vi in vis:
        for block, sub in subsystems(vi):
            if not equation_problem(sub, equation):
                return block, sub
    return None


def loop_problems(vi: VI, final_time: float = 0.1, solver: str = EULER, step: float = 1e-5) -> list[str]:
    """How the VI's Simulation Loop differs from Step 8's settings."""
    if vi.diagram.loop_bounds is None:
        return ["the VI has no Simulation Loop (Functions > Control Design & Simulation > Simulation)"]
    sim = vi.simulation
    out = []
    if sim.solver != solver:
        out.append(f"the ODE solver is {sim.solver}; Step 8 sets {solver}")
    if not math.isclose(sim.step_size, step, rel_tol=1e-9):
        out.append(f"the step size is {sim.step_size:g} s; Step 8 sets {step:g} s")
    if not math.isclose(sim.final_time, final_time, rel_tol=1e-9):
        out.append(f"the final time is {sim.final_time:g} s; Step 8 sets {final_time:g} s")
    return out


def chart_problems(chart: Block, y_range: tuple[float, float], history: int = 50000,
                   x_range: tuple[float, float] = (0.0, 0.1)) -> list[str]:
    """How a chart differs from Step 8's history length and axis ranges."""
    p = chart.params
    out = []
    if p.get("history_length") != history:
        out.append(f"{chart.name}: chart history length is {p.get('history_length')}; Step 8 enters {history}")
    if p.get("autoscale_y", True):
        out.append(f"{chart.name}: AutoScale Y is on; Step 8 unchecks it")
    elif [float(v) for v in p.get("y_range", [0, 0])] != list(y_range):
        out.append(f"{chart.name}: the y axis runs {p.get('y_range')}; Step 8 sets {y_range[0]:g} to {y_range[1]:g}")
    if not p.get("autoscale_x", True) and [float(v) for v in p.get("x_range", [0, 0])] != list(x_range):
        out.append(f"{chart.name}: the x axis runs {p.get('x_range')}; Step 8 sets {x_range[0]:g} to {x_range[1]:g}")
    return out


def saved(path: Path | None) -> bool:
    return path is not None and path.is_file()
