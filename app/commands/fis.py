"""`labpanel fis eval FILE.fis X1 [X2 ...]`: evaluate a MATLAB fuzzy inference system."""
from __future__ import annotations

import argparse
import math

from labpanel.app.errors import UserError


MAX_SAMPLES = 100_000


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser("fis", help="work with MATLAB .fis fuzzy inference systems",
                                   description="Work with MATLAB .fis fuzzy inference systems.")
    actions = parser.add_subparsers(dest="fis_action", metavar="ACTION")
    ev = actions.add_parser(
        "eval", help="print the outputs of a FIS for one input vector",
        description="Evaluate FILE.fis (or a built-in system: speed_controller, fuzzy_pid) at the inputs X1 X2 ... (one number per input, in the file's "
                    "order) and print one 'name = value' line per output, as MATLAB's evalfis does. "
                    "Inputs outside their range are clipped and an output no rule fires for is its "
                    "range midpoint; a note line says so.")
    ev.add_argument("file", metavar="FILE.fis", help="a MATLAB .fis file, or a built-in system's name "
                    "(speed_controller, fuzzy_pid)")
    ev.add_argument("values", metavar="X", nargs="+", help="input values, one per input")
    ev.add_argument("--samples", type=int, default=101, metavar="N",
                    help="number of output samples for Mamdani systems (MATLAB's default: 101)")
    ev.set_defaults(func=run_eval)
    parser.set_defaults(func=lambda args: _usage(parser))


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2


def run_eval(args: argparse.Namespace) -> int:
    from labpanel.app.commands.fuzzy import fis_path
    from labpanel.engines.fuzzy import FISError, read_fis

    if args.samples < 2:
        raise UserError(f"--samples {args.samples} is too small; give at least 2 (MATLAB's default is 101)")
    if args.samples > MAX_SAMPLES:
        raise UserError(f"--samples {args.samples} is more than the {MAX_SAMPLES} output samples LabPanel evaluates; "
                        "give a smaller number (MATLAB's default is 101)")
    try:
        fis = read_fis(fis_path(args.file), num_samples=args.samples)
    except FISError as exc:
        raise UserError(f"{exc}") from None
    values = []
    for k, text in enumerate(args.values, start=1):
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value):
            raise UserError(f"input {k} '{text}' is not a finite number; give {fis.n_inputs} number(s) for "
                            f"{', '.join(v.name for v in fis.inputs)}")
        values.append(value)
    if len(values) != fis.n_inputs:
        names = ", ".join(v.name for v in fis.inputs)
        raise UserError(f"{args.file} has {fis.n_inputs} input(s) ({names}) but {len(values)} value(s) were "
                        f"given; give one number per input, in that order")
    result = fis.evaluate(values)
    for var, value in zip(fis.outputs, result):
        print(f"{var.name} = {float(value):.10g}")
    for var, value, clipped in zip(fis.inputs, values, result.clipped):
        if clipped:
            lo, hi = var.range
            print(f"note: input {var.name} = {value:.10g} is outside its range [{lo:g} {hi:g}]; it was clipped "
                  f"to {min(max(value, lo), hi):g}, as MATLAB does")
    for var, none in zip(fis.outputs, result.no_rule_fired):
        if none:
            lo, hi = var.range
            print(f"note: no rule fired for output {var.name}; it is the midpoint of its range "
                  f"[{lo:g} {hi:g}], as MATLAB does")
    return 0
