"""Scenarios: a TOML file (loading), its a0 schedule (schedules) and the step-by-step run
through the FMU (running). The names below are the package's interface."""
from .loading import Scenario, from_dict, load
from .running import Boundary, Result, run
from .schedules import A0Cycle, Segment, SegmentSchedule, SpeedCycle
from . import traffic  # noqa: E402  (traffic scenarios: [[vehicle]] tables)

__all__ = ["A0Cycle", "Boundary", "Result", "Scenario", "Segment", "SegmentSchedule",
           "SpeedCycle", "from_dict", "load", "run", "traffic"]
