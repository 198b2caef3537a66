"""Tools menu of a VI window: DAQ Assistant, Configuration Explorer, Fuzzy Logic Designer."""
import numpy as np
import pytest
from PySide6.QtCore import Qt, QTimer

from labpanel.engines.examples import example_path


@pytest.fixture
def mydaq():
    from labpanel.hardware.sim.mydaq import forget_simulated_devices, simulated_device

    forget_simulated_devices()
    yield simulated_device("myDAQ1")
    forget_simulated_devices()


def _menu_action(window, menu_title, action_text):
    menu = next(a.menu() for a in window.menuBar().actions() if a.text().replace("&", "") == menu_title)
    return next(a for a in menu.actions() if a.text() == action_text)


def _when(condition, then, tries=200):
    if condition():
        then()
    elif tries:
        QTimer.singleShot(25, lambda: _when(condition, then, tries - 1))


def test_daq_assistant_from_the_diagram_adds_an_undoable_block(qtbot, open_vi, mydaq):
    controller = open_vi(example_path("dc_motor"))
    before = len(controller.vi.diagram.blocks)

    def press_ok():
        dialog = controller.daq_assistant
        voltage = dialog.signal_tree.findItems("Voltage", Qt.MatchFlag.MatchRecursive)[0]
        dialog.signal_tree.setCurrentItem(voltage)
        dialog.channel_list.setCurrentRow(0)
        qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok), Qt.MouseButton.LeftButton)

    QTimer.singleShot(0, lambda: _when(lambda: getattr(controller, "daq_assistant", None) is not None
                                       and controller.daq_assistant.ready, press_ok))
    _menu_action(controller.diagram_window, "Tools", "DAQ Assistant...").trigger()
    types = [b.type for b in controller.vi.diagram.blocks]
    assert len(types) == before + 2 and "DAQ Assistant" in types
    indicator = controller.vi.diagram.blocks[-1]
    assert controller.panel_window.findChild(object, indicator.name) is not None  # one object, two views
    controller.diagram_window.editor.document.undo()
    assert len(controller.vi.diagram.blocks) == before


def test_explorer_point_added_to_the_vi(qtbot, open_vi):
    import socket

    from labpanel.hardware.fieldpoint.server import FieldPointServer

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    server = FieldPointServer(port=port).start()
    try:
        controller = open_vi(example_path("dc_motor"))
        explorer = _menu_action(controller.panel_window, "Tools", "Configuration Explorer...")
        explorer.trigger()
        window = controller.explorer
        qtbot.addWidget(window)
        with qtbot.waitSignal(window.systemReady, timeout=10_000):
            window.create_fieldpoint("127.0.0.1", port)
        channel = next(item for item in _walk(window.tree) if item.text(0) == "Channel 0")
        window.add_to_vi(channel)
        fp = [b for b in controller.vi.diagram.blocks if b.type.startswith("FieldPoint")]
        assert len(fp) == 1 and fp[0].params["port"] == port
        window.close()
    finally:
        server.stop()


def _walk(tree):
    stack = [tree.topLevelItem(k) for k in range(tree.topLevelItemCount())]
    while stack:
        item = stack.pop()
        yield item
        stack.extend(item.child(k) for k in range(item.childCount()))


@pytest.mark.slow
def test_fuzzy_designer_opens_on_the_blocks_system_and_exports_back(qtbot, open_vi):
    from labpanel.engines.fuzzy.builtin import BUILDERS

    controller = open_vi(example_path("dc_motor_fuzzy"))
    _menu_action(controller.diagram_window, "Tools", "Fuzzy Logic Designer...").trigger()
    designer = controller.fuzzy_designer
    qtbot.addWidget(designer)
    fis = designer.doc.fis
    assert [v.name for v in fis.inputs] == ["e", "de"] and len(fis.rules) == 49
    block_id = next(b.id for b in controller.vi.diagram.blocks if b.type == "Fuzzy Logic Controller")
    result = designer.export_to_block(controller.vi, block_id)
    assert result is not None and controller.modified


def test_dragging_a_fieldpoint_channel_onto_the_diagram_places_a_block(qtbot, open_vi):
    import socket

    from PySide6.QtCore import QPointF
    from PySide6.QtGui import QDragEnterEvent, QDropEvent
    from PySide6.QtWidgets import QApplication

    from labpanel.hardware.fieldpoint.server import FieldPointServer

    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        port = probe.getsockname()[1]
    server = FieldPointServer(port=port).start()
    try:
        controller = open_vi(example_path("dc_motor"))
        _menu_action(controller.diagram_window, "Tools", "Configuration Explorer...").trigger()
        window = controller.explorer
        qtbot.addWidget(window)
        with qtbot.waitSignal(window.systemReady, timeout=10_000):
            window.create_fieldpoint("127.0.0.1", port)
        channel = next(item for item in _walk(window.tree) if item.text(0) == "Channel 0")
        mime = window.tree.mimeData([channel])
        viewport = controller.diagram_window.view.viewport()
        at = QPointF(200, 150)
        enter = QDragEnterEvent(at.toPoint(), Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                                Qt.KeyboardModifier.NoModifier)
        QApplication.sendEvent(viewport, enter)
        assert enter.isAccepted()
        drop = QDropEvent(at, Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier)
        QApplication.sendEvent(viewport, drop)
        fp = [b for b in controller.vi.diagram.blocks if b.type.startswith("FieldPoint")]
        assert len(fp) == 1 and fp[0].params["point"].endswith("ch0")
        where = controller.diagram_window.view.mapToScene(at.toPoint())
        assert fp[0].position == (where.x(), where.y())
        window.close()
    finally:
        server.stop()
