"""What a run gives and how it fails: chunks, the collected result and the run's errors.

Shared by the run (engines.sim.run), the variable-step solvers, the device seam and every
consumer (the CLI, the app's workers, tests), so none of them imports the run for its types.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from labpanel.engines.diagram import VI, DiagramError
from labpanel.engines.sim.params import SimulationParams



class SimulationError(Exception):
    """A run that cannot start or could not finish; the message says why and what to do."""


class InvalidModel(SimulationError):
    """The VI cannot run: its Error List (diagram errors and Simulation Loop settings) is in `errors`."""

    def __init__(self, errors: list[DiagramError]):
        self.errors = errors
        lines = "; ".join(str(e) for e in errors[:5])
        more = f" (and {len(errors) - 5} more)" if len(errors) > 5 else ""
        super().__init__(f"the VI has {len(errors)} error(s): {lines}{more}")


class Diverged(SimulationError):
    def __init__(self, message: str, t: float, states: dict[str, float]):
        super().__init__(message)
        self.t = t
        self.states = states
        self.result: Result | None = None


class DeviceUnavailable(SimulationError):
    """A device block whose device is not there (no provider installed, a channel the device lacks,
    a controller that refuses the connection): the run is refused before its first step."""


@dataclass
class Chunk:
    t: np.ndarray
    values: np.ndarray  # (len(t), number of recorded signals)
    names: list[str]

    @property
    def signals(self) -> dict[str, np.ndarray]:
        return {name: self.values[:, k] for k, name in enumerate(self.names)}


@dataclass
class Result:
    t: np.ndarray
    signals: dict[str, np.ndarray]
    params: SimulationParams
    units: dict[str, str] = field(default_factory=dict)
    charts: list[dict[str, Any]] = field(default_factory=list)  # chart configurations, for plots
    aborted: bool = False
    vi: VI | None = None  # the VI that ran (its values as run), for analyses such as the load-step time
    warnings: list[str] = field(default_factory=list)  # what to know before trusting it (an unstable step, a clipped output)
