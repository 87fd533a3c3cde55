"""Gait-state machines: per leg, the state that gated connections and direct reflexes read.

A machine maps each leg's previous state and the current plant signals to its new state, as
CasADi expressions, so that it runs inside the compiled closed-loop step (a few ``if_else`` per
leg). States are coded by their index in :data:`netspec.registry.GAIT_STATES` (EarlyStance 0,
LateStance 1, Liftoff 2, Swing 3, Landing 4) and ``UNKNOWN`` (-1) before the first step.

``scone`` is SCONE's GaitStateController (``UpdateLegStates``): first every leg's statuses from
its load (contact force in body weights) and sagittal position (foot centre of mass minus the
base body's, forward positive, in metres; thresholds are in leg lengths), then every leg's
transition from its own statuses and the contralateral leg's (its load status and position, not
its state, so the order of the legs does not matter):

- Unknown: loaded -> Liftoff if the other leg is loaded and this foot is behind it, else
  LateStance if behind ``late_stance_threshold``, else EarlyStance; unloaded -> Landing if beyond
  ``landing_threshold``, else Swing;
- EarlyStance -> Liftoff if the other leg is loaded and this foot is behind it; else -> LateStance
  if behind ``late_stance_threshold``;
- LateStance -> Liftoff if the other leg is loaded and this foot is behind it, or if behind
  ``liftoff_threshold``;
- Liftoff -> Swing if the load is at or below ``swing_load_threshold``;
- Swing -> EarlyStance if loaded and this foot is ahead of the other; -> Landing if not loaded and
  beyond ``landing_threshold``;
- Landing -> EarlyStance if loaded.

"Loaded" is ``load > stance_load_threshold``.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from compiler.plant.layout import leg_load, vertical_grf
from netspec.plant import PlantSpec
from netspec.registry import GAIT_MACHINES, GAIT_STATES

UNKNOWN = -1.0
EARLY, LATE, LIFTOFF, SWING, LANDING = (float(GAIT_STATES.index(s)) for s in
                                        ("EarlyStance", "LateStance", "Liftoff", "Swing", "Landing"))
THRESHOLDS = ("stance_load_threshold", "swing_load_threshold", "landing_threshold", "late_stance_threshold",
              "liftoff_threshold")


@dataclass(frozen=True)
class Thresholds:
    """A scone machine's thresholds (expressions or numbers): loads in body weights, positions in
    leg lengths."""

    stance_load: ca.SX | float
    swing_load: ca.SX | float
    landing: ca.SX | float
    late_stance: ca.SX | float
    liftoff: ca.SX | float


def _is(x: ca.SX, code: float) -> ca.SX:
    return ca.fabs(x - code) < 0.5


def scone_transitions(prev: list[ca.SX], load: list[ca.SX], pos: list[ca.SX], th: Thresholds,
                      leg_length: list[float]) -> list[ca.SX]:
    """New state per leg (two legs; ``prev``, ``load``, ``pos`` per leg, ``pos`` in metres)."""
    if len(prev) != 2:
        raise ValueError("SCONE's gait machine pairs each leg with the other: it needs exactly two legs")
    loaded = [ld > th.stance_load for ld in load]
    unloaded = [ld <= th.swing_load for ld in load]
    late = [p < L * th.late_stance for p, L in zip(pos, leg_length, strict=True)]
    lift = [p < L * th.liftoff for p, L in zip(pos, leg_length, strict=True)]
    landing = [p > L * th.landing for p, L in zip(pos, leg_length, strict=True)]
    out = []
    for i in range(2):
        j = 1 - i
        yield_to_other = loaded[j] * (pos[i] < pos[j])  # the other leg is loaded and ahead of this one
        from_unknown = ca.if_else(loaded[i], ca.if_else(yield_to_other, LIFTOFF, ca.if_else(late[i], LATE, EARLY)),
                                  ca.if_else(landing[i], LANDING, SWING))
        from_early = ca.if_else(yield_to_other, LIFTOFF, ca.if_else(late[i], LATE, EARLY))
        from_late = ca.if_else(ca.fmax(yield_to_other, lift[i]), LIFTOFF, LATE)
        from_liftoff = ca.if_else(unloaded[i], SWING, LIFTOFF)
        from_swing = ca.if_else(loaded[i] * (pos[i] > pos[j]), EARLY,
                                ca.if_else((1 - loaded[i]) * landing[i], LANDING, SWING))
        from_landing = ca.if_else(loaded[i], EARLY, LANDING)
        p = prev[i]
        new = ca.if_else(_is(p, EARLY), from_early, ca.if_else(_is(p, LATE), from_late, ca.if_else(
            _is(p, LIFTOFF), from_liftoff, ca.if_else(_is(p, SWING), from_swing, ca.if_else(
                _is(p, LANDING), from_landing, from_unknown)))))
        out.append(new)
    return out


def scone_events(prev: ca.SX, new: ca.SX) -> tuple[ca.SX, ca.SX]:
    """(heel strike, toe off) flags of one leg's transition: entering EarlyStance from Swing or
    Landing, entering Swing (from Liftoff)."""
    heel = _is(new, EARLY) * ca.fmax(_is(prev, SWING), _is(prev, LANDING))
    toe = _is(new, SWING) * _is(prev, LIFTOFF)
    return heel, toe


def state_flags(state: ca.SX) -> list[ca.SX]:
    """One flag per registered gait state (1 while in it)."""
    return [_is(state, float(k)) for k in range(len(GAIT_STATES))]


def scone_function() -> ca.Function:
    """``gait_states(prev[2], load[2], pos[2], thresholds[5], leg_length[2]) -> state[2]`` (thresholds
    in :data:`THRESHOLDS` order), for tests and for replaying the machine over a recorded run."""
    prev, load, pos = ca.SX.sym("prev", 2), ca.SX.sym("load", 2), ca.SX.sym("pos", 2)
    th, L = ca.SX.sym("thresholds", 5), ca.SX.sym("leg_length", 2)
    new = scone_transitions([prev[0], prev[1]], [load[0], load[1]], [pos[0], pos[1]], Thresholds(*(th[k] for k in range(5))),
                            [L[0], L[1]])
    return ca.Function("gait_states", [prev, load, pos, th, L], [ca.vertcat(*new)],
                       ["prev", "load", "pos", "thresholds", "leg_length"], ["state"])


def leg_length(plant: PlantSpec, pins: dict, foot: str, thigh: str) -> float:
    """SCONE's ``Leg::MeasureLength``: the sum of the distances between body origins from ``foot``
    up to ``thigh``, at the plant's default pose."""
    from compiler.plant.geometry import Kinematics

    q = ca.SX.sym("q", len(plant.coordinates))
    kin = Kinematics(plant, q, pins)
    total, body = ca.SX(0), foot
    while body != thigh:
        parent = plant.joints[body].parent
        total = total + ca.norm_2(kin.frames[body].o - kin.frames[parent].o)
        body = parent
    q0 = np.array([c.default for c in plant.coordinates.values()])
    return float(ca.Function("leg_length", [q], [total])(q0))


@dataclass(frozen=True)
class Transition:
    """One update of a machine, per side (the network's sides order): the new state (the next
    step's ``stance_prev``), the heel-strike and toe-off flags, and the flag of each gait state the
    machine tells apart (states it does not name read 0)."""

    states: list[ca.SX]
    heel_strike: list[ca.SX]
    toe_off: list[ca.SX]
    flags: list[dict[str, ca.SX]]


@dataclass(frozen=True)
class LoadMachine:
    """The two-state machine: EarlyStance while the leg's vertical ground force exceeds
    ``threshold`` body weights, Swing otherwise; its state is a stance flag (1 or 0), so a heel
    strike is a step in stance after one out of it, a toe-off the reverse."""

    threshold: float
    #: ``stance_prev`` before the first update (the state found then does not depend on it)
    start: float = 0.0

    def transition(self, q: ca.SX, grf: ca.SX, feet: list[int], weight: float, prev: ca.SX, p: ca.SX) -> Transition:
        stance = [ca.if_else(grf[vertical_grf(k)] > self.threshold * weight, 1.0, 0.0) for k in feet]
        heel = [st * (1.0 - prev[i]) for i, st in enumerate(stance)]
        toe = [(1.0 - st) * prev[i] for i, st in enumerate(stance)]
        return Transition(stance, heel, toe, [{"EarlyStance": st, "Swing": 1.0 - st} for st in stance])

    def codes(self, states: np.ndarray) -> np.ndarray:
        """Recorded states as indices into ``GAIT_STATES`` (EarlyStance or Swing)."""
        return np.where(states > 0.5, EARLY, SWING)


@dataclass(frozen=True)
class SconeMachine:
    """A circuit's ``scone`` machine, ready for the closed loop: thresholds (a parameter index into
    ``p`` or a constant), per side its foot and base bodies and leg length, and the load kind."""

    thresholds: dict[str, tuple[str, int | float]]
    feet: tuple[str, ...]
    bases: tuple[str, ...]
    leg_lengths: tuple[float, ...]
    load: str
    positions: ca.Function  # q -> per side, foot COM x minus base COM x (m)

    def threshold_values(self, p: ca.SX) -> Thresholds:
        vals = [p[v] if kind == "param" else v for kind, v in (self.thresholds[t] for t in THRESHOLDS)]
        return Thresholds(*vals)

    #: ``stance_prev`` before the first update: SCONE finds each leg's state from Unknown
    start: float = UNKNOWN

    def transition(self, q: ca.SX, grf: ca.SX, feet: list[int], weight: float, prev: ca.SX, p: ca.SX) -> Transition:
        new, _ = self.step(q, grf, feet, weight, prev, p)
        events = [scone_events(prev[i], new[i]) for i in range(len(feet))]
        flags = [dict(zip(GAIT_STATES, state_flags(n), strict=True)) for n in new]
        return Transition(new, [h for h, _ in events], [t for _, t in events], flags)

    def codes(self, states: np.ndarray) -> np.ndarray:
        """Recorded states are indices into ``GAIT_STATES`` already."""
        return states

    def step(self, q: ca.SX, grf: ca.SX, foot_index: list[int], weight: float, prev: ca.SX, p: ca.SX
             ) -> tuple[list[ca.SX], list[ca.SX]]:
        """(new state per side, leg load per side) at plant state ``q`` with ground forces ``grf``
        (per foot x, y; ``foot_index`` gives each side's foot)."""
        load = [leg_load(grf, k, weight, self.load) for k in foot_index]
        pos = self.positions(q)
        new = scone_transitions([prev[i] for i in range(len(foot_index))], load, [pos[i] for i in range(len(foot_index))],
                                self.threshold_values(p), list(self.leg_lengths))
        return new, load


GaitMachine = LoadMachine | SconeMachine


@GAIT_MACHINES.implement("load")
def load_machine(info: dict | None, plant: PlantSpec, pins: dict, suffixes: list[str], parameters: tuple[str, ...],
                 where: str, stance_threshold: float) -> LoadMachine:
    """The two-state machine at the scenario's ``stance_threshold``."""
    return LoadMachine(stance_threshold)


@GAIT_MACHINES.implement("scone")
def scone_machine(info: dict, plant: PlantSpec, pins: dict, suffixes: list[str], parameters: tuple[str, ...],
                  where: str, stance_threshold: float | None = None) -> SconeMachine:
    """Build a circuit's machine (``circuit.graph.graph["gait"]``) for ``plant``; located errors for
    foot or thigh bodies the plant lacks. (Its thresholds are the circuit's; the scenario's
    ``stance_threshold`` is not used.)"""
    from compiler.plant.geometry import Kinematics
    from netspec.errors import Diagnostic, Location, SpecError, allowed_list

    feet = tuple(info["foot"] + s for s in suffixes)
    thighs = tuple(info["thigh"] + s for s in suffixes)
    missing = [b for b in (*feet, *thighs) if b not in plant.bodies or b not in plant.joints]
    if missing:
        raise SpecError([Diagnostic("unknown-body", f"the gait machine needs bodies {missing}, which the plant lacks",
                                    Location(where), allowed_list(plant.bodies) + " (gait.foot and gait.thigh, without the side suffix)")])
    bases = tuple(plant.joints[t].parent for t in thighs)
    index = {n: i for i, n in enumerate(parameters)}
    thresholds: dict[str, tuple[str, int | float]] = {}
    for t in THRESHOLDS:
        kind, v = ("const", info[t]) if t == "liftoff_threshold" else info[t]
        thresholds[t] = ("param", index[v]) if kind == "param" else ("const", float(v))
    lengths = tuple(info["leg_length"] or leg_length(plant, pins, f, t) for f, t in zip(feet, thighs, strict=True))
    q = ca.SX.sym("q", len(plant.coordinates))
    kin = Kinematics(plant, q, pins)
    com_x = {b: kin.frames[b].point(list(plant.bodies[b].com))[0] for b in (*feet, *bases)}
    positions = ca.Function("sagittal_positions", [q], [ca.vertcat(*[com_x[f] - com_x[b] for f, b in zip(feet, bases, strict=True)])])
    return SconeMachine(thresholds, feet, bases, lengths, info["load"], positions)


def gait_machine(info: dict | None, plant: PlantSpec, pins: dict, suffixes: list[str], parameters: tuple[str, ...],
                 where: str, stance_threshold: float) -> GaitMachine:
    """The machine a circuit's ``gait:`` block names (``load`` without one), built through the
    :data:`~netspec.registry.GAIT_MACHINES` registry."""
    name = "load" if info is None else info["machine"]
    build = GAIT_MACHINES.get(name, None, "gait.machine")
    return build(info, plant, pins, suffixes, parameters, where, stance_threshold)
