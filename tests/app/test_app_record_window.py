"""File > Lab Record as a student uses it: pick a record, type a value by hand, Check my table, export."""
from __future__ import annotations

from PySide6.QtCore import Qt
from PySide6.QtTest import QTest
from PySide6.QtWidgets import QAbstractItemDelegate, QLineEdit

from labpanel.app.launcher import Launcher
from labpanel.engines.record import Notebook


def _notebook(path) -> None:
    with Notebook.open(path) as nb:
        nb.set_student("Asha Raman", "21EE042")
        rec = nb.start_record("labview_dc_motor", "Procedure in LabVIEW: DC motor simulation")
        nb.add(rec.id, "step", step="1", text="Open a new VI.")
        for row, value in (("Rise time (s)", 0.00435), ("Overshoot (%)", 0.0)):
            nb.add(rec.id, "cell", table_name="Response of DC motor", row_key=row, column_key="Kp = 0.14", value=value)


def test_type_check_and_export(qtbot, tmp_path) -> None:
    path = tmp_path / "nb.sqlite"
    _notebook(path)
    launcher = Launcher()
    launcher.notebook_path = path
    qtbot.addWidget(launcher)
    launcher.findChild(type(launcher.menuBar().actions()[0]), "Lab Record").trigger()
    window = launcher.record_window
    qtbot.addWidget(window)
    assert window.records.count() == 1 and window.tabs.count() == 1
    table = window.tabs.widget(0)
    # the student types a rise time read off the chart, wrongly: 0.009 s where the run gave 0.00435 s
    window.show()
    qtbot.waitExposed(window)
    window.activateWindow()  # keys go to the active window
    qtbot.waitUntil(window.isActiveWindow, timeout=2000)
    table.setFocus()
    table.setCurrentCell(0, 0)
    table.editItem(table.item(0, 0))  # double-click or F2 on the cell opens its editor
    editor = table.viewport().findChild(QLineEdit)
    assert editor is not None, "the cell's editor did not open"
    editor.selectAll()
    QTest.keyClicks(editor, "0.009")
    # Enter: the delegate commits the editor's text to the cell and closes it (what offscreen Qt's key
    # routing does not deliver to an inactive window)
    table.commitData(editor)
    table.closeEditor(editor, QAbstractItemDelegate.EndEditHint.NoHint)
    assert table.item(0, 0).text() == "0.009", (table.item(0, 0).text(), window.statusBar().currentMessage())
    with Notebook.open(path) as nb:
        typed = [e for e in nb.entries(1, "cell") if e.by_hand]
        assert [(e.row_key, e.value) for e in typed] == [("Rise time (s)", 0.009)]
    checks = window.check_current_table()
    assert [c.agrees for c in checks] == [False]
    assert "disagree" in window.result.text() and "0.00435" in window.result.text()
    assert table.item(0, 0).background().color().name() == "#f7c6c6"
    # a letter is refused in one line and the cell keeps its value
    table.item(1, 0).setText("zero")
    assert "not a number" in window.statusBar().currentMessage()
    assert table.item(1, 0).text() == "0"
    pdf = window.export_pdf(str(tmp_path / "record.pdf"))
    assert pdf.read_bytes().startswith(b"%PDF-")
    (csv_file,) = window.export_csv(str(tmp_path / "tables.csv"))
    assert "Rise time (s),0.009" in csv_file.read_text(encoding="utf-8")
    window.close()


def test_no_notebook_yet_says_what_to_do(qtbot, tmp_path) -> None:
    from labpanel.app.record_window import RecordWindow

    window = RecordWindow(tmp_path / "none.sqlite")
    qtbot.addWidget(window)
    assert "No records yet" in window.heading.text()
    assert not (tmp_path / "none.sqlite").exists()
