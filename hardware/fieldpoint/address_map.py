"""The Modbus/TCP address map of a (simulated) cFP-180x controller in Modbus mode.

Modelled on the cFP-180x Modbus mode, where the data type, the backplane slot and the channel
number determine the address. Addresses are 0-based PDU addresses; slots are 1..8, channels
0..15. Analog values are IEEE-754 32-bit floats in two registers, high word first (big-endian).

| table (function codes)              | address                         | contents                                   |
|-------------------------------------|---------------------------------|--------------------------------------------|
| input registers (4)                 | 32*(slot-1) + 2*channel         | AI/TC reading, float32 (V, mA or °C)       |
| input registers (4)                 | 1000 + 16*(slot-1) + channel    | channel status, uint16 bit field (below)   |
| input registers (4)                 | 2000                            | number of slots on the backplane           |
| input registers (4)                 | 2000 + slot                     | module code in that slot (110, 120, ...; 0 empty) |
| holding registers (3, 6, 16)        | 32*(slot-1) + 2*channel         | AO value, float32 (V), read back as set    |
| holding registers (3, 6, 16)        | 3000 + 16*(slot-1) + channel    | channel range code (index in the module's range list) |
| coils (1, 5, 15)                    | 16*(slot-1) + channel           | DO line state                              |
| discrete inputs (2)                 | 16*(slot-1) + channel           | DI line state                              |

Status bits: 0x0001 open circuit (open thermocouple), 0x0002 over range, 0x0004 under range,
0x8000 no such channel (empty slot or channel beyond the module's count).
A write to a point the module in that slot does not have, or a range code it does not offer,
is answered with Modbus exception 2 (illegal address) or 3 (illegal value).
"""
from __future__ import annotations

import struct

MAX_SLOTS = 8
MAX_CHANNELS = 16
VALUE_REGISTERS = 32 * MAX_SLOTS  # 256 registers: 8 slots x 16 channels x 2
STATUS_BASE = 1000
MODULE_BASE = 2000
RANGE_BASE = 3000

STATUS_OK = 0x0000
STATUS_OPEN_CIRCUIT = 0x0001
STATUS_OVER_RANGE = 0x0002
STATUS_UNDER_RANGE = 0x0004
STATUS_NO_CHANNEL = 0x8000


def value_address(slot: int, channel: int) -> int:
    return 32 * (slot - 1) + 2 * channel


def status_address(slot: int, channel: int) -> int:
    return STATUS_BASE + 16 * (slot - 1) + channel


def range_address(slot: int, channel: int) -> int:
    return RANGE_BASE + 16 * (slot - 1) + channel


def bit_address(slot: int, channel: int) -> int:
    return 16 * (slot - 1) + channel


def float_to_registers(value: float) -> list[int]:
    high, low = struct.unpack(">HH", struct.pack(">f", value))
    return [high, low]


def registers_to_float(high: int, low: int) -> float:
    return struct.unpack(">f", struct.pack(">HH", high, low))[0]


def describe_status(status: int) -> str:
    """Status bits in words, e.g. 'open thermocouple' (empty string when OK)."""
    words = []
    if status & STATUS_NO_CHANNEL:
        words.append("no such channel")
    if status & STATUS_OPEN_CIRCUIT:
        words.append("open circuit (open thermocouple or broken wire)")
    if status & STATUS_OVER_RANGE:
        words.append("over range")
    if status & STATUS_UNDER_RANGE:
        words.append("under range")
    return ", ".join(words)
