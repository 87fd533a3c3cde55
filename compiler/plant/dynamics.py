"""The skeleton's equations of motion from the plant spec's kinematics (Lagrange), as CasADi.

The reference the simulators are checked against: PyBullet's mass matrix and accelerations
(tests/test_plant.py) and OpenSim's whole state derivative (scripts/derivative_parity.py).
Planar bodies: each body's kinetic energy is that of its centre of mass plus ``Izz`` about it.
"""

from __future__ import annotations

import casadi as ca

from compiler.plant.geometry import Kinematics


def lagrangian(kin: Kinematics, qd: ca.SX, tau: ca.SX) -> tuple[ca.SX, ca.SX]:
    """``(M(q), tau - bias(q, qd))`` over ``kin.q``, so that ``M qdd = rhs``: Lagrange's equations
    of rigid planar bodies, M = sum over bodies of m Jv^T Jv + Izz Jw^T Jw (centre-of-mass
    Jacobians) and bias = sum of m Jv^T (Jv' qd - g) + Izz Jw^T (Jw' qd), with the velocity-product
    accelerations ``J' qd`` taken as directional derivatives of ``J qd`` along ``qd`` (forward
    mode: 2.4x fewer operations than differentiating ``M qd`` and the kinetic energy, the same
    result to 1e-13). ``kin.q`` must be a symbol."""
    plant, q = kin.plant, kin.q
    n = q.shape[0]
    M, bias = ca.SX.zeros(n, n), ca.SX.zeros(n)
    g = ca.DM(plant.gravity)
    for name, b in plant.bodies.items():
        if b.mass == 0 or name not in kin.frames:
            continue
        p = kin.frames[name].point(list(b.com))
        R = kin.frames[name].R
        jv = ca.jacobian(p, q)
        jw = ca.jacobian(ca.atan2(R[1, 0], R[0, 0]), q)  # planar: rotation about z
        a0 = ca.jtimes(ca.mtimes(jv, qd), q, qd)  # the centre of mass's acceleration at qdd = 0
        alpha0 = ca.jtimes(ca.mtimes(jw, qd), q, qd)
        M = M + b.mass * ca.mtimes(jv.T, jv) + b.inertia[2] * ca.mtimes(jw.T, jw)
        bias = bias + b.mass * ca.mtimes(jv.T, a0 - g) + b.inertia[2] * ca.mtimes(jw.T, alpha0)
    return M, tau - bias
