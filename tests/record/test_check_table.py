"""Check my table: typed values against the simulator's, within the meters' resolution."""
from __future__ import annotations

from labpanel.engines.record import Notebook
from labpanel.engines.record.check import check_table, resolution
from labpanel.engines.record.report import build_report


def test_a_typed_value_is_checked_against_the_reading_noted_for_that_cell(tmp_path) -> None:
    with Notebook.open(tmp_path / "nb.sqlite") as nb:
        rec = nb.start_record("labview_dc_motor", "DC motor")
        for row, value in (("Voltage (V)", 110.04), ("Current (A)", 1.362)):
            nb.add(rec.id, "cell", table_name="T", row_key=row, column_key="Without", value=value)
        nb.add(rec.id, "cell", table_name="T", row_key="Voltage (V)", column_key="Without", value=110.0, by_hand=True)
        nb.add(rec.id, "cell", table_name="T", row_key="Current (A)", column_key="Without", value=1.42, by_hand=True)
        nb.add(rec.id, "cell", table_name="T", row_key="Power Factor", column_key="Without", value=0.8, by_hand=True)
        report = build_report(nb, rec.id)
        checks = check_table(report.record, report.tables[0], nb.entries(rec.id, "cell"))
    by_row = {c.row: c for c in checks}
    assert by_row["Voltage (V)"].agrees is True  # 110.0 against 110.04: within the meter's 0.1 V
    assert by_row["Current (A)"].agrees is False and "1.362" in by_row["Current (A)"].message
    assert by_row["Power Factor"].agrees is None  # nothing noted, and a DC motor table has no simulator checker


def test_resolution_by_quantity() -> None:
    assert resolution("Sending end: Voltage (V)") == 0.1
    assert resolution("Receiving end: Current (A)") == 0.01
    assert resolution("Phase Angle of STATCOM") == 1.0
