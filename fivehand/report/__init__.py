"""Output for people: a hand's vital statistics and the demo report.

The statistics are :mod:`.info` (``fivehand info``); the report is one HTML page (:mod:`.page`, ``fivehand report``).
"""

from .info import format_info, hand_info
from .page import (
    REPORT_CLOUD_POINTS,
    STIFFNESS_ROWS,
    best_grasps,
    info_tables,
    job_rows,
    screenshot_report,
    stiffness_rows,
    write_report,
)

__all__ = [
    "REPORT_CLOUD_POINTS",
    "STIFFNESS_ROWS",
    "best_grasps",
    "format_info",
    "hand_info",
    "info_tables",
    "job_rows",
    "screenshot_report",
    "stiffness_rows",
    "write_report",
]
