"""Fuzzy designer responsiveness, on the built-in 7x7 speed controller (49 rules, 101 samples).

* surface recompute: the Surface viewer's 51x51 grid of the 7x7 system, evaluated as one
  compiled batch and put on its heat map (``SurfaceViewer.recompute``; target under 20 ms);
* drag-to-redraw: one mouse move of an MF vertex in the MF editor, from the move event to the
  repainted plot, with everything a move sets off (the edit validated into a new FIS, the dragged
  curve and handles redrawn, the surface recomputed); target under 33 ms (30 frames a second).

Run: ``.venv/bin/python -m benchmarks fuzzy_designer`` (offscreen: ``QT_QPA_PLATFORM=offscreen``).
"""
from __future__ import annotations

import os
import time

import numpy as np

SURFACE_TARGET_S = 0.020
DRAG_TARGET_S = 0.033


def _app():
    os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    from PySide6.QtWidgets import QApplication

    return QApplication.instance() or QApplication([])


def bench_surface(repeat: int = 40) -> dict[str, float]:
    from labpanel.engines.fuzzy import speed_controller
    from labpanel.widgets.fuzzy.document import FISDocument
    from labpanel.widgets.fuzzy.surface_viewer import SurfaceViewer, compute_surface

    app = _app()
    fis = speed_controller()
    viewer = SurfaceViewer(FISDocument(fis))
    viewer.resize(800, 600)
    viewer.show()
    app.processEvents()
    assert viewer.grid_box.value() == 51
    compute, full = [], []
    for _ in range(repeat):
        t0 = time.perf_counter()
        compute_surface(fis, 0, 1, 0, 51, [0.0, 0.0])
        compute.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        viewer.recompute(sync=True)
        viewer.view.viewport().repaint()
        full.append(time.perf_counter() - t0)
    viewer.close()
    return {"compute_ms": 1e3 * float(np.median(compute)), "recompute_ms": 1e3 * float(np.median(full)),
            "recompute_p95_ms": 1e3 * float(np.percentile(full, 95))}


def bench_drag(moves: int = 60) -> dict[str, float]:
    from PySide6.QtCore import QEvent, QPointF, Qt
    from PySide6.QtGui import QMouseEvent
    from PySide6.QtWidgets import QApplication

    from labpanel.engines.fuzzy import speed_controller
    from labpanel.widgets.fuzzy import FuzzyDesigner

    app = _app()
    designer = FuzzyDesigner(speed_controller())
    designer.resize(1100, 760)
    designer.show()
    designer.tabs.setCurrentWidget(designer.mf_editor)
    ed = designer.mf_editor
    ed.mf_list.setCurrentRow(3)                         # ZE of e: trimf [-1/3 0 1/3]
    app.processEvents()
    vb = ed.plot.getPlotItem().vb
    viewport = ed.plot.viewport()

    def send(kind, x, y, button, buttons):
        pos = ed.plot.mapFromScene(vb.mapViewToScene(QPointF(x, y)))
        event = QMouseEvent(kind, QPointF(pos), QPointF(viewport.mapToGlobal(pos)), button, buttons,
                            Qt.KeyboardModifier.NoModifier)
        QApplication.sendEvent(viewport, event)

    left, none = Qt.MouseButton.LeftButton, Qt.MouseButton.NoButton
    send(QEvent.Type.MouseMove, 0.0, 1.0, none, none)
    time.sleep(0.011)
    send(QEvent.Type.MouseButtonPress, 0.0, 1.0, left, left)
    times, seen = [], set()
    for k, x in enumerate(0.25 * np.sin(np.linspace(0, 4 * np.pi, moves))):
        time.sleep(0.011)    # pyqtgraph drops moves closer than 10 ms apart (mouseRateLimit); a mouse is slower
        t0 = time.perf_counter()
        send(QEvent.Type.MouseMove, float(x), 1.0, none, left)
        app.processEvents()                             # the surface's coalesced recompute runs here
        viewport.repaint()
        times.append(time.perf_counter() - t0)
        seen.add(designer.fis.inputs[0].mfs[3].params[1])
    if len(seen) < moves - 5:
        raise RuntimeError(f"the drag moved the vertex to only {len(seen)} positions; the benchmark measured nothing")
    send(QEvent.Type.MouseButtonRelease, float(x), 1.0, left, none)
    moved = designer.fis.inputs[0].mfs[3].params[1]
    designer.doc._set_dirty(False)
    designer.close()
    times = times[3:]                                   # the drag's first moves pass the drag threshold
    return {"drag_ms": 1e3 * float(np.median(times)), "drag_p95_ms": 1e3 * float(np.percentile(times, 95)),
            "moved_to": moved}


def main() -> None:
    s = bench_surface()
    ok = "ok" if s["recompute_ms"] < SURFACE_TARGET_S * 1e3 else "SLOW"
    print(f"surface 51x51, 7x7 system: compute {s['compute_ms']:.2f} ms, recompute + heat map "
          f"{s['recompute_ms']:.2f} ms median ({s['recompute_p95_ms']:.2f} ms p95); target "
          f"< {SURFACE_TARGET_S * 1e3:.0f} ms: {ok}")
    d = bench_drag()
    ok = "ok" if d["drag_ms"] < DRAG_TARGET_S * 1e3 else "SLOW"
    print(f"MF drag-to-redraw (vertex of ZE, surface live): {d['drag_ms']:.2f} ms median "
          f"({d['drag_p95_ms']:.2f} ms p95); target < {DRAG_TARGET_S * 1e3:.0f} ms: {ok}")
    from PySide6.QtGui import QGuiApplication

    QGuiApplication.clipboard().clear()


if __name__ == "__main__":
    main()
