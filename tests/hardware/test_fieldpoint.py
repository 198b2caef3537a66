"""Compact FieldPoint: a real Modbus/TCP server on loopback, read and written through the client."""
from __future__ import annotations

import math
import time

import pytest
from pymodbus.client import ModbusTcpClient

from labpanel.hardware.errors import ConfigurationError, FieldPointConnectionError, FieldPointError
from labpanel.hardware.fieldpoint import address_map as amap
from labpanel.hardware.fieldpoint.client import FieldPointClient
from labpanel.hardware.fieldpoint.modules import parse_modules
from labpanel.hardware.fieldpoint.server import FieldPointServer


@pytest.fixture
def server():
    with FieldPointServer("AI-110,AO-210,DI-300,DO-400,TC-120", port=0) as running:
        yield running


@pytest.fixture
def client(server):
    with FieldPointClient("127.0.0.1", server.port, timeout=0.5, backoff_initial=0.05, backoff_max=0.2) as fp:
        yield fp


def test_client_lists_the_backplane(client):
    modules = client.modules()
    assert [m.model for m in modules.values()] == ["cFP-AI-110", "cFP-AO-210", "cFP-DI-300", "cFP-DO-400", "cFP-TC-120"]
    channels = client.channels()
    assert channels[0] == "cFP-AI-110@1/ch0" and "cFP-TC-120@5/ch7" in channels and len(channels) == 8 + 4 + 8 + 8 + 8


def test_analog_input_read_over_tcp(server, client):
    server.backplane.set_input("cFP-AI-110@1/ch3", 4.25)
    value = client.read("cFP-AI-110@1/ch3")
    assert value.value == pytest.approx(4.25, abs=1e-6) and value.unit == "V" and value.ok
    assert value.timestamp == pytest.approx(time.time(), abs=5)


def test_input_beyond_range_clips_with_status(server, client):
    client.set_range("cFP-AI-110@1/ch0", "0-5 V")
    assert client.range_of("cFP-AI-110@1/ch0") == "0-5 V"
    server.backplane.set_input("cFP-AI-110@1/ch0", 9.0)
    value = client.read("cFP-AI-110@1/ch0")
    assert value.value == pytest.approx(5.25) and value.status == amap.STATUS_OVER_RANGE
    assert "over range" in value.fault and not value.ok


def test_analog_output_written_and_read_back(server, client):
    client.write("cFP-AO-210@2/ch1", 7.5)
    assert server.backplane.output("cFP-AO-210@2/ch1") == pytest.approx(7.5)
    assert client.read("cFP-AO-210@2/ch1").value == pytest.approx(7.5)


def test_digital_output_and_input(server, client):
    client.write("cFP-DO-400@4/ch2", True)
    assert server.backplane.output("cFP-DO-400@4/ch2") == 1.0
    server.backplane.set_input("cFP-DI-300@3/ch6", True)
    values = client.read_many(["cFP-DO-400@4/ch2", "cFP-DO-400@4/ch3", "cFP-DI-300@3/ch6", "cFP-DI-300@3/ch5"])
    assert [v.value for v in values.values()] == [True, False, True, False]


def test_thermocouple_and_open_thermocouple_diagnostic(server, client):
    server.backplane.set_input("cFP-TC-120@5/ch1", 215.5)
    reading = client.read("cFP-TC-120@5/ch1")
    assert reading.value == pytest.approx(215.5) and reading.unit == "°C" and reading.ok
    server.backplane.set_open_thermocouple("cFP-TC-120@5/ch1")
    broken = client.read("cFP-TC-120@5/ch1")
    assert math.isnan(broken.value) and broken.status == amap.STATUS_OPEN_CIRCUIT
    assert "open thermocouple" in broken.fault
    server.backplane.set_open_thermocouple("cFP-TC-120@5/ch1", False)
    assert client.read("cFP-TC-120@5/ch1").ok


@pytest.mark.parametrize("name, fragment", [
    ("cFP-AI-110@1/ch8", "ch0 to ch7"),
    ("cFP-AO-210@1/ch0", "slot 1 holds cFP-AI-110"),
    ("cFP-AI-110@7/ch0", "slot 7 is empty; modules: cFP-AI-110@1"),
    ("ai0", "MODULE@SLOT/chN"),
])
def test_invalid_point_names_are_refused_with_the_backplane(client, name, fragment):
    with pytest.raises(FieldPointError, match=fragment):
        client.read(name)


def test_invalid_writes_and_ranges_are_refused(client):
    with pytest.raises(FieldPointError, match="0 to 10.2 V"):
        client.write("cFP-AO-210@2/ch0", 12.0)
    with pytest.raises(FieldPointError, match="is an input.*cFP-AO-210@2/ch0"):
        client.write("cFP-AI-110@1/ch0", 1.0)
    with pytest.raises(FieldPointError, match="J, K, T, E, N, R, S, B"):
        client.set_range("cFP-TC-120@5/ch0", "X")


def test_server_answers_raw_modbus_with_exceptions_for_missing_points(server):
    raw = ModbusTcpClient("127.0.0.1", port=server.port, timeout=1)
    assert raw.connect()
    try:
        assert raw.read_input_registers(amap.MODULE_BASE, count=9, device_id=1).registers == [8, 110, 210, 300, 400, 120, 0, 0, 0]
        assert raw.write_coil(amap.bit_address(3, 0), True, device_id=1).exception_code == 2  # a DI module
        assert raw.write_register(amap.range_address(1, 0), 99, device_id=1).exception_code == 3
        high_word_first = amap.float_to_registers(2.0)
        assert raw.write_registers(amap.value_address(2, 3), high_word_first, device_id=1).isError() is False
        assert server.backplane.output("cFP-AO-210@2/ch3") == 2.0
    finally:
        raw.close()


def test_server_restart_mid_poll_marks_gap_stale_and_recovers(server, client):
    name = "cFP-AI-110@1/ch0"
    server.backplane.set_input(name, 1.5)
    before = client.read(name)
    assert before.ok
    port = server.port
    server.stop()
    during = [client.read(name) for _ in range(3)]
    assert all(v.stale for v in during) and all(v.value == pytest.approx(1.5) for v in during)
    assert all(v.timestamp == before.timestamp for v in during)  # the age of the value is honest
    assert not client.connected and client.last_error
    with pytest.raises(FieldPointConnectionError, match="not reachable"):
        client.write("cFP-AO-210@2/ch0", 1.0)
    restarted = FieldPointServer("AI-110,AO-210,DI-300,DO-400,TC-120", port=port).start()
    try:
        restarted.backplane.set_input(name, 2.5)
        deadline = time.monotonic() + 5
        value = client.read(name)
        while value.stale and time.monotonic() < deadline:
            time.sleep(0.05)
            value = client.read(name)
        assert not value.stale and value.value == pytest.approx(2.5)
        assert value.timestamp > before.timestamp and client.reconnects == 1
    finally:
        restarted.stop()


def test_client_without_a_server_says_how_to_start_one():
    probe = FieldPointServer(port=0).start()
    port = probe.port
    probe.stop()
    client = FieldPointClient("127.0.0.1", port, timeout=0.3)
    with pytest.raises(FieldPointConnectionError, match="labpanel fieldpoint serve"):
        client.modules()


def test_remote_binding_needs_the_explicit_flag():
    with pytest.raises(FieldPointError, match="allow_remote=True"):
        FieldPointServer(host="0.0.0.0", port=0)
    FieldPointServer(host="0.0.0.0", port=0, allow_remote=True)  # allowed, not started


def test_busy_port_is_reported(server):
    with pytest.raises(FieldPointError, match="choose another with --port"):
        FieldPointServer(port=server.port).start()


@pytest.mark.parametrize("spec, fragment", [
    ("AI-999", "cFP-AI-110, cFP-AO-210"),
    ("1:AI-110,1:AO-210", "slot 1 is given twice"),
    ("9:AI-110", "slots 1 to 8"),
    ("", "names no module"),
])
def test_bad_module_specs_are_refused(spec, fragment):
    with pytest.raises(ConfigurationError, match=fragment):
        parse_modules(spec)


def test_module_spec_places_slots():
    slots = parse_modules("1:AI-110, 3:tc-120, DO-400")
    assert {s: m.model for s, m in slots.items()} == {1: "cFP-AI-110", 3: "cFP-TC-120", 4: "cFP-DO-400"}
