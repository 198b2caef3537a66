"""The simulated cFP controller against a hostile client: refused writes change nothing, coil values
follow the Modbus specification, idle connections are closed and the number of clients is capped."""
from __future__ import annotations

import socket
import struct
import time

import pytest
from pymodbus.client import ModbusTcpClient

from labpanel.hardware.errors import FieldPointError
from labpanel.hardware.fieldpoint import address_map as amap
from labpanel.hardware.fieldpoint.server import FieldPointServer

SPEC = "AI-110,AO-210,DI-300,DO-400,TC-120"


@pytest.fixture
def server():
    with FieldPointServer(SPEC, port=0, idle_timeout=0.5, max_clients=3) as running:
        yield running


@pytest.fixture
def raw(server):
    client = ModbusTcpClient("127.0.0.1", port=server.port, timeout=1, retries=0)
    assert client.connect()
    yield client
    client.close()


def test_a_refused_multi_register_write_changes_nothing(server, raw):
    """Four AO floats, the last out of the ±10 V range: an exception, and none of the four written."""
    start = amap.value_address(2, 0)
    good = [r for v in (1.0, 2.0, 3.0, 4.0) for r in amap.float_to_registers(v)]
    assert raw.write_registers(start, good, device_id=1).isError() is False
    before = [server.backplane.output(f"cFP-AO-210@2/ch{ch}") for ch in range(4)]
    assert before == [1.0, 2.0, 3.0, 4.0]
    bad = [r for v in (-5.0, -5.0, -5.0, 99.0) for r in amap.float_to_registers(v)]
    response = raw.write_registers(start, bad, device_id=1)
    assert response.isError() and response.exception_code == 3
    assert [server.backplane.output(f"cFP-AO-210@2/ch{ch}") for ch in range(4)] == before


def test_a_refused_range_write_changes_nothing(server, raw):
    start = amap.range_address(1, 0)
    before = raw.read_holding_registers(start, count=8, device_id=1).registers
    response = raw.write_registers(start, [1, 1, 1, 1, 1, 1, 1, 99], device_id=1)
    assert response.isError() and response.exception_code == 3
    assert raw.read_holding_registers(start, count=8, device_id=1).registers == before


def test_a_refused_multi_coil_write_changes_nothing(server, raw):
    """Sixteen DO lines and one beyond them (slot 5 is a thermocouple module): none is set."""
    start = amap.bit_address(4, 0)
    response = raw.write_coils(start, [True] * 17, device_id=1)
    assert response.isError() and response.exception_code == 2
    assert all(server.backplane.output(f"cFP-DO-400@4/ch{ch}") == 0.0 for ch in range(8))


def _write_single_coil_raw(port: int, address: int, value: int) -> bytes:
    """FC 5 with any 16-bit value (the client library only sends 0x0000 and 0xFF00)."""
    pdu = struct.pack(">BHH", 5, address, value)
    frame = struct.pack(">HHHB", 7, 0, len(pdu) + 1, 1) + pdu
    with socket.create_connection(("127.0.0.1", port), timeout=2) as s:
        s.sendall(frame)
        return s.recv(256)


@pytest.mark.parametrize("value", [0x0001, 0x00FF, 0xFFFF, 0x1234])
def test_write_single_coil_accepts_only_ff00_and_0000(server, value):
    address = amap.bit_address(4, 2)
    answer = _write_single_coil_raw(server.port, address, value)
    assert answer[7] == 0x85 and answer[8] == 3  # exception response: illegal data value
    assert server.backplane.output("cFP-DO-400@4/ch2") == 0.0
    answer = _write_single_coil_raw(server.port, address, 0xFF00)
    assert answer[7] == 5 and server.backplane.output("cFP-DO-400@4/ch2") == 1.0
    answer = _write_single_coil_raw(server.port, address, 0x0000)
    assert answer[7] == 5 and server.backplane.output("cFP-DO-400@4/ch2") == 0.0


def _closed_by_server(sock: socket.socket, within: float) -> bool:
    sock.settimeout(within)
    try:
        return sock.recv(1) == b""
    except TimeoutError:
        return False


def test_an_idle_connection_is_closed_and_an_active_one_is_not(server):
    idle = socket.create_connection(("127.0.0.1", server.port))
    active = ModbusTcpClient("127.0.0.1", port=server.port, timeout=1, retries=0)
    assert active.connect()
    try:
        deadline = time.monotonic() + 1.5
        while time.monotonic() < deadline:  # a request every 0.1 s keeps it open past the 0.5 s timeout
            assert not active.read_input_registers(amap.MODULE_BASE, count=1, device_id=1).isError()
            time.sleep(0.1)
        assert _closed_by_server(idle, within=5.0)
    finally:
        idle.close()
        active.close()


def test_connections_beyond_the_cap_are_closed_and_the_server_keeps_serving(server):
    held = [socket.create_connection(("127.0.0.1", server.port)) for _ in range(3)]
    extra = socket.create_connection(("127.0.0.1", server.port))
    try:
        assert _closed_by_server(extra, within=0.4)  # at once, not after the idle timeout
    finally:
        extra.close()
        for s in held:
            s.close()
    time.sleep(0.2)  # the server notices the closed ones
    client = ModbusTcpClient("127.0.0.1", port=server.port, timeout=1, retries=0)
    assert client.connect()
    try:
        assert client.read_input_registers(amap.MODULE_BASE, count=1, device_id=1).registers == [8]
    finally:
        client.close()


@pytest.mark.parametrize("kwargs", [{"idle_timeout": 0}, {"idle_timeout": float("nan")}, {"max_clients": 0}])
def test_absurd_limits_are_refused(kwargs):
    with pytest.raises(FieldPointError):
        FieldPointServer(SPEC, port=0, **kwargs)
