"""`labpanel microgrid pv|charger|wind|charge`: the hybrid microgrid's models from the command line.

    labpanel microgrid pv --panels 4 --irradiance 1000 --cell-temp 25 --json
    labpanel microgrid charger --panels 4 --irradiance 1000 --cell-temp 25 --battery-voltage 330 --duty 0.48
    labpanel microgrid wind --wind-speed 10.63
    labpanel microgrid charge --panels 4 --irradiance 1000 --soc 0.5 --hours 12 --out charge.csv
"""
from __future__ import annotations

import argparse
import csv
import io
import json
import math
import sys
from pathlib import Path

from labpanel.app.errors import UserError

MAX_PANELS = 25  # the rig's modules; the wiring panel groups them in 5 panels of 90 V
MAX_HOURS = 72.0
MAX_ROWS = 1_000_000


def add_parser(subparsers) -> None:
    parser = subparsers.add_parser(
        "microgrid", help="the hybrid microgrid: PV array, charger, wind chain, a charging session",
        description="The hybrid microgrid's models (lab manual 'Hybrid microgrid setup' and 'For Battery "
                    "Charging'; physics in rigs/SPEC.md section 5). A panel is the wiring panel's 90-V panel "
                    "(200 W at STC).")
    actions = parser.add_subparsers(dest="microgrid_action", metavar="ACTION")

    pv = actions.add_parser("pv", help="the maximum power point, Voc and Isc of N panels in series",
                            description="The PV string of N 90-V panels in series at an irradiance and cell "
                                        "temperature: its maximum power point, open-circuit voltage and "
                                        "short-circuit current.")
    _array_options(pv)
    pv.add_argument("--json", action="store_true", help='print {"mpp": {"V", "I", "P_W"}, "voc_V", "isc_A"}')
    pv.set_defaults(func=run_pv)

    ch = actions.add_parser("charger", help="the charger's steady operating point at a duty ratio",
                            description="Where the PV string settles with the charger's PWM at duty D into a "
                                        "battery held at a voltage: V_in = V_bat·(1 − D)/D, η = 0.95.")
    _array_options(ch)
    ch.add_argument("--battery-voltage", required=True, metavar="V", help="the bank's voltage (V), e.g. 330")
    ch.add_argument("--duty", required=True, metavar="D", help="the PWM duty ratio as a fraction, 0 to 0.95")
    ch.add_argument("--json", action="store_true",
                    help='print {"pv": {"V", "I", "P_W"}, "battery": {"V", "I"}, "dc_rail_V"}')
    ch.set_defaults(func=run_charger)

    wd = actions.add_parser("wind", help="the wind chain at its maximum power point",
                            description="The wind simulator's turbine, PMSG, rectifier and boost at the "
                                        "maximum DC power for a wind speed.")
    wd.add_argument("--wind-speed", required=True, metavar="V", help="wind speed (m/s), 0 to 14")
    wd.add_argument("--json", action="store_true",
                    help='print {"rotor_rpm", "tip_speed_ratio", "Cp", "P_aero_W", "P_dc_W", "V_dc"}')
    wd.set_defaults(func=run_wind)

    cg = actions.add_parser("charge", help="simulate a charging session and write it to a CSV",
                            description="Charge the 300 V, 42 Ah bank from N panels in series through the "
                                        "charger (MPPT on unless --duty is given) for H hours, in the loop's "
                                        "0.05 s steps, and write t, state of charge, bank voltage, charging "
                                        "current, PV power and charging stage to FILE.csv.")
    cg.add_argument("--panels", required=True, metavar="N", help="panels in series (1 to 25)")
    cg.add_argument("--irradiance", required=True, metavar="G", help="irradiance on the panels (W/m²)")
    temp = cg.add_mutually_exclusive_group()
    temp.add_argument("--cell-temp", metavar="T", help="cell temperature (°C); 25 unless --ambient is given")
    temp.add_argument("--ambient", metavar="T", help="ambient temperature (°C): cells by the NOCT rule")
    cg.add_argument("--soc", required=True, metavar="S", help="starting state of charge, a fraction 0 to 1")
    cg.add_argument("--hours", required=True, metavar="H", help="how long to charge (hours)")
    cg.add_argument("--out", required=True, metavar="FILE.csv", help="where to write the session")
    cg.add_argument("--wind-speed", default="0", metavar="V", help="the wind chain too, at this wind (m/s)")
    cg.add_argument("--duty", metavar="D", help="a fixed PWM duty instead of the MPPT (fraction, 0 to 0.95)")
    cg.add_argument("--every", default="60", metavar="SECONDS", help="one CSV row per this many seconds (60)")
    cg.set_defaults(func=run_charge)
    parser.set_defaults(func=lambda args: _usage(parser))


def _usage(parser: argparse.ArgumentParser) -> int:
    parser.print_help()
    return 2


def _array_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--panels", required=True, metavar="N", help="panels in series (1 to 25)")
    parser.add_argument("--parallel", default="1", metavar="P", help="identical strings in parallel (1)")
    parser.add_argument("--irradiance", required=True, metavar="G", help="irradiance (W/m²), e.g. 1000")
    parser.add_argument("--cell-temp", required=True, metavar="T", help="cell temperature (°C), e.g. 25")


# ---- reading the numbers the user typed ----------------------------------------------------------

def _number(option: str, text: str, lo: float, hi: float, what: str, example: str) -> float:
    try:
        value = float(text)
    except (TypeError, ValueError):
        raise UserError(f"{option} {text!r} is not a number; give {what}, e.g. {option} {example}") from None
    if not math.isfinite(value) or not lo <= value <= hi:
        raise UserError(f"{option} {text} is outside {lo:g} to {hi:g}; give {what}, e.g. {option} {example}")
    return value


def _count(option: str, text: str, hi: int, what: str, example: str) -> int:
    try:
        value = int(text)
    except (TypeError, ValueError):
        raise UserError(f"{option} {text!r} is not a whole number; give {what}, e.g. {option} {example}") from None
    if not 1 <= value <= hi:
        raise UserError(f"{option} {value} is outside 1 to {hi}; give {what}, e.g. {option} {example}")
    return value


def _array(args):
    from labpanel.engines.plants.microgrid.pv import PanelConditions, PVArray

    n = _count("--panels", args.panels, MAX_PANELS, "the number of 90-V panels in series", "4")
    parallel = _count("--parallel", args.parallel, MAX_PANELS, "the number of strings in parallel", "1")
    if n * parallel > MAX_PANELS:
        raise UserError(f"{n} × {parallel} panels is more than the rig's {MAX_PANELS}; use fewer")
    g = _number("--irradiance", args.irradiance, 0.0, 1500.0, "the irradiance in W/m² (0 to 1500)", "1000")
    t = _number("--cell-temp", args.cell_temp, -40.0, 100.0, "the cell temperature in °C", "25")
    return PVArray.uniform(n, parallel, PanelConditions(g, t))


def _print_json(data) -> None:
    print(json.dumps(data, indent=2))


# ---- the actions ---------------------------------------------------------------------------------

def run_pv(args) -> int:
    from labpanel.engines.plants.microgrid.charger import CHARGER

    array = _array(args)
    mpp, voc, isc = array.mpp(), array.voc(), array.isc()
    data = {"mpp": {"V": mpp.v, "I": mpp.i, "P_W": mpp.p}, "voc_V": voc, "isc_A": isc,
            "above_charger_input_limit": voc > CHARGER.input_limit}
    if args.json:
        _print_json(data)
        return 0
    print(f"maximum power point  {mpp.v:8.2f} V × {mpp.i:.4f} A = {mpp.p:8.2f} W")
    print(f"open-circuit voltage {voc:8.2f} V")
    print(f"short-circuit current {isc:7.4f} A")
    if voc > CHARGER.input_limit:
        print(f"note: Voc is above the charger's {CHARGER.input_limit:g} V input limit: its input-overvoltage "
              "protection would trip; patch fewer panels in series")
    return 0


def run_charger(args) -> int:
    from labpanel.engines.plants.microgrid.charger import CHARGER, steady_point

    array = _array(args)
    v_bat = _number("--battery-voltage", args.battery_voltage, 1.0, 1000.0, "the bank's voltage in volts", "330")
    duty = _number("--duty", args.duty, 0.0, CHARGER.duty_max, "the duty ratio as a fraction", "0.48")
    point = steady_point(array, v_bat, duty)
    if args.json:
        _print_json(point.as_dict())
        return 0
    print(f"PV        {point.pv.v:8.2f} V  {point.pv.i:7.4f} A  {point.pv.p:8.2f} W")
    print(f"battery   {point.battery_v:8.2f} V  {point.battery_i:7.4f} A")
    print(f"DC rail   {point.dc_rail_v:8.2f} V")
    if point.trip:
        print(f"protection: {point.trip.message}")
    elif point.current_limited:
        print(f"note: the charger holds the current at its {CHARGER.current_limit:g} A limit")
    return 0


def run_wind(args) -> int:
    from labpanel.engines.plants.microgrid.wind import WIND, wind_mpp

    v = _number("--wind-speed", args.wind_speed, 0.0, WIND.knob_max, "the wind speed in m/s (the wind "
                f"simulator's 0 to {WIND.knob_max:g})", "10")
    point = wind_mpp(v)
    if args.json:
        _print_json(point.as_dict())
        return 0
    print(f"rotor            {point.rotor_rpm:8.1f} rpm (tip-speed ratio {point.tip_speed_ratio:.2f}, Cp {point.cp:.3f})")
    print(f"shaft power      {point.p_aero:8.1f} W")
    print(f"rectifier        {point.v_dc:8.2f} V  {point.i_dc:6.2f} A  {point.p_dc:8.1f} W")
    print(f"boost to 360 V   D = {point.boost_duty:.3f}, {point.p_out:.1f} W out")
    if point.boost_at_limit:
        print(f"note: the boost needs D = {point.boost_duty:.3f} > {WIND.d_max:g} here, so in the rig it runs at "
              f"D = {WIND.d_max:g} below this maximum power point")
    return 0


def run_charge(args) -> int:
    import numpy as np

    from labpanel.engines.datafiles import DataFileError, atomic_target
    from labpanel.engines.plants.microgrid import kernel as k
    from labpanel.engines.plants.microgrid.charger import CHARGER, Stage
    from labpanel.engines.plants.microgrid.model import MicrogridModel
    from labpanel.engines.plants.microgrid.pv import PanelConditions, PVArray, cell_temperature
    from labpanel.engines.plants.microgrid.wind import WIND

    n = _count("--panels", args.panels, MAX_PANELS, "the number of 90-V panels in series", "4")
    g = _number("--irradiance", args.irradiance, 0.0, 1500.0, "the irradiance in W/m² (0 to 1500)", "1000")
    if args.ambient is not None:
        cell = cell_temperature(g, _number("--ambient", args.ambient, -40.0, 60.0, "the ambient temperature in °C", "30"))
    else:
        cell = _number("--cell-temp", args.cell_temp or "25", -40.0, 100.0, "the cell temperature in °C", "25")
    soc = _number("--soc", args.soc, 0.0, 1.0, "the starting state of charge as a fraction (0.5 is 50 %)", "0.5")
    hours = _number("--hours", args.hours, 1e-3, MAX_HOURS, f"the session's length in hours (up to {MAX_HOURS:g})", "12")
    wind = _number("--wind-speed", args.wind_speed, 0.0, WIND.knob_max, "the wind speed in m/s", "10")
    every = _number("--every", args.every, 0.05, 3600.0, "the seconds between CSV rows", "60")
    duty = None if args.duty is None else _number("--duty", args.duty, 0.01, CHARGER.duty_max,
                                                  "the PWM duty ratio as a fraction", "0.48")
    if hours * 3600.0 / every > MAX_ROWS:
        raise UserError(f"--hours {args.hours} with a row every {every:g} s is {hours * 3600 / every:,.0f} rows, more "
                        f"than {MAX_ROWS:,}; give a larger --every, e.g. --every 60")
    out = Path(args.out)
    if out.is_dir():
        raise UserError(f"--out {out} is a folder; give a file name such as {out / 'charge.csv'}")
    if not out.parent.is_dir():
        raise UserError(f"--out {out}: the folder {out.parent} does not exist; create it or write elsewhere")

    model = MicrogridModel(soc=soc)
    array = PVArray.uniform(n, 1, PanelConditions(g, cell))
    if array.voc() > CHARGER.input_limit:
        raise UserError(f"{n} panels in series give {array.voc():.0f} V open-circuit, above the charger's "
                        f"{CHARGER.input_limit:g} V input: its protection would trip at once; use fewer panels")
    model.set_array(array)
    model.converting = True
    if duty is None:
        model.duty = 0.30  # the MPPT starts low on the I-V curve and climbs to the maximum
        model.mppt = True
    else:
        model.duty = duty
    if wind > 0.0:
        model.wind_connected = True
        model.wind_speed = wind

    total = int(round(hours * 3600.0 / model.step))
    record_every = max(int(round(every / model.step)), 1)
    chunk = record_every * max(1, 36_000 // record_every)  # about half an hour of steps per chunk
    records = np.zeros((total // record_every + 1, k.N_RECORD))
    written = 0
    done = 0
    bar = _ProgressBar(total, sys.stderr)
    while done < total:
        steps = min(chunk, total - done)
        written += model.advance_steps(steps, record_every, records[written:])
        done += steps
        bar.update(done)
    bar.finish()
    rows = records[:written]

    names = ["t", "soc", "bank_voltage", "current", "pv_power", "stage", "wind_power", "duty", "dc_rail_voltage"]
    units = ["s", "%", "V", "A", "W", "", "W", "", "V"]
    text = io.StringIO()
    text.write("# units: " + ", ".join(f"{n}={u}" for n, u in zip(names, units)) + "\n")
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(names)
    for r in rows:
        writer.writerow([f"{r[k.R_T]:.6g}", f"{100.0 * r[k.R_SOC]:.4f}", f"{r[k.R_VBAT]:.3f}", f"{r[k.R_ICH]:.4f}",
                         f"{r[k.R_PPV]:.2f}", Stage(int(r[k.R_STAGE])).label, f"{r[k.R_PWIND]:.2f}",
                         f"{r[k.R_DUTY]:.4f}", f"{r[k.R_VIN]:.2f}"])
    try:
        with atomic_target(out) as temp:
            temp.write_text(text.getvalue(), encoding="utf-8")
    except DataFileError as exc:
        raise UserError(str(exc)) from None
    last = rows[-1] if len(rows) else None
    if last is not None:
        print(f"wrote {len(rows)} rows to {out}: after {hours:g} h the bank is at {100 * last[k.R_SOC]:.1f} % "
              f"({last[k.R_VBAT]:.1f} V), stage {Stage(int(last[k.R_STAGE])).label}")
    return 0


class _ProgressBar:
    """A one-line bar on stderr, redrawn in place."""

    WIDTH = 30

    def __init__(self, total: int, stream) -> None:
        self.total = max(total, 1)
        self.stream = stream
        self.update(0)

    def update(self, done: int) -> None:
        frac = min(done / self.total, 1.0)
        filled = int(round(frac * self.WIDTH))
        self.stream.write(f"\rcharging [{'#' * filled}{'.' * (self.WIDTH - filled)}] {100 * frac:5.1f} %")
        self.stream.flush()

    def finish(self) -> None:
        self.stream.write("\n")
        self.stream.flush()
