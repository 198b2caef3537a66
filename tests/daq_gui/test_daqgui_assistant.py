"""The DAQ Assistant as a student uses it: signal, channel, mode, test panel, OK -> block and indicator."""
from __future__ import annotations

import threading

import pytest
from PySide6.QtCore import Qt

from labpanel.engines.diagram import VI, validate
from labpanel.engines.sim.params import SimulationParams
from labpanel.engines.sim.run import Simulation
from labpanel.widgets.daq import DAQAssistant

LSB_10V = 20.0 / 65536


def click_tree_item(qtbot, tree, *path):
    item = None
    for text in path:
        parent = item
        count = tree.topLevelItemCount() if parent is None else parent.childCount()
        item = next(i for i in (tree.topLevelItem(k) if parent is None else parent.child(k) for k in range(count))
                    if i.text(0) == text)
    rect = tree.visualItemRect(item)
    qtbot.mouseClick(tree.viewport(), Qt.MouseButton.LeftButton, pos=rect.center())
    assert tree.currentItem() is item


def click_list_row(qtbot, lst, starts_with):
    row = next(r for r in range(lst.count()) if lst.item(r).text().startswith(starts_with))
    qtbot.mouseClick(lst.viewport(), Qt.MouseButton.LeftButton, pos=lst.visualItemRect(lst.item(row)).center())
    assert lst.currentRow() == row


@pytest.fixture
def assistant(qtbot, mydaq):
    vi = VI("student", simulation=SimulationParams(final_time=0.02, step_size=1e-3, solver="Runge-Kutta 1 (Euler)"))
    dialog = DAQAssistant(vi)
    qtbot.addWidget(dialog)
    dialog.show()
    qtbot.waitUntil(lambda: dialog.ready, timeout=5000)
    yield dialog
    if dialog.test_panel is not None:
        dialog.test_panel.close()


def test_ai0_on_demand_test_panel_shows_the_supply_then_ok_places_block_and_indicator(qtbot, assistant, mydaq):
    mydaq.bench.power_supply.voltage = 3.75
    dialog, vi = assistant, assistant.vi
    click_tree_item(qtbot, dialog.signal_tree, "Acquire Signals", "Analog Input", "Voltage")
    click_list_row(qtbot, dialog.channel_list, "ai0")
    assert dialog.channel() == "myDAQ1/ai0"
    dialog.mode.setCurrentText("1 Sample (On Demand)")
    assert not dialog.rate.isEnabled()  # an on-demand read has no rate
    qtbot.mouseClick(dialog.run_test, Qt.MouseButton.LeftButton)
    panel = dialog.test_panel
    assert panel is not None and panel.isVisible()
    qtbot.waitUntil(lambda: panel.last_value is not None, timeout=3000)
    assert panel.indicator.value() == pytest.approx(3.75, abs=LSB_10V / 2)
    assert panel._channel.reader_thread not in ("", threading.main_thread().name)  # read off the GUI thread
    mydaq.bench.power_supply.voltage = 6.0  # live: the panel follows the knob
    qtbot.waitUntil(lambda: abs(panel.indicator.value() - 6.0) < LSB_10V, timeout=3000)

    qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok), Qt.MouseButton.LeftButton)
    assert dialog.result() == dialog.DialogCode.Accepted
    assert not panel.poller.running  # OK stops the test panel and frees the device
    placed = dialog.placed
    assert placed.block.type == "DAQ Assistant" and placed.block.params["channel"] == "myDAQ1/ai0"
    assert placed.block.params["mode"] == "1 Sample (On Demand)"
    assert placed.terminal.type == "Indicator" and vi.panel.item(placed.terminal.id) is placed.panel_item
    assert [(str(w.source), str(w.target)) for w in vi.diagram.wires] == [(f"{placed.block.id}.data",
                                                                             f"{placed.terminal.id}.in")]
    assert validate(vi) == []
    # and the VI runs with the hardware: the indicator records the supply
    chunks = list(Simulation(vi).chunks())
    assert chunks[-1].signals[placed.terminal.name][-1] == pytest.approx(6.0, abs=LSB_10V / 2)


def test_rate_above_the_maximum_is_refused_with_the_maximum(qtbot, assistant):
    dialog, vi = assistant, assistant.vi
    click_tree_item(qtbot, dialog.signal_tree, "Acquire Signals", "Analog Input", "Voltage")
    click_list_row(qtbot, dialog.channel_list, "ai1")
    dialog.mode.setCurrentText("Continuous Samples")
    assert dialog.rate.isEnabled()
    dialog.rate.clear()
    qtbot.keyClicks(dialog.rate, "500000")
    qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok), Qt.MouseButton.LeftButton)
    assert dialog.isVisible() and dialog.placed is None
    assert "200000 S/s" in dialog.error.text() and "500000" in dialog.error.text()
    assert vi.diagram.blocks == [] and vi.panel.items == []
    # the maximum itself is accepted
    dialog.rate.clear()
    qtbot.keyClicks(dialog.rate, "200k")
    qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok), Qt.MouseButton.LeftButton)
    assert dialog.placed is not None and dialog.placed.block.params["rate"] == 200000.0


def test_text_that_is_not_a_rate_is_refused_in_words(qtbot, assistant):
    dialog = assistant
    dialog.mode.setCurrentText("N Samples")
    dialog.rate.clear()
    qtbot.keyClicks(dialog.rate, "fast")
    qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok), Qt.MouseButton.LeftButton)
    assert dialog.placed is None and "'fast' is not a number" in dialog.error.text()


def test_digital_line_input_lights_the_led(qtbot, assistant, mydaq):
    dialog = assistant
    mydaq.bench.set_digital_input(3, True)
    click_tree_item(qtbot, dialog.signal_tree, "Acquire Signals", "Digital Input", "Line Input")
    click_list_row(qtbot, dialog.channel_list, "port0/line3")
    assert not dialog.min_edit.isEnabled()
    qtbot.mouseClick(dialog.run_test, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: dialog.test_panel.last_value is not None, timeout=3000)
    assert dialog.test_panel.led.value() is True


def test_analog_output_places_a_control_and_the_test_panel_writes(qtbot, assistant, mydaq):
    dialog, vi = assistant, assistant.vi
    click_tree_item(qtbot, dialog.signal_tree, "Generate Signals", "Analog Output", "Voltage")
    click_list_row(qtbot, dialog.channel_list, "ao1")
    qtbot.mouseClick(dialog.run_test, Qt.MouseButton.LeftButton)
    panel = dialog.test_panel
    display = panel.control.findChild(type(dialog.rate), "Output value.display")
    display.selectAll()
    qtbot.keyClicks(display, "2.5")
    qtbot.keyClick(display, Qt.Key.Key_Return)
    qtbot.waitUntil(lambda: abs(mydaq.analog_outputs[1].voltage_at([mydaq.now()])[0] - 2.5) < LSB_10V, timeout=3000)
    qtbot.mouseClick(dialog.buttons.button(dialog.buttons.StandardButton.Ok), Qt.MouseButton.LeftButton)
    placed = dialog.placed
    assert placed.block.type == "DAQ Assistant Output" and placed.terminal.type == "Control"
    assert validate(vi) == []
