"""One home for the plant's vector conventions, which every backend and the network's inputs share.

- **Muscle state** ``muscles``: per muscle (the plant spec's order) its activation, then its fiber
  length (m): ``2 n`` entries, ``muscles[0::2]`` activations, ``muscles[1::2]`` fiber lengths.
- **Muscle sensors** ``sensors``: per muscle the three values of :data:`MUSCLE_SIGNALS`, in that
  order (``3 n``): the normalized fiber velocity (SCONE's ``dlce / lopt``), the normalized fiber
  length and the normalized tendon force.
- **Ground forces** ``grf``: per foot of :data:`FEET` (right, then left) the force on it (x, y) in
  N, in ground axes (``4`` entries).
- **Centre of mass** ``com`` and ``com_velocity``: (x, y) of the whole body.
"""

from __future__ import annotations

from typing import Any

import casadi as ca

#: the muscle signals a plant reports, in their order within a muscle's three sensor entries
MUSCLE_SIGNALS: tuple[str, ...] = ("fiber_velocity_norm", "fiber_length_norm", "tendon_force_norm")

#: the feet, in their order in ``grf``: a foot is the side whose body names end in ``_r`` / ``_l``
FEET: tuple[str, ...] = ("r", "l")


def muscle_sensor_index(muscle: int, signal: str) -> int:
    """Index in ``sensors`` of ``signal`` (one of :data:`MUSCLE_SIGNALS`) of the ``muscle``-th muscle."""
    return len(MUSCLE_SIGNALS) * muscle + MUSCLE_SIGNALS.index(signal)


def foot_side(body: str) -> str:
    """The foot a body belongs to (``"r"``, ``"l"``), or ``""`` for a body of neither side."""
    return next((f for f in FEET if body.endswith("_" + f)), "")


def foot_index(suffix: str) -> int:
    """The foot (index into :data:`FEET`) of a network side with body-name suffix ``suffix``
    (``_r`` -> 0, ``_l`` -> 1)."""
    for i, f in enumerate(FEET):
        if suffix.endswith(f):
            return i
    raise ValueError(f"side suffix {suffix!r} names none of the feet {FEET}")


def vertical_grf(foot: int) -> int:
    """Index in ``grf`` of a foot's vertical force."""
    return 2 * foot + 1


def leg_load(grf: Any, foot: int, weight: float, kind: str = "magnitude") -> Any:
    """A foot's load in body weights from ``grf`` (per foot x, y): the force's magnitude, as SCONE's
    LegLoadSensor (``kind="magnitude"``), or its vertical component (``"vertical"``)."""
    fx, fy = grf[2 * foot], grf[vertical_grf(foot)]
    return (ca.sqrt(fx * fx + fy * fy) if kind == "magnitude" else fy) / weight
