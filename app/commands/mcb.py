"""`labpanel mcb --rating A --curve {B,C,D} --current A [--dc] [--json]`: a breaker's trip time from cold."""
from __future__ import annotations

import argparse
import json
import math

from labpanel.app.errors import UserError


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "mcb", help="trip time of a miniature circuit breaker from cold",
        description="Print the time a miniature circuit breaker (thermal bimetal + magnetic release, the model "
                    "of the FACTS benches' MCBs) takes to trip at a constant current, starting cold.")
    p.add_argument("--rating", metavar="A", help="rated current In in amperes (the benches' MCBs: 3)")
    p.add_argument("--curve", metavar="{B,C,D}", default="C", help="tripping curve (default C)")
    p.add_argument("--current", metavar="A", help="the current that flows, amperes rms (DC: the DC current)")
    p.add_argument("--dc", action="store_true", help="a DC breaker (magnetic release sqrt 2 higher)")
    p.add_argument("--json", action="store_true", help='print {"trip_time_s": seconds or null}')
    p.set_defaults(func=mcb_command)


def _amps(flag: str, text: str | None, allow_zero: bool) -> float:
    allowed = "a current in amperes" + (" (0 or more)" if allow_zero else " above 0")
    if text is None:
        raise UserError(f"give {flag} A: {allowed}")
    try:
        value = float(text)
    except ValueError:
        raise UserError(f"{flag} '{text}' is not a number; give {allowed}") from None
    if not math.isfinite(value) or value < 0 or (value == 0 and not allow_zero):
        raise UserError(f"{flag} {text} is out of range; give {allowed}")
    return value


def mcb_command(args: argparse.Namespace) -> int:
    from labpanel.engines.plants.mcb import MCBRating, trip_time_from_cold

    rating_a = _amps("--rating", args.rating, allow_zero=False)
    current = _amps("--current", args.current, allow_zero=True)
    curve = args.curve.strip().upper()
    if curve not in ("B", "C", "D"):
        raise UserError(f"--curve {args.curve}: give B, C or D")
    rating = MCBRating(rating_a=rating_a, curve=curve, dc=args.dc)
    t = trip_time_from_cold(rating, current)
    if args.json:
        print(json.dumps({"trip_time_s": t}))
        return 0
    name = f"{curve}{rating_a:g} ({'DC' if args.dc else 'AC'})"
    multiple = current / rating_a
    if t is None:
        print(f"{name} at {current:g} A ({multiple:.2f} In): never trips (the bimetal settles at "
              f"{rating.theta_steady(current) * 100:.0f} % of its trip point)")
    else:
        how = "magnetic" if current > rating.magnetic_threshold_a and t <= rating.magnetic_delay_s + 1e-12 else "thermal"
        print(f"{name} at {current:g} A ({multiple:.2f} In): trips after {t:.3g} s ({how})")
    return 0
