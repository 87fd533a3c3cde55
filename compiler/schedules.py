"""The value of a drive's schedule at a time: the semantics :mod:`compiler.lower` builds in
CasADi (and tests check it against), used wherever a drive's time course is needed in numpy (the
numpy reference network, the recorded ``drives`` of a run)."""

from __future__ import annotations

import math
from collections.abc import Sequence


def schedule_value(kind: str, values: Sequence[float], t: float) -> float:
    """Schedule ``kind`` with its numbers ``values`` (in the order of
    :data:`netspec.models.SCHEDULE_FIELDS`) at time ``t`` (s)."""
    if kind == "constant":
        return float(values[0])
    if kind == "step":
        at, initial, final = values
        return float(final if t >= at else initial)
    if kind == "ramp":
        start, stop, initial, final = values
        if t <= start:
            return float(initial)
        return float(final if t >= stop else initial + (final - initial) * (t - start) / (stop - start))
    if kind == "pulses":
        start, stop, period, width, amplitude, baseline = values
        on = start <= t < stop and math.fmod(t - start, period) < width
        return float(baseline + (amplitude if on else 0.0))
    raise ValueError(f"unknown schedule kind {kind!r}")


def step_time(step: int, dt: float) -> float:
    """The time a control step's drives are evaluated at: the step's middle (see compiler.lower)."""
    return (step + 0.5) * dt
