"""Step 3: the Simulation Loop placed from the palette; a VI without one cannot run and says why."""
import pytest

from labpanel.engines.diagram import VI, Diagram, load, save, validate
from labpanel.widgets.diagram.editor import DiagramEditor


@pytest.fixture
def blank(qtbot):
    ed = DiagramEditor(VI("Untitled 1", "", Diagram(loop_bounds=None)))
    qtbot.addWidget(ed)
    ed.resize(1400, 900)
    ed.show()
    qtbot.waitExposed(ed)
    return ed


def test_a_new_vi_has_no_loop_and_the_error_list_says_where_to_find_one(blank):
    assert blank.scene.loop is None
    [error] = validate(blank.vi)
    assert error.kind == "no loop" and "Simulation Loop" in error.fix and "palette" in error.fix


def test_placing_the_loop_is_one_undoable_edit_and_a_second_is_refused(blank, student):
    student.place_loop(blank, (40, 50))
    assert blank.vi.diagram.loop_bounds == (40.0, 50.0, 560.0, 340.0)
    assert blank.scene.loop is not None and blank.scene.loop.rect.topLeft().toTuple() == (40.0, 50.0)
    assert validate(blank.vi) == []
    student.place_loop(blank, (300, 300))
    assert blank.vi.diagram.loop_bounds == (40.0, 50.0, 560.0, 340.0)
    assert "has its Simulation Loop already" in blank.status.text()
    blank.undo()
    assert blank.vi.diagram.loop_bounds is None and blank.scene.loop is None
    blank.redo()
    assert blank.vi.diagram.loop_bounds == (40.0, 50.0, 560.0, 340.0) and blank.scene.loop is not None


def test_a_loop_placed_after_the_blocks_encloses_them(blank, student):
    far = student.place(blank, "Gain", (1100, 700))
    student.place_loop(blank, (40, 40))
    x, y, w, h = blank.vi.diagram.loop_bounds
    item = blank.scene.blocks[far]
    x0, y0, x1, y1 = item.obstacle()
    assert x <= x0 and y <= y0 and x + w >= x1 and y + h >= y1


def test_no_loop_survives_save_and_load_and_the_command_line_refuses_to_run_it(blank, tmp_path, capsys):
    from labpanel.app.cli import main

    path = tmp_path / "empty.lpvi"
    save(blank.vi, path)
    assert load(path).diagram.loop_bounds is None
    assert main(["run", str(path), "--out", str(tmp_path / "x.csv")]) == 1
    err = capsys.readouterr().err
    assert "no Simulation Loop" in err and "Traceback" not in err and not (tmp_path / "x.csv").exists()
