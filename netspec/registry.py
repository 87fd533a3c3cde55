"""Registered names: activation functions, receptors, gait states, events, balance signals,
oscillators, gait machines (and, in the rooms that implement them, measures and plant backends).

Adding an activation function or a receptor is one entry in one of these tables. Each entry
carries its formula as a function of an array namespace ``ops`` (numpy, or casadi: both have
``fmin``, ``fmax``, ``sqrt``, ``exp``), so the same entry serves the CasADi lowering and the numpy
reference implementation without this module importing either.

Names whose behaviour needs a room further down the pipeline (a gait machine's CasADi
expressions, a measure's evaluation, a plant backend) are :class:`Registry` entries: the name and
its description are registered where the checker can see them, and the behaviour is attached by
the room that owns it (``@GAIT_MACHINES.implement("scone")``). Asking a registry for a name it
lacks is a located ``unknown-name`` error listing the registered names; asking for one whose
behaviour was never attached is a programming error (``tests/test_registry.py`` checks that every
entry has one).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from typing import Any, Generic, TypeVar

from netspec.errors import Diagnostic, Location, SpecError, allowed_list, did_you_mean

Ops = Any  # numpy or casadi, duck-typed
T = TypeVar("T")


@dataclass
class Entry(Generic[T]):
    """A registered name: what it is (for checks and docs) and what it does (``impl``)."""

    name: str
    description: str
    impl: T | None = None


class Registry(Generic[T]):
    """Names that carry behaviour (Brian2's ``StateUpdateMethod.register``, Nengo's
    ``Builder.register``).

    ``kind`` names what is registered (``"gait machine"``) in messages. Iterating yields the names
    in registration order; ``in`` tests a name.
    """

    def __init__(self, kind: str, code: str = "bad-value") -> None:
        self.kind, self.code = kind, code
        self._entries: dict[str, Entry[T]] = {}

    def register(self, name: str, description: str, impl: T | None = None) -> None:
        """Register ``name`` (once); ``impl`` may come later through :meth:`implement`."""
        if name in self._entries:
            raise ValueError(f"{self.kind} {name!r} is registered twice")
        self._entries[name] = Entry(name, description, impl)

    def implement(self, name: str) -> Callable[[T], T]:
        """Decorator: attach the behaviour of an already registered ``name``."""

        def attach(impl: T) -> T:
            if name not in self._entries:
                raise ValueError(f"{self.kind} {name!r} is implemented but not registered")
            self._entries[name].impl = impl
            return impl

        return attach

    def __contains__(self, name: object) -> bool:
        return name in self._entries

    def __iter__(self) -> Iterator[str]:
        return iter(self._entries)

    def __len__(self) -> int:
        return len(self._entries)

    def items(self) -> list[tuple[str, str]]:
        """``(name, description)`` pairs, for docs and allowed-lists."""
        return [(e.name, e.description) for e in self._entries.values()]

    def entries(self) -> list[Entry[T]]:
        return list(self._entries.values())

    def unknown(self, name: str, where: Location | None, what: str | None = None) -> Diagnostic:
        """The located diagnostic for a name that is not registered."""
        label = what or self.kind
        return Diagnostic(self.code, f"{label} '{name}' is not registered{did_you_mean(name, self._entries)}", where,
                          allowed_list(self._entries))

    def get(self, name: str, where: Location | None = None, what: str | None = None) -> T:
        """The behaviour registered under ``name``.

        Raises
        ------
        SpecError
            For a name that is not registered, located at ``where``, listing the registered names.
        LookupError
            For a registered name without behaviour (a bug: its room never attached it).
        """
        entry = self._entries.get(name)
        if entry is None:
            raise SpecError([self.unknown(name, where, what)])
        if entry.impl is None:
            raise LookupError(f"{self.kind} {name!r} is registered but has no implementation attached")
        return entry.impl


@dataclass(frozen=True)
class Activation:
    """A neuron's output nonlinearity ``f(y)``."""

    name: str
    formula: str
    fn: Callable[[Any, Ops], Any]


@dataclass(frozen=True)
class Receptor:
    """A sensory signal ``r(t)`` computed from one normalized plant quantity.

    ``signal`` names the plant quantity; ``scope`` says whether it is measured per muscle, per
    leg (shared by the sensory neurons of every muscle on that side) or once for the body (shared
    by all). ``delay`` is its afferent delay in s when the receptor has its own (the vestibular
    and load pathways); ``None``: the muscle's ``delay``. A population's ``delay`` overrides both.
    """

    name: str
    signal: str
    scope: str
    formula: str
    fn: Callable[[Any, Ops], Any]
    delay: float | None = None


ACTIVATIONS: dict[str, Activation] = {}
RECEPTORS: dict[str, Receptor] = {}


def register_activation(name: str, formula: str, fn: Callable[[Any, Ops], Any]) -> None:
    """Register an activation function under ``name`` (one line per new function)."""
    ACTIVATIONS[name] = Activation(name, formula, fn)


def register_receptor(
    name: str, signal: str, formula: str, fn: Callable[[Any, Ops], Any], scope: str = "muscle",
    delay: float | None = None,
) -> None:
    """Register a receptor under ``name``; ``signal`` is the plant quantity it reads."""
    RECEPTORS[name] = Receptor(name, signal, scope, formula, fn, delay)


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
# Load receptors of the foot (Ib from the ground reaction, SCONE's LegLoadSensor): the magnitude of
# the leg's contact force in body weights. Its delay is the muscle's unless the population gives one.
register_receptor("leg_load", "leg_load", "|F_contact| / body weight", lambda x, ops: x, scope="leg")
# The vestibular organ's trunk orientation and angular velocity in the sagittal plane (the model's
# torso is welded to the pelvis, so the pelvis tilt is the trunk's; OpenSim's sign: + backward), rad
# and rad/s, with the paper's balance delay (5 ms) as their own.
register_receptor("trunk_tilt", "pelvis_tilt.angle", "pelvis tilt (rad, + backward)", lambda x, ops: x,
                  scope="body", delay=0.005)
register_receptor("trunk_tilt_rate", "pelvis_tilt.rate", "pelvis tilt rate (rad/s)", lambda x, ops: x,
                  scope="body", delay=0.005)
# Joint angle and velocity receptors of each leg (the coordinate of the leg's side), rad and rad/s.
for _joint, _coordinate in (("hip", "hip_flexion"), ("knee", "knee_angle"), ("ankle", "ankle_angle")):
    register_receptor(f"{_joint}_angle", f"{_coordinate}.angle", f"{_coordinate} (rad, OpenSim's sign)",
                      lambda x, ops: x, scope="leg")
    register_receptor(f"{_joint}_velocity", f"{_coordinate}.rate", f"d {_coordinate} / dt (rad/s)",
                      lambda x, ops: x, scope="leg")

#: SCONE's gait states, in its order: a state set's bit i is state i, so EarlyStance and
#: LateStance give the parameter prefix ``S00011``.
GAIT_STATES: tuple[str, ...] = ("EarlyStance", "LateStance", "Liftoff", "Swing", "Landing")

#: Gait-state machines: how a leg's state is found from its load and foot position. The
#: behaviour (CasADi expressions of the plant state) is attached in :mod:`compiler.plant.gait`.
GAIT_MACHINES: Registry[Any] = Registry("gait machine")
GAIT_MACHINES.register(
    "load", "two states: EarlyStance while the leg's vertical ground force exceeds the scenario's "
    "stance_threshold, Swing otherwise (the default when a network has no gait: block)")
GAIT_MACHINES.register(
    "scone", "SCONE's GaitStateController: EarlyStance, LateStance, Liftoff, Swing, Landing from the leg load "
    "(body weights) and the foot's sagittal position relative to the pelvis (leg lengths), with the "
    "contralateral leg's load and position")

#: Discrete events that can reset an oscillator.
EVENTS: dict[str, str] = {
    "heel_strike": "the leg enters stance (machine load: its vertical ground force rises through the threshold; "
                   "machine scone: it enters EarlyStance from Swing or Landing)",
    "toe_off": "the leg leaves stance (machine load: its vertical ground force falls through the threshold; "
               "machine scone: it enters Swing)",
    "load_onset": "the leg load (|contact force| / body weight, as SCONE's LegLoadSensor), seen cpg.reset_delay "
                  "late, rises through cpg.reset_threshold, whatever the gait state (the paper's SCONE fork's "
                  "PhaseOscillator: 50 ms, 0.1)",
}
#: The events a gait machine emits (the others are computed by the network from its own signals).
MACHINE_EVENTS: tuple[str, ...] = ("heel_strike", "toe_off")

@dataclass(frozen=True)
class BodySignal:
    """What a body signal reads: a coordinate's value (the angle) and its speed (the rate)."""

    coordinate: str


#: Body signals a balance controller (or a DofReflex) can feed back: the angle and its rate.
BALANCE_SIGNALS: Registry[BodySignal] = Registry("balance signal")
BALANCE_SIGNALS.register(
    "pelvis_tilt", "the pelvis_tilt coordinate (rad, OpenSim's sign: positive tilts backward) and its rate (rad/s)",
    BodySignal("pelvis_tilt"))


@dataclass(frozen=True)
class Oscillator:
    """A rhythm generator's phase model: ``rate(phi, others, omega, coupling, ops)`` is
    ``dphi/dt`` of one oscillator coupled to the phases ``others`` (rad)."""

    rate: Callable[[Any, list, Any, Any, Ops], Any]


#: Oscillator models for the rhythm generator.
OSCILLATORS: Registry[Oscillator] = Registry("oscillator")
OSCILLATORS.register(
    "phase", "dphi_i/dt = omega - coupling * sin(phi_i - phi_j - pi) (Aoi; Di Russo 2023 eq. 6)",
    Oscillator(lambda phi, others, omega, coupling, ops:
               omega - coupling * sum((ops.sin(phi - o - math.pi) for o in others), 0.0)))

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
