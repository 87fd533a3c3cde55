"""What the network reads from a plant state: its sensor channels and its gait events.

The same expressions serve every backend and the imitation stage: the PyBullet backend computes
the plant's readings (muscle sensors, ground forces) in its compiled step from ``(q, qdot,
muscles)``; a backend that simulates the muscles itself (OpenSim) reports them; a recorded
trajectory gives them back. :func:`network_inputs` turns readings into the network's inputs.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca

from compiler.layout import NetworkLayout
from compiler.plant.gait import GaitMachine
from compiler.plant.layout import (
    MUSCLE_SIGNALS,
    foot_index,
    leg_load,
    muscle_sensor_index,
    vertical_grf,
)
from netspec.errors import Diagnostic, Location, SpecError
from netspec.models import Side
from netspec.plant import PlantSpec
from netspec.registry import BALANCE_SIGNALS


@dataclass(frozen=True)
class PlantSignals:
    """The network's inputs at one plant state (expressions).

    ``sensors`` are the network's sensor channels (``layout.sensors`` order, noise-free);
    ``events`` its event and gait-state flags (``layout.events`` order); ``stance`` the gait state
    per side (sides order), which is the next step's ``stance_prev``; ``foot`` maps a side to its
    foot's index in ``grf`` (:data:`compiler.plant.layout.FEET`).
    """

    sensors: ca.SX
    events: ca.SX
    stance: ca.SX
    foot: dict[str, int]


def feet_of(sides: Mapping[str, Side]) -> dict[str, int]:
    """Each network side's foot index (by its body-name suffix)."""
    return {s: foot_index(side.suffix) for s, side in sides.items()}


def network_inputs(plant: PlantSpec, lay: NetworkLayout, sides: Mapping[str, Side], machine: GaitMachine,
                   q: ca.SX, qd: ca.SX, psens: ca.SX, grf: ca.SX, prev: ca.SX, p: ca.SX, where: str) -> PlantSignals:
    """The network's sensor channels and gait events from the plant's readings.

    ``psens`` and ``grf`` are laid out as :mod:`compiler.plant.layout` says; ``prev`` is each
    side's previous gait state; ``p`` the parameter vector (a machine's thresholds).

    Raises
    ------
    SpecError
        For a sensor channel the plant has no signal for, located at ``where``.
    """
    muscles, names = list(plant.muscles), list(plant.coordinates)
    weight = plant.weight
    foot = feet_of(sides)
    chan = []
    for name in lay.sensors:
        head, _, signal = name.rpartition(".")
        if signal in MUSCLE_SIGNALS and head in muscles:
            chan.append(psens[muscle_sensor_index(muscles.index(head), signal)])
        elif head in BALANCE_SIGNALS and signal in ("angle", "rate"):
            coordinate = names.index(BALANCE_SIGNALS.get(head).coordinate)
            chan.append(q[coordinate] if signal == "angle" else qd[coordinate])
        elif signal == "foot_contact_force_norm":
            chan.append(grf[vertical_grf(foot[head])] / weight)
        elif signal == "leg_load" and head in foot:  # SCONE's LegLoadSensor: |contact force| / BW
            chan.append(leg_load(grf, foot[head], weight))
        elif signal in ("angle", "rate") and head.partition(".")[0] in sides and \
                head.partition(".")[2] + sides[head.partition(".")[0]].suffix in names:  # a leg's joint
            side, _, coordinate = head.partition(".")
            k = names.index(coordinate + sides[side].suffix)
            chan.append(q[k] if signal == "angle" else qd[k])
        else:
            raise SpecError([Diagnostic("bad-value", f"the plant has no signal for the network's sensor channel {name}",
                                        Location(where), "muscle signals of the plant's muscles, "
                                        f"{', '.join(BALANCE_SIGNALS)} (angle, rate), a leg's coordinates (angle, rate), foot contact, leg load")])
    ev = [ca.SX(0)] * len(lay.events)
    tr = machine.transition(q, grf, [foot[s] for s in sides], weight, prev, p)
    for i, s in enumerate(sides):
        ev[lay.event_index(s, "heel_strike")], ev[lay.event_index(s, "toe_off")] = tr.heel_strike[i], tr.toe_off[i]
        for state, flag in tr.flags[i].items():
            ev[lay.event_index(s, state)] = flag
    return PlantSignals(ca.vertcat(*chan), ca.vertcat(*ev), ca.vertcat(*tr.states), foot)
