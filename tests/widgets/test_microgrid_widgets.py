"""The microgrid panels as a student uses them: leads dragged and keyed in, duty keys held, mistakes ringed."""
import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt

from labpanel.hardware.sim.microgrid_wiring import WiringPanel
from labpanel.widgets.microgrid.fronts import REPEAT_DELAY_MS, REPEAT_INTERVAL_MS, BatteryFront, ChargerFront
from labpanel.widgets.microgrid.observation_table import NOT_IN_MANUAL, ObservationTable
from labpanel.widgets.microgrid.pv_curves import PVCurves, nice_ceiling
from labpanel.widgets.microgrid.wiring_panel import Fault, WiringPanelView, board_layout, lead_key


@pytest.fixture
def board(qtbot):
    view = WiringPanelView(*board_layout(WiringPanel().terminals()))
    qtbot.addWidget(view)
    view.resize(900, 500)
    view.show()
    qtbot.waitExposed(view)
    return view


def drag(qtbot, view, a, b):
    start, end = view.post_position(a).toPoint(), view.post_position(b).toPoint()
    qtbot.mousePress(view.viewport(), Qt.MouseButton.LeftButton, pos=start)
    middle = (start + end) / 2
    for point in (start + QPoint(3, 3), middle, end):
        qtbot.mouseMove(view.viewport(), point)
    qtbot.mouseRelease(view.viewport(), Qt.MouseButton.LeftButton, pos=end)


def test_dragging_from_post_to_post_asks_for_that_lead(qtbot, board):
    with qtbot.waitSignal(board.leadRequested) as signal:
        drag(qtbot, board, "P1-", "P2+")
    assert signal.args == ["P1-", "P2+"]
    assert board.carrying_from() is None


def test_releasing_off_any_post_drops_the_lead(qtbot, board):
    requested = []
    board.leadRequested.connect(lambda a, b: requested.append((a, b)))
    start = board.post_position("P1+").toPoint()
    qtbot.mousePress(board.viewport(), Qt.MouseButton.LeftButton, pos=start)
    qtbot.mouseMove(board.viewport(), start + QPoint(0, 120))
    qtbot.mouseRelease(board.viewport(), Qt.MouseButton.LeftButton, pos=start + QPoint(0, 120))
    assert requested == [] and board.carrying_from() is None


def test_a_lead_is_plugged_with_the_keyboard(qtbot, board):
    board.setFocus()
    requested = []
    board.leadRequested.connect(lambda a, b: requested.append((a, b)))
    # Focus starts top-left, on panel 1's + post; its - post is to the right.
    assert board.focused_post() == "P1+"
    qtbot.keyClick(board, Qt.Key.Key_Right)
    assert board.focused_post() == "P1-"
    qtbot.keyClick(board, Qt.Key.Key_Return)
    assert board.carrying_from() == "P1-"
    qtbot.keyClick(board, Qt.Key.Key_Right)
    assert board.focused_post() == "P2+"
    qtbot.keyClick(board, Qt.Key.Key_Return)
    assert requested == [("P1-", "P2+")]
    qtbot.keyClick(board, Qt.Key.Key_Down)  # down from panel 2 reaches the charger's posts below
    assert board.focused_post().startswith("CHG")
    qtbot.keyClick(board, Qt.Key.Key_Space)
    qtbot.keyClick(board, Qt.Key.Key_Escape)
    assert board.carrying_from() is None and requested == [("P1-", "P2+")]


def test_leads_are_drawn_as_told_and_removed_by_delete(qtbot, board):
    board.set_leads([("P2+", "P1-"), ("P1+", "OUT+")])
    assert sorted(board.leads()) == sorted([lead_key("P1-", "P2+"), lead_key("P1+", "OUT+")])
    removed = []
    board.leadRemoveRequested.connect(lambda a, b: removed.append(lead_key(a, b)))
    board.setFocus()  # focus on P1+, which has one lead: Delete asks to take it off
    qtbot.keyClick(board, Qt.Key.Key_Delete)
    assert removed == [lead_key("P1+", "OUT+")]
    board.set_leads([("P1-", "P2+")])
    assert board.leads() == [lead_key("P1-", "P2+")]


def test_a_mistake_rings_its_posts(qtbot, board):
    board.set_faults([Fault(("P3-", "OUT-"), "Panel 3 is reversed")])
    assert board.fault_posts() == {"P3-", "OUT-"}
    board.set_faults([])
    assert board.fault_posts() == set()


def test_holding_duty_up_repeats_ten_presses_a_second(qtbot):
    front = ChargerFront()
    qtbot.addWidget(front)
    steps = []
    front.dutyStepped.connect(steps.append)
    qtbot.mouseClick(front.duty_down, Qt.MouseButton.LeftButton)
    assert steps == [-1]
    assert front.duty_up.autoRepeat()
    assert (front.duty_up.autoRepeatDelay(), front.duty_up.autoRepeatInterval()) == (REPEAT_DELAY_MS,
                                                                                        REPEAT_INTERVAL_MS)
    qtbot.mousePress(front.duty_up, Qt.MouseButton.LeftButton)
    qtbot.waitUntil(lambda: len(steps) >= 4, timeout=3000)
    qtbot.mouseRelease(front.duty_up, Qt.MouseButton.LeftButton)
    assert set(steps[1:]) == {1}


def test_charger_front_reports_presses_and_shows_the_bench(qtbot):
    front = ChargerFront()
    qtbot.addWidget(front)
    seen = []
    front.powerToggled.connect(lambda on: seen.append(("power", on)))
    front.mcbRequested.connect(lambda on: seen.append(("mcb", on)))
    front.resetPressed.connect(lambda: seen.append(("reset",)))
    qtbot.mouseClick(front.power.button(), Qt.MouseButton.LeftButton)
    qtbot.mouseClick(front.reset, Qt.MouseButton.LeftButton)
    qtbot.mouseClick(front.mcb, Qt.MouseButton.LeftButton)
    assert seen == [("power", True), ("reset",), ("mcb", True)]
    front.mcb.show_state("tripped")
    qtbot.mouseClick(front.mcb, Qt.MouseButton.LeftButton)  # a tripped handle goes to OFF first
    assert seen[-1] == ("mcb", False)
    front.show_protection(True, "reverse input")
    assert front.protection.value() and "reverse input" in front.protection_reason.text()
    front.show_readings(0.48, 359.96, 2.304)
    assert (front.duty.text(), front.dc_rail.text(), front.ammeter.text()) == ("48", "360", "2.3")
    with pytest.raises(ValueError):
        front.mcb.show_state("half")


def test_battery_front_shows_soc_as_percent(qtbot):
    front = BatteryFront()
    qtbot.addWidget(front)
    front.show_readings(330.04, 2.3, 0.5, "bulk")
    assert front.soc.value() == 50.0 and front.soc_bar.value() == 500 and "bulk" in front.stage.text()


def test_pv_curves_mark_the_maximum_and_the_operating_point(qtbot):
    curves = PVCurves()
    qtbot.addWidget(curves)
    v = np.linspace(0, 432, 200)
    i = np.clip(2.4 * (1 - np.exp((v - 432) / 20)), 0, None)
    curves.set_curve(v, i, (360.0, 2.22))
    curves.set_operating_point(400.0, 1.5)
    assert curves.pv.marked(curves.pv.operating_marker) == pytest.approx((400.0, 600.0))
    assert curves.pv.marked(curves.pv.mpp_marker) == pytest.approx((360.0, 360 * 2.22))
    assert curves.iv.marked(curves.iv.operating_marker) == pytest.approx((400.0, 1.5))
    assert curves.iv.config()["x_range"] == (0.0, 500.0)
    curves.set_operating_point(None, None)
    assert curves.operating_point() is None and curves.iv.marked(curves.iv.operating_marker) is None


@pytest.mark.parametrize("value, ceiling", [(432 * 1.05, 500.0), (2.4 * 1.1, 5.0), (1.9, 2.0), (0.0, 1.0),
                                            (920.0, 1000.0), (230.0, 250.0)])
def test_nice_ceiling(value, ceiling):
    assert nice_ceiling(value) == ceiling


def test_observation_table_says_it_is_not_in_the_manual(qtbot):
    table = ObservationTable()
    qtbot.addWidget(table)
    assert "Not in the manual" in NOT_IN_MANUAL
    table.show_rows(["Duty ratio (%)", "DC rail voltage (V)"], [["48", "360.0"]])
    assert table.row_count() == 1 and table.cell(0, "DC rail voltage (V)") == "360.0"
    with qtbot.waitSignal(table.noteRequested):
        qtbot.mouseClick(table.note_button, Qt.MouseButton.LeftButton)


def test_every_bench_terminal_has_a_post_on_the_board():
    terminals = WiringPanel(panel_count=6).terminals()
    _blocks, posts = board_layout(terminals)
    assert sorted(p.name for p in posts) == sorted(t.name for t in terminals)
    assert len({(p.x, p.y) for p in posts}) == len(posts)  # no two posts drawn on top of each other


def test_ctrl_up_and_down_press_the_duty_keys(qtbot):
    front = ChargerFront()
    qtbot.addWidget(front)
    front.show()
    qtbot.waitExposed(front)
    front.activateWindow()
    qtbot.waitUntil(front.isActiveWindow, timeout=2000)
    steps = []
    front.dutyStepped.connect(steps.append)
    qtbot.keyClick(front, Qt.Key.Key_Up, Qt.KeyboardModifier.ControlModifier)
    qtbot.keyClick(front, Qt.Key.Key_Down, Qt.KeyboardModifier.ControlModifier)
    qtbot.waitUntil(lambda: len(steps) == 2, timeout=2000)  # a shortcut clicks after its short animation
    assert steps == [1, -1]


def test_clicking_a_lead_selects_it_and_delete_asks_to_remove_it(qtbot, board):
    board.set_leads([("P1+", "OUT+"), ("P1-", "P2+")])
    lead = board._leads[lead_key("P1+", "OUT+")]
    middle = board.mapFromScene(lead.path().pointAtPercent(0.5))
    qtbot.mouseClick(board.viewport(), Qt.MouseButton.LeftButton, pos=middle)
    assert lead.isSelected()
    removed = []
    board.leadRemoveRequested.connect(lambda a, b: removed.append(lead_key(a, b)))
    qtbot.keyClick(board, Qt.Key.Key_Delete)
    assert removed == [lead_key("P1+", "OUT+")]
