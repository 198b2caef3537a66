"""The hybrid microgrid bench's panels: wiring panel, charger and battery fronts, PV curves,
charge chart, wind chain, instructor settings and the battery-charging observation table."""
