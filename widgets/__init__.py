"""LabPanel reusable Qt widgets: front-panel controls, indicators, charts, diagram canvas, dialogs."""
