"""Ctrl+S saves from either window of a VI, as in LabVIEW."""
import shutil

from PySide6.QtCore import Qt

from labpanel.engines.diagram import load
from labpanel.engines.examples import FOLDER


def test_ctrl_s_in_the_block_diagram_window_saves(qtbot, open_vi, tmp_path):
    for name in ("dc_motor.lpvi", "electrical_subsystem.lpvi", "mechanical_subsystem.lpvi"):
        shutil.copyfile(FOLDER / name, tmp_path / name)
    controller = open_vi(tmp_path / "dc_motor.lpvi")
    window = controller.diagram_window
    window.show()
    qtbot.waitExposed(window)
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow, timeout=2000)
    controller.diagram_window.editor.apply("move", lambda vi: setattr(vi.diagram.blocks[0], "position", (44.0, 66.0)))
    assert controller.modified
    qtbot.keyClick(window.view.viewport(), Qt.Key.Key_S, Qt.KeyboardModifier.ControlModifier)
    qtbot.waitUntil(lambda: not controller.modified, timeout=2000)
    assert load(tmp_path / "dc_motor.lpvi").diagram.blocks[0].position == (44.0, 66.0)


def test_a_long_run_shows_its_progress(qtbot, open_vi):
    from labpanel.engines.examples import example_path

    controller = open_vi(example_path("dc_motor"))
    controller.vi.simulation = controller.vi.simulation.with_changes(final_time=2.0, synchronize_to_timing_source=True,
                                                                    speed_factor=2.0)
    bar = controller.panel_window.progress
    assert controller.run()
    qtbot.waitUntil(lambda: bar.isVisible() and 100 < bar.value() < 1000, timeout=10_000)
    assert "of 2 s" in bar.format()
    with qtbot.waitSignal(controller.runFinished, timeout=5_000):
        controller.abort()
    assert not bar.isVisible()
