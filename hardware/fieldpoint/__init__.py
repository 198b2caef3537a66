"""Compact FieldPoint: I/O modules, a simulated cFP controller serving Modbus/TCP, and the client.

The address map is in `hardware.fieldpoint.address_map` and ADDRESS_MAP.md beside this file.
"""
