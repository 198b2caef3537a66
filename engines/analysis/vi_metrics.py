"""Step-response metrics of a VI's run, read off its charts.

Every chart with a trace named ``Setpoint`` is a tracking chart: each of its other traces is
measured against the setpoint (the Setpoint trace's final value; the step starts where the trace
last changed, or at the start of the run). The load-disturbance time is the step time of the
Step block wired to a ``T_load`` input (the manual's load-torque step), unless given.

    result = simulate("dc_motor_pid")
    print(result_metrics_table(result))       # what `labpanel run ... --metrics` prints
"""
from __future__ import annotations

from typing import Any

import numpy as np

from labpanel.engines.analysis.metrics import StepMetrics, format_table, step_metrics

SETPOINT_TRACE = "Setpoint"
LOAD_PORT = "T_load"
_FIND = object()  # disturbance_time default: look for the load Step in the VI


def load_step_time(vi: Any) -> float | None:
    """The step time of the Step block wired to a T_load input on the VI's diagram, else None."""
    if vi is None:
        return None
    diagram = vi.diagram
    for wire in diagram.wires:
        if wire.target.port.lower() != LOAD_PORT.lower():
            continue
        block = diagram.block(wire.source.block)
        if block is not None and block.type == "Step":
            return float(block.params.get("step_time", 1.0))  # 1.0: the Step block's default
    return None


def tracking_traces(result: Any) -> list[str]:
    """The recorded traces that share a chart with a Setpoint trace."""
    names = []
    for chart in result.charts:
        traces = [str(name) for name in chart.get("traces", [])]
        if SETPOINT_TRACE in traces:
            names += [n for n in traces if n != SETPOINT_TRACE and n in result.signals]
    return names


def result_metrics(result: Any, *, disturbance_time: Any = _FIND, settling_band: float = 0.02) -> dict[str, StepMetrics]:
    """{trace name: metrics against the Setpoint on its chart} for every tracking chart of the run.

    ``disturbance_time``: the load step's time in seconds, None for no disturbance, or (the
    default) the step time of the Step wired to T_load when it falls inside the run.
    Raises ValueError when the run is too short to measure (fewer than 2 samples).
    """
    t = np.asarray(result.t, dtype=float)
    if SETPOINT_TRACE not in result.signals:
        return {}
    if t.size < 2:
        raise ValueError(f"the run recorded {t.size} sample(s); metrics need at least 2, so run longer")
    setpoint_trace = np.asarray(result.signals[SETPOINT_TRACE], dtype=float)
    setpoint = float(setpoint_trace[-1])
    changed = np.flatnonzero(setpoint_trace != setpoint)
    # The step starts where the setpoint took its final value (the start of the run when constant).
    t_start = float(t[changed[-1] + 1]) if changed.size else float(t[0])
    disturbance = load_step_time(getattr(result, "vi", None)) if disturbance_time is _FIND else disturbance_time
    if disturbance is not None and not t_start < disturbance < t[-1]:
        if disturbance_time is not _FIND:
            raise ValueError(f"disturbance_time = {disturbance:g} s is outside the step response "
                             f"({t_start:g} s to {t[-1]:g} s); pass a time inside it, or None")
        disturbance = None  # the load step falls outside this run: measure without it
    return {name: step_metrics(t, result.signals[name], setpoint, t_start=t_start, settling_band=settling_band,
                               disturbance_time=disturbance, y_unit=result.units.get(name, ""))
            for name in tracking_traces(result)}


def result_metrics_table(result: Any, **options: Any) -> str:
    """The metrics of every tracking trace laid out side by side (one table per unit)."""
    try:
        metrics = result_metrics(result, **options)
    except ValueError as exc:
        return f"no step-response metrics: {exc}"
    if not metrics:
        return ("no step-response metrics: no chart has a trace named 'Setpoint'; wire the setpoint to a chart "
                "input named Setpoint, beside the signal that should follow it")
    by_unit: dict[str, dict[str, StepMetrics]] = {}
    for name, m in metrics.items():
        by_unit.setdefault(m.y_unit, {})[name] = m
    return "\n\n".join(format_table(group) for group in by_unit.values())
