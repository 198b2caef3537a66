"""`labpanel facts` and `labpanel mcb` as typed: the issue's JSON keys, the spec's numbers, one-line errors."""
import json

import pytest

from labpanel.app.cli import main


def run(args, capsys):
    code = main(args)
    out, err = capsys.readouterr()
    return code, out, err


KEYS = {"sending": {"V", "I", "P_kW", "Q_kVAR", "PF"}, "receiving": {"V", "I", "P_kW", "Q_kVAR", "PF"},
        "statcom": {"I", "P_kW", "Q_kVAR", "angle_deg", "m"}, "sssc": {"amplitude_V", "angle_deg", "P_kW", "Q_kVAR"}}


def facts_json(capsys, *args):
    code, out, err = run(["facts", *args, "--json"], capsys)
    assert code == 0, err
    data = json.loads(out)
    assert set(data) == set(KEYS) | {"voltage_regulation_pct"}
    for key, inner in KEYS.items():
        assert set(data[key]) == inner
    return data


def test_rig2_statcom_json(capsys):
    d = facts_json(capsys, "--rig", "2", "--mode", "statcom", "--load", "100", "--load-kind", "RL")
    assert d["sending"]["V"] == pytest.approx(110.0, abs=0.05) and d["sending"]["PF"] == pytest.approx(1.0, abs=1e-3)
    assert d["receiving"]["V"] == pytest.approx(90.6, abs=0.05)
    assert d["statcom"]["angle_deg"] == -6 and d["statcom"]["m"] == 0.8
    assert d["statcom"]["Q_kVAR"] == pytest.approx(0.308, abs=1e-3)
    assert d["voltage_regulation_pct"] == pytest.approx(21.4, abs=0.05)


def test_rig1_given_angle_and_index(capsys):
    d = facts_json(capsys, "--rig", "1", "--mode", "statcom", "--load", "100", "--load-kind", "RL", "--m-st", "0.95",
                   "--delta-st", "-17")
    assert d["sending"]["Q_kVAR"] == pytest.approx(-0.042, abs=1e-3)  # leading: Q < 0
    assert d["receiving"]["V"] == pytest.approx(107.5, abs=0.05)


def test_none_and_sssc_modes(capsys):
    d = facts_json(capsys, "--rig", "1", "--mode", "none", "--load", "80", "--load-kind", "RC")
    assert d["sending"]["I"] == pytest.approx(2.28, abs=0.005) and d["statcom"]["I"] == 0.0
    assert d["sssc"]["amplitude_V"] == 0.0 and d["voltage_regulation_pct"] == pytest.approx(-15.2, abs=0.05)
    d = facts_json(capsys, "--rig", "1", "--mode", "sssc", "--load", "100", "--load-kind", "RL")
    assert d["sssc"]["amplitude_V"] == pytest.approx(49.0, abs=0.05) and d["sssc"]["angle_deg"] == pytest.approx(41.3, abs=0.05)
    assert d["receiving"]["V"] == pytest.approx(110.0, abs=0.05)
    d = facts_json(capsys, "--rig", "1", "--mode", "upfc", "--load", "60", "--load-kind", "RL")
    assert d["statcom"]["angle_deg"] == -19 and d["sssc"]["angle_deg"] == pytest.approx(72.8, abs=0.05)


def test_vs_and_vdc(capsys):
    d = facts_json(capsys, "--rig", "1", "--mode", "none", "--load", "100", "--load-kind", "RL", "--vs", "100",
                   "--vdc", "340")
    assert d["sending"]["V"] == pytest.approx(100.0, abs=1e-6)


def test_readable_output(capsys):
    code, out, _ = run(["facts", "--rig", "2", "--mode", "statcom", "--load", "100", "--load-kind", "RL"], capsys)
    assert code == 0
    assert "Sending end    110.0    1.01   0.333" in out and "0.800 lag" in out
    assert "STATCOM: I 0.99 A" in out and "Voltage regulation: 21.4 %" in out


@pytest.mark.parametrize("args, says", [
    (["--load", "-5"], "0 to 150 %"),
    (["--load", "500"], "0 to 150 %"),
    (["--load", "abc"], "'abc' is not a number"),
    (["--load", "nan"], "not a finite number"),
    (["--m-st", "1.5"], "from 0 to 1"),
    (["--mode", "turbo"], "none, statcom, sssc, upfc"),
    (["--load-kind", "RX"], "RL (inductive) or RC"),
    (["--rig", "3"], "--rig 1 or --rig 2"),
    (["--vdc", "250"], "262.5 to 400 V"),
    (["--delta-st", "400"], "-180 to 180"),
    (["--vs", "ten"], "not a number"),
])
def test_bad_input_is_one_line_saying_what_is_allowed(args, says, capsys):
    base = {"--rig": "1", "--mode": "statcom", "--load": "100", "--load-kind": "RL"}
    for flag, value in zip(args[::2], args[1::2]):
        base[flag] = value
    argv = ["facts"] + [x for pair in base.items() for x in pair]
    code, out, err = run(argv, capsys)
    assert code != 0 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("labpanel: error: ") and says in lines[0]
    assert "Traceback" not in err


def test_rig2_has_no_sssc(capsys):
    code, _, err = run(["facts", "--rig", "2", "--mode", "upfc", "--load", "100"], capsys)
    assert code == 1 and "rig 2 has no SSSC" in err and len(err.strip().splitlines()) == 1


def test_facts_table_rig2(capsys, tmp_path):
    out_csv = tmp_path / "rig2.csv"
    code, out, err = run(["facts", "table", "--rig", "2", "--out", str(out_csv)], capsys)
    assert code == 0, err
    for text in ("A) Power Factor Compensation", "i. Inductive Loading = 100%", "iv. Inductive Loading = 40%",
                 "Phase Angle of STATCOM = -22°", "B) Voltage Regulation", "Sending End Voltage = 110V."):
        assert text in out
    assert "81.3 V" in out and "21.4 %" in out
    assert "i. Inductive Loading = 100%" in out_csv.read_text(encoding="utf-8")


def test_facts_table_rig1_capacitive_json(capsys):
    code, out, err = run(["facts", "table", "--rig", "1", "--load-kind", "RC", "--json"], capsys)
    assert code == 0
    data = json.loads(out)
    assert set(data) == {"STATCOM", "SSSC", "UPFC"}
    assert data["SSSC"]["tables"][0]["load_kind"] == "RC"
    assert "UPFC at 100 %" in err  # the SSSC cannot equalise the voltages there (spec 6.6)


@pytest.mark.parametrize("current, expected", [(3.39, None), (4.35, 65.1), (7.65, 12.0), (15.0, 2.8), (30.0, 0.01)])
def test_mcb_json(current, expected, capsys):
    code, out, _ = run(["mcb", "--rating", "3", "--curve", "C", "--current", str(current), "--json"], capsys)
    assert code == 0
    t = json.loads(out)["trip_time_s"]
    assert t is None if expected is None else t == pytest.approx(expected, abs=0.05)


def test_mcb_dc_and_readable(capsys):
    code, out, _ = run(["mcb", "--rating", "10", "--curve", "C", "--current", "100", "--dc"], capsys)
    assert code == 0 and "thermal" in out  # 10 In is below the DC release (10.6 In)
    code, out, _ = run(["mcb", "--rating", "10", "--current", "100"], capsys)
    assert "0.01 s (magnetic)" in out


@pytest.mark.parametrize("args, says", [(["--rating", "0", "--current", "3"], "above 0"),
                                        (["--rating", "3", "--current", "-1"], "0 or more"),
                                        (["--rating", "3", "--current", "x"], "not a number"),
                                        (["--rating", "3", "--curve", "K", "--current", "3"], "B, C or D"),
                                        (["--current", "3"], "give --rating")])
def test_mcb_bad_input(args, says, capsys):
    code, out, err = run(["mcb", *args], capsys)
    assert code == 1 and out == "" and len(err.strip().splitlines()) == 1 and says in err


def test_facts_table_loads_and_its_mistakes(capsys):
    code, out, _ = run(["facts", "table", "--rig", "1", "--loads", "90,50"], capsys)
    assert code == 0 and "i. Inductive Loading = 90%" in out and "ii. Inductive Loading = 50%" in out
    assert "iii. Inductive Loading = _____%" in out  # the third table stays blank
    for args, says in ((["--loads", "90,x"], "not a number"), (["--loads", "0"], "above 0"),
                       (["--mode", "statcom"], "tune the angles themselves"), (["--rig", "7"], "--rig 1 or --rig 2")):
        base = {"--rig": "1"}
        base.update(dict(zip(args[::2], args[1::2])))
        code, out, err = run(["facts", "table"] + [x for pair in base.items() for x in pair], capsys)
        assert code == 1 and out == "" and len(err.strip().splitlines()) == 1 and says in err, err
    code, _, err = run(["facts", "tables", "--rig", "1"], capsys)
    assert code == 1 and "facts table" in err


def test_no_load_and_dead_line_print_nulls(capsys):
    d = facts_json(capsys, "--rig", "1", "--mode", "none", "--load", "0")
    assert d["receiving"]["I"] == 0.0 and d["receiving"]["PF"] is None  # no current: the meter shows ---
    assert d["receiving"]["V"] == pytest.approx(115.66, abs=0.01)  # the Ferranti rise of spec 6.1
    assert d["sending"]["Q_kVAR"] == pytest.approx(-0.147, abs=0.001)  # G4: line charging 147 var, leading
    assert d["voltage_regulation_pct"] == pytest.approx((110 - 115.66) / 115.66 * 100, abs=0.01)
