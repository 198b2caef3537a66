"""The FACTS benches' procedures in their windows: a Procedure pane fed by the simulated bench, and
every "Note down" of the observation tables written into the lab notebook at once.

Rig 1 offers its three procedures (STATCOM, SSSC, UPFC) in the pane's choice; rig 2 has the midpoint
STATCOM's steps 9-20. The checks read the bench's snapshot and which columns of the loading's table
have been noted (`FactsWork`).
"""
from __future__ import annotations

from pathlib import Path

from labpanel.app.procedure_session import ProcedureSession


def noted_columns(window) -> frozenset[str]:
    """The columns ("without", "with") of the current sheet's table for the load set now."""
    snapshot = window.bench.snapshot()
    for table in window.current_sheet().tables:
        if table.load_pct is not None and abs(table.load_pct - snapshot.load_pct) < 1e-9 \
                and table.load_kind == snapshot.load_kind:
            return frozenset(table.values)
    return frozenset()


def table_values(table, column: str) -> dict[str, float]:
    """One column of a FACTS loading table as notebook cells: 'Sending end: Voltage (V)' -> value."""
    from labpanel.engines.plants.facts.tables import ENDS, QUANTITIES

    out: dict[str, float] = {}
    for end in ENDS:
        values = table.values.get(column, {}).get(end)
        if values is None:
            continue
        for quantity, value in zip(QUANTITIES, (values.V, values.I, values.P_kW, values.Q_kVAR, values.PF)):
            if value is not None:
                out[f"{end}: {quantity}"] = float(value)
    for name, value in (table.footer or {}).items() if column == "with" else ():
        if value is not None:
            out[name] = float(value)
    return out


def facts_session(window, notebook_path: str | Path | None = None) -> ProcedureSession:
    """Follow the rig's procedure in `window` (a FactsBenchWindow)."""
    from labpanel.hardware.procedures.facts import MIDPOINT_STATCOM, SSSC, STATCOM, UPFC, FactsWork

    choices = (STATCOM, SSSC, UPFC) if window.rig == 1 else (MIDPOINT_STATCOM,)
    session = ProcedureSession(
        choices[0], notebook_path=notebook_path, alternatives=choices if len(choices) > 1 else (),
        snapshot=lambda: FactsWork(window.bench.snapshot(), window.bench.params, noted_columns(window)),
        follow_vi_windows=False, can_note=False, parent=window)
    session.attach(window)

    def noted(column: str, table) -> None:
        s = window.bench.snapshot()
        session.note_table(table.heading, table.column_titles[0 if column == "without" else 1],
                           table_values(table, column),
                           settings={"rig": window.rig, "load_pct": s.load_pct, "load_kind": s.load_kind,
                                     "m_src": s.kit.m_src, "m_st": s.kit.m_st, "delta_st_deg": s.kit.delta_st_deg,
                                     "theta_se_deg": s.kit.theta_se_deg, "v_dc": s.dc_voltage,
                                     "mcbs": {b.number: b.handle for b in s.breakers}})
    window.notedDown.connect(noted)
    session.refresh()
    return session
