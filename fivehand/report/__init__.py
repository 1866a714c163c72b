"""Output for people: a hand's vital statistics (:mod:`.info`, ``fivehand info``) and the demo
report, one HTML page (:mod:`.page`, ``fivehand report``).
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
