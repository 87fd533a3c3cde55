"""The skeleton's equations of motion from the plant spec's kinematics (Lagrange), as CasADi.

The reference the simulators are checked against: PyBullet's mass matrix and accelerations
(tests/test_plant.py) and OpenSim's whole state derivative (scripts/derivative_parity.py).
Planar bodies: each body's kinetic energy is that of its centre of mass plus ``Izz`` about it.
"""

from __future__ import annotations

import casadi as ca

from compiler.plant.geometry import Kinematics


def lagrangian(kin: Kinematics, qd: ca.SX, tau: ca.SX) -> tuple[ca.SX, ca.SX]:
    """``(M(q), tau - bias(q, qd))`` over ``kin.q``: M = sum over bodies of m Jv^T Jv + Izz Jw^T Jw
    (centre-of-mass Jacobians), the bias (velocity terms and gravity) from Lagrange's equations,
    so that ``M qdd = rhs``. ``kin.q`` must be a symbol."""
    plant, q = kin.plant, kin.q
    n = q.shape[0]
    M, V = ca.SX.zeros(n, n), ca.SX(0)
    for name, b in plant.bodies.items():
        if b.mass == 0 or name not in kin.frames:
            continue
        p = kin.frames[name].point(list(b.com))
        jv = ca.jacobian(p, q)
        R = kin.frames[name].R
        jw = ca.jacobian(ca.atan2(R[1, 0], R[0, 0]), q)  # planar: rotation about z
        M = M + b.mass * ca.mtimes(jv.T, jv) + b.inertia[2] * ca.mtimes(jw.T, jw)
        V = V - b.mass * ca.dot(ca.DM(plant.gravity), p)
    T = 0.5 * ca.mtimes([qd.T, M, qd])
    rhs = tau - (ca.mtimes(ca.jacobian(ca.mtimes(M, qd), q), qd) - ca.gradient(T, q) + ca.gradient(V, q))
    return M, rhs
