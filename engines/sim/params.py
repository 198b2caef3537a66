"""The Simulation Loop's parameters, with LabVIEW's names, defaults and checks.

These are the fields of LabVIEW's Configure Simulation Parameters dialog. `problems()` returns
every invalid entry with what to do about it, so a dialog can explain each field and the command
line can refuse a run before it starts.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

FIXED_STEP = {
    "Runge-Kutta 1 (Euler)": 1,
    "Runge-Kutta 2": 2,
    "Runge-Kutta 3": 3,
    "Runge-Kutta 4": 4,
}
VARIABLE_STEP = ("Runge-Kutta 23", "Runge-Kutta 45", "BDF", "Rosenbrock")
SOLVERS = tuple(FIXED_STEP) + VARIABLE_STEP
CHUNK_SECONDS = 0.025  # a run yields a chunk about this often (abort and live values act between chunks)
STATE_LIMIT = 1e12  # a state beyond this counts as diverged (with the NaN/Inf check on)

# Short names accepted on the command line and in files, as students type them.
SOLVER_ALIASES = {
    "euler": "Runge-Kutta 1 (Euler)", "rk1": "Runge-Kutta 1 (Euler)", "runge-kutta 1": "Runge-Kutta 1 (Euler)",
    "rk2": "Runge-Kutta 2", "rk3": "Runge-Kutta 3", "rk4": "Runge-Kutta 4",
    "rk23": "Runge-Kutta 23", "rk45": "Runge-Kutta 45", "bdf": "BDF", "rosenbrock": "Rosenbrock",
}


def canonical_solver(name: str) -> str | None:
    """LabVIEW's name of a solver given its name or a common alias, else None."""
    if name in SOLVERS:
        return name
    return SOLVER_ALIASES.get(str(name).strip().lower()) or next(
        (s for s in SOLVERS if s.lower() == str(name).strip().lower()), None)


@dataclass(frozen=True)
class SimulationParams:
    """Configure Simulation Parameters, with LabVIEW's defaults."""

    initial_time: float = 0.0
    final_time: float = 10.0  # math.inf runs until stopped
    solver: str = "Runge-Kutta 23"
    step_size: float = 0.01  # fixed-step size; initial step for variable-step solvers
    minimum_step_size: float = 1e-10
    maximum_step_size: float = 1.0
    relative_tolerance: float = 1e-3
    absolute_tolerance: float = 1e-7
    discrete_step_size: float = 0.01
    auto_discrete_time: bool = True
    decimation: int = 0  # 0 or 1: record every step; n: every n-th step
    nan_inf_check: bool = True
    synchronize_to_timing_source: bool = False
    speed_factor: float = 1.0  # simulated seconds per wall-clock second when synchronized

    @property
    def fixed_step(self) -> bool:
        return self.solver in FIXED_STEP

    @property
    def every(self) -> int:
        """Record every n-th step."""
        return max(1, int(self.decimation))

    def with_changes(self, **changes: Any) -> "SimulationParams":
        return replace(self, **changes)

    def problems(self) -> list[tuple[str, str]]:
        """(field, what is wrong and how to fix it) for every invalid entry."""
        out: list[tuple[str, str]] = []
        numeric = ("initial_time", "final_time", "step_size", "minimum_step_size", "maximum_step_size",
                   "relative_tolerance", "absolute_tolerance", "discrete_step_size", "speed_factor")
        for name in numeric:
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)):
                out.append((name, f"is {value!r}; enter a number"))
            elif math.isnan(value):
                out.append((name, "is NaN; enter a number"))
        if out:
            return out
        if not math.isfinite(self.initial_time):
            out.append(("initial_time", "must be finite"))
        if self.final_time <= self.initial_time:
            out.append(("final_time", f"({self.final_time:g} s) must be after the initial time "
                        f"({self.initial_time:g} s); enter a later final time (Inf runs until stopped)"))
        if self.solver not in SOLVERS:
            out.append(("solver", f"{self.solver!r} is not a solver; choose one of: {', '.join(SOLVERS)}"))
        if not self.step_size > 0 or not math.isfinite(self.step_size):
            out.append(("step_size", f"is {self.step_size:g} s; the step size must be a positive number of seconds"))
        elif (math.isfinite(self.final_time) and self.final_time > self.initial_time
              and self.step_size > self.final_time - self.initial_time):
            out.append(("step_size", f"({self.step_size:g} s) is longer than the run "
                        f"({self.final_time - self.initial_time:g} s); enter a smaller step or a later final time"))
        if not self.fixed_step and self.solver in SOLVERS:
            if not self.minimum_step_size > 0:
                out.append(("minimum_step_size", "must be positive"))
            if not self.maximum_step_size > 0:
                out.append(("maximum_step_size", "must be positive"))
            elif self.minimum_step_size > self.maximum_step_size:
                out.append(("minimum_step_size", f"({self.minimum_step_size:g} s) is above the maximum step size "
                            f"({self.maximum_step_size:g} s); make the minimum smaller than the maximum"))
        if not self.relative_tolerance > 0:
            out.append(("relative_tolerance", f"is {self.relative_tolerance:g}; tolerances must be positive, such as 1e-3"))
        if not self.absolute_tolerance > 0:
            out.append(("absolute_tolerance", f"is {self.absolute_tolerance:g}; tolerances must be positive, such as 1e-7"))
        if not self.discrete_step_size > 0:
            out.append(("discrete_step_size", "must be a positive number of seconds"))
        if isinstance(self.decimation, bool) or not isinstance(self.decimation, int) or self.decimation < 0:
            out.append(("decimation", f"is {self.decimation!r}; enter a whole number ≥ 0 (0 records every step)"))
        if not self.speed_factor > 0:
            out.append(("speed_factor", "must be positive (1 runs in real time)"))
        return out

    # -- files ----------------------------------------------------------------------------------
    def to_json(self) -> dict[str, Any]:
        data = asdict(self)
        if math.isinf(self.final_time):
            data["final_time"] = "Inf"
        return data

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> "SimulationParams":
        """Build from a VI file's `simulation` object; unknown keys raise KeyError (caller reports)."""
        known = {f.name for f in fields(cls)}
        unknown = set(data) - known
        if unknown:
            raise KeyError(f"unknown simulation parameter(s) {', '.join(sorted(unknown))}; "
                           f"known ones are: {', '.join(sorted(known))}")
        values = dict(data)
        if values.get("final_time") in ("Inf", "inf", "Infinity"):
            values["final_time"] = math.inf
        if "solver" in values:
            values["solver"] = canonical_solver(values["solver"]) or values["solver"]
        return cls(**values)
