"""Window layout remembered across close and reopen; Ctrl+H context help; Ctrl+T tiling."""
from PySide6.QtCore import QEvent, QRect, Qt
from PySide6.QtGui import QEnterEvent, QGuiApplication
from PySide6.QtCore import QPointF
from PySide6.QtWidgets import QApplication

from labpanel.engines.blocks import get_block_type
from labpanel.engines.examples import FOLDER

PID = FOLDER / "dc_motor_pid.lpvi"


def test_layout_is_remembered_across_close_and_reopen(qtbot, open_vi, private_settings):
    controller = open_vi(PID)
    controller.tuning.dock.hide()
    controller.panel_window.setGeometry(40, 50, 900, 700)
    qtbot.wait(20)
    assert controller.panel_window.geometry().width() == 900
    controller.close()
    assert any(private_settings.rglob("*")), "written to the temporary settings folder"
    again = open_vi(PID, show=False)  # not resized by the fixture
    again.show()
    qtbot.waitExposed(again.panel_window)
    geometry = again.panel_window.geometry()
    assert (geometry.width(), geometry.height()) == (900, 700)
    assert not again.tuning.dock.isVisible()


def test_a_screenshot_neither_reads_nor_changes_the_remembered_layout(qtbot, open_vi, private_settings,
                                                                      monkeypatch):
    from labpanel.app import settings as settings_module
    from labpanel.app.commands.screenshot import render_vi
    from labpanel.app.settings import settings
    from labpanel.engines.diagram import load

    controller = open_vi(PID)
    controller.tuning.dock.hide()
    controller.close()
    remembered = {key: settings().value(key) for key in settings().allKeys()}
    assert remembered

    def must_not_restore(_controller):
        raise AssertionError("a screenshot must show the window as it first opens")

    monkeypatch.setattr(settings_module, "restore_layout", must_not_restore)
    image = render_vi(load(PID), size=(1000, 760))
    assert image.width() == 1000
    assert {key: settings().value(key) for key in settings().allKeys()} == remembered


def test_ctrl_h_shows_the_hovered_control_and_selected_block(qtbot, open_vi):
    controller = open_vi(PID)
    window = controller.panel_window
    qtbot.keyClick(window, Qt.Key.Key_H, Qt.KeyboardModifier.ControlModifier)
    helper = controller._context_help
    assert helper.dock.isVisible()
    assert "DC motor speed control" in helper.browser.toPlainText()
    slide = controller.tuning.widget.sliders["pid.Ki"].slider()
    QApplication.sendEvent(slide, QEnterEvent(QPointF(5, 5), QPointF(5, 5), QPointF(slide.mapToGlobal(QPointF(5, 5)))))
    text = helper.browser.toPlainText()
    pid = get_block_type("PID")
    assert pid.description.split(".")[0] in text
    assert pid.param("Ki").description in text and "Ki = 19.0 1/s" in text
    controller.diagram_window.show_window()
    controller.diagram_window.select_block("load")
    text = helper.browser.toPlainText()
    assert "Load torque" in text and get_block_type("Step").description.split(".")[0] in text
    qtbot.keyClick(window, Qt.Key.Key_H, Qt.KeyboardModifier.ControlModifier)
    assert not helper.dock.isVisible()


def test_ctrl_t_tiles_panel_left_and_diagram_right(qtbot, open_vi):
    controller = open_vi(PID)
    qtbot.keyClick(controller.panel_window, Qt.Key.Key_T, Qt.KeyboardModifier.ControlModifier)
    screen = (controller.panel_window.screen() or QGuiApplication.primaryScreen()).availableGeometry()
    panel, diagram = controller.panel_window.geometry(), controller.diagram_window.geometry()
    assert controller.diagram_window.isVisible()
    half = screen.width() // 2
    assert panel.left() <= screen.left() + 20 and abs(diagram.left() - (screen.left() + half)) <= 20
    # each takes its half, or its minimum width when the half is narrower (a small screen)
    assert abs(panel.width() - max(half, controller.panel_window.minimumSizeHint().width())) <= 20
    assert diagram.right() <= screen.right() + 20 or diagram.width() <= controller.diagram_window.minimumSizeHint().width()
    assert panel.top() >= screen.top() and diagram.top() == panel.top()
