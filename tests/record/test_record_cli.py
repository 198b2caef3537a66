"""`labpanel record list|show|export`: the notebook read back, exported as PDF and CSV, bad input refused in one line."""
from __future__ import annotations

import csv
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from labpanel.app.cli import main
from labpanel.engines.record import Notebook

ROWS = ["Voltage (V)", "Current (A)", "Active Power (kW)", "Reactive Power (kVAR)", "Power Factor"]


@pytest.fixture
def notebook_file(tmp_path: Path) -> Path:
    path = tmp_path / "nb.sqlite"
    with Notebook.open(path) as nb:
        nb.set_student("Asha Raman", "21EE042")
        rec = nb.start_record("labview_dc_motor", "Procedure in LabVIEW: DC motor simulation")
        nb.add(rec.id, "step", step="1", text="Open a new VI.")
        for column, values in (("Without STATCOM", [110.0, 1.62, 0.412, 0.309, 0.8]),
                               ("With STATCOM", [110.0, 1.3, 0.41, 0.0, 1.0])):
            for row, value in zip(ROWS, values):
                nb.add(rec.id, "cell", table_name="i. Inductive Loading = 100 %", row_key=row, column_key=column,
                       value=value)
        nb.add(rec.id, "cell", table_name="B) Voltage Regulation", row_key="100%", column_key="Without STATCOM",
               value=12.5, by_hand=True)
        nb.add(rec.id, "result", text="The sending-end power factor was brought to unity.")
    return path


def test_list_and_show(notebook_file: Path, capsys) -> None:
    assert main(["record", "list", "--record", str(notebook_file)]) == 0
    out = capsys.readouterr().out
    assert "Procedure in LabVIEW" in out and "Asha Raman (21EE042)" in out and "practice" in out
    assert main(["record", "show", "1", "--record", str(notebook_file), "--json"]) == 0
    shown = json.loads(capsys.readouterr().out)
    assert shown["record"]["roll_number"] == "21EE042"
    assert shown["tables"][0]["rows"]["Power Factor"] == {"Without STATCOM": 0.8, "With STATCOM": 1.0}
    assert shown["steps"] == [{"step": "1", "at": shown["steps"][0]["at"], "text": "Open a new VI."}]


def test_export_csv_writes_each_table(notebook_file: Path, tmp_path: Path, capsys) -> None:
    out = tmp_path / "record.csv"
    assert main(["record", "export", "1", "--record", str(notebook_file), "--out", str(out)]) == 0
    written = sorted(tmp_path.glob("record_*.csv"))
    assert [p.name for p in written] == ["record_1_i_Inductive_Loading_100.csv", "record_2_B_Voltage_Regulation.csv"]
    lines = written[0].read_text(encoding="utf-8").splitlines()
    assert lines[0] == "# i. Inductive Loading = 100 %"
    table = list(csv.reader(lines[1:]))
    assert table[0] == ["Quantity", "Without STATCOM", "With STATCOM"]
    assert table[1:] == [[row, f"{a:.6g}", f"{b:.6g}"] for row, a, b in
                         zip(ROWS, [110.0, 1.62, 0.412, 0.309, 0.8], [110.0, 1.3, 0.41, 0.0, 1.0])]


def _pdf_pages(data: bytes) -> int:
    return len(re.findall(rb"/Type\s*/Page[^s]", data))


def test_export_pdf(notebook_file: Path, tmp_path: Path) -> None:
    out = tmp_path / "record.pdf"
    assert main(["record", "export", "1", "--record", str(notebook_file), "--out", str(out)]) == 0
    data = out.read_bytes()
    assert data.startswith(b"%PDF-") and _pdf_pages(data) == 1
    if shutil.which("pdftoppm"):  # render it as a reader would (poppler), where it is installed
        subprocess.run(["pdftoppm", "-png", "-r", "40", str(out), str(tmp_path / "page")], check=True)
        assert (tmp_path / "page-1.png").stat().st_size > 1000


@pytest.mark.parametrize("argv, message", [
    (["record", "show", "7"], "there is no record 7"),
    (["record", "export", "1", "--out", "x.txt"], "ending in .pdf"),
    (["record", "list", "--record", "{missing}"], "there is no notebook"),
    (["record", "list", "--record", "{foreign}"], "not a LabPanel notebook"),
])
def test_bad_input_is_one_line(notebook_file: Path, tmp_path: Path, argv, message) -> None:
    foreign = tmp_path / "photo.sqlite"
    foreign.write_bytes(b"\x89PNG\r\n\x1a\n" + bytes(100))
    argv = [a.format(missing=tmp_path / "none.sqlite", foreign=foreign) for a in argv]
    if "--record" not in argv:
        argv += ["--record", str(notebook_file)]
    result = subprocess.run([sys.executable, "-m", "labpanel", *argv], capture_output=True, text=True, cwd=tmp_path)
    assert result.returncode == 1
    assert result.stderr.count("\n") == 1 and message in result.stderr and "Traceback" not in result.stderr
    assert foreign.read_bytes().startswith(b"\x89PNG")  # refused, untouched
