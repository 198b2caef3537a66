"""The hybrid microgrid bench window: wiring panel, charger, battery, PV curves, wind chain."""
