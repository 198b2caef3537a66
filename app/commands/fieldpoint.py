"""`labpanel fieldpoint serve`: run a simulated Compact FieldPoint controller on Modbus/TCP."""
from __future__ import annotations

import argparse
import threading

from labpanel.app.errors import UserError
from labpanel.hardware.errors import HardwareError
from labpanel.hardware.fieldpoint.modules import DEFAULT_SPEC
from labpanel.hardware.fieldpoint.server import DEFAULT_PORT, FieldPointServer


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser("fieldpoint", help="simulated Compact FieldPoint controller (Modbus/TCP)")
    actions = parser.add_subparsers(dest="fieldpoint_command", metavar="ACTION")
    serve = actions.add_parser("serve", help="serve a simulated cFP backplane until Ctrl+C")
    serve.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1)")
    serve.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"TCP port (default {DEFAULT_PORT}; 0 picks a free one)")
    serve.add_argument("--modules", default=DEFAULT_SPEC,
                       help=f"modules by slot, e.g. '{DEFAULT_SPEC}' or '1:AI-110,3:TC-120' (default: {DEFAULT_SPEC})")
    serve.add_argument("--allow-remote", action="store_true", help="allow listening on a non-loopback address")
    serve.add_argument("--idle-timeout", type=float, default=60.0, metavar="SECONDS",
                       help="close a connection that sends no request for this long (default 60)")
    serve.add_argument("--max-clients", type=int, default=16, metavar="N",
                       help="serve at most N connections at once; further ones are closed (default 16)")
    serve.set_defaults(func=serve_command)
    parser.set_defaults(func=lambda args: (parser.print_help(), 2)[1])


def serve_command(args: argparse.Namespace, stop: threading.Event | None = None) -> int:
    """Serve until Ctrl+C (or until `stop` is set, which tests use)."""
    try:
        server = FieldPointServer(args.modules, args.host, args.port, allow_remote=args.allow_remote,
                                  idle_timeout=getattr(args, "idle_timeout", 60.0),
                                  max_clients=getattr(args, "max_clients", 16)).start()
    except HardwareError as exc:
        raise UserError(str(exc)) from exc
    print(f"Simulated Compact FieldPoint listening on {server.host}:{server.port} (Modbus/TCP, unit 1)", flush=True)
    print("Module map:", flush=True)
    for line in server.module_map_lines():
        print(line, flush=True)
    print("Address map: hardware/fieldpoint/ADDRESS_MAP.md. Press Ctrl+C to stop.", flush=True)
    waiter = stop or threading.Event()
    try:
        while not waiter.wait(0.5):
            pass
    except KeyboardInterrupt:
        pass
    finally:
        server.stop()
        print("FieldPoint server stopped.", flush=True)
    return 0
