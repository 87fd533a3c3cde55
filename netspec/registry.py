"""Registered names: activation functions, receptors, gait states, events, balance signals.

Adding an activation function or a receptor is one entry in one of these tables. Each entry
carries its formula as a function of an array namespace ``ops`` (numpy, or casadi: both have
``fmin``, ``fmax``, ``sqrt``, ``exp``), so the same entry serves the CasADi lowering and the numpy
reference implementation without this module importing either.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

Ops = Any  # numpy or casadi, duck-typed


@dataclass(frozen=True)
class Activation:
    """A neuron's output nonlinearity ``f(y)``."""

    name: str
    formula: str
    fn: Callable[[Any, Ops], Any]


@dataclass(frozen=True)
class Receptor:
    """A sensory signal ``r(t)`` computed from one normalized plant quantity.

    ``signal`` names the plant quantity; ``scope`` says whether it is measured per muscle or per
    leg (a leg signal is shared by the sensory neurons of every muscle on that side).
    """

    name: str
    signal: str
    scope: str
    formula: str
    fn: Callable[[Any, Ops], Any]


ACTIVATIONS: dict[str, Activation] = {}
RECEPTORS: dict[str, Receptor] = {}


def register_activation(name: str, formula: str, fn: Callable[[Any, Ops], Any]) -> None:
    """Register an activation function under ``name`` (one line per new function)."""
    ACTIVATIONS[name] = Activation(name, formula, fn)


def register_receptor(
    name: str, signal: str, formula: str, fn: Callable[[Any, Ops], Any], scope: str = "muscle"
) -> None:
    """Register a receptor under ``name``; ``signal`` is the plant quantity it reads."""
    RECEPTORS[name] = Receptor(name, signal, scope, formula, fn)


register_activation("relu", "max(0, y)", lambda y, ops: ops.fmax(y, 0.0))
register_activation("clip01", "min(max(0, y), 1)", lambda y, ops: ops.fmin(ops.fmax(y, 0.0), 1.0))
register_activation("identity", "y", lambda y, ops: y)
register_activation("sigmoid", "1 / (1 + exp(-y))", lambda y, ops: 1.0 / (1.0 + ops.exp(-y)))

# Di Russo et al. 2023, eq. 11 (r_Ia after Prochazka 1999, lengthening only).
register_receptor(
    "spindle_velocity",
    "fiber_velocity_norm",
    "65/200 * sqrt(max(0, v_norm))",
    lambda v, ops: 65.0 / 200.0 * ops.sqrt(ops.fmax(v, 0.0)),
)
register_receptor("spindle_length", "fiber_length_norm", "l_norm", lambda x, ops: x)
# SCONE's MuscleVelocitySensor as a MuscleReflex reads it (no Prochazka transform)
register_receptor("fiber_velocity", "fiber_velocity_norm", "v_norm", lambda v, ops: v)
register_receptor("tendon_force", "tendon_force_norm", "f_norm", lambda x, ops: x)
register_receptor(
    "foot_contact", "foot_contact_force_norm", "f_contact / body weight", lambda x, ops: x, scope="leg"
)

#: SCONE's gait states, in its order: a state set's bit i is state i, so EarlyStance and
#: LateStance give the parameter prefix ``S00011``.
GAIT_STATES: tuple[str, ...] = ("EarlyStance", "LateStance", "Liftoff", "Swing", "Landing")

#: Gait-state machines: how a leg's state is found from its load and foot position.
GAIT_MACHINES: dict[str, str] = {
    "load": "two states: EarlyStance while the leg's vertical ground force exceeds the scenario's "
            "stance_threshold, Swing otherwise (the default when a network has no gait: block)",
    "scone": "SCONE's GaitStateController: EarlyStance, LateStance, Liftoff, Swing, Landing from the leg load "
             "(body weights) and the foot's sagittal position relative to the pelvis (leg lengths), with the "
             "contralateral leg's load and position",
}

#: Discrete events that can reset an oscillator.
EVENTS: dict[str, str] = {
    "heel_strike": "the leg enters stance (machine load: its vertical ground force rises through the threshold; "
                   "machine scone: it enters EarlyStance from Swing or Landing)",
    "toe_off": "the leg leaves stance (machine load: its vertical ground force falls through the threshold; "
               "machine scone: it enters Swing)",
}

#: Body signals a balance controller can feed back (angle and its rate).
BALANCE_SIGNALS: dict[str, str] = {
    "pelvis_tilt": "the pelvis_tilt coordinate (rad, OpenSim's sign: positive tilts backward) and its rate (rad/s)",
}

#: Oscillator models for the rhythm generator.
OSCILLATORS: dict[str, str] = {
    "phase": "dphi_i/dt = omega - coupling * sin(phi_i - phi_j - pi) (Aoi; Di Russo 2023 eq. 6)",
}

@dataclass(frozen=True)
class PatternShape:
    """A pattern-formation primitive ``fn(phase, mean, half_width, periodic, ops)`` of the
    normalized phase in [0, 1)."""

    name: str
    formula: str
    fn: Callable[[Any, float, float, bool, Ops], Any]


def _raised_cosine(phase: Any, mean: float, half_width: float, periodic: bool, ops: Ops) -> Any:
    d = phase - mean
    if periodic:  # distance around the cycle, in [-0.5, 0.5)
        d = d - ops.floor(d + 0.5)
    bump = 0.5 * (1.0 + ops.cos(math.pi * d / half_width))
    return bump * (ops.fabs(d) <= half_width)


#: Pattern shapes for the pattern-formation layer (Di Russo 2023 eq. 8).
PATTERN_SHAPES: dict[str, PatternShape] = {
    "raised_cosine": PatternShape(
        "raised_cosine",
        "0.5 (1 + cos(pi d / half_width)) for |d| <= half_width, d = phase - mean (around the cycle if periodic)",
        _raised_cosine,
    ),
}


def state_mask(states: tuple[str, ...] | list[str]) -> str:
    """SCONE's state-set prefix: ``S`` then one digit per state, last state first."""
    bits = ["1" if s in states else "0" for s in reversed(GAIT_STATES)]
    return "S" + "".join(bits)
