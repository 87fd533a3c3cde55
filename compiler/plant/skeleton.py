"""The skeleton integrated in CasADi: the compiled backend's equations of motion and its step.

:func:`skeleton_substep` is one step of the skeleton at ``h``: the contact and coordinate-limit
forces at the current state (as PyBullet's substeps recompute them), plus the generalized forces
held over the control step (the muscles' and the pushes'), then the accelerations from the
Lagrangian (:func:`compiler.plant.dynamics.lagrangian`: the mass matrix and bias forces of the
plant spec's kinematics, the knee's spline translations included exactly) and a semi-implicit
(symplectic) Euler step::

    qdd = M(q)^-1 (tau - bias(q, qdot)),   qdot' = qdot + h qdd,   q' = q + h qdot'

over the free coordinates (locked ones stay at their value, at rest).

Why this integrator: it is the one PyBullet uses (``btMultiBody`` updates the velocities, then
the positions with the new velocities), so the compiled and the PyBullet backends differ only
by PyBullet's constraint solver on the knee's ties, and every step-size figure measured for the
PyBullet plant (docs/plant.md, "Error against step size") carries over; it is explicit in the
forces, so its cost is one evaluation of the forces and one 9 x 9 solve per substep. The stiff
parts are handled where they are: the tendons inside the muscle step (linearly implicit
trapezoidal substeps), the Hunt-Crossley contact by the skeleton substeps (at 1 ms the explicit
contact chatters, at 0.5 ms, the scenarios' ``plant_substeps: 2``, it does not; a linearly
implicit contact step was not needed to reach OpenSim's accuracy, see docs/plant.md).
"""

from __future__ import annotations

import casadi as ca

from compiler.build import merged
from compiler.plant.contact import contact_generalized_forces, limit_generalized_forces
from compiler.plant.dynamics import lagrangian
from compiler.plant.geometry import Kinematics, Pin
from compiler.plant.step import LoweredPlant
from netspec.plant import PlantSpec


def skeleton_update(plant: PlantSpec, pins: dict[str, Pin], h: float) -> ca.Function:
    """``skeleton_update(q, qdot, tau) -> (q_next, qdot_next)``: one semi-implicit Euler step of
    ``h`` seconds under the total generalized force ``tau`` (muscles, contact, limits, pushes)."""
    n = len(plant.coordinates)
    q, qd, tau = ca.SX.sym("q", n), ca.SX.sym("qdot", n), ca.SX.sym("tau", n)
    M, rhs = lagrangian(Kinematics(plant, q, pins), qd, tau)
    free = [i for i, c in enumerate(plant.coordinates.values()) if not c.locked]
    qdd = ca.solve(M[free, free], rhs[free])
    qd_next = ca.SX.zeros(n)
    qd_next[free] = qd[free] + h * qdd
    return merged(ca.Function("skeleton_update", [q, qd, tau], [q + h * qd_next, qd_next], ["q", "qdot", "tau"],
                              ["q_next", "qdot_next"]))


def skeleton_substep(plant: PlantSpec, pins: dict[str, Pin], h: float) -> ca.Function:
    """``skeleton_substep(q, qdot, tau_held) -> (q_next, qdot_next)``: :func:`skeleton_update` with
    the contact and limit forces at ``(q, qdot)`` added to ``tau_held``."""
    n = len(plant.coordinates)
    q, qd, held = ca.SX.sym("q", n), ca.SX.sym("qdot", n), ca.SX.sym("tau_held", n)
    kin = Kinematics(plant, q, pins)
    tau_c, _ = contact_generalized_forces(plant, kin, qd)
    q_next, qd_next = skeleton_update(plant, pins, h)(q, qd, held + tau_c + limit_generalized_forces(plant, kin, qd))
    return merged(ca.Function("skeleton_substep", [q, qd, held], [q_next, qd_next], ["q", "qdot", "tau_held"],
                              ["q_next", "qdot_next"]))


def coupled_substep(lp: LoweredPlant) -> ca.Function:
    """``coupled_substep(q, qdot, muscles, excitation, tau_push) -> (q_next, qdot_next, muscles_next)``:
    the muscles and the skeleton stepped together over ``lp.dt`` (one plant substep of
    ``muscle_forces: substep``): the plant step's forces at ``(q, qdot)`` (muscles after their
    step, contact, limits) plus ``tau_push``, then :func:`skeleton_update`."""
    n, nm = len(lp.coordinates), len(lp.muscles)
    q, qd, ms, u, push = (ca.SX.sym("q", n), ca.SX.sym("qdot", n), ca.SX.sym("muscles", 2 * nm),
                          ca.SX.sym("excitation", nm), ca.SX.sym("tau_push", n))
    tau, ms_next, _, _, _ = lp.step(q, qd, ms, u)
    q_next, qd_next = skeleton_update(lp.plant, lp.pins, lp.dt)(q, qd, tau + push)
    return merged(ca.Function("coupled_substep", [q, qd, ms, u, push], [q_next, qd_next, ms_next],
                              ["q", "qdot", "muscles", "excitation", "tau_push"], ["q_next", "qdot_next", "muscles_next"]))


def substep_length(lp: LoweredPlant, dt: float, substeps: int, coupled: bool) -> float:
    """The skeleton's substep ``dt / substeps``; ``coupled`` substeps (the muscles stepped with the
    skeleton) need ``lp`` lowered at it (a ``ValueError`` otherwise)."""
    h = dt / substeps
    if coupled and abs(lp.dt - h) > 1e-15:
        raise ValueError(f"coupled substeps need the plant lowered at the substep ({h} s), not at {lp.dt} s")
    return h


def later_substeps(lp: LoweredPlant, h: float, count: int, coupled: bool, q: ca.MX, qd: ca.MX, ms: ca.MX,
                   u: ca.MX, tau_push: ca.MX, tau_held: ca.MX) -> tuple[ca.MX, ca.MX, ca.MX]:
    """``count`` skeleton substeps of ``h`` after the first, as MX calls of one substep function:
    contact and limits recomputed each, the muscle forces ``tau_held`` held (``coupled`` false) or
    the muscles ``ms`` stepped with the skeleton under the excitation ``u`` (``coupled``)."""
    if count > 0:
        follow = coupled_substep(lp) if coupled else skeleton_substep(lp.plant, lp.pins, h)
        for _ in range(count):
            if coupled:
                q, qd, ms = follow(q, qd, ms, u, tau_push)
            else:
                q, qd = follow(q, qd, tau_held)
    return q, qd, ms


def integrate(lp: LoweredPlant, dt: float, substeps: int, coupled: bool, q: ca.MX, qd: ca.MX, tau: ca.MX, ms_next: ca.MX,
              u: ca.MX, tau_push: ca.MX, tau_held: ca.MX) -> tuple[ca.MX, ca.MX, ca.MX]:
    """The skeleton over one control step ``dt`` in ``substeps``, as MX calls (one C function per
    substep, not the substep inlined ``substeps`` times): the first substep under ``tau`` (the plant
    step's total at the start: muscles, contact, limits, pushes), then :func:`later_substeps`.
    ``ms_next``: the muscles after the plant step. Returns the state after ``dt``."""
    h = substep_length(lp, dt, substeps, coupled)
    q, qd = skeleton_update(lp.plant, lp.pins, h)(q, qd, tau)
    return later_substeps(lp, h, substeps - 1, coupled, q, qd, ms_next, u, tau_push, tau_held)

