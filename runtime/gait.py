"""Gait analysis from a simulated run.

Events follow SCONE's gait measure: a foot is loaded while its vertical ground force exceeds
0.1 body weight; a heel strike is the sample where it becomes loaded, a toe off where it stops.

Definitions (the paper's reference gait: 1.17 m/s, step length 0.79 m, step duration 0.67 s;
its speed files: stride length 1.57 m, stride duration 1.34 s, so a step is half a stride):

- a gait cycle (stride) of a leg runs from one of its heel strikes to the next; the first cycle
  of each leg is dropped (the start is not steady);
- stride duration: the time between consecutive heel strikes of one leg; step duration: half
  the mean stride duration;
- stride length: the distance the centre of mass travels in a stride; step length: half of it;
- speed: the mean forward COM velocity over the kept cycles (over the whole run if none);
- stance fraction: the part of each kept cycle during which the leg is loaded.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field

import numpy as np


@dataclass(frozen=True)
class GaitSummary:
    speed: float
    step_length: float | None
    step_duration: float | None
    stride_length: float | None
    stride_duration: float | None
    stance_fraction: float | None
    cycles: int
    heel_strikes: dict[str, list[float]] = field(default_factory=dict)
    toe_offs: dict[str, list[float]] = field(default_factory=dict)

    def as_dict(self) -> dict:
        return asdict(self)


def events(time: np.ndarray, fy: np.ndarray, weight: float, threshold: float = 0.1,
           min_duration: float = 0.02) -> tuple[list[float], list[float]]:
    """Heel-strike and toe-off times of one foot from its vertical ground force.

    A change of load state counts once it has lasted ``min_duration`` (a foot chattering on the
    threshold is not a string of steps); the event's time is where it began.
    """
    loaded = fy > threshold * weight
    if len(time) < 2:
        return [], []
    need = max(1, int(round(min_duration / (time[1] - time[0]))))
    state, run_start, strikes, offs = bool(loaded[0]), None, [], []
    for i in range(1, len(loaded)):
        if loaded[i] != state:
            if run_start is None:
                run_start = i
            if i - run_start + 1 >= need:
                (strikes if loaded[i] else offs).append(float(time[run_start]))
                state, run_start = bool(loaded[i]), None
        else:
            run_start = None
    return strikes, offs


def analyse(time: np.ndarray, grf: np.ndarray, com_x: np.ndarray, com_vx: np.ndarray, weight: float,
            threshold: float = 0.1, sides: tuple[str, ...] = ("right", "left")) -> GaitSummary:
    """Gait summary of a run; ``grf`` has (x, y) per side, in the order of ``sides``."""
    strikes, offs = {}, {}
    strides, lengths, stance = [], [], []
    kept_start, kept_end = [], []
    for i, side in enumerate(sides):
        s, o = events(time, grf[:, 2 * i + 1], weight, threshold)
        strikes[side], offs[side] = s, o
        for a, b in zip(s[1:-1], s[2:], strict=False):  # drop the first cycle
            strides.append(b - a)
            ia, ib = np.searchsorted(time, [a, b])
            lengths.append(float(com_x[ib] - com_x[ia]))
            loaded = grf[ia:ib, 2 * i + 1] > threshold * weight
            stance.append(float(loaded.mean()))
            kept_start.append(ia)
            kept_end.append(ib)
    if strides:
        lo, hi = min(kept_start), max(kept_end)
        speed = float(np.mean(com_vx[lo:hi]))
        return GaitSummary(speed, float(np.mean(lengths)) / 2, float(np.mean(strides)) / 2, float(np.mean(lengths)),
                           float(np.mean(strides)), float(np.mean(stance)), len(strides), strikes, offs)
    speed = float(np.mean(com_vx)) if len(com_vx) else 0.0
    return GaitSummary(speed, None, None, None, None, None, 0, strikes, offs)
