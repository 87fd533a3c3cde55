"""Foot contact and joint limits as CasADi expressions of the coordinates and their speeds.

Hunt-Crossley contact between spheres and the ground half space (y < 0), with Simbody's law as
OpenSim applies it (both surfaces of stiffness ``k``, so the effective stiffness is
``k / 2^(3/2)``): for depth ``d`` and approach speed ``v``,
``F_n = (4/3) k_eff sqrt(R) d^(3/2) (1 + 1.5 c v)`` (not below 0), friction
``F_t = -mu(v_s) F_n`` with ``mu = mu_d min(v_s / v_t, 1)`` (static = dynamic friction, no
viscous term, as in the paper's model) on the slip speed ``v_s`` of the contact point, which lies
``d/2`` inside the sphere's lowest point. Coordinate limit forces follow OpenSim's
CoordinateLimitForce (stiffness per degree, a smooth step over the transition, damping scaled
by the same step; damping per degree per second). Both become generalized forces through the Jacobians of their points, so a
simulator only has to apply one vector of joint forces.
"""

from __future__ import annotations

import math
from collections.abc import Iterator

import casadi as ca

from compiler.plant.geometry import Kinematics
from netspec.plant import ContactSphere, HuntCrossley, PlantSpec


def step_up(x: ca.SX) -> ca.SX:
    """Simbody's smooth step on [0, 1]: ``x^3 (10 - 15 x + 6 x^2)``, 0 below and 1 above."""
    t = ca.fmin(ca.fmax(x, 0.0), 1.0)
    return t**3 * (10.0 + t * (6.0 * t - 15.0))


def smooth_step(x: ca.SX, x0: float, x1: float, y0: float, y1: float) -> ca.SX:
    """SimTK::Function::Step: ``y0`` before ``x0``, ``y1`` after ``x1``, smooth between."""
    return y0 + (y1 - y0) * step_up((x - x0) / (x1 - x0))


def body_angle(kin: Kinematics, body: str) -> ca.SX:
    """Rotation of a body about z (planar models)."""
    R = kin.frames[body].R
    return ca.atan2(R[1, 0], R[0, 0])


def sphere_force(kin: Kinematics, qdot: ca.SX, sphere: ContactSphere, k: float, c: float, mu: float, vt: float) -> tuple[ca.SX, ca.SX, ca.SX]:
    """Ground force on one sphere: ``(force[3], point[3], depth)`` in ground."""
    force, point, depth, _ = _hunt_crossley(kin, qdot, sphere, k, c, mu, vt)
    return force, point, depth


def _hunt_crossley(kin: Kinematics, qdot: ca.SX, sphere: ContactSphere, k: float, c: float, mu: float, vt: float
                   ) -> tuple[ca.SX, ca.SX, ca.SX, ca.SX]:
    """:func:`sphere_force` and the Hunt-Crossley normal force before it is cut at 0."""
    q = kin.q
    centre = kin.frames[sphere.body].point(list(sphere.location))
    v = ca.mtimes(ca.jacobian(centre, q), qdot)
    omega = ca.mtimes(ca.jacobian(body_angle(kin, sphere.body), q), qdot)
    r = sphere.radius
    depth = r - centre[1]
    d = ca.fmax(depth, 0.0)
    k_eff = k / 2.0 ** 1.5
    approach = -v[1]
    raw = 4.0 / 3.0 * k_eff * ca.sqrt(r) * d**1.5 * (1.0 + 1.5 * c * approach)
    fn = ca.fmax(0.0, raw)
    lever = r - 0.5 * d  # contact point: halfway into the overlap
    slip = v[0] + omega * lever  # spin about z moves the lowest point along +x
    ft = -mu * ca.fmin(ca.fmax(slip / vt, -1.0), 1.0) * fn
    force = ca.vertcat(ft, fn, 0.0)
    point = centre - ca.vertcat(0.0, lever, 0.0)
    return ca.if_else(depth > 0.0, force, ca.DM.zeros(3)), point, depth, raw


def sphere_forces(plant: PlantSpec, kin: Kinematics, qdot: ca.SX) -> list[tuple[str, ContactSphere, ca.SX, ca.SX]]:
    """Every contact sphere's ground force and the point it acts at, ``(name, sphere, force[3],
    point[3])``, each Hunt-Crossley force's contacts combined by its ``separation`` rule.

    ``simbody`` reproduces Simbody's ``HuntCrossleyForceImpl::calcForce``, which OpenSim uses: it
    visits the force's contacts in the order its ``GeneralContactSubsystem`` finds them (a sweep
    along the ground axis over which the surfaces' bounding-sphere centres spread most, by the low
    end of each bounding sphere; the half space's is infinite, so it pairs with every sphere) and
    returns at the first contact whose Hunt-Crossley force is not positive, so that a heel lifting
    off fast enough (faster than 1 / (1.5 c)) also switches off the toes after it. Equal ends are
    taken in the order of ``geometry``.
    """
    out = []
    for hc in plant.contact_forces.values():
        members = [(g, plant.contact_geometry[g]) for g in hc.geometry]
        done = []
        for g, sph in members:
            if isinstance(sph, ContactSphere):
                force, point, depth, raw = _hunt_crossley(kin, qdot, sph, hc.stiffness, hc.dissipation,
                                                          hc.dynamic_friction, hc.transition_velocity)
                done.append((g, sph, force, point, depth, raw))
        if hc.separation == "simbody" and len(done) > 1:
            centres = {g: kin.frames[geo.body].point(list(geo.location)) for g, geo in members}
            mean = sum(centres.values(), ca.SX.zeros(3)) / len(centres)
            spread = [sum((ca.fabs(c[a] - mean[a]) for c in centres.values()), ca.SX(0)) for a in range(3)]
            x_or_y = ca.if_else(spread[0] > spread[1], 0, 1)
            z_wins = spread[2] > ca.if_else(x_or_y == 0, spread[0], spread[1])
            ends = [ca.if_else(z_wins, centres[g][2], ca.if_else(x_or_y == 0, centres[g][0], centres[g][1])) - sph.radius
                    for g, sph, *_ in done]
            # a contact in touch whose Hunt-Crossley force is not positive ends the visit
            ends_visit = [ca.logic_and(depth > 0.0, raw <= 0.0) for *_, depth, raw in done]
            kept = []
            for i, (g, sph, force, point, depth, raw) in enumerate(done):
                stop = ca.SX(0)
                for j in range(len(done)):
                    if j != i:
                        earlier = ends[j] <= ends[i] if j < i else ends[j] < ends[i]
                        stop = ca.logic_or(stop, ca.logic_and(earlier, ends_visit[j]))
                kept.append((g, sph, ca.if_else(stop, ca.DM.zeros(3), force), point, depth, raw))
            done = kept
        out += [(g, sph, force, point) for g, sph, force, point, _, _ in done]
    return out


def spheres(plant: PlantSpec) -> Iterator[tuple[str, ContactSphere, HuntCrossley]]:
    """Every contact sphere with the Hunt-Crossley parameters that act on it."""
    for hc in plant.contact_forces.values():
        for gname in hc.geometry:
            g = plant.contact_geometry[gname]
            if isinstance(g, ContactSphere):
                yield gname, g, hc


def contact_generalized_forces(plant: PlantSpec, kin: Kinematics, qdot: ca.SX) -> tuple[ca.SX, dict[str, ca.SX]]:
    """Generalized forces of every Hunt-Crossley contact, and the force on each sphere."""
    q = kin.q
    tau = ca.SX.zeros(q.shape[0])
    forces: dict[str, ca.SX] = {}
    for _, _, hc in spheres(plant):
        if abs(hc.static_friction - hc.dynamic_friction) > 1e-12 or hc.viscous_friction != 0.0:
            raise NotImplementedError("only equal static and dynamic friction without viscous friction")
    for gname, g, f, point in sphere_forces(plant, kin, qdot):
        tau = tau + ca.mtimes(point_jacobian(kin, g.body, point).T, f)
        forces[gname] = f
    return tau, forces


def point_jacobian(kin: Kinematics, body: str, point: ca.SX) -> ca.SX:
    """Jacobian of the material point of ``body`` that is at ``point`` now (force -> J^T f)."""
    local = ca.mtimes(kin.frames[body].R.T, point - kin.frames[body].o)
    p_sym = ca.SX.sym("p", 3)
    return ca.substitute(ca.jacobian(kin.frames[body].point(p_sym), kin.q), p_sym, local)


def limit_generalized_forces(plant: PlantSpec, kin: Kinematics, qdot: ca.SX) -> ca.SX:
    """OpenSim CoordinateLimitForce torques (limits in degrees for rotational coordinates)."""
    names = list(plant.coordinates)
    tau = [ca.SX(0)] * len(names)
    for lf in plant.limit_forces.values():
        i = names.index(lf.coordinate)
        w = math.pi / 180.0 if plant.coordinates[lf.coordinate].motion == "rotational" else 1.0
        q, u = kin.q[i], qdot[i]
        k_up, k_lo = lf.upper_stiffness / w, lf.lower_stiffness / w
        K_up = smooth_step(q, w * lf.upper_limit, w * (lf.upper_limit + lf.transition), 0.0, k_up)
        K_lo = smooth_step(q, w * (lf.lower_limit - lf.transition), w * lf.lower_limit, k_lo, 0.0)
        damping = lf.damping / w  # per degree per second, like the stiffness
        f = -K_up * (q - w * lf.upper_limit) + K_lo * (w * lf.lower_limit - q) - damping * (K_up / k_up + K_lo / k_lo) * u
        tau[i] = tau[i] + f
    return ca.vertcat(*tau)


def forces_function(plant: PlantSpec) -> ca.Function:
    """``plant_forces(q, qdot) -> (tau_contact, tau_limits, sphere_forces[3 x n])``."""
    q = ca.SX.sym("q", len(plant.coordinates))
    qdot = ca.SX.sym("qdot", len(plant.coordinates))
    kin = Kinematics(plant, q)
    tau_c, forces = contact_generalized_forces(plant, kin, qdot)
    tau_l = limit_generalized_forces(plant, kin, qdot)
    return ca.Function("plant_forces", [q, qdot], [tau_c, tau_l, ca.horzcat(*forces.values())],
                       ["q", "qdot"], ["tau_contact", "tau_limits", "sphere_forces"])
