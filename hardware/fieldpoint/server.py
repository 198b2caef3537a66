"""A simulated Compact FieldPoint controller: a backplane of modules served over Modbus/TCP.

`FieldPointServer(modules).start()` listens (on 127.0.0.1 unless `allow_remote=True`) in a
background thread with its own asyncio loop; pymodbus handles the protocol and calls back into
the `Backplane` on every request, so readings are always the current state and writes land at
once. The address map is documented in `hardware.fieldpoint.address_map`.

A refused request changes nothing: a multi-register or multi-coil write is checked whole before
any of it is applied. A write-single-coil value other than 0x0000 or 0xFF00 is an illegal data
value, as the Modbus specification says. A connection idle for `idle_timeout` seconds is closed,
and at most `max_clients` connections are served at once (a further one is closed at once).
"""
from __future__ import annotations

import asyncio
import ipaddress
import logging
import math
import struct
import threading
from typing import Any

from pymodbus.constants import ExcCodes
from pymodbus.pdu import ExceptionResponse
from pymodbus.pdu.bit_message import WriteSingleCoilRequest
from pymodbus.server import ModbusTcpServer
from pymodbus.server.requesthandler import ServerRequestHandler
from pymodbus.simulator import DataType, SimData, SimDevice

from labpanel.hardware.errors import FieldPointError
from labpanel.hardware.fieldpoint import address_map as amap
from labpanel.hardware.fieldpoint.modules import DEFAULT_SPEC, OVERRANGE_FRACTION, ModuleType, parse_modules
from labpanel.hardware.fieldpoint.points import Point, point_name, resolve_point

DEFAULT_PORT = 5020  # 502 needs root; a real cFP-180x listens on 502
DEFAULT_IDLE_TIMEOUT = 60.0  # seconds without a request before a connection is closed
DEFAULT_MAX_CLIENTS = 16
COIL_ON, COIL_OFF = 0xFF00, 0x0000


class Backplane:
    """The modules in their slots and every channel's state; thread-safe."""

    def __init__(self, modules: dict[int, ModuleType]) -> None:
        self.modules = dict(modules)
        self._lock = threading.Lock()
        self._signal: dict[tuple[int, int], float] = {}  # inputs: the field signal; outputs: the set value
        self._range: dict[tuple[int, int], int] = {}
        self._open: set[tuple[int, int]] = set()
        for slot, module in self.modules.items():
            for ch in range(module.channels):
                self._range[slot, ch] = module.default_range
                self._signal[slot, ch] = 25.0 if module.kind == "tc" else 0.0

    def point(self, name: str) -> Point:
        return resolve_point(name, self.modules)

    def points(self) -> list[str]:
        return [point_name(m, s, ch) for s, m in self.modules.items() for ch in range(m.channels)]

    # --- the field side (what the wiring presents; tests and the bench GUI set these) -------
    def set_input(self, name: str, value: float | bool) -> None:
        """The signal at an input: volts or mA (AI), °C (TC), on/off (DI)."""
        point = self.point(name)
        if not point.module.is_input:
            raise FieldPointError(f"{name} is an output; write it through the client (or FieldPointServer.backplane.write)")
        with self._lock:
            self._signal[point.slot, point.channel] = float(value)

    def set_open_thermocouple(self, name: str, is_open: bool = True) -> None:
        """Break (or mend) a thermocouple wire: the module then reports an open thermocouple."""
        point = self.point(name)
        if point.module.kind != "tc":
            raise FieldPointError(f"{name} is not a thermocouple channel; the open-thermocouple diagnostic is on cFP-TC-120 modules")
        with self._lock:
            (self._open.add if is_open else self._open.discard)((point.slot, point.channel))

    def output(self, name: str) -> float:
        """What an output drives (volts for AO, 1.0/0.0 for DO)."""
        point = self.point(name)
        with self._lock:
            return self._signal[point.slot, point.channel]

    # --- the controller side ----------------------------------------------------------------
    def reading(self, slot: int, channel: int) -> tuple[float, int]:
        """(value, status) as the module reports it, clipped to the range's over-ranging."""
        module = self.modules.get(slot)
        if module is None or channel >= module.channels:
            return 0.0, amap.STATUS_NO_CHANNEL
        with self._lock:
            value = self._signal[slot, channel]
            rng = module.ranges[self._range[slot, channel]]
            is_open = (slot, channel) in self._open
        if module.kind == "tc" and is_open:
            return math.nan, amap.STATUS_OPEN_CIRCUIT
        if not module.analog or not module.is_input:
            return value, amap.STATUS_OK
        span = (rng.high - rng.low) * OVERRANGE_FRACTION if module.kind == "ai" else 0.0
        if value > rng.high + span:
            return rng.high + span, amap.STATUS_OVER_RANGE
        if value < rng.low - span:
            return rng.low - span, amap.STATUS_UNDER_RANGE
        return value, amap.STATUS_OK

    def range_code(self, slot: int, channel: int) -> int:
        with self._lock:
            return self._range.get((slot, channel), 0)

    def output_problem(self, slot: int, channel: int, value: float) -> ExcCodes | None:
        """Why writing `value` to an output would be refused (None: it would be accepted)."""
        module = self.modules.get(slot)
        if module is None or channel >= module.channels or module.is_input:
            return ExcCodes.ILLEGAL_ADDRESS
        if not math.isfinite(value):
            return ExcCodes.ILLEGAL_VALUE
        if module.kind == "ao":
            rng = module.ranges[self._range[slot, channel]]
            if not (rng.low <= value <= rng.high):
                return ExcCodes.ILLEGAL_VALUE
        return None

    def write_output(self, slot: int, channel: int, value: float) -> ExcCodes | None:
        if problem := self.output_problem(slot, channel, value):
            return problem
        with self._lock:
            self._signal[slot, channel] = float(value)
        return None

    def write_outputs(self, writes: list[tuple[int, int, float]]) -> ExcCodes | None:
        """Several outputs at once: all are checked first, so a refused request changes nothing."""
        for slot, channel, value in writes:
            if problem := self.output_problem(slot, channel, value):
                return problem
        with self._lock:
            for slot, channel, value in writes:
                self._signal[slot, channel] = float(value)
        return None

    def range_problem(self, slot: int, channel: int, code: int) -> ExcCodes | None:
        module = self.modules.get(slot)
        if module is None or channel >= module.channels:
            return ExcCodes.ILLEGAL_ADDRESS
        if not 0 <= code < len(module.ranges):
            return ExcCodes.ILLEGAL_VALUE
        return None

    def write_range(self, slot: int, channel: int, code: int) -> ExcCodes | None:
        return self.write_ranges([(slot, channel, code)])

    def write_ranges(self, writes: list[tuple[int, int, int]]) -> ExcCodes | None:
        """Several range codes at once, all checked before any is applied."""
        for slot, channel, code in writes:
            if problem := self.range_problem(slot, channel, code):
                return problem
        with self._lock:
            for slot, channel, code in writes:
                self._range[slot, channel] = code
        return None


def _slot_channel(offset: int, per_slot: int, width: int = 1) -> tuple[int, int]:
    return offset // per_slot + 1, (offset % per_slot) // width


class ModbusImage:
    """Translates Modbus requests into backplane reads and writes (the SimDevice action)."""

    def __init__(self, backplane: Backplane) -> None:
        self.backplane = backplane

    def device(self) -> SimDevice:
        regs = DataType.REGISTERS
        n_bits = amap.MAX_SLOTS * amap.MAX_CHANNELS
        coils = [SimData(0, values=[False] * n_bits, datatype=DataType.BITS)]
        inputs = [SimData(0, values=[False] * n_bits, datatype=DataType.BITS)]
        holding = [SimData(0, count=amap.VALUE_REGISTERS, datatype=regs),
                   SimData(amap.RANGE_BASE, count=n_bits, datatype=regs)]
        input_regs = [SimData(0, count=amap.VALUE_REGISTERS, datatype=regs),
                      SimData(amap.STATUS_BASE, count=n_bits, datatype=regs),
                      SimData(amap.MODULE_BASE, count=amap.MAX_SLOTS + 1, datatype=regs)]
        return SimDevice(0, simdata=(coils, inputs, holding, input_regs), action=self.action)

    async def action(self, function_code: int, start_address: int, address: int, count: int,
                     registers: list[int], set_values: list[int] | list[bool] | None) -> ExcCodes | None:
        if function_code in (1, 2, 5, 15):
            return self._bits(function_code, start_address, address, registers, set_values)
        offset = address - start_address
        if set_values is not None:
            return self._write_registers(address, list(set_values))
        for i in range(count):
            registers[offset + i] = self._register(function_code, address + i)
        return None

    def _register(self, function_code: int, address: int) -> int:
        bp = self.backplane
        if address < amap.VALUE_REGISTERS:
            slot, channel = _slot_channel(address, 32, 2)
            if function_code == 4:
                value = bp.reading(slot, channel)[0]
            else:
                module = bp.modules.get(slot)
                value = bp.reading(slot, channel)[0] if module and module.kind == "ao" else 0.0
            return amap.float_to_registers(value)[address % 2]
        if amap.STATUS_BASE <= address < amap.STATUS_BASE + 128 and function_code == 4:
            return bp.reading(*_slot_channel(address - amap.STATUS_BASE, 16))[1]
        if function_code == 4 and address == amap.MODULE_BASE:
            return amap.MAX_SLOTS
        if function_code == 4 and amap.MODULE_BASE < address <= amap.MODULE_BASE + amap.MAX_SLOTS:
            module = bp.modules.get(address - amap.MODULE_BASE)
            return module.code if module else 0
        if amap.RANGE_BASE <= address < amap.RANGE_BASE + 128:
            return bp.range_code(*_slot_channel(address - amap.RANGE_BASE, 16))
        return 0

    def _write_registers(self, address: int, values: list[int]) -> ExcCodes | None:
        if address >= amap.RANGE_BASE:
            return self.backplane.write_ranges([(*_slot_channel(address + i - amap.RANGE_BASE, 16), code)
                                                for i, code in enumerate(values)])
        if address % 2 or len(values) % 2:  # a float is two registers, written together
            return ExcCodes.ILLEGAL_ADDRESS
        writes = [(*_slot_channel(address + i, 32, 2), amap.registers_to_float(values[i], values[i + 1]))
                  for i in range(0, len(values), 2)]
        return self.backplane.write_outputs(writes)

    def _bits(self, function_code: int, start_address: int, address: int, registers: list[int],
              set_values: list[bool] | None) -> ExcCodes | None:
        bp = self.backplane
        if set_values is not None:
            writes = []
            for i, level in enumerate(set_values):
                slot, channel = _slot_channel(address + i, 16)
                module = bp.modules.get(slot)
                if module is None or module.kind != "do" or channel >= module.channels:
                    return ExcCodes.ILLEGAL_ADDRESS
                writes.append((slot, channel, 1.0 if level else 0.0))
            return bp.write_outputs(writes)
        wanted = "di" if function_code == 2 else "do"
        for reg in range(len(registers) - 1):  # the block ends with one guard register
            bits = 0
            for bit in range(16):
                slot, channel = _slot_channel((start_address + reg) * 16 + bit, 16)
                module = bp.modules.get(slot)
                if module is not None and module.kind == wanted and channel < module.channels:
                    if bp.reading(slot, channel)[0] >= 0.5:
                        bits |= 1 << bit
            registers[reg] = bits
        return None


class FieldPointServer:
    """The simulated cFP controller, serving its backplane on Modbus/TCP in a background thread."""

    def __init__(self, modules: str | dict[int, ModuleType] = DEFAULT_SPEC, host: str = "127.0.0.1",
                 port: int = DEFAULT_PORT, *, allow_remote: bool = False,
                 idle_timeout: float = DEFAULT_IDLE_TIMEOUT, max_clients: int = DEFAULT_MAX_CLIENTS) -> None:
        if not (idle_timeout > 0 and math.isfinite(idle_timeout)):
            raise FieldPointError(f"idle timeout {idle_timeout!r}: give a positive number of seconds")
        if int(max_clients) < 1:
            raise FieldPointError(f"max clients {max_clients!r}: give a whole number of at least 1")
        self.idle_timeout, self.max_clients = float(idle_timeout), int(max_clients)
        if not _is_loopback(host) and not allow_remote:
            raise FieldPointError(f"{host} is not a loopback address; the simulated controller listens on 127.0.0.1 "
                                  "unless you allow remote access explicitly (allow_remote=True / --allow-remote)")
        if not 0 <= int(port) <= 65535:
            raise FieldPointError(f"port {port} is outside 0 to 65535")
        slots = parse_modules(modules) if isinstance(modules, str) else dict(modules)
        self.backplane = Backplane(slots)
        self.host, self.port = host, int(port)
        self._thread: threading.Thread | None = None
        self._loop: asyncio.AbstractEventLoop | None = None
        self._stop_event: asyncio.Event | None = None
        self._ready = threading.Event()
        self._failure: BaseException | None = None

    def start(self, timeout: float = 5.0) -> "FieldPointServer":
        """Listen; returns once the port is open (raises FieldPointError if it cannot be)."""
        if self._thread is not None:
            return self
        _quiet_pymodbus()
        self._ready.clear()
        self._failure = None
        self._thread = threading.Thread(target=self._serve, name=f"cfp-modbus-{self.port}", daemon=True)
        self._thread.start()
        if not self._ready.wait(timeout):
            self.stop(timeout)  # never leave a half-started server thread behind
            raise FieldPointError(f"the FieldPoint server did not start within {timeout:g} s; try again, or "
                                  "choose another --port")
        if self._failure is not None:
            self._thread.join(timeout)
            self._thread = None
            # pymodbus reports a busy port and a wrong address alike, so name both.
            raise FieldPointError(f"cannot listen on {self.host}:{self.port} ({self._failure}); the port may be in "
                                  "use (choose another with --port), or the --host address is not one of this "
                                  "computer's") from self._failure
        return self

    def _serve(self) -> None:
        async def main() -> None:
            self._loop = asyncio.get_running_loop()
            self._stop_event = asyncio.Event()
            try:
                server = _GuardedServer(ModbusImage(self.backplane).device(), address=(self.host, self.port),
                                        custom_pdu=[_StrictWriteCoil])
                server.idle_timeout, server.max_clients = self.idle_timeout, self.max_clients
                await server.serve_forever(background=True)
                sockets = getattr(server.transport, "sockets", None)
                if sockets:
                    self.port = sockets[0].getsockname()[1]
            except Exception as exc:  # reported to the starting thread
                self._failure = exc
                self._ready.set()
                return
            self._ready.set()
            await self._stop_event.wait()
            await server.shutdown()

        asyncio.run(main())

    def stop(self, timeout: float = 5.0) -> None:
        """Close the port and every connection; the backplane state is kept for a restart."""
        if self._thread is None:
            return
        if self._loop is not None and self._stop_event is not None and self._loop.is_running():
            self._loop.call_soon_threadsafe(self._stop_event.set)
        self._thread.join(timeout)
        self._thread = None
        self._loop = None

    @property
    def running(self) -> bool:
        return self._thread is not None and self._thread.is_alive()

    def __enter__(self) -> "FieldPointServer":
        return self.start()

    def __exit__(self, *exc: Any) -> None:
        self.stop()

    def module_map_lines(self) -> list[str]:
        """One line per slot, for `labpanel fieldpoint serve`."""
        lines = []
        for slot, module in self.backplane.modules.items():
            ranges = ", ".join(r.name for r in module.ranges)
            lines.append(f"  slot {slot}: {module.model:<11} {module.description}; "
                         f"{module.model}@{slot}/ch0..ch{module.channels - 1}; ranges: {ranges}")
        return lines


class _StrictWriteCoil(WriteSingleCoilRequest):
    """Write Single Coil (FC 5) that keeps the raw value: only 0xFF00 (on) and 0x0000 (off) are values."""

    def decode(self, data: bytes) -> None:
        self.address, self.raw_value = struct.unpack(">HH", data[:4])
        self.bits = [self.raw_value == COIL_ON]

    async def datastore_update(self, context: Any, device_id: int) -> Any:
        if getattr(self, "raw_value", COIL_ON) not in (COIL_ON, COIL_OFF):
            return ExceptionResponse(self.function_code, ExcCodes.ILLEGAL_VALUE)
        return await super().datastore_update(context, device_id)


class _GuardedHandler(ServerRequestHandler):
    """One client connection: closed when idle for the server's idle_timeout, or over its max_clients."""

    def connection_made(self, transport: Any) -> None:
        super().connection_made(transport)
        server = self.server
        if len(server.active_connections) > server.max_clients:
            transport.close()
            return
        loop = asyncio.get_running_loop()
        self._last_request = loop.time()
        self._idle_timer = loop.call_later(server.idle_timeout, self._close_if_idle)

    def data_received(self, data: bytes) -> None:
        self._last_request = asyncio.get_running_loop().time()
        super().data_received(data)

    def _close_if_idle(self) -> None:
        transport = getattr(self, "transport", None)
        if transport is None or transport.is_closing():
            return
        loop = asyncio.get_running_loop()
        left = self._last_request + self.server.idle_timeout - loop.time()
        if left <= 0:
            transport.close()
        else:
            self._idle_timer = loop.call_later(left, self._close_if_idle)


class _GuardedServer(ModbusTcpServer):
    idle_timeout = DEFAULT_IDLE_TIMEOUT
    max_clients = DEFAULT_MAX_CLIENTS

    def callback_new_connection(self) -> ServerRequestHandler:
        return _GuardedHandler(self, self.trace_packet, self.trace_pdu, self.trace_connect)


def _is_loopback(host: str) -> bool:
    if host.strip().lower() == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False


def _quiet_pymodbus() -> None:
    """pymodbus logs every dropped connection as an error; a student needs none of that."""
    logging.getLogger("pymodbus").setLevel(logging.CRITICAL)
