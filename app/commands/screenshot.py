"""`labpanel screenshot (FILE.lpvi | --example NAME | --bench facts1|facts2) [--run] [--view panel|diagram]
--out FILE.png`.

Renders a VI's front panel or block diagram offscreen to a PNG, after a run if asked, or a FACTS
bench window after its procedure: the README's pictures and a quick look on a machine without a
screen.
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from labpanel.app.errors import UserError

DEFAULT_SIZE = (1000, 760)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("screenshot", help="render a VI's front panel or block diagram, or a FACTS bench, to a PNG",
                       description="Render a VI window offscreen to a PNG, optionally after running it, or a FACTS "
                                   "bench window after its procedure.")
    p.add_argument("vi", nargs="?", metavar="FILE.lpvi", help="the VI to draw")
    p.add_argument("--example", metavar="NAME", help="draw a built-in example instead of a file")
    p.add_argument("--bench", choices=tuple(BENCH_STATES), metavar="{" + ",".join(BENCH_STATES) + "}",
                   help="draw a FACTS bench window instead (facts1: rig 1 in UPFC operation, facts2: rig 2 "
                        "with the STATCOM compensating), after the procedure's steps")
    p.add_argument("--run", action="store_true", help="run the VI first, so the charts show its response")
    p.add_argument("--view", choices=("panel", "diagram"), default="panel", help="which window (default: panel)")
    p.add_argument("--size", default=f"{DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}", metavar="WxH",
                   help=f"window size in pixels (default {DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]})")
    p.add_argument("--out", required=True, metavar="FILE.png", help="where to write the picture")
    p.set_defaults(func=screenshot_command)


def parse_size(text: str) -> tuple[int, int]:
    w, sep, h = text.lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit() or not (200 <= int(w) <= 8000 and 150 <= int(h) <= 8000):
        raise UserError(f"--size {text!r}: give WIDTHxHEIGHT in pixels, such as 1000x760 (200x150 to 8000x8000)")
    return int(w), int(h)


def screenshot_command(args: argparse.Namespace) -> int:
    from labpanel.app.commands.open import load_vi

    if sum(map(bool, (args.vi, args.example, args.bench))) != 1:
        raise UserError("give one of FILE.lpvi, --example NAME (see `labpanel examples`) or --bench facts1|facts2")
    if args.bench:
        out = _checked_out(args.out)
        size = parse_size(args.size) if args.size != f"{DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}" else BENCH_SIZE
        image = render_bench(args.bench, size)
        if not image.save(str(out), "PNG"):
            raise UserError(f"could not write {out}; check that the folder is writable")
        print(f"wrote the {args.bench} bench ({image.width()}x{image.height()}) to {out}")
        return 0
    if args.example:
        from labpanel.engines.examples import example_path

        try:
            source = str(example_path(args.example))
        except KeyError as exc:
            raise UserError(str(exc.args[0])) from None
    else:
        source = args.vi
    out = _checked_out(args.out)
    size = parse_size(args.size)
    vi = load_vi(source)
    image = render_vi(vi, view=args.view, run=args.run, size=size)
    if not image.save(str(out), "PNG"):
        raise UserError(f"could not write {out}; check that the folder is writable")
    print(f"wrote the {args.view} of {vi.name} ({image.width()}x{image.height()}) to {out}")
    return 0


def _checked_out(text: str) -> Path:
    out = Path(text)
    if out.suffix.lower() != ".png":
        raise UserError(f"--out {out}: the picture is a PNG; give a file name ending in .png")
    if not out.parent.exists():
        raise UserError(f"--out {out}: the folder {out.parent} does not exist; create it or choose another")
    return out


BENCH_SIZE = (1400, 980)
BENCH_STATES = {"facts1": "upfc", "facts2": "statcom"}


def render_bench(name: str, size: tuple[int, int] = BENCH_SIZE):
    """A FACTS bench window after its procedure (rig 1: UPFC steps 1-8 at 100 % R-L; rig 2: steps
    9-17 at 100 %), as a QImage of `size`."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PySide6.QtCore import QCoreApplication

    from labpanel.app.facts_window import FactsBenchWindow
    from labpanel.app.launcher import application
    from labpanel.hardware.sim.facts_procedures import run_procedure

    application()
    rig = 1 if name == "facts1" else 2
    window = FactsBenchWindow(rig, realtime=False)
    try:
        run_procedure(window.bench, BENCH_STATES[name], load_pct=100.0)
        window.advance(3.0)
        window.resize(*size)
        window.show()
        QCoreApplication.processEvents()
        return window.grab().toImage()
    finally:
        window.close()
        window.deleteLater()  # freed now, not at interpreter exit (pyqtgraph's scene crashes there)
        QCoreApplication.sendPostedEvents(None, 0)


def render_vi(vi, view: str = "panel", run: bool = False, size: tuple[int, int] = DEFAULT_SIZE):
    """The window of `vi` as a QImage of `size`, rendered offscreen (after a run if asked)."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PySide6.QtCore import QCoreApplication

    from labpanel.app.launcher import application
    from labpanel.app.vi_window import VIController

    application()
    controller = VIController(vi, remember_layout=False)
    try:
        if run:
            if controller.broken:
                raise UserError(f"{vi.name} cannot run: " + "; ".join(str(e) for e in controller.errors[:3]))
            controller.run()
            outcome = controller.wait_for_run(timeout_s=120)
            if outcome is not None and outcome.status not in ("done", "diverged"):
                raise UserError(f"the run of {vi.name} did not finish: {outcome.message}")
        window = controller.panel_window if view == "panel" else controller.diagram_window
        window.resize(*size)
        window.show()
        for chart in controller.panel_window.panel.charts.values():
            chart.refresh()
        QCoreApplication.processEvents()
        return window.grab().toImage()
    finally:
        controller._closing = True
        controller.panel_window.close()
        controller.diagram_window.close()
