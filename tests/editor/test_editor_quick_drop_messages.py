"""Quick Drop (Ctrl+Space): Enter with nothing matching says so in the status line, with a suggestion,
instead of doing nothing; the text stays to be corrected."""
from __future__ import annotations

from PySide6.QtCore import QPointF, Qt
from PySide6.QtTest import QTest


def quick_drop(editor, text: str) -> None:
    editor.window().activateWindow()
    QTest.keyClick(editor.view, Qt.Key.Key_Space, Qt.KeyboardModifier.ControlModifier)
    if text:
        QTest.keyClicks(editor.palette.search, text)
    QTest.keyClick(editor.palette.search, Qt.Key.Key_Return)


def test_no_match_says_so_and_suggests_a_near_name(editor, student):
    quick_drop(editor, "integrater")
    assert editor.status.text() == "No block is called 'integrater'; try Integrator."
    assert editor.armed is None and editor.vi.diagram.blocks == []
    assert editor.palette.search.text() == "integrater"  # kept, to correct
    # corrected, Enter arms the block and a click places it
    editor.palette.search.selectAll()
    QTest.keyClicks(editor.palette.search, "integrator")
    QTest.keyClick(editor.palette.search, Qt.Key.Key_Return)
    assert editor.armed == "Integrator"
    QTest.mouseClick(editor.view.viewport(), Qt.MouseButton.LeftButton,
                     pos=student.viewport_point(editor, QPointF(400, 240)))
    assert [b.type for b in editor.vi.diagram.blocks] == ["Integrator"]


def test_nothing_near_suggests_what_to_type(editor):
    quick_drop(editor, "xyz")
    text = editor.status.text()
    assert text.startswith("No block is called 'xyz'; try ")
    assert "gain" in text and "Functions palette" in text
    assert editor.armed is None


def test_enter_with_nothing_typed_asks_for_a_name_rather_than_arming_the_first_block(editor):
    quick_drop(editor, "")
    assert editor.armed is None
    assert editor.status.text().startswith("Type part of a block's name in Quick Drop first")


def test_a_match_still_arms_the_block(editor):
    quick_drop(editor, "pid")
    assert editor.armed == "PID"
    assert editor.status.text() == "Click on the diagram to place a PID."
