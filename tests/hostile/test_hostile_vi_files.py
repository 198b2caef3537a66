"""Hostile and absurd VI files end in one line saying what is wrong and what to do: on `labpanel run`
and on the app's load path (the Cannot-open dialog, or the Error List of the opened VI).

The files are kept in vi_cases/ (made by build_cases.py); the FIFO and the link to /dev/zero are
made here, since a repository cannot hold them.
"""
from __future__ import annotations

import os
import shutil
import threading
from pathlib import Path

import pytest

from labpanel.app.cli import main
from labpanel.engines.diagram import VIFormatError, analyse, load

CASES_DIR = Path(__file__).parent / "vi_cases"

# file -> (what the one line must say, whether the file itself loads: False = refused by the loader)
CASES = {
    "overflow_position.lpvi": ("beyond float range", False),
    "digits_5000.lpvi": ("'value' is inf; enter a finite number", True),
    "float_overflow_value.lpvi": ("'value' is inf; enter a finite number", True),
    "decimation_1e29.lpvi": ("decimation", True),
    "subsystem_nul_byte.lpvi": ("holds a NUL", True),
    "subsystem_name_too_long.lpvi": ("(5,005 characters) is missing", True),
    "subsystem_parent_folder.lpvi": ("is outside the VI's folder", True),
    "subsystem_absolute.lpvi": ("is outside the VI's folder", True),
    "fis_dev_zero.lpvi": ("is outside the VI's folder", True),
    "fis_dev_urandom.lpvi": ("is outside the VI's folder", True),
    "summation_5000_inputs.lpvi": ("at most 256", True),
    "twice_1.lpvi": ("expands to more than 20,000 blocks", True),
    "fieldpoint_output_down.lpvi": ("cannot reach the FieldPoint controller at 127.0.0.1:9", True),
    "fieldpoint_remote_host.lpvi": ("--allow-host 192.0.2.7", True),
}


@pytest.fixture
def cases(tmp_path) -> Path:
    """A copy of vi_cases/, with the special files the tests need beside the VIs."""
    folder = tmp_path / "cases"
    shutil.copytree(CASES_DIR, folder)
    os.mkfifo(folder / "pipe.fis")
    (folder / "zero.fis").symlink_to("/dev/zero")
    return folder


@pytest.fixture(autouse=True)
def private_config(tmp_path, monkeypatch):
    monkeypatch.setenv("LABPANEL_CONFIG_DIR", str(tmp_path / "config"))


def _run(capsys, *args: str) -> tuple[int, str]:
    code = main(["run", *args])
    out, err = capsys.readouterr()
    return code, err


def _one_error_line(err: str) -> str:
    lines = [line for line in err.splitlines() if not line.startswith("labpanel: warning:")]
    assert len(lines) == 1 and lines[0].startswith("labpanel: error: "), err
    assert "Traceback" not in err
    return lines[0]


@pytest.mark.parametrize("name", sorted(CASES))
def test_labpanel_run_refuses_it_in_one_line(cases, tmp_path, capsys, name):
    said, _ = CASES[name]
    code, err = _run(capsys, str(cases / name), "--out", str(tmp_path / "o.csv"))
    assert code == 1
    line = _one_error_line(err)
    assert said in line
    assert len(line) < 1200
    assert not (tmp_path / "o.csv").exists()


def test_a_foreign_file_is_never_quoted(tmp_path, capsys):
    """A subsystem path that reaches a file that is not a VI (allowed, to get that far) says so without its text."""
    secret = tmp_path / "elsewhere" / "notes.lpvi"
    secret.parent.mkdir()
    secret.write_text("password=hunter2\n")
    vi = (tmp_path / "vi")
    vi.mkdir()
    text = (CASES_DIR / "subsystem_absolute.lpvi").read_text().replace("/etc/passwd", str(secret))
    (vi / "v.lpvi").write_text(text)
    code, err = _run(capsys, str(vi / "v.lpvi"), "--out", str(tmp_path / "o.csv"))
    assert code == 1 and "outside the VI's folder" in err and "hunter2" not in err
    code, err = _run(capsys, str(vi / "v.lpvi"), "--allow-path", str(secret.parent), "--out", str(tmp_path / "o.csv"))
    line = _one_error_line(err)
    assert code == 1 and "not a readable VI file" in line and "hunter2" not in line and "password" not in line
    secret.write_text('{"format": "password=hunter2"}')
    code, err = _run(capsys, str(vi / "v.lpvi"), "--allow-path", str(secret.parent), "--out", str(tmp_path / "o.csv"))
    line = _one_error_line(err)
    assert "this is not a LabPanel VI file" in line and "hunter2" not in line


@pytest.mark.parametrize("name, said", [
    ("fis_fifo.lpvi", "not a regular file"),
    ("fis_link_to_zero.lpvi", "outside the VI's folder"),
])
def test_fifos_and_links_to_devices_neither_block_nor_read_forever(cases, tmp_path, capsys, name, said):
    result: dict[str, object] = {}

    def run() -> None:
        result["run"] = _run(capsys, str(cases / name), "--out", str(tmp_path / "o.csv"))

    worker = threading.Thread(target=run, daemon=True)
    worker.start()
    worker.join(120)
    if worker.is_alive():  # never leave the test blocked on the FIFO
        with open(cases / "pipe.fis", "w"):
            pass
        pytest.fail("the load blocked")
    code, err = result["run"]
    assert code == 1 and said in _one_error_line(err)


def test_allowing_dev_zero_still_refuses_it_as_a_device(cases, tmp_path, capsys):
    code, err = _run(capsys, str(cases / "fis_link_to_zero.lpvi"), "--allow-path", "/dev/zero",
                     "--out", str(tmp_path / "o.csv"))
    assert code == 1 and "not a regular file" in _one_error_line(err)


def test_a_huge_file_is_refused_by_its_size_before_it_is_read(tmp_path, capsys):
    big = tmp_path / "big.lpvi"
    with open(big, "wb") as f:
        f.truncate(40 << 20)  # sparse: 40 MiB of zeros
    code, err = _run(capsys, str(big), "--out", str(tmp_path / "o.csv"))
    assert code == 1 and "more than the 32 MiB" in _one_error_line(err)


def test_nested_embedded_subsystems_with_one_id_run(cases, tmp_path, capsys):
    code = main(["run", str(cases / "embedded_same_id_nested.lpvi"), "--out", str(tmp_path / "o.csv")])
    assert code == 0 and "includes itself" not in capsys.readouterr().err
    from labpanel.engines.datafiles import read_csv

    _, signals, _ = read_csv(tmp_path / "o.csv")
    assert set(signals["top"]) == {1.0}


def test_a_file_inside_the_folder_and_the_examples_are_allowed(tmp_path, capsys):
    from labpanel.engines.examples import copy_examples, example_path

    assert main(["run", str(example_path("dc_motor")), "--out", str(tmp_path / "a.csv")]) == 0
    copy_examples(tmp_path / "mine")
    sub = tmp_path / "mine" / "lab1"
    sub.mkdir()
    text = (tmp_path / "mine" / "dc_motor.lpvi").read_text().replace('"electrical_subsystem.lpvi"',
                                                                      '"../electrical_subsystem.lpvi"')
    (tmp_path / "mine" / "dc_motor.lpvi").unlink()
    (sub / "motor.lpvi").write_text(text.replace('"mechanical_subsystem.lpvi"', '"../mechanical_subsystem.lpvi"'))
    code, err = _run(capsys, str(sub / "motor.lpvi"), "--out", str(tmp_path / "b.csv"))
    assert code == 1 and "outside the VI's folder" in err and "--allow-path" in err
    code, err = _run(capsys, str(sub / "motor.lpvi"), "--allow-path", str(tmp_path / "mine"), "--out",
                     str(tmp_path / "b.csv"))
    assert code == 0, err


@pytest.mark.parametrize("name", sorted(n for n, (_, loads) in CASES.items() if not loads))
def test_the_app_says_it_in_its_cannot_open_dialog(qtbot, cases, monkeypatch, name):
    from labpanel.app import launcher as launcher_module

    shown = []
    monkeypatch.setattr(launcher_module.QMessageBox, "warning", lambda parent, title, text: shown.append(text))
    window = launcher_module.Launcher()
    qtbot.addWidget(window)
    assert window.open_path(cases / name) is None
    assert len(shown) == 1 and CASES[name][0] in shown[0] and "\n" not in shown[0]


@pytest.mark.parametrize("name", sorted(n for n, (_, loads) in CASES.items()
                                        if loads and "fieldpoint" not in n and "decimation" not in n))
def test_the_app_lists_it_in_the_error_list(qtbot, cases, name):
    from labpanel.app.vi_window import VIController

    controller = VIController.open(cases / name)
    try:
        controller.recheck()
        assert controller.errors, "the Run arrow should be broken"
        assert any(CASES[name][0] in f"{e}" for e in controller.errors)
    finally:
        controller.modified = False
        controller.close()


def test_loading_and_analysing_never_raises_anything_else(cases):
    for path in sorted(cases.glob("*.lpvi")):
        try:
            vi = load(path)
        except VIFormatError:
            continue
        analyse(vi)
