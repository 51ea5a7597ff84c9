"""The HTML report of a study's results: one self-contained file (docs/report.md).

`build_report(results)` returns the page, `write_report(path, results)` writes it
atomically; `flexloads report RESULTS.nc` rebuilds it from a results file alone.
"""

from flexloads.report.html import build_report, model_summary, peak_table, write_report

__all__ = ["build_report", "model_summary", "peak_table", "write_report"]
