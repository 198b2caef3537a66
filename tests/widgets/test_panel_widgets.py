"""Front-panel widgets driven as a student would: typing, arrows, Tab, clicks, Space."""
from __future__ import annotations

import math

import pytest
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QLineEdit, QToolButton, QVBoxLayout, QWidget

from labpanel.widgets.panel import (
    LED,
    BooleanControl,
    KnobControl,
    MechanicalAction,
    NumericControl,
    NumericIndicator,
    PushButton,
    SliderControl,
    ToggleButton,
)


def display_of(control: QWidget) -> QLineEdit:
    return control.findChild(QLineEdit, f"{control.objectName()}.display")


def type_into(qtbot, control: NumericControl, text: str, finish=Qt.Key.Key_Return) -> None:
    edit = display_of(control)
    edit.setFocus()
    edit.selectAll()
    qtbot.keyClicks(edit, text)
    qtbot.keyClick(edit, finish)


@pytest.fixture
def vapp(qtbot) -> NumericControl:
    control = NumericControl("Vapp", 12.0, "V", minimum=0.0, maximum=24.0, increment=0.5, out_of_range="Coerce")
    qtbot.addWidget(control)
    control.show()
    return control


def test_numeric_control_is_found_by_label_and_shows_unit_and_tooltip(vapp) -> None:
    assert vapp.objectName() == "Vapp"
    assert vapp.label() == "Vapp" and vapp.unit() == "V"
    assert "V" in vapp.toolTip()
    assert vapp.text() == "12"


def test_typing_a_number_sets_it_and_emits_once(qtbot, vapp) -> None:
    with qtbot.waitSignal(vapp.valueChanged) as signal:
        type_into(qtbot, vapp, "7.25")
    assert signal.args == [7.25]
    assert vapp.value() == 7.25 and vapp.text() == "7.25"


def test_typing_with_the_unit_and_exponent_is_understood(qtbot, vapp) -> None:
    type_into(qtbot, vapp, "1.5e1 V")
    assert vapp.value() == 15.0


@pytest.mark.parametrize("junk", ["abc", "", "1.2.3", "--", "12 volts"])
def test_invalid_text_reverts_without_changing_the_value(qtbot, vapp, junk: str) -> None:
    with qtbot.assertNotEmitted(vapp.valueChanged):
        type_into(qtbot, vapp, junk)
    assert vapp.value() == 12.0 and vapp.text() == "12"


def test_escape_reverts_what_was_typed(qtbot, vapp) -> None:
    type_into(qtbot, vapp, "3", finish=Qt.Key.Key_Escape)
    assert vapp.value() == 12.0 and vapp.text() == "12"


def test_out_of_range_typing_is_coerced_to_the_nearest_limit(qtbot, vapp) -> None:
    type_into(qtbot, vapp, "99")
    assert vapp.value() == 24.0 and vapp.text() == "24"
    type_into(qtbot, vapp, "-5")
    assert vapp.value() == 0.0


def test_out_of_range_typing_is_kept_when_the_response_is_ignore(qtbot) -> None:
    control = NumericControl("R", 1.85, "Ω", minimum=0.0, maximum=10.0, out_of_range="Ignore")
    qtbot.addWidget(control)
    type_into(qtbot, control, "42")
    assert control.value() == 42.0
    control.set_data_range(out_of_range="Coerce")
    assert control.value() == 10.0


def test_arrow_keys_and_page_keys_step_by_the_increment(qtbot, vapp) -> None:
    edit = display_of(vapp)
    edit.setFocus()
    qtbot.keyClick(edit, Qt.Key.Key_Up)
    assert vapp.value() == 12.5
    qtbot.keyClick(edit, Qt.Key.Key_Down)
    qtbot.keyClick(edit, Qt.Key.Key_Down)
    assert vapp.value() == 11.5
    qtbot.keyClick(edit, Qt.Key.Key_PageUp)
    assert vapp.value() == 16.5
    for _ in range(30):
        qtbot.keyClick(edit, Qt.Key.Key_PageUp)
    assert vapp.value() == 24.0  # coerced at the maximum


def test_increment_arrow_buttons_step(qtbot, vapp) -> None:
    up = vapp.findChild(QToolButton, "Vapp.up")
    down = vapp.findChild(QToolButton, "Vapp.down")
    qtbot.mouseClick(up, Qt.MouseButton.LeftButton)
    qtbot.mouseClick(up, Qt.MouseButton.LeftButton)
    assert vapp.value() == 13.0
    qtbot.mouseClick(down, Qt.MouseButton.LeftButton)
    assert vapp.value() == 12.5


def test_typed_text_commits_when_focus_leaves_by_tab(qtbot) -> None:
    panel = QWidget()
    layout = QVBoxLayout(panel)
    first = NumericControl("Kp", 1.0)
    second = NumericControl("Ki", 2.0)
    indicator = NumericIndicator("omega", 0.0, "rad/s")
    third = NumericControl("Kd", 3.0)
    for widget in (first, second, indicator, third):
        layout.addWidget(widget)
    qtbot.addWidget(panel)
    panel.show()
    panel.activateWindow()
    qtbot.waitActive(panel)
    display_of(first).setFocus()
    qtbot.waitUntil(display_of(first).hasFocus)
    display_of(first).selectAll()
    qtbot.keyClicks(display_of(first), "4.5")
    qtbot.keyClick(display_of(first), Qt.Key.Key_Tab)
    assert first.value() == 4.5
    assert display_of(second).hasFocus()
    qtbot.keyClick(display_of(second), Qt.Key.Key_Tab)
    assert display_of(third).hasFocus(), "indicators are skipped by Tab, as in LabVIEW"


def test_display_precision_does_not_round_an_untouched_value(qtbot) -> None:
    control = NumericControl("J", 8.5e-6 + 1e-13)
    qtbot.addWidget(control)
    edit = display_of(control)
    edit.setFocus()
    qtbot.keyClick(edit, Qt.Key.Key_Return)
    assert control.value() == 8.5e-6 + 1e-13


def test_bad_data_range_is_refused_with_a_message() -> None:
    with pytest.raises(ValueError, match="minimum 5.0 is above maximum 1.0"):
        NumericControl("x", minimum=5.0, maximum=1.0)
    with pytest.raises(ValueError, match="increment must be positive"):
        NumericControl("x", increment=0)
    with pytest.raises(ValueError, match="'Ignore' or 'Coerce'"):
        NumericControl("x", out_of_range="Wrap")


def test_numeric_indicator_is_read_only_and_formats(qtbot) -> None:
    indicator = NumericIndicator("i(t)", 0.0, "A")
    qtbot.addWidget(indicator)
    indicator.setValue(4.123456789)
    assert indicator.objectName() == "i(t)"
    assert indicator.text() == "4.12346"
    assert display_of(indicator).isReadOnly()
    indicator.setValue(math.nan)
    assert indicator.text() == "NaN"


@pytest.mark.parametrize("orientation", ["horizontal", "vertical"])
def test_slider_keys_move_and_digital_display_follows(qtbot, orientation: str) -> None:
    slider = SliderControl("Kp", 2.0, "", minimum=0.0, maximum=10.0, increment=0.5, orientation=orientation)
    qtbot.addWidget(slider)
    slider.show()
    assert slider.objectName() == "Kp"
    slide = slider.slider()
    slide.setFocus()
    with qtbot.waitSignal(slider.valueChanged) as signal:
        qtbot.keyClick(slide, Qt.Key.Key_Up if orientation == "vertical" else Qt.Key.Key_Right)
    assert signal.args == [2.5]
    assert slider.digital_display().text() == "2.5"
    qtbot.keyClick(slide, Qt.Key.Key_End)
    assert slider.value() == 10.0


@pytest.mark.parametrize("maximum", [0.001, 10.0, 123456.0])
def test_slide_scale_numbers_never_overprint_and_keep_both_ends(qtbot, maximum: float) -> None:
    slider = SliderControl("Kd", 0.0, "s", minimum=0.0, maximum=maximum, increment=maximum / 1000,
                           orientation="horizontal")
    qtbot.addWidget(slider)
    slider.resize(230, 90)
    slider.show()
    qtbot.waitExposed(slider)
    scale = next(w for w in slider.findChildren(QWidget) if hasattr(w, "horizontal_labels"))
    labels = scale.horizontal_labels()
    texts = [text for _, _, text in labels]
    assert texts[0] == "0" and float(texts[-1]) == maximum
    for (x0, w0, _), (x1, _, _) in zip(labels, labels[1:]):
        assert x0 + w0 + 6 <= x1, texts  # a gap between every two numbers


def test_slider_digital_display_typing_moves_the_slide_and_coerces(qtbot) -> None:
    slider = SliderControl("Load", 0.0, "N·m", minimum=0.0, maximum=0.05, increment=0.001)
    qtbot.addWidget(slider)
    type_into(qtbot, slider.digital_display(), "0.02")
    assert slider.value() == pytest.approx(0.02)
    assert slider.slider().value() == 20
    type_into(qtbot, slider.digital_display(), "7")
    assert slider.value() == 0.05


def test_knob_turns_with_arrow_keys_and_shows_value(qtbot) -> None:
    knob = KnobControl("Ki", 30.0, "", minimum=0.0, maximum=100.0, increment=1.0)
    qtbot.addWidget(knob)
    knob.show()
    assert knob.objectName() == "Ki"
    knob.dial().setFocus()
    qtbot.keyClick(knob.dial(), Qt.Key.Key_Up)
    assert knob.value() == 31.0
    assert knob.digital_display().text() == "31"
    knob.setValue(250)
    assert knob.value() == 100.0 and knob.dial().value() == knob.dial().maximum()


def test_toggle_switches_when_pressed_by_mouse_and_space(qtbot) -> None:
    toggle = ToggleButton("Motor power")
    qtbot.addWidget(toggle)
    toggle.show()
    button = toggle.button()
    with qtbot.waitSignal(toggle.valueChanged) as signal:
        qtbot.mousePress(button, Qt.MouseButton.LeftButton)
    assert signal.args == [True], "switch when pressed changes on the press, not on release"
    qtbot.mouseRelease(button, Qt.MouseButton.LeftButton)
    assert toggle.value() is True and button.text() == "ON" and button.isChecked()
    button.setFocus()
    qtbot.keyClick(button, Qt.Key.Key_Space)
    assert toggle.value() is False and button.text() == "OFF"
    assert toggle.read() is False and toggle.read() is False


def test_push_button_latches_when_released_until_the_diagram_reads_it(qtbot) -> None:
    stop = PushButton("Stop")
    qtbot.addWidget(stop)
    stop.show()
    assert stop.mechanical_action is MechanicalAction.LATCH_WHEN_RELEASED
    qtbot.mousePress(stop.button(), Qt.MouseButton.LeftButton)
    assert stop.value() is False, "latch when released does nothing on the press"
    qtbot.mouseRelease(stop.button(), Qt.MouseButton.LeftButton)
    assert stop.value() is True
    assert stop.read() is True
    assert stop.value() is False and stop.read() is False


@pytest.mark.parametrize(
    ("action", "after_press", "after_release", "read_then"),
    [
        ("Switch When Pressed", True, True, True),
        ("Switch When Released", False, True, True),
        ("Switch Until Released", True, False, False),
        ("Latch When Pressed", True, True, False),
        ("Latch When Released", False, True, False),
        ("Latch Until Released", True, True, False),
    ],
)
def test_every_mechanical_action(qtbot, action: str, after_press: bool, after_release: bool, read_then: bool) -> None:
    control = BooleanControl("B", mechanical_action=action)
    qtbot.addWidget(control)
    control.show()
    qtbot.mousePress(control.button(), Qt.MouseButton.LeftButton)
    assert control.value() is after_press
    qtbot.mouseRelease(control.button(), Qt.MouseButton.LeftButton)
    assert control.value() is after_release
    control.read()
    assert control.value() is read_then


def test_latch_until_released_read_while_held_stays_true_until_release(qtbot) -> None:
    control = BooleanControl("B", mechanical_action="Latch Until Released")
    qtbot.addWidget(control)
    qtbot.mousePress(control.button(), Qt.MouseButton.LeftButton)
    assert control.read() is True
    assert control.value() is True
    qtbot.mouseRelease(control.button(), Qt.MouseButton.LeftButton)
    assert control.value() is False


def test_led_paints_on_and_off_colours(qtbot) -> None:
    led = LED("Running")
    qtbot.addWidget(led)
    led.show()
    lamp = led.findChild(QWidget, "Running.lamp")
    centre = lamp.rect().center()
    off = lamp.grab().toImage().pixelColor(centre)
    led.setValue(True)
    on = lamp.grab().toImage().pixelColor(centre)
    assert led.objectName() == "Running" and led.value() is True
    assert on.green() > off.green() + 80, (on.name(), off.name())
