"""Simulation: Simulation Loop parameters, the compiler to one numba kernel, solvers, runs.

Names are loaded on first use, so the diagram model can import the parameters without the solver.
"""
from labpanel.engines.sim.params import SOLVERS, SimulationParams

_RUN_NAMES = {"Chunk", "Result", "Simulation", "SimulationError", "InvalidModel", "Diverged", "DeviceUnavailable",
              "simulate", "run_errors", "register_device_provider"}


def __getattr__(name):
    if name in _RUN_NAMES:
        from labpanel.engines.sim import devices, run

        return getattr(devices if name == "register_device_provider" else run, name)
    raise AttributeError(name)


__all__ = ["SOLVERS", "SimulationParams", *sorted(_RUN_NAMES)]
