"""Errors raised by the device layer.

Every message says what went wrong and what the student can do about it, so the app can show it
as one line. `DaqError` carries the NI-DAQmx error code where one applies (the simulated myDAQ
uses the same codes as the real driver, so code that handles one handles both).
"""
from __future__ import annotations


class HardwareError(Exception):
    """Base of every device-layer error; the message is meant for the user."""


class ConfigurationError(HardwareError, ValueError):
    """A channel name, range, rate or setting the device does not offer."""


class DaqError(HardwareError):
    """An acquisition or generation failed; `code` is the NI-DAQmx error code (negative)."""

    def __init__(self, code: int, message: str, *, samples_read: int | None = None) -> None:
        super().__init__(message)
        self.code = code
        self.samples_read = samples_read


class FieldPointError(HardwareError):
    """A Compact FieldPoint point name, value or connection problem."""


class FieldPointConnectionError(FieldPointError, ConnectionError):
    """The FieldPoint controller cannot be reached right now."""


# NI-DAQmx error codes the simulated device raises too.
SAMPLES_NO_LONGER_AVAILABLE = -200279
SAMPLES_NOT_YET_AVAILABLE = -200284
DEVICE_CANNOT_BE_ACCESSED = -201003
INVALID_ATTRIBUTE_VALUE = -200077
PHYSICAL_CHANNEL_DOES_NOT_EXIST = -200170
RESOURCE_RESERVED = -50103
INVALID_TASK = -200088
MISSED_SAMPLE_CLOCK = -209802
