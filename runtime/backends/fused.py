"""What the PyBullet and the compiled backends share: the network fused with the plant's forces in
one compiled step, and SCONE's start.

:func:`closed_loop_function` builds ``closed_loop_step``: the plant's sensors at the current
state, the network's inputs (gait state, ground load, phase events) and its step, the muscles'
step under its excitations (over the control step, or over the first plant substep with
``muscle_forces: substep``), and the generalized forces for the next (sub)step (muscles,
contact, limits, pushes; the pushes' and the plant-ordered excitations also alone, for the
substeps that follow). A backend integrates the skeleton under those forces; PyBullet does it
with its own engine, the compiled backend with :mod:`compiler.plant.skeleton` inside the same
C function.

:class:`FusedBackend` holds the arrays the step is bound to and starts a run as SCONE does
(:meth:`FusedBackend.reset`); a subclass says how the skeleton's state is placed
(:meth:`FusedBackend._place`) and how it is stepped.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from compiler.build import merged
from compiler.plant.step import point_force_function, sense_function
from runtime.assembly import Assembly
from runtime.backends.base import PlantBackend

#: the outputs of ``closed_loop_step``, in order
OUTPUTS = ("tau", "x_next", "muscles_next", "stance", "excitation", "probes", "grf", "com", "com_velocity", "tau_held",
           "tau_push", "plant_excitation")
#: its inputs, in order
INPUTS = ("q", "qdot", "x", "muscles", "stance_prev", "p", "perturbation", "noise")


@dataclass(frozen=True)
class FusedFunctions:
    #: ``closed_loop_step(q, qdot, x, muscles, stance_prev, p, perturbation, noise) -> OUTPUTS``
    step: ca.Function
    #: ``plant_sense(q, qdot, muscles) -> (sensors, grf, com, com_velocity)``
    sense: ca.Function
    #: ``sensor_channels(q, qdot, muscles) -> the network's sensor channels``, noise-free (for the
    #: delay lines at the start)
    channels: ca.Function


def closed_loop_function(asm: Assembly) -> FusedFunctions:
    """The network, the muscles, geometry, contact, limits and pushes of a scenario in one step."""
    lay, lp, plant = asm.layout, asm.lowered_plant, asm.plant
    n, nm, sides = len(asm.coordinates), len(lp.muscles), len(asm.sides)
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qdot", n)
    xn, ms = ca.SX.sym("x", lay.n_x), ca.SX.sym("muscles", 2 * nm)
    prev, p = ca.SX.sym("stance_prev", sides), ca.SX.sym("p", len(lay.parameters))
    rows = max(1, len(asm.pushes))
    force, noise = ca.SX.sym("perturbation", 2 * rows), ca.SX.sym("noise", len(lay.sensors))
    sense = sense_function(plant, lp.pins)
    pushes = [point_force_function(plant, lp.pins, body, point) for body, point in asm.pushes]

    def push(q: ca.SX, force: ca.SX) -> ca.SX:  # each row of the perturbation at its body's point
        return sum((f(q, force[2 * k:2 * k + 2]) for k, f in enumerate(pushes)), ca.SX.zeros(q.shape[0]))

    psens, grf, com, com_v = sense(q, qd, ms)
    sig = asm.inputs(q, qd, psens, grf, prev, p)
    channels = ca.Function("sensor_channels", [q, qd, ms], [sig.sensors])
    xn_next, exc, probes = asm.network.step(xn, sig.sensors * (1.0 + noise), sig.events, p)
    u = asm.to_plant(exc)
    tau, ms_next, _, _, tau_mus = lp.step(q, qd, ms, u)
    tau_push = push(q, force)
    tau = tau + tau_push
    step = merged(ca.Function("closed_loop_step", [q, qd, xn, ms, prev, p, force, noise],
                              [tau, xn_next, ms_next, sig.stance, exc, probes, grf, com, com_v, tau_mus + tau_push, tau_push, u],
                              list(INPUTS), list(OUTPUTS)))
    return FusedFunctions(step, sense, channels)


class FusedBackend(PlantBackend):
    """A backend whose network runs fused with the plant's forces (:func:`closed_loop_function`).

    Subclasses fill :attr:`q`, :attr:`qdot`, :attr:`a` (the arrays bound to their compiled step:
    ``x``, ``muscles``, ``prev``, ``p``, ``exc``, ``stance``, ``sensors0``), :attr:`_trigger` (the
    buffered call of the step) and :attr:`init_fn` (``network_init``)."""

    q: np.ndarray
    qdot: np.ndarray
    sense: ca.Function
    channels: ca.Function
    init_fn: ca.Function
    #: the step's buffered call (:func:`compiler.build.bind`)
    _trigger: Callable[[], None]
    #: the network's excitations in the plant's muscle order
    _first: np.ndarray

    @abstractmethod
    def _place(self, q0: np.ndarray, u0: np.ndarray) -> None:
        """Put the skeleton at ``q0`` with speeds ``u0`` (into :attr:`q` and :attr:`qdot` too)."""

    def reset(self, p: np.ndarray, q0: np.ndarray, u0: np.ndarray) -> float:
        a, lp = self.a, self.assembly.lowered_plant
        a["p"][:] = p
        self._place(q0, u0)
        init = self.assembly.spec.initial_state
        act, qd = init.activation, (self.qdot if init.fibers == "moving" else None)
        a["muscles"][0::2] = act  # SCONE's start: equilibrate at 0.05, ...
        a["muscles"][1::2] = lp.equilibrium(self.q, act, qd)
        _, _, com, _ = (np.array(v).ravel() for v in self.sense(self.q, self.qdot, a["muscles"]))
        # the network's delay lines start filled with the initial sensor values
        a["sensors0"][:] = np.array(self.channels(self.q, self.qdot, a["muscles"])).ravel()
        a["x"][:] = np.array(self.init_fn(a["p"], a["sensors0"])).ravel()
        # ... then set each activation to the controller's first output and equilibrate again
        self.perturbation[:] = 0.0
        self.noise[:] = 0.0  # the first output must not see the previous run's last noise sample
        a["prev"][:] = self.assembly.machine.start
        self._trigger()
        first = a["exc"][self._first]
        a["muscles"][0::2] = first
        a["muscles"][1::2] = lp.equilibrium(self.q, first, qd)
        a["prev"][:] = a["stance"]  # the gait state found at the start
        return float(com[1])

    def finite(self) -> bool:
        a = self.a
        # a NaN can hide in the network (the excitation clamp swallows it): check the sums
        return bool(np.isfinite(a["tau"].sum()) and np.isfinite(a["muscles_next"].sum()) and np.isfinite(a["x_next"].sum()))
