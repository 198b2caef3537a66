"""`labpanel compare A.lpvi B.lpvi ... --out FILE.csv [--plot FILE.png]`: runs side by side.

Runs each VI (a file or a built-in example's name), takes from each the trace that follows its
Setpoint (the speed, in the speed-control examples), prints their step-response metrics in one
table and writes the traces on one time grid to a CSV (and, with --plot, overlaid on one chart).
"""
from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

import numpy as np

from labpanel.app.commands.run import _number, parse_values, resolve_vi_path
from labpanel.app.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("compare", help="run several VIs and compare their setpoint responses",
                       description="Run each VI headless, overlay the trace that follows each one's Setpoint "
                                   "(such as omega), print their step-response metrics side by side and write "
                                   "the traces on a common time grid to a CSV.")
    p.add_argument("vis", metavar="VI", nargs="+", help="VI files or names of built-in examples (such as dc_motor_pid)")
    p.add_argument("--out", required=True, metavar="FILE.csv", help="where to write t and one column per run")
    p.add_argument("--plot", metavar="FILE.png", help="also draw the traces overlaid on one chart")
    p.add_argument("--trace", metavar="NAME", help="the trace to compare (default: each VI's trace beside its Setpoint)")
    p.add_argument("--set", dest="values", metavar="NAME=VALUE", action="append", default=[],
                   help="set a control or constant in every VI that has it (such as Setpoint=80); repeatable")
    p.add_argument("--final-time", type=_number, metavar="T", help="final time in seconds for every run")
    p.set_defaults(func=compare_command)


class Run:
    """One VI's run: its name in the table and CSV, the compared trace and its metrics."""

    def __init__(self, name: str, result: Any, trace: str):
        self.name, self.result, self.trace = name, result, trace

    @property
    def column(self) -> str:
        return f"{self.name}: {self.trace}"


def compare_command(args: argparse.Namespace) -> int:
    from labpanel.engines.analysis import format_table
    from labpanel.engines.analysis.vi_metrics import result_metrics
    from labpanel.engines.datafiles import DataFileError, write_csv

    out = Path(args.out)
    if out.suffix.lower() != ".csv":
        raise UserError(f"--out {out}: the traces are written as CSV; give a file name ending in .csv")
    if not out.parent.exists():
        raise UserError(f"--out {out}: the folder {out.parent} does not exist; create it or choose another")
    if args.plot and not args.plot.lower().endswith(".png"):
        raise UserError(f"--plot {args.plot}: give a file name ending in .png")
    if args.final_time is not None and not np.isfinite(args.final_time):
        raise UserError("--final-time must be finite to compare runs; give a time in seconds such as 0.1")
    values = parse_values(args.values)
    named = _named(args.vis)
    sims = [(text, _prepare(text, args.final_time)) for _, text in named]
    _apply(sims, values)
    runs = [_run(text, sim, args.trace, name) for (name, _), (text, sim) in zip(named, sims)]
    try:
        metrics = {run.name: result_metrics(run.result)[run.trace] for run in runs}
        print(format_table(metrics))
    except ValueError as exc:
        raise UserError(f"cannot tabulate the runs side by side: {exc}") from None
    t, columns = common_grid(runs)
    units = {run.column: run.result.units.get(run.trace, "") for run in runs}
    try:
        write_csv(out, t, columns, {k: v for k, v in units.items() if v})
    except DataFileError as exc:
        raise UserError(str(exc)) from None
    print(f"wrote {t.size} samples of {', '.join(columns)} to {out}")
    if args.plot:
        _plot(runs, t, columns, args.plot)
        print(f"drew the {len(runs)} traces to {args.plot}")
    return 0


def _named(texts: list[str]) -> list[tuple[str, str]]:
    """(run name, VI text) pairs: the file's stem, numbered when two runs would share one."""
    names: list[str] = []
    for text in texts:
        stem = Path(text).stem
        name, n = stem, 2
        while name in names:
            name, n = f"{stem} ({n})", n + 1
        names.append(name)
    return list(zip(names, texts))


def _prepare(text: str, final_time: float | None):
    from labpanel.engines.diagram import VIFormatError
    from labpanel.engines.sim.run import Simulation, SimulationError

    overrides = {} if final_time is None else {"final_time": final_time}
    try:
        return Simulation(resolve_vi_path(text), **overrides)
    except (SimulationError, VIFormatError) as exc:
        raise UserError(f"{text}: {exc}") from None


def _apply(sims: list[tuple[str, Any]], values: dict[str, float]) -> None:
    """Set each NAME=VALUE in every VI that has it; a name no VI has is an error."""
    from labpanel.engines.sim.run import SimulationError

    for key, value in values.items():
        used = False
        for text, sim in sims:
            if key in sim.settable() or "." in key and key.rsplit(".", 1)[0] in sim.analysis.nodes:
                try:
                    sim.set(key, value)
                except SimulationError as exc:
                    raise UserError(f"{text}: --set {key}={value:g}: {exc}") from None
                used = True
        if not used:
            raise UserError(f"--set {key}: none of the VIs has a value called {key!r}; settable values are: "
                            f"{', '.join(sorted(set().union(*(sim.settable() for _, sim in sims))))}")


def _run(text: str, sim: Any, trace: str | None, name: str) -> Run:
    from labpanel.engines.analysis.vi_metrics import SETPOINT_TRACE, tracking_traces
    from labpanel.engines.sim.run import SimulationError

    try:
        result = sim.run()
    except SimulationError as exc:
        raise UserError(f"{text}: {exc}") from None
    candidates = tracking_traces(result)
    if not candidates:
        raise UserError(f"{text}: no chart has a trace named {SETPOINT_TRACE!r}, so there is nothing to compare; "
                        "wire the setpoint to a chart input named Setpoint beside the signal that follows it")
    if trace is None:
        return Run(name, result, candidates[0])
    if trace not in candidates:
        raise UserError(f"{text}: --trace {trace!r} is not charted beside a Setpoint; its traces that are: "
                        f"{', '.join(candidates)}")
    return Run(name, result, trace)


def common_grid(runs: list[Run]) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """One time grid for every run: their own when they share it, else the finest step over the
    time all runs cover, each trace linearly interpolated onto it."""
    times = [run.result.t for run in runs]
    first = times[0]
    if all(t.shape == first.shape and np.allclose(t, first, rtol=0, atol=1e-12) for t in times):
        return first, {run.column: run.result.signals[run.trace] for run in runs}
    start, end = max(t[0] for t in times), min(t[-1] for t in times)
    if not end > start:
        raise UserError("the runs do not overlap in time, so they cannot share a time grid; give them a common "
                        "--final-time")
    step = min(float(np.median(np.diff(t))) for t in times if t.size > 1)
    n = int(np.floor((end - start) / step + 1e-9)) + 1
    grid = start + step * np.arange(n)
    return grid, {run.column: np.interp(grid, run.result.t, run.result.signals[run.trace]) for run in runs}


def _plot(runs: list[Run], t: np.ndarray, columns: dict[str, np.ndarray], path: str) -> None:
    try:
        from labpanel.widgets.charts import render_charts_png
    except ImportError as exc:
        raise UserError(f"--plot needs the chart widgets, which cannot be loaded here ({exc}); leave out --plot") from None
    from labpanel.engines.analysis.vi_metrics import SETPOINT_TRACE

    chart = next(c for c in runs[0].result.charts if runs[0].trace in c.get("traces", []))
    signals = dict(columns)
    traces = list(columns)
    setpoints = {float(run.result.signals[SETPOINT_TRACE][-1]) for run in runs}
    if len(setpoints) == 1:  # one setpoint for all: draw it once
        signals[SETPOINT_TRACE] = np.full(t.shape, setpoints.pop())
        traces.insert(0, SETPOINT_TRACE)  # first, so the runs are drawn over it
    config = {**chart, "label": f"{runs[0].trace} compared", "traces": traces, "history_length": max(t.size, 1)}
    try:
        render_charts_png([config], t, signals, path)
    except Exception as exc:  # ChartConfigError, DataFileError: both say what to fix
        raise UserError(f"--plot {path}: {exc}") from None
