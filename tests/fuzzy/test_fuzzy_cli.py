"""`labpanel fis eval FILE.fis X1 [X2 ...]`."""
from pathlib import Path

import pytest

from labpanel.app.cli import main

TIPPER = Path(__file__).with_name("data") / "tipper.fis"


def test_prints_one_line_per_output(capsys):
    assert main(["fis", "eval", str(TIPPER), "2", "1"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert len(out) == 1
    name, value = out[0].split(" = ")
    assert name == "tip" and round(float(value), 4) == 7.0169


def test_notes_clipping_and_no_rule_fired(capsys, tmp_path):
    assert main(["fis", "eval", str(TIPPER), "-1", "12"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith("tip = ")
    assert "note: input service = -1 is outside its range [0 10]; it was clipped to 0" in lines[1]
    assert "note: input food = 12 is outside its range [0 10]; it was clipped to 10" in lines[2]
    # a system whose only rule cannot fire at the given input
    text = TIPPER.read_text().split("[Rules]")[0] + "[Rules]\n2 0, 2 (1) : 1\n"
    text = text.replace("NumRules=3", "NumRules=1").replace("'gaussmf',[1.5 5]", "'trimf',[4 5 6]")
    path = tmp_path / "one.fis"
    path.write_text(text)
    assert main(["fis", "eval", str(path), "0", "5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines == ["tip = 15", "note: no rule fired for output tip; it is the midpoint of its range [0 30], "
                                  "as MATLAB does"]


def test_samples_option(capsys):
    assert main(["fis", "eval", "--samples", "50", str(TIPPER), "2", "1"]) == 0
    value = float(capsys.readouterr().out.split(" = ")[1])
    assert value != pytest.approx(7.016879, abs=1e-6)


@pytest.mark.parametrize("args, message", [
    (["2"], "has 2 input(s) (service, food) but 1 value(s) were given"),
    (["2", "abc"], "input 2 'abc' is not a finite number"),
    (["2", "nan"], "input 2 'nan' is not a finite number"),
])
def test_bad_values_are_one_line_errors(capsys, args, message):
    assert main(["fis", "eval", str(TIPPER), *args]) == 1
    err = capsys.readouterr().err
    assert err.startswith("labpanel: error: ") and message in err and len(err.strip().splitlines()) == 1


def test_bad_files_give_the_line_numbered_message(capsys, tmp_path):
    bad = tmp_path / "bad.fis"
    bad.write_text(TIPPER.read_text().replace("'trimf',[10 15 20]", "'trimf',[15 10 20]"))
    assert main(["fis", "eval", str(bad), "1", "2"]) == 1
    err = capsys.readouterr().err.strip()
    assert err == (f"labpanel: error: {bad}, line 34: MF2 'average' of output 1 'tip': trimf needs a <= b <= c, "
                   "got [15 10 20] (a > b); put the parameters in increasing order")
    assert main(["fis", "eval", str(tmp_path / "none.fis"), "1"]) == 1
    assert "does not exist; check the path" in capsys.readouterr().err
