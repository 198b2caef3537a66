"""LabPanel device backends: simulated and real NI myDAQ (DAQmx), Compact FieldPoint over Modbus/TCP. No Qt here."""
