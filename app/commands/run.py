"""`labpanel run FILE.lpvi ... --out OUT.csv [--plot OUT.png]`: run a VI headless."""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from labpanel.app.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("run", help="run a VI headless and write its charted signals",
                       description="Run a VI's Simulation Loop headless. The CSV has a t column and one "
                                   "column per chart trace or indicator, named as on the front panel.")
    p.add_argument("vi", metavar="FILE.lpvi", help="the VI to run (or the name of a built-in example)")
    p.add_argument("--set", dest="values", metavar="NAME=VALUE", action="append", default=[],
                   help="set a control or constant (by label or id, or BLOCK_ID.PARAMETER); repeatable")
    p.add_argument("--final-time", type=_number, metavar="T", help="final time in seconds (Inf runs until Ctrl+C)")
    p.add_argument("--step", type=_number, metavar="H", help="step size in seconds")
    p.add_argument("--solver", metavar="NAME", help="ODE solver, such as 'Runge-Kutta 4', rk4, euler, rk45, bdf")
    p.add_argument("--decimation", type=int, metavar="N", help="record every N-th step")
    p.add_argument("--out", required=True, metavar="OUT.csv", help="where to write the signals")
    p.add_argument("--plot", metavar="OUT.png", help="also draw the charts, with their axis ranges, to a PNG")
    p.add_argument("--metrics", action="store_true", help="print step-response metrics of each setpoint-tracking chart")
    p.add_argument("--kernel", choices=("auto", "compiled", "interpreted"), default=None,
                   help="how the model runs: compiled by numba for this model (fastest per step, a compile "
                        "the first time), interpreted (starts at once, slower per step), or auto: compiled "
                        "unless the diagram is large (the default, or $LABPANEL_KERNEL)")
    p.add_argument("--supply", type=_number, metavar="VOLTS",
                   help="set the simulated myDAQ's 0-30 V bench supply (wired to AI0) before the run")
    p.set_defaults(func=run_command)


def _number(text: str) -> float:
    try:
        return float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None


def parse_values(pairs: list[str]) -> dict[str, float]:
    """`--set NAME=VALUE` pairs as a name -> number mapping; a UserError for a pair that is not one."""
    values = {}
    for pair in pairs:
        name, eq, text = pair.partition("=")
        if not eq or not name.strip():
            raise UserError(f"--set {pair!r}: write NAME=VALUE, such as --set Vapp=12")
        try:
            value = float(text)
        except ValueError:
            raise UserError(f"--set {pair!r}: {text!r} is not a number") from None
        if math.isnan(value):
            raise UserError(f"--set {pair!r}: NaN is not a value a block can take; give a number")
        values[name.strip()] = value
    return values


def resolve_vi_path(text: str) -> Path:
    """A path to a VI file, or the file of a built-in example of that name."""
    path = Path(text)
    if path.exists() or path.suffix == ".lpvi" or "/" in text:
        return path
    from labpanel.engines.examples import example_path

    try:
        return example_path(text)
    except KeyError as exc:
        raise UserError(f"{text!r} is neither a file nor a built-in example: {exc.args[0]}") from None


def run_command(args: argparse.Namespace) -> int:
    from labpanel.engines.datafiles import DataFileError, write_csv
    from labpanel.engines.diagram import VIFormatError
    from labpanel.engines.sim.run import Diverged, Simulation, SimulationError

    overrides = {}
    if args.final_time is not None:
        overrides["final_time"] = args.final_time
    if args.step is not None:
        overrides["step_size"] = args.step
    if args.solver is not None:
        overrides["solver"] = args.solver
    if args.decimation is not None:
        overrides["decimation"] = args.decimation
    out = Path(args.out)
    if out.suffix.lower() != ".csv":
        raise UserError(f"--out {out}: the signals are written as CSV; give a file name ending in .csv")
    if not out.parent.exists():
        raise UserError(f"--out {out}: the folder {out.parent} does not exist; create it or choose another")
    if args.plot and not args.plot.lower().endswith(".png"):
        raise UserError(f"--plot {args.plot}: give a file name ending in .png")
    if args.plot and not Path(args.plot).parent.exists():
        raise UserError(f"--plot {args.plot}: the folder {Path(args.plot).parent} does not exist; create it or choose another")
    values = parse_values(args.values)
    if args.supply is not None:
        _set_bench_supply(args.supply)
    try:
        sim = Simulation(resolve_vi_path(args.vi), values=values, kernel=args.kernel,
                         on_warning=lambda m: print(f"labpanel: warning: {m}", file=sys.stderr), **overrides)
        for warning in sim.warnings:
            print(f"labpanel: warning: {warning}", file=sys.stderr)
        # DAQ and FieldPoint blocks trade values with their devices inside the run's chunks.
        result = sim.collect(sim.chunks())  # an Inf final time runs until Ctrl+C
    except Diverged as exc:
        if exc.result is not None and exc.result.t.size:
            write_csv(out, exc.result.t, exc.result.signals, exc.result.units)
            raise UserError(f"{exc} (the {exc.result.t.size} samples before it are in {out})") from None
        raise UserError(str(exc)) from None
    except (SimulationError, VIFormatError, DataFileError) as exc:
        raise UserError(str(exc)) from None
    try:
        write_csv(out, result.t, result.signals, result.units)
    except DataFileError as exc:
        raise UserError(str(exc)) from None
    print(f"wrote {result.t.size} samples of {', '.join(result.signals) or 'no signals'} to {out}")
    if args.plot:
        from labpanel.widgets.charts import render_charts_png

        try:
            render_charts_png(result.charts, result.t, result.signals, args.plot)
        except DataFileError as exc:
            raise UserError(f"the signals are in {out}, but the plot could not be drawn: {exc}") from None
        print(f"drew {len(result.charts)} chart(s) to {args.plot}")
    if args.metrics:
        from labpanel.engines.analysis.vi_metrics import result_metrics_table

        print(result_metrics_table(result))
    return 0


def _set_bench_supply(volts: float) -> None:
    from labpanel.hardware.sim.mydaq import simulated_device

    if not 0.0 <= volts <= 30.0:
        raise UserError(f"--supply {volts:g}: the bench supply gives 0 to 30 V; choose a voltage in that range")
    simulated_device("myDAQ1").bench.power_supply.voltage = volts


def run_default_example() -> int:
    """What `make run` does until the app window exists: run the DC motor and say where the files went."""
    out = Path("out")
    out.mkdir(exist_ok=True)
    ns = argparse.Namespace(vi="dc_motor", values=[], final_time=None, step=None, solver=None, decimation=None,
                            out=str(out / "dc_motor.csv"), plot=str(out / "dc_motor.png"), metrics=False,
                            supply=None)
    return run_command(ns)
