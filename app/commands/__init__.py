"""Sub-commands of the `labpanel` command line, one module each.

Each module defines `add_parser(subparsers)` that adds its sub-command and sets `func` on the
parser with `set_defaults(func=...)`; `func(args)` returns the exit code. Expected user errors are
raised as `app.errors.UserError` and printed as one line by `app.cli.main`.
"""
