"""LabPanel device backends: simulated and real NI myDAQ (DAQmx), Compact FieldPoint over Modbus/TCP. No Qt here.

Map of the package:

- `hardware.task.Task`: the device interface, shaped after `nidaqmx.Task` (channels, timing,
  read/write, every-N-samples callback, streaming to TDMS/CSV).
- `hardware.discovery`: `list_devices()`, `driver_note()`, `find_device(name)`.
- `hardware.sim`: the simulated myDAQ (`simulated_device("myDAQ1")`), its virtual bench
  (0-30 V power supply on AI0, function generator on AI1, AO loop-back) and paced acquisition.
- `hardware.daqmx`: the real NI-DAQmx backend and the error-code messages.
- `hardware.fieldpoint`: cFP modules, the simulated controller (`FieldPointServer`) and
  `FieldPointClient`; the address map is in `hardware/fieldpoint/ADDRESS_MAP.md`.
- `hardware.errors`: `ConfigurationError`, `DaqError` (with NI code), `FieldPointError`.

Device threads hand data on through callbacks and return values, never Qt.
"""
