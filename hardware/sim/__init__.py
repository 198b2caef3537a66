"""The simulated NI myDAQ and its virtual bench (the default backend, always present)."""
