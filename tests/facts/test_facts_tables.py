"""The manual's observation tables: headings as printed, "note down", both ends, CSV and plain-data round trips."""
import csv
import json

import pytest

from labpanel.engines.datafiles import DataFileError
from labpanel.engines.plants.facts import (ObservationSheet, RigParams, observation_sheets, procedure_readings,
                                           settings_for_mode, solve)
from labpanel.engines.plants.facts.tables import QUANTITIES

RIG1, RIG2 = RigParams.rig1(), RigParams.rig2()


def test_blank_pages_have_the_manuals_headings():
    sheets = observation_sheets(1)
    assert list(sheets) == ["STATCOM", "SSSC", "UPFC"]
    statcom = sheets["STATCOM"]
    assert [t.heading for t in statcom.tables] == ["i. Inductive Loading = _____%", "ii. Inductive Loading = _____%",
                                                   "iii. Inductive Loading = _____%"]
    assert statcom.tables[0].column_titles == ("Without STATCOM", "With STATCOM")
    assert QUANTITIES == ("Voltage (V)", "Current (A)", "Active Power (kW)", "Reactive Power (kVAR)", "Power Factor")
    assert statcom.tables[0].footer_lines() == ["Phase Angle of STATCOM = _____",
                                                "Reactive power supplied by STATCOM = _____ kVAR."]
    assert sheets["SSSC"].tables[0].column_titles == ("Without SSSC", "With SSSC")
    assert sheets["SSSC"].tables[0].footer_lines()[0] == "Amplitude of SSSC = _____"
    assert sheets["UPFC"].tables[2].footer_lines()[:2] == ["Phase Angle of STATCOM = _____", "Amplitude of SSSC = _____"]
    rig2 = observation_sheets(2)
    assert list(rig2) == ["STATCOM"]
    a = rig2["STATCOM"]
    assert a.title == "A) Power Factor Compensation" and len(a.tables) == 4
    assert a.tables[3].heading == "iv. Inductive Loading = _____%"
    assert [row.load_pct for row in a.regulation] == [100, 80, 60, 40]
    rows = a.csv_rows()
    assert ["B) Voltage Regulation"] in rows and ["Sending End Voltage = 110V."] in rows
    assert ["Inductive Loading", "Receiving End Voltage: Without STATCOM", "Receiving End Voltage: With STATCOM",
            "Voltage Regulation: Without STATCOM", "Voltage Regulation: With STATCOM"] in rows


def test_note_down_fills_both_ends_and_the_lines_under_the_table():
    sheet = ObservationSheet.blank(2)
    result = procedure_readings(RIG2, "STATCOM", 100)
    sheet.note_down(result.without, "without")
    table = sheet.note_down(result.with_, "with")
    assert table is sheet.tables[0] and table.heading == "i. Inductive Loading = 100%"
    assert [table.cell("without", "Sending end", k) for k in range(5)] == ["110.0", "1.36", "0.340", "0.292", "0.759 lag"]
    assert [table.cell("with", "Sending end", k) for k in range(5)] == ["110.0", "1.01", "0.333", "0.007", "1.000"]
    assert table.cell("without", "Receiving end", 0) == "81.3" and table.cell("with", "Receiving end", 0) == "90.6"
    assert table.footer_lines() == ["Phase Angle of STATCOM = -6°", "Reactive power supplied by STATCOM = 0.308 kVAR."]
    row = sheet.regulation[0]
    assert row.cells() == ("100%", "81.3 V", "90.6 V", "35.3 %", "21.4 %")
    # the next loading takes the next blank table; the same loading again overwrites its own
    second = sheet.note_down(procedure_readings(RIG2, "STATCOM", 60).without, "without")
    assert second is sheet.tables[1] and second.heading == "ii. Inductive Loading = 60%"
    again = solve(RIG2, result.with_.settings.replace(delta_st_deg=-5.0))
    assert sheet.note_down(again, "with") is sheet.tables[0]
    assert sheet.tables[0].footer["Phase Angle of STATCOM"] == -5.0


def test_capacitive_loading_gets_its_own_heading_g9():
    sheet = ObservationSheet.blank(1, "STATCOM")
    sheet.note_down(procedure_readings(RIG1, "STATCOM", 100).without, "without")
    cap = sheet.note_down(procedure_readings(RIG1, "STATCOM", 100, "RC").without, "without")
    assert cap.heading == "ii. Capacitive Loading = 100%"
    assert cap.cell("without", "Sending end", 4) == "0.970 lead"
    for load in (80, 60):
        sheet.note_down(procedure_readings(RIG1, "STATCOM", load).without, "without")
    assert sheet.tables[-1].heading == "iv. Inductive Loading = 60%"  # a fourth table when three are used


def test_sssc_and_upfc_lines():
    sssc = ObservationSheet.blank(1, "SSSC")
    sssc.note_down(procedure_readings(RIG1, "SSSC", 100).with_, "with")
    assert sssc.tables[0].footer_lines() == ["Amplitude of SSSC = 49.0 V", "Phase Angle of SSSC = 41.3°"]
    upfc = ObservationSheet.blank(1, "UPFC")
    upfc.note_down(procedure_readings(RIG1, "UPFC", 80).with_, "with")
    assert upfc.tables[0].footer_lines() == ["Phase Angle of STATCOM = -18°", "Amplitude of SSSC = 49.0 V",
                                             "Phase Angle of SSSC = 65.2°"]


def test_plain_data_round_trip_through_json():
    sheet = ObservationSheet.blank(2)
    for load in (100, 40):
        result = procedure_readings(RIG2, "STATCOM", load)
        sheet.note_down(result.without, "without")
        sheet.note_down(result.with_, "with")
    data = json.loads(json.dumps(sheet.to_dict()))
    assert ObservationSheet.from_dict(data) == sheet


def test_csv_export(tmp_path):
    sheet = ObservationSheet.blank(1, "STATCOM")
    result = procedure_readings(RIG1, "STATCOM", 100)
    sheet.note_down(result.without, "without")
    sheet.note_down(result.with_, "with")
    path = tmp_path / "statcom.csv"
    sheet.write_csv(path)
    with path.open(newline="", encoding="utf-8") as f:
        rows = list(csv.reader(f))
    assert rows == [[str(c) for c in row] for row in sheet.csv_rows()]
    assert ["i. Inductive Loading = 100%"] in rows
    assert ["Voltage (V)", "81.3", "107.5"] in rows and ["Power Factor", "0.800 lag", "0.996 lead"] in rows
    # a folder that does not exist: a message, and no file
    with pytest.raises(DataFileError, match="does not exist"):
        sheet.write_csv(tmp_path / "missing" / "x.csv")
    assert not (tmp_path / "missing").exists()


def test_bad_columns_and_devices_are_refused():
    sheet = ObservationSheet.blank(1)
    with pytest.raises(ValueError, match="'without' or 'with'"):
        sheet.note_down(solve(RIG1, settings_for_mode(RIG1, "none")), "after")
    with pytest.raises(ValueError, match="STATCOM experiment only"):
        ObservationSheet.blank(2, "SSSC")
