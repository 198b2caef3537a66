"""`labpanel facts ...`: the steady readings of a FACTS bench setting, and the manual's tables.

    labpanel facts --rig {1,2} --mode {none,statcom,sssc,upfc} --load PCT --load-kind {RL,RC}
                   [--vs VOLTS] [--vdc VOLTS] [--m-st M] [--delta-st DEG] [--theta-se DEG] [--json]
    labpanel facts table --rig N [--load-kind RL|RC] [--loads 100,80,60] [--vdc V] [--m-st M] [--out FILE.csv] [--json]

Values are taken as text and checked here, so that every mistake is one line saying what is allowed.
"""
from __future__ import annotations

import argparse
import json
import math
import sys

from labpanel.app.errors import UserError

MODE_HELP = ("none = MCB 1 only; statcom = the STATCOM's breaker closed and running; sssc = the SSSC sequence "
             "done (MCB 1 off, MCB 2, 3, 5 on); upfc = both (sssc and upfc: rig 1)")
CONVERTER_NAMES = {"source": "source", "statcom": "STATCOM", "sssc": "SSSC"}
DC_LIMITS = (262.5, 400.0)  # the inverters' DC under/over-voltage protection (spec 7.2)


def add_parser(subparsers) -> None:
    p = subparsers.add_parser(
        "facts", help="readings of the FACTS benches (STATCOM, SSSC, UPFC) at a setting, or the manual's tables",
        description="Print the steady meter readings of a FACTS bench at one setting (V line-to-neutral, P and Q "
                    "three-phase totals, PF with lag/lead, powers 'supplied by' a converter positive into the "
                    "network), or with `table` the manual's observation tables as its procedures fill them.",
        epilog="Angles are degrees against the source inverter's voltage. Without --delta-st / --theta-se the "
               "angles are the ones the procedure tunes to (best power factor; V_R = V_S for the SSSC).")
    p.add_argument("action", nargs="?", metavar="table", help="print the observation tables instead of one setting")
    p.add_argument("--rig", metavar="{1,2}", help="rig 1 (FPGA kit: STATCOM at R, SSSC) or rig 2 (DSP kit: STATCOM at M)")
    p.add_argument("--mode", metavar="{none,statcom,sssc,upfc}", help=MODE_HELP)
    p.add_argument("--load", metavar="PCT", help="load bank, 0-150 %% of the 952.6 VA (PF 0.8) load")
    p.add_argument("--load-kind", metavar="{RL,RC}", default="RL", help="R-L (inductive, default) or R-C (capacitive)")
    p.add_argument("--vs", metavar="VOLTS", default="110", help="sending-end voltage L-N the source is set to "
                   "(default 110, the procedures' step 4)")
    p.add_argument("--vdc", metavar="VOLTS", default="300", help="the DC bus (default 300)")
    p.add_argument("--m-st", metavar="M", help="STATCOM modulation index, a fraction 0-1 (default: the procedure's, "
                   "0.95 on rig 1, 0.80 on rig 2)")
    p.add_argument("--delta-st", metavar="DEG", help="STATCOM angle, -180 to 180 (default: the procedure's best)")
    p.add_argument("--theta-se", metavar="DEG", help="SSSC angle, -180 to 180 (default: where V_R = V_S, from 90)")
    p.add_argument("--loads", metavar="PCT,PCT,...", help="table: the loadings (default 100,80,60 rig 1; "
                   "100,80,60,40 rig 2)")
    p.add_argument("--out", metavar="FILE.csv", help="table: also write the tables to this CSV file")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=lambda args: facts_command(args, p))


def facts_command(args: argparse.Namespace, parser: argparse.ArgumentParser) -> int:
    if args.action is None and args.rig is None and args.mode is None and args.load is None:
        parser.print_help()
        return 2
    if args.action not in (None, "table"):
        raise UserError(f"'{args.action}' is not a facts action; use `labpanel facts table --rig N`, or give "
                        "--rig, --mode and --load for one setting")
    rig = _rig(args.rig)
    if args.action == "table":
        return table_command(args, rig)
    return setting_command(args, rig)


# -- checking values -------------------------------------------------------------------------------
def _number(flag: str, text: str | None, allowed: str) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise UserError(f"{flag} '{text}' is not a number; give {allowed}") from None
    if not math.isfinite(value):
        raise UserError(f"{flag} {text} is not a finite number; give {allowed}")
    return value


def _in_range(flag: str, text: str | None, lo: float, hi: float, allowed: str) -> float:
    value = _number(flag, text, allowed)
    if not lo <= value <= hi:
        raise UserError(f"{flag} {text} is out of range; give {allowed}")
    return value


def _rig(text: str | None) -> int:
    if text is None:
        raise UserError("give the bench with --rig 1 (FPGA kit: STATCOM, SSSC, UPFC) or --rig 2 (DSP kit: midpoint "
                        "STATCOM)")
    if text.strip() not in ("1", "2"):
        raise UserError(f"--rig {text}: there are two FACTS benches; give --rig 1 or --rig 2")
    return int(text)


def _load_kind(text: str) -> str:
    kind = text.strip().upper()
    if kind not in ("RL", "RC"):
        raise UserError(f"--load-kind {text}: give RL (inductive) or RC (capacitive)")
    return kind


def _vdc(text: str) -> float:
    v = _number("--vdc", text, "the DC bus in volts, 262.5 to 400")
    lo, hi = DC_LIMITS
    if not lo <= v <= hi:
        side = "under" if v < lo else "over"
        raise UserError(f"--vdc {text}: at {v:g} V the inverters' DC {side}-voltage protection trips; give "
                        f"{lo:g} to {hi:g} V")
    return v


LOAD_ALLOWED = "a load from 0 to 150 % (the load bank's range)"
M_ALLOWED = "a modulation index from 0 to 1 (0.95 = 95 %)"
ANGLE_ALLOWED = "an angle in degrees from -180 to 180"


# -- one setting --------------------------------------------------------------------------------------
def setting_command(args: argparse.Namespace, rig: int) -> int:
    from labpanel.engines.plants.facts import (MODES, SourceLimit, best_statcom_angle, for_rig, network_for,
                                               sending_voltage_index, settings_for_mode, sssc_crossing_angle)

    if args.mode is None:
        raise UserError(f"give --mode: one of {', '.join(MODES)} ({MODE_HELP})")
    mode = args.mode.strip().lower()
    if mode not in MODES:
        raise UserError(f"--mode {args.mode} is not a mode; give one of {', '.join(MODES)} ({MODE_HELP})")
    if args.load is None:
        raise UserError(f"give --load PCT: {LOAD_ALLOWED}")
    load = _in_range("--load", args.load, 0.0, 150.0, LOAD_ALLOWED)
    kind = _load_kind(args.load_kind)
    v_dc = _vdc(args.vdc)
    vs = _in_range("--vs", args.vs, 0.0, 200.0, "the sending-end voltage line-to-neutral in volts, 0 to 200 "
                   "(the procedures set 110)")
    params = for_rig(rig)
    if mode in ("sssc", "upfc") and not params.has_sssc:
        raise UserError(f"--mode {mode}: rig 2 has no SSSC; modes sssc and upfc are rig 1's (use --rig 1)")
    m_st = params.default_m_st if args.m_st is None else _in_range("--m-st", args.m_st, 0.0, 1.0, M_ALLOWED)
    notes: list[str] = []
    s = settings_for_mode(params, mode, load_pct=load, load_kind=kind, v_dc=v_dc,
                          m_st=m_st if mode in ("statcom", "upfc") else 0.0)
    if args.m_st is not None and mode in ("none", "sssc"):
        notes.append(f"--m-st is not used in mode {mode}: the STATCOM is not connected")
    try:
        s = s.replace(m_src=sending_voltage_index(params, settings_for_mode(params, "none", load_pct=load,
                                                                            load_kind=kind, v_dc=v_dc), vs))
    except SourceLimit as exc:
        s = s.replace(m_src=1.0)
        notes.append(f"{exc}; the source runs at m = 100 %")
    if mode in ("statcom", "upfc"):
        if args.delta_st is not None:
            s = s.replace(delta_st_deg=_in_range("--delta-st", args.delta_st, -180.0, 180.0, ANGLE_ALLOWED))
        else:
            s = s.replace(delta_st_deg=best_statcom_angle(params, s.replace(sssc_running=False,
                                                                            closed=s.closed | {params.breakers.bypass})))
    if mode in ("sssc", "upfc"):
        if args.theta_se is not None:
            s = s.replace(theta_se_deg=_in_range("--theta-se", args.theta_se, -180.0, 180.0, ANGLE_ALLOWED))
        else:
            theta = sssc_crossing_angle(params, s)
            if theta is None:
                notes.append("no SSSC angle brings V_R to V_S here; shown at the reset angle 90°")
            else:
                s = s.replace(theta_se_deg=theta)
    r = network_for(params).solve(s)
    notes.extend(_protection_notes(r))
    if args.json:
        print(json.dumps(r.as_dict(), indent=2))
        for note in notes:
            print(f"note: {note}", file=sys.stderr)
    else:
        print(readable(r, rig, mode))
        for note in notes:
            print(f"note: {note}")
    return 0


def _protection_notes(r) -> list[str]:
    from labpanel.engines.plants.facts import ConverterLimits

    lim = ConverterLimits()
    notes = [w.text for w in r.warnings]
    for name, current in r.converter_currents.items():
        if current > lim.overcurrent_a:
            notes.append(f"the {CONVERTER_NAMES[name]} inverter carries {current:.2f} A, above its {lim.overcurrent_a:g} A "
                         "protection: on the bench it trips within 20 ms")
    return notes


def readable(r, rig: int, mode: str) -> str:
    s = r.settings
    kind = "R-L" if s.load_kind == "RL" else "R-C"
    lines = [f"Rig {rig}, mode {mode}, {kind} load {s.load_pct:g} %, V_dc {s.v_dc:g} V (source m = "
             f"{s.m_src * 100:.1f} %)", ""]
    head = ["", "V (L-N)", "I (A)", "P (kW)", "Q (kVAR)", "PF"]
    rows = [head]
    for name, end in (("Sending end", r.sending), ("Receiving end", r.receiving)):
        rows.append([name, f"{end.V:.1f}", f"{end.I:.2f}", f"{end.P_kW:.3f}", f"{end.Q_kVAR:.3f}",
                     end.pf_text + (" (reverse power)" if end.reverse_power else "")])
    widths = [max(len(row[k]) for row in rows) for k in range(len(head))]
    lines += ["  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in rows]
    lines.append("")
    st = r.statcom
    if st.connected:
        lines.append(f"STATCOM: I {st.I:.2f} A, supplies P {st.P_kW:.3f} kW and Q {st.Q_kVAR:.3f} kVAR; angle "
                     f"{st.angle_deg:g}°, m {st.m * 100:.1f} % (EMF {st.emf_V:.1f} V)")
    else:
        lines.append("STATCOM: not connected")
    se = r.sssc
    if se.state == "injecting":
        lines.append(f"SSSC: amplitude {se.amplitude_V:.1f} V at {se.angle_deg:.1f}° ({se.angle_to_current_deg:.1f}° "
                     f"from the line current), supplies P {se.P_kW:.3f} kW and Q {se.Q_kVAR:.3f} kVAR")
    elif rig == 1:
        lines.append(f"SSSC: series transformer {se.state}")
    lines.append(f"Midpoint voltage: {r.v_midpoint:.1f} V")
    if math.isnan(r.voltage_regulation_pct):
        lines.append("Voltage regulation: --- (no receiving-end voltage)")
    else:
        lines.append(f"Voltage regulation: {r.voltage_regulation_pct:.1f} % ((V_S - V_R) / V_R; textbook "
                     f"(V_S/|A| - V_R) / V_R: {r.textbook_regulation_pct:.1f} %)")
    return "\n".join(lines)


# -- the manual's tables ------------------------------------------------------------------------------
def table_command(args: argparse.Namespace, rig: int) -> int:
    from labpanel.engines.datafiles import DataFileError
    from labpanel.engines.plants.facts import for_rig, procedure_readings
    from labpanel.engines.plants.facts.tables import observation_sheets

    kind = _load_kind(args.load_kind)
    v_dc = _vdc(args.vdc)
    params = for_rig(rig)
    m_st = None if args.m_st is None else _in_range("--m-st", args.m_st, 0.0, 1.0, M_ALLOWED)
    loads = _loads(args.loads, rig)
    if args.mode is not None or args.delta_st is not None or args.theta_se is not None:
        raise UserError("`facts table` runs the procedures, which tune the angles themselves; drop --mode, "
                        "--delta-st and --theta-se (or leave out `table` for one setting)")
    sheets = observation_sheets(rig)
    notes = []
    for device, sheet in sheets.items():
        for load in loads:
            result = procedure_readings(params, device, load, kind, v_dc=v_dc, m_st=m_st)
            sheet.note_down(result.without, "without")
            if result.with_ is not None:
                sheet.note_down(result.with_, "with")
            else:
                notes.append(f"{device} at {load:g} %: {result.note}")
    if args.out:
        if not args.out.lower().endswith(".csv"):
            raise UserError(f"--out {args.out}: the tables are written as CSV; give a file name ending in .csv")
        text = "\n".join(sheet.csv_text() for sheet in sheets.values())
        from labpanel.engines.datafiles import write_text_atomic

        try:
            write_text_atomic(args.out, text)
        except DataFileError as exc:
            raise UserError(str(exc)) from None
    if args.json:
        print(json.dumps({device: sheet.to_dict() for device, sheet in sheets.items()}, indent=2))
    else:
        word = "Inductive" if kind == "RL" else "Capacitive"
        print(f"Rig {rig}: observation tables, {word} loading, V_S = 110 V, V_dc = {v_dc:g} V\n")
        for sheet in sheets.values():
            print(sheet.text())
    for note in notes:
        print(f"note: {note}", file=sys.stderr if args.json else sys.stdout)
    return 0


def _loads(text: str | None, rig: int) -> list[float]:
    if text is None:
        return [100.0, 80.0, 60.0, 40.0] if rig == 2 else [100.0, 80.0, 60.0]
    loads = [_in_range("--loads", part.strip(), 0.0, 150.0, "loads from 0 to 150 %, separated by commas "
                       "(such as 100,80,60)") for part in text.split(",") if part.strip()]
    if not loads or any(x <= 0 for x in loads):
        raise UserError(f"--loads {text}: give loads above 0 and up to 150 %, separated by commas (such as 100,80,60)")
    return loads
