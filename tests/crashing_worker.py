"""A stand-in evaluation for the process pool's crash test (imported by spawned workers)."""

from __future__ import annotations

import os
from pathlib import Path

from runtime.executors import EvalResult, Problem


def evaluate(problem: Problem, x: list[float]) -> EvalResult:
    """Objective ``x[0]``; ``x[0] == 13`` kills its worker the first time (a marker file in the
    folder named by ``problem.scenario`` remembers it), ``x[0] == 66`` every time."""
    marker = Path(problem.scenario) / "crashed"
    if x[0] == 66 or (x[0] == 13 and not marker.exists()):
        marker.touch()
        os._exit(3)  # as a segfault would: no exception, the process is gone
    return EvalResult(float(x[0]))
