"""NI-DAQmx error codes in words a student understands, with what to do about them.

The driver's own text stays available (`DaqError.__cause__`); the message shown leads with the
plain explanation and keeps the code, so a search for "-200279" still finds NI's documents.
"""
from __future__ import annotations

from labpanel.hardware.errors import DaqError

STUDENT_MESSAGES: dict[int, str] = {
    -200279: "samples were overwritten before they were read: the program reads too slowly for the sample rate. "
             "Read more samples per call or more often, lower the rate, or enlarge the input buffer",
    -200284: "the samples asked for had not arrived within the timeout: raise the timeout, ask for fewer samples, "
             "or check that the sample clock is running",
    -201003: "the device cannot be accessed: it was unplugged, or another program (MAX, another LabVIEW VI) is using it. "
             "Reconnect the USB cable or close the other program, then start again",
    -50405: "the USB transfer stopped: the device was disconnected during the acquisition; reconnect it and start again",
    -200077: "a setting has a value the device does not accept (rate, range, sample count): check the value "
             "against the device's limits in `labpanel daq list`",
    -200431: "this physical channel cannot make that measurement (e.g. a voltage input on an output or digital channel); "
             "choose an ai channel for analog input",
    -200170: "the physical channel does not exist on this device; check the name in `labpanel daq list`",
    -200220: "no device has that name; check the device name in NI MAX or `labpanel daq list`",
    -200552: "the channel name contains a character DAQmx does not accept; write it like 'myDAQ1/ai0'",
    -50103: "the device's resource is in use by another task: stop or close the other task (or VI) first",
    -200022: "the resource is already reserved by another task: stop or close the other task first",
    -201105: "another task holds this resource with different settings: stop or close it first",
    -200088: "the task was already closed: create a new task",
    -200010: "the device's input FIFO overflowed: the USB link could not keep up; lower the sample rate",
    -200019: "the ADC was asked to convert faster than it can: lower the sample rate or use fewer channels",
    -200081: "the sample rate is too high for this number of channels: lower the rate",
    -200018: "the output ran out of data (DAC underflow): write data faster or lower the update rate",
    -200621: "the output ran out of data (FIFO underflow): write data faster or lower the update rate",
    -200290: "generation stopped so as not to repeat old samples: write new data before the buffer runs out",
    -209802: "the loop missed one or more sample clocks: make the loop faster or lower the rate",
    -200473: "the task is not running: start it before reading, or read with auto-start",
    -200452: "that property does not apply to this kind of task",
    -200560: "the task did not finish within the timeout: raise the timeout or check the sample count and rate",
    -200012: "this line cannot be used as a digital output",
}


def explain(code: int, driver_message: str = "") -> str:
    """The message shown for a DAQmx error code."""
    plain = STUDENT_MESSAGES.get(code)
    if plain is not None:
        return f"{plain} (NI-DAQmx error {code})"
    first_line = next((line.strip() for line in driver_message.splitlines() if line.strip()), "no description")
    return f"NI-DAQmx error {code}: {first_line}"


def translate(exc: Exception) -> DaqError:
    """Turn an `nidaqmx.errors.DaqError` (anything with `error_code`) into our `DaqError`."""
    code = int(getattr(exc, "error_code", -1))
    error = DaqError(code, explain(code, str(exc)), samples_read=getattr(exc, "samps_per_chan_read", None))
    error.__cause__ = exc
    return error
