"""LabPanel application: windows, workers, command line."""
