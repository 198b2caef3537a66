"""`labpanel examples [--copy DIR]`: list the built-in VIs, or copy them out to work on."""
from __future__ import annotations

import argparse
from pathlib import Path

from labpanel.app.errors import UserError


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("examples", help="list the built-in VIs, or copy them to a folder",
                       description="List the built-in VIs of the lab manual's experiments.")
    p.add_argument("--copy", metavar="DIR", help="copy every example (with its subsystem files) into DIR")
    p.set_defaults(func=examples_command)


def examples_command(args: argparse.Namespace) -> int:
    from labpanel.engines.examples import copy_examples, examples

    if args.copy:
        folder = Path(args.copy)
        if folder.exists() and not folder.is_dir():
            raise UserError(f"--copy {folder}: that is a file, not a folder; give a folder")
        try:
            copied = copy_examples(folder)
        except OSError as exc:
            raise UserError(f"cannot copy the examples to {folder}: {exc.strerror}; choose a folder you can write") from None
        print(f"copied {len(copied)} files to {folder}")
        return 0
    items = examples()
    width = max(len(e.name) for e in items)
    for e in items:
        print(f"{e.name:<{width}}  {e.title}")
    print("\nRun one with: labpanel run NAME --out NAME.csv --plot NAME.png")
    return 0
