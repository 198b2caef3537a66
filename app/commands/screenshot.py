"""`labpanel screenshot (FILE.lpvi | --example NAME) [--run] [--view panel|diagram] --out FILE.png`,
and `labpanel screenshot --bench microgrid [--scene NAME] [--tab NAME] --out FILE.png`.

Renders a VI's front panel or block diagram, or a bench window in a state a student reaches by
the procedure (``--scene``), offscreen to a PNG: the README's pictures and a quick look at a
window on a machine without a screen.
"""
from __future__ import annotations

import argparse
import os
from pathlib import Path

from labpanel.app.errors import UserError

DEFAULT_SIZE = (1000, 760)


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser("screenshot", help="render a VI's front panel or block diagram to a PNG",
                       description="Render a VI window offscreen to a PNG, optionally after running it.")
    p.add_argument("vi", nargs="?", metavar="FILE.lpvi", help="the VI to draw")
    p.add_argument("--example", metavar="NAME", help="draw a built-in example instead of a file")
    p.add_argument("--bench", choices=("microgrid",), help="draw a bench window instead of a VI")
    p.add_argument("--scene", metavar="NAME", help="with --bench: the state to show, reached as a student "
                                                   "does (microgrid: start, wired, charging, charging-hours, "
                                                   "reversed-panel, wind, table)")
    p.add_argument("--tab", metavar="NAME", help="with --bench: the tab in front (such as 'PV curves')")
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

    if args.bench:
        return _bench_screenshot(args)
    if args.scene or args.tab:
        raise UserError("--scene and --tab go with --bench microgrid")
    if bool(args.vi) == bool(args.example):
        raise UserError("give either a FILE.lpvi or --example NAME (see `labpanel examples`)")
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
    if not _save_png(image, out):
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


def _bench_screenshot(args: argparse.Namespace) -> int:
    from labpanel.app.microgrid.scenes import SCENES

    if args.vi or args.example or args.run:
        raise UserError("--bench draws a bench window; leave out the VI, --example and --run")
    scene = args.scene or "start"
    if scene not in SCENES:
        raise UserError(f"--scene {scene!r}: the microgrid scenes are {', '.join(SCENES)}")
    out = _checked_out(args.out)
    size = parse_size(args.size) if args.size != f"{DEFAULT_SIZE[0]}x{DEFAULT_SIZE[1]}" else (1500, 960)
    image = render_microgrid(scene, args.tab, size)
    if not _save_png(image, out):
        raise UserError(f"could not write {out}; check that the folder is writable")
    print(f"wrote the microgrid bench ({scene}) ({image.width()}x{image.height()}) to {out}")
    return 0


def _save_png(image, out: Path) -> bool:
    """Write to a temporary file beside ``out`` and rename it, so a failed write leaves no half picture."""
    partial = out.with_name(out.name + ".partial")
    if not image.save(str(partial), "PNG"):
        partial.unlink(missing_ok=True)
        return False
    os.replace(partial, out)
    return True


def render_microgrid(scene: str = "start", tab: str | None = None, size: tuple[int, int] = (1500, 960)):
    """The microgrid window in ``scene`` (see app.microgrid.scenes) as a QImage, rendered offscreen."""
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PySide6.QtCore import QCoreApplication

    from labpanel.app.launcher import application
    from labpanel.app.microgrid.scenes import build_scene
    from labpanel.app.microgrid.window import MicrogridWindow

    application()
    window = MicrogridWindow(start_clock=False)
    try:
        window.resize(*size)
        window.show()
        QCoreApplication.processEvents()
        build_scene(window, scene)
        if tab is not None:
            names = [window.tabs.tabText(k) for k in range(window.tabs.count())]
            matches = [k for k, name in enumerate(names) if name.lower() == tab.lower()]
            if not matches:
                raise UserError(f"--tab {tab!r}: the tabs are {', '.join(repr(n) for n in names)}")
            window.tabs.setCurrentIndex(matches[0])
        window.draw_frame()
        for chart in window.charge_chart.charts.values():
            chart.refresh()
        for graph in (window.curves.iv, window.curves.pv, window.wind.cp_graph):
            graph.refresh()
        QCoreApplication.processEvents()
        return window.grab().toImage()
    finally:
        window.stop_clock()
        window.close()
        window.deleteLater()  # freed now, not at interpreter exit, where pyqtgraph's scenes may crash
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
