"""Analysis of simulated or acquired runs: step-response metrics for the speed-control experiments.

No Qt here; numpy only, so it runs in any plain Python process (CLI, tests, batch work).
"""

from labpanel.engines.analysis.metrics import StepMetrics, format_table, metrics_table, step_metrics

__all__ = ["StepMetrics", "step_metrics", "metrics_table", "format_table"]
