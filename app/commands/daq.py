"""`labpanel daq list`: the DAQ devices here, simulated and real, with their capabilities."""
from __future__ import annotations

import argparse

from labpanel.hardware.discovery import driver_note, list_devices


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("daq", help="data-acquisition devices (NI myDAQ, simulated or real)")
    actions = parser.add_subparsers(dest="daq_command", metavar="ACTION")
    listing = actions.add_parser("list", help="list simulated and real devices")
    listing.set_defaults(func=list_command)
    parser.set_defaults(func=lambda args: (parser.print_help(), 2)[1])


def list_command(args: argparse.Namespace) -> int:
    for device in list_devices():
        print("\n".join(device.summary_lines()))
    note = driver_note()
    if note:
        print(note)
    return 0
