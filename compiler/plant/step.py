"""The plant's compiled step: muscles, geometry, contact and limits in one CasADi function.

``plant_step(q, qdot, muscles, excitation) -> (tau, muscles_next, sensors, grf, tau_muscles)``
(the vectors' layouts: :mod:`compiler.plant.layout`):

- ``q``, ``qdot``: every coordinate of the plant spec, in its order (locked ones at their value);
- ``muscles``: per muscle its activation then its fiber length (``2 n``);
- ``tau``: generalized forces of the muscles (``-J^T F`` with ``J = dL/dq``), the foot contacts
  and the coordinate limits, to be applied for the next control step;
- ``sensors``: per muscle the normalized fiber velocity (SCONE's: ``dlce / lopt``, in optimal
  fiber lengths per second, not OpenSim's ``dlce / (vmax lopt)``), the normalized fiber length
  and the normalized tendon force;
- ``grf``: per foot (right, left), the ground force on it (x, y) in newtons;
- ``tau_muscles``: the muscles' part of ``tau`` alone (held over plant substeps).

The kinematics are those of the simulated skeleton: the model's own (the knee's translations as
its splines say) unless ``pins`` replace a custom joint by a fixed axis
(:func:`compiler.plant.geometry.fit_pin`), so that muscle and contact forces do virtual work on the
same mechanism that is integrated.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np

from compiler.build import bind, merged
from compiler.plant.contact import (
    limit_generalized_forces,
    point_jacobian,
    sphere_forces,
)
from compiler.plant.geometry import Kinematics, Pin, fit_pin, force_jacobian, mtu_length
from compiler.plant.layout import FEET, foot_side
from compiler.plant.muscle import SIGNIFICANT, Thelen, muscle_step
from netspec.plant import PlantSpec


def muscle_sensors(th: Thelen, a: ca.SX, lce: ca.SX, lmt: ca.SX, force: ca.SX | None = None) -> list[ca.SX]:
    """Normalized fiber velocity (SCONE's ``dlce / lopt``), fiber length and tendon force
    (``force`` when the caller has it already)."""
    m = th.m
    f = th.tendon_force(lce, lmt) if force is None else force
    return [th.fiber_velocity(a, lce, lmt) / m.optimal_fiber_length, lce / m.optimal_fiber_length,
            f / m.max_isometric_force]


def default_pins(plant: PlantSpec) -> dict[str, Pin]:
    """A least-squares pin for every custom joint (the knees)."""
    return {c: fit_pin(plant, c)[0] for c, j in plant.joints.items() if j.type == "custom"}


@dataclass(frozen=True)
class LoweredPlant:
    plant: PlantSpec
    dt: float
    pins: dict[str, Pin]
    step: ca.Function
    #: ``(q, qdot, a, lce) ->`` each fiber's velocity from force equilibrium minus its share of the
    #: MTU's lengthening speed (:func:`fiber_share`); its root is the fiber's equilibrium
    fiber_mismatch: ca.Function
    coordinates: tuple[str, ...]
    muscles: tuple[str, ...]

    def equilibrium(self, q: np.ndarray, activation: float | np.ndarray, qdot: np.ndarray | None = None) -> np.ndarray:
        """Fiber lengths at force equilibrium at posture ``q``: at rest without ``qdot``; with it,
        moving as OpenSim's ``equilibrateMuscles`` has them (Thelen2003Muscle's initial
        equilibrium): the MTU's lengthening speed is shared between tendon and fiber in proportion
        to their stiffnesses, and the fiber's velocity from force equilibrium must equal its share.

        Either condition falls as the fiber lengthens, so each muscle's root is bisected, all
        muscles at once: 100 halvings of [minimum length, 3 optimal lengths], or fewer when a
        halving leaves every bracket as it was (the brackets have shrunk to neighbouring doubles:
        each later halving would repeat that one, so the result is the 100 halvings' to the bit,
        after 55-60 of them).
        """
        nm = len(self.muscles)
        acts = np.broadcast_to(np.asarray(activation, float), (nm,)).copy()
        lo = np.array([Thelen(self.plant.muscles[m]).min_fiber_length for m in self.muscles])
        hi = np.array([3.0 * self.plant.muscles[m].optimal_fiber_length for m in self.muscles])
        q = np.ascontiguousarray(q, float)
        qd = np.zeros(len(q)) if qdot is None else np.ascontiguousarray(qdot, float)  # at rest: no share to take
        mid, v = np.zeros(nm), np.zeros(nm)
        buf, trigger = bind(self.fiber_mismatch, (q, qd, acts, mid), (v,))  # buf holds the pointers while trigger runs
        for _ in range(100):
            mid[:] = 0.5 * (lo + hi)
            trigger()
            up = v > 0
            lo_next, hi_next = np.where(up, mid, lo), np.where(up, hi, mid)
            if np.array_equal(lo_next, lo) and np.array_equal(hi_next, hi):
                break  # a fixed point: (lo, hi) decide the next halving alone
            lo, hi = lo_next, hi_next
        return 0.5 * (lo + hi)


def lower_plant(plant: PlantSpec, dt: float = 0.001, substeps: int = 1, pins: dict[str, Pin] | None = None,
                scheme: str = "trapezoidal") -> LoweredPlant:
    """Build ``plant_step`` (and the fiber-rate function used to equilibrate the muscles), on the
    model's exact kinematics unless ``pins`` are given."""
    pins = {} if pins is None else pins
    names, muscles = list(plant.coordinates), list(plant.muscles)
    n, nm = len(names), len(muscles)
    q, qd = ca.SX.sym("q", n), ca.SX.sym("qdot", n)
    ms, u = ca.SX.sym("muscles", 2 * nm), ca.SX.sym("excitation", nm)
    kin = Kinematics(plant, q, pins)
    lengths = ca.vertcat(*(mtu_length(kin, m) for m in muscles))
    jac = ca.jacobian(lengths, q)
    speeds = ca.mtimes(jac, qd)
    jac_force = force_jacobian(kin, muscles)  # jac, but past a coordinate's range as OpenSim applies forces
    nxt, forces, sensors = [], [], []
    for i, name in enumerate(muscles):
        th = Thelen(plant.muscles[name])
        a, lce = muscle_step(th, ms[2 * i], ms[2 * i + 1], lengths[i], speeds[i], u[i], dt, substeps, scheme)
        lmt_end = lengths[i] + speeds[i] * dt
        f = th.tendon_force(lce, lmt_end)
        nxt += [a, lce]
        forces.append(f)
        sensors += muscle_sensors(th, a, lce, lmt_end, f)
    tau = -ca.mtimes(jac_force.T, ca.vertcat(*forces))
    tau_muscles = tau
    grf = {f: ca.SX.zeros(2) for f in FEET}
    for _, sph, force, point in sphere_forces(plant, kin, qd):
        tau = tau + ca.mtimes(point_jacobian(kin, sph.body, point).T, force)
        side = foot_side(sph.body)
        if side:
            grf[side] = grf[side] + force[:2]
    tau = tau + limit_generalized_forces(plant, kin, qd)
    step = merged(ca.Function("plant_step", [q, qd, ms, u],
                              [tau, ca.vertcat(*nxt), ca.vertcat(*sensors), ca.vertcat(*(grf[f] for f in FEET)), tau_muscles],
                              ["q", "qdot", "muscles", "excitation"], ["tau", "muscles_next", "sensors", "grf", "tau_muscles"]))
    # every fiber's velocity from force equilibrium against its share of the MTU speed, for the equilibrium
    a_v, l_v = ca.SX.sym("a", nm), ca.SX.sym("lce", nm)
    ths = [Thelen(plant.muscles[m]) for m in muscles]
    rates = ca.vertcat(*(th.fiber_velocity(a_v[k], l_v[k], lengths[k]) for k, th in enumerate(ths)))
    shares = ca.vertcat(*(fiber_share(th, a_v[k], l_v[k], lengths[k], speeds[k]) for k, th in enumerate(ths)))
    mismatch = ca.Function("fiber_mismatch", [q, qd, a_v, l_v], [rates - shares])
    return LoweredPlant(plant, dt, pins, step, mismatch, tuple(names), tuple(muscles))


def lower_plant_stepped(plant: PlantSpec, dt: float, muscle_substeps: int, plant_substeps: int, muscle_forces: str,
                        pins: dict[str, Pin] | None = None, scheme: str = "trapezoidal") -> LoweredPlant:
    """:func:`lower_plant` for a control step ``dt`` taken in ``plant_substeps`` skeleton substeps:
    with ``muscle_forces`` ``held`` the muscles step over ``dt`` (``muscle_substeps`` steps), with
    ``substep`` over each skeleton substep (an equal share of the muscle steps each).

    Raises
    ------
    ValueError
        With ``substep``, when ``muscle_substeps`` is not a multiple of ``plant_substeps`` (a
        scenario reports it located: :func:`netspec.scenario.check_step_settings`).
    """
    if muscle_forces == "substep":
        if muscle_substeps % plant_substeps:
            raise ValueError(f"{muscle_substeps} muscle substeps cannot be shared among {plant_substeps} plant substeps")
        return lower_plant(plant, dt / plant_substeps, muscle_substeps // plant_substeps, pins, scheme)
    return lower_plant(plant, dt, muscle_substeps, pins, scheme)


def fiber_share(th: Thelen, a: ca.SX, lce: ca.SX, lmt: ca.SX, vmt: ca.SX) -> ca.SX:
    """The fiber's share of the MTU lengthening speed ``vmt`` (m/s), as Thelen2003Muscle's initial
    equilibrium estimates it: tendon and fiber (along the tendon) as springs in series, the
    tendon taking ``K_fiber / (K_fiber + K_tendon)`` of the speed (all of it when slack), the fiber
    the rest, divided by cos(pennation). The stiffnesses are taken at the force-velocity
    multiplier that force equilibrium gives at this state."""
    m = th.m
    a_c = ca.fmin(ca.fmax(a, m.minimum_activation), 1.0)
    lce_c, cos_phi, tl = th.kinematics(lce, lmt)
    lopt, fiso, tsl = m.optimal_fiber_length, m.max_isometric_force, m.tendon_slack_length
    x, t = ca.SX.sym("lce"), ca.SX.sym("tl")
    fal, fpe = th.fal(lce_c / lopt), th.fpe(lce_c / lopt)
    fv = (th.fse(tl / tsl) / cos_phi - fpe) / ca.fmax(a_c * fal, SIGNIFICANT)  # equilibrium's multiplier
    h = th.height
    fm_at = (a_c * th.fal(x / lopt) * fv + th.fpe(x / lopt)) * fiso * ca.sqrt(1.0 - (h / x) ** 2)
    k_fiber = ca.substitute(ca.jacobian(fm_at, x), x, lce_c) * cos_phi  # d(F_m cos phi)/d(l_ce cos phi)
    k_tendon = ca.substitute(ca.jacobian(th.fse(t / tsl) * fiso, t), t, tl)
    split = ca.logic_and(ca.fabs(k_fiber + k_tendon) > SIGNIFICANT, tl > tsl)
    dtl = ca.if_else(split, k_fiber / (k_fiber + k_tendon) * vmt, vmt)
    return (vmt - dtl) * cos_phi


def sense_function(plant: PlantSpec, pins: dict[str, Pin]) -> ca.Function:
    """``plant_sense(q, qdot, muscles) -> (sensors, grf, com, com_velocity)`` at the current state.

    ``sensors`` as in ``plant_step`` (normalized fiber velocity, length, tendon force per
    muscle), ``grf`` per side (x, y) in N, the whole body's centre of mass and its velocity.
    """
    names, muscles = list(plant.coordinates), list(plant.muscles)
    q, qd = ca.SX.sym("q", len(names)), ca.SX.sym("qdot", len(names))
    ms = ca.SX.sym("muscles", 2 * len(muscles))
    kin = Kinematics(plant, q, pins)
    lengths = ca.vertcat(*(mtu_length(kin, m) for m in muscles))
    sensors = []
    for i, name in enumerate(muscles):
        sensors += muscle_sensors(Thelen(plant.muscles[name]), ms[2 * i], ms[2 * i + 1], lengths[i])
    grf = {f: ca.SX.zeros(2) for f in FEET}
    for _, sph, force, _ in sphere_forces(plant, kin, qd):
        if foot_side(sph.body):
            grf[foot_side(sph.body)] = grf[foot_side(sph.body)] + force[:2]
    mass = plant.mass
    com = sum((b.mass * kin.frames[n].point(list(b.com)) for n, b in plant.bodies.items() if b.mass > 0), ca.SX.zeros(3)) / mass
    com_v = ca.mtimes(ca.jacobian(com, q), qd)
    return ca.Function("plant_sense", [q, qd, ms], [ca.vertcat(*sensors), ca.vertcat(*(grf[f] for f in FEET)), com[:2], com_v[:2]],
                       ["q", "qdot", "muscles"], ["sensors", "grf", "com", "com_velocity"])


def point_force_function(plant: PlantSpec, pins: dict[str, Pin], body: str,
                         point: tuple[float, float, float] | None = None) -> ca.Function:
    """Generalized forces of a force (x, y, in ground) applied at a point of a body (in its
    frame; default its centre of mass)."""
    q, f = ca.SX.sym("q", len(plant.coordinates)), ca.SX.sym("f", 2)
    kin = Kinematics(plant, q, pins)
    point = kin.frames[body].point(list(plant.bodies[body].com if point is None else point))
    return ca.Function("point_force", [q, f], [ca.mtimes(ca.jacobian(point[:2], q).T, f)])


def pinned_forces_function(plant: PlantSpec, pins: dict[str, Pin]) -> ca.Function:
    """``plant_forces(q, qdot) -> (tau_contact, tau_limits, sphere_forces)`` with the skeleton's
    (pinned) kinematics, for substeps within a control step."""
    from compiler.plant.contact import contact_generalized_forces

    q = ca.SX.sym("q", len(plant.coordinates))
    qd = ca.SX.sym("qdot", len(plant.coordinates))
    kin = Kinematics(plant, q, pins)
    tau_c, forces = contact_generalized_forces(plant, kin, qd)
    return merged(ca.Function("plant_forces", [q, qd], [tau_c, limit_generalized_forces(plant, kin, qd),
                                                        ca.horzcat(*forces.values())],
                              ["q", "qdot"], ["tau_contact", "tau_limits", "sphere_forces"]))
