"""The configuration explorer against a real FieldPointServer on loopback, clicked as a student would."""
from __future__ import annotations

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QApplication

from labpanel.engines.diagram import VI, validate
from labpanel.engines.sim.params import SimulationParams
from labpanel.engines.sim.run import Simulation
from labpanel.widgets.explorer import POINT_MIME, ConfigurationExplorer, FieldPointAddressDialog, decode_point_mime


def click(qtbot, tree, item):
    tree.scrollToItem(item)
    qtbot.mouseClick(tree.viewport(), Qt.MouseButton.LeftButton, pos=tree.visualItemRect(item).center())
    assert tree.currentItem() is item


@pytest.fixture
def explorer(qtbot):
    vi = VI("student", simulation=SimulationParams(final_time=0.02, step_size=1e-3, solver="Runge-Kutta 1 (Euler)"))
    window = ConfigurationExplorer(vi)
    qtbot.addWidget(window)
    window.show()
    qtbot.waitUntil(lambda: window.devices_listed, timeout=5000)
    yield window
    window.close()


def test_my_system_lists_the_simulated_mydaq_and_the_driver_note(explorer):
    from labpanel.hardware.discovery import driver_note

    devices = explorer.find_item(["My System", "Devices and Interfaces"])
    assert any(devices.child(k).text(0).startswith("myDAQ1") for k in range(devices.childCount()))
    note = driver_note()
    texts = [explorer.my_system.child(k).text(0) for k in range(explorer.my_system.childCount())]
    assert (note in texts) if note else len(texts) == 1


def test_create_remote_system_test_channels_and_add_to_vi(qtbot, explorer, fieldpoint_server):
    backplane = fieldpoint_server.backplane
    backplane.set_input("cFP-AI-110@1/ch3", 4.25)
    tree = explorer.tree
    # right-click Remote Systems > Create New > FieldPoint Ethernet..., type the address
    menu = explorer.context_menu_for(explorer.remote)
    create = next(a for a in menu.actions() if a.text() == "Create New").menu()
    fp_action = next(a for a in create.actions() if a.text() == "FieldPoint Ethernet...")
    fp_action.trigger()
    dialog = explorer.address_dialog
    assert isinstance(dialog, FieldPointAddressDialog) and dialog.isVisible()
    dialog.host.clear()
    qtbot.keyClicks(dialog.host, "127.0.0.1")
    dialog.port.setValue(fieldpoint_server.port)
    qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok), Qt.MouseButton.LeftButton)
    # the controller's modules appear (listed on a worker thread)
    qtbot.waitUntil(lambda: explorer.find_item(["Remote Systems", "cFP", "cFP-AI-110"]) is not None, timeout=5000)
    system_item = explorer.find_item(["Remote Systems", "cFP"])
    modules = [system_item.child(k).text(0) for k in range(system_item.childCount())]
    assert modules == ["cFP-AI-110 @ slot 1", "cFP-AO-210 @ slot 2", "cFP-DI-300 @ slot 3", "cFP-DO-400 @ slot 4"]
    assert system_item.child(0).childCount() == 8
    # channels carry LabVIEW/MAX's display names; the I/O point names stay the client's
    ai = system_item.child(0)
    assert [ai.child(k).text(0) for k in range(3)] == ["Channel 0", "Channel 1", "Channel 2"]
    assert ai.child(3).data(0, Qt.ItemDataRole.UserRole)["point"] == "cFP-AI-110@1/ch3"
    assert "cFP-AI-110@1/ch3" in ai.child(3).toolTip(0)

    # the test panel reads an AI value live
    click(qtbot, tree, explorer.find_item(["Remote Systems", "cFP", "cFP-AI-110", "Channel 3"]))
    panel = explorer.test_panel
    qtbot.waitUntil(lambda: panel.last is not None and not panel.last.stale, timeout=3000)
    assert panel.value_display.value() == pytest.approx(4.25, abs=1e-6)
    backplane.set_input("cFP-AI-110@1/ch3", -1.5)  # live: the panel follows the field signal
    qtbot.waitUntil(lambda: abs(panel.value_display.value() + 1.5) < 1e-6, timeout=3000)
    assert panel.write_button is None  # inputs cannot be written

    # ... and writes an AO value, read back from the controller
    click(qtbot, tree, explorer.find_item(["Remote Systems", "cFP", "cFP-AO-210", "Channel 1"]))
    panel = explorer.test_panel
    qtbot.keyClicks(panel.write_edit, "6.5")
    qtbot.mouseClick(panel.write_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: backplane.output("cFP-AO-210@2/ch1") == pytest.approx(6.5, abs=1e-6), timeout=3000)
    qtbot.waitUntil(lambda: abs(panel.value_display.value() - 6.5) < 1e-6, timeout=3000)
    # a value the module cannot drive: refused in words, nothing written
    panel.write_edit.clear()
    qtbot.keyClicks(panel.write_edit, "12")
    qtbot.mouseClick(panel.write_button, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: "10.2" in panel.message.text(), timeout=3000)
    assert backplane.output("cFP-AO-210@2/ch1") == pytest.approx(6.5, abs=1e-6)

    # Add to VI: the AI point becomes a FieldPoint block with a panel indicator
    click(qtbot, tree, explorer.find_item(["Remote Systems", "cFP", "cFP-AI-110", "Channel 3"]))
    added = []
    explorer.pointAdded.connect(added.append)
    qtbot.mouseClick(explorer.test_panel.add_button, Qt.MouseButton.LeftButton)
    placed = added[0]
    vi = explorer.vi
    assert placed.block.type == "FieldPoint Input" and placed.block.params["point"] == "cFP-AI-110@1/ch3"
    assert placed.block.params["port"] == fieldpoint_server.port
    assert placed.terminal.type == "Indicator" and vi.panel.item(placed.terminal.id) is placed.panel_item
    assert validate(vi) == []
    chunks = list(Simulation(vi).chunks())  # and it runs, fed from the controller
    assert chunks[-1].signals[placed.terminal.name][-1] == pytest.approx(-1.5, abs=1e-6)

    # the same point dragged out carries its address
    item = explorer.find_item(["Remote Systems", "cFP", "cFP-AO-210", "Channel 0"])
    mime = tree.mimeData([item])
    assert mime.hasFormat(POINT_MIME)
    assert decode_point_mime(mime) == {"host": "127.0.0.1", "port": fieldpoint_server.port,
                                       "point": "cFP-AO-210@2/ch0", "input": False, "unit": "V"}


def test_stale_values_are_shown_as_stale_when_the_controller_stops(qtbot, explorer, fieldpoint_server):
    fieldpoint_server.backplane.set_input("cFP-AI-110@1/ch0", 2.0)
    explorer.create_fieldpoint("127.0.0.1", fieldpoint_server.port)
    qtbot.waitUntil(lambda: explorer.find_item(["Remote Systems", "cFP", "cFP-AI-110"]) is not None, timeout=5000)
    click(qtbot, explorer.tree, explorer.find_item(["Remote Systems", "cFP", "cFP-AI-110", "Channel 0"]))
    panel = explorer.test_panel
    qtbot.waitUntil(lambda: panel.last is not None and not panel.last.stale, timeout=3000)
    fieldpoint_server.stop()
    qtbot.waitUntil(lambda: panel.last.stale, timeout=5000)
    assert panel.state.text().startswith("STALE") and panel.value_display.value() == pytest.approx(2.0, abs=1e-6)


def test_an_unreachable_address_says_so_in_one_line(qtbot, explorer):
    import socket

    with socket.socket() as s:  # a free loopback port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    explorer.create_fieldpoint("127.0.0.1", port)
    qtbot.waitUntil(lambda: "not reachable" in explorer.remote.child(0).text(0), timeout=5000)
    assert "cannot reach" in explorer.status.text() and "Traceback" not in explorer.status.text()


def test_a_fieldpoint_point_goes_onto_a_new_vi_that_has_no_loop_yet():
    from labpanel.app.launcher import blank_vi
    from labpanel.widgets.daq.placement import add_fieldpoint_block

    vi = blank_vi()
    assert vi.diagram.loop_bounds is None
    placed = add_fieldpoint_block(vi, "127.0.0.1", 5020, "AI0", is_input=True, unit="V")
    assert placed.block in vi.diagram.blocks and placed.block.position[0] >= 0
