"""The real NI-DAQmx backend (through the `nidaqmx` package, imported lazily)."""
