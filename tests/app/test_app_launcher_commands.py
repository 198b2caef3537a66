"""The launcher (groups, coming experiments, bad files, drag-drop, recent files) and the commands."""
import json

import numpy as np
from PySide6.QtCore import QMimeData, QPointF, Qt, QUrl
from PySide6.QtGui import QDropEvent, QImage
from PySide6.QtWidgets import QMessageBox

from labpanel.app.cli import main as cli
from labpanel.app.launcher import COMING, Launcher


def test_launcher_groups_experiments_as_the_manual_and_opens_one(qtbot) -> None:
    launcher = Launcher()
    qtbot.addWidget(launcher)
    groups = [launcher.tree.topLevelItem(k).text(0) for k in range(launcher.tree.topLevelItemCount())]
    assert groups[:5] == ["DC motor simulation in LabVIEW", "DC motor speed control in Simulink", "NI myDAQ",
                          "Compact FieldPoint", "FACTS and hybrid microgrid"]
    items = launcher.experiment_items()
    microgrid = items["Hybrid microgrid setup"]  # no longer "coming": it opens the microgrid bench
    assert not microgrid.isDisabled() and COMING not in microgrid.text(1)
    launcher.tree.itemActivated.emit(items["DC motor (Step 8)"], 0)
    assert [c.vi.name for c in launcher.open_vis] == ["DC motor"]
    assert launcher.open_vis[0].panel_window.isVisible()
    launcher.open_vis[0].close()
    assert launcher.open_vis == []


def test_a_bad_file_says_why_and_the_launcher_stays_usable_then_drop_opens_a_good_one(qtbot, vi_copy, tmp_path, monkeypatch) -> None:
    launcher = Launcher()
    qtbot.addWidget(launcher)
    broken = tmp_path / "cut.lpvi"
    broken.write_text('{"format": "labpanel-vi", "version": 1, "diag')
    warnings = []
    monkeypatch.setattr(QMessageBox, "warning", staticmethod(lambda parent, title, text: warnings.append(text)))
    assert launcher.open_path(broken) is None
    assert len(warnings) == 1 and "cut short" in warnings[0] and "Traceback" not in warnings[0]
    good = vi_copy("dc_motor_pid")
    mime = QMimeData()
    mime.setUrls([QUrl.fromLocalFile(str(good))])
    event = QDropEvent(QPointF(50, 50), Qt.DropAction.CopyAction, mime, Qt.MouseButton.LeftButton,
                       Qt.KeyboardModifier.NoModifier)
    launcher.dropEvent(event)
    assert [c.vi.path for c in launcher.open_vis] == [good.resolve()]
    assert launcher.recent.item(0).data(Qt.ItemDataRole.UserRole) == str(good.resolve())
    launcher.open_vis[0].close()


def test_recent_files_show_name_and_folder_once_each_newest_first(qtbot, tmp_path) -> None:
    from labpanel.app.recent import RECENT_KEY
    from labpanel.app.settings import settings

    folders = [tmp_path / "week1", tmp_path / "week2"]
    for folder in folders:
        folder.mkdir()
        (folder / "motor.lpvi").write_text("{}")
    first = folders[0] / "motor.lpvi"
    again = tmp_path / "week1" / ".." / "week1" / "motor.lpvi"  # the same file by another path
    settings().setValue(RECENT_KEY, [str(first), str(again), str(folders[1] / "motor.lpvi"), str(first)])
    launcher = Launcher()
    qtbot.addWidget(launcher)
    paths = [launcher.recent.item(k).data(Qt.ItemDataRole.UserRole) for k in range(launcher.recent.count())]
    assert paths == [str(first.resolve()), str((folders[1] / "motor.lpvi").resolve())]
    texts = [launcher.recent.item(k).text() for k in range(launcher.recent.count())]
    assert [t.splitlines()[0] for t in texts] == ["motor.lpvi", "motor.lpvi"]
    assert texts[0].splitlines()[1].endswith("week1") and texts[1].splitlines()[1].endswith("week2")


def test_experiment_titles_show_in_full_and_aims_have_tooltips(qtbot) -> None:
    launcher = Launcher()
    qtbot.addWidget(launcher)
    launcher.show()
    qtbot.waitExposed(launcher)
    metrics = launcher.tree.fontMetrics()
    for title, item in launcher.experiment_items().items():
        room = launcher.tree.columnWidth(0) - launcher.tree.visualItemRect(item).left()
        assert metrics.horizontalAdvance(title) <= room, title
        assert item.text(1) in item.toolTip(1) and title in item.toolTip(0)


def non_blank(image: QImage) -> int:
    """How many distinct colours a picture has (a blank one has one or two)."""
    ptr = image.convertToFormat(QImage.Format.Format_RGB32).constBits()
    pixels = np.frombuffer(ptr, dtype=np.uint32)
    return np.unique(pixels).size


def test_screenshot_writes_panel_and_diagram_pngs_of_the_asked_size(qtbot, tmp_path, capsys) -> None:
    for view in ("panel", "diagram"):
        out = tmp_path / f"{view}.png"
        assert cli(["screenshot", "--example", "dc_motor", "--run", "--view", view, "--size", "900x700",
                    "--out", str(out)]) == 0
        image = QImage(str(out))
        assert (image.width(), image.height()) == (900, 700)
        assert non_blank(image) > 20
    assert cli(["screenshot", "--example", "no_such_vi", "--out", str(tmp_path / "x.png")]) == 1
    assert "no example called 'no_such_vi'" in capsys.readouterr().err


def test_screenshot_after_a_run_shows_the_response_on_the_charts(qtbot, tmp_path) -> None:
    before, after = tmp_path / "before.png", tmp_path / "after.png"
    assert cli(["screenshot", "--example", "dc_motor", "--out", str(before)]) == 0
    assert cli(["screenshot", "--example", "dc_motor", "--run", "--out", str(after)]) == 0
    assert QImage(str(before)) != QImage(str(after)), "the run's traces are drawn"


def test_open_refuses_a_file_that_is_not_a_vi_in_one_line(tmp_path, capsys) -> None:
    wrong = tmp_path / "notes.lpvi"
    wrong.write_text(json.dumps({"format": "something-else"}))
    assert cli(["open", str(wrong)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "not a LabPanel VI file" in err


def test_new_vi_opens_a_blank_vi_with_its_block_diagram_in_front(qtbot) -> None:
    from PySide6.QtCore import Qt

    launcher = Launcher()
    qtbot.addWidget(launcher)
    launcher.show()
    qtbot.waitExposed(launcher)
    launcher.activateWindow()
    qtbot.waitUntil(launcher.isActiveWindow, timeout=2000)
    qtbot.keyClick(launcher, Qt.Key.Key_N, Qt.KeyboardModifier.ControlModifier)  # File > New VI
    assert len(launcher.open_vis) == 1
    first = launcher.open_vis[0]
    assert first.vi.name.startswith("Untitled ") and first.vi.diagram.blocks == [] and first.vi.path is None
    assert first.diagram_window.isVisible() and not first.modified
    new_action = next(a for a in first.panel_window.menuBar().actions()[0].menu().actions() if a.text() == "New VI")
    new_action.trigger()  # File > New VI in a VI window: the launcher opens it too
    assert len(launcher.open_vis) == 2 and launcher.open_vis[1].vi.name != first.vi.name
    for controller in list(launcher.open_vis):
        controller.close()
