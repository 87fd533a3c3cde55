"""Muscle-tendon geometry of a plant spec as CasADi expressions of the coordinates.

Forward kinematics follows OpenSim 3's joint definitions: a body's frame is its parent's, moved
to the joint frame in the parent (``location_in_parent``, ``orientation_in_parent``), moved by
the joint's motion, and back from the joint frame in the child (``location``, ``orientation``).
Orientations are body-fixed X-Y-Z rotations. A planar joint rotates about z and translates in
x and y of its parent frame; a pin joint rotates about z; a custom joint applies its rotation
axes in order and translates along its translation axes in the parent frame; a weld is rigid.

MTU length is the sum of the distances between consecutive active path points (a conditional
point is active while its coordinate is in its range; a moving point's location is a function
of its coordinate, clamped to the coordinate's range as OpenSim clamps it). Moment arms are minus
the derivative of the length, by automatic differentiation, with a moving point's slope taken
at its coordinate's own value (:func:`force_jacobian`, as OpenSim applies a muscle's tension).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import casadi as ca
import numpy as np

from netspec.plant import Constant, Joint, Linear, PathPoint, PlantSpec, Spline


def spline_coefficients(x: list[float], y: list[float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Cubic spline coefficients ``b, c, d`` with Forsythe-Malcolm-Moler end conditions.

    ``s(t) = y[i] + b[i] h + c[i] h^2 + d[i] h^3`` for ``h = t - x[i]`` on ``[x[i], x[i+1]]``
    (OpenSim's SimmSpline). With two points the spline is the line through them.
    """
    xa, ya = np.asarray(x, float), np.asarray(y, float)
    n = len(xa)
    b, c, d = np.zeros(n), np.zeros(n), np.zeros(n)
    if n < 2:
        raise ValueError("a spline needs two points")
    if n < 3:
        b[:] = (ya[1] - ya[0]) / (xa[1] - xa[0])
        return b, c, d
    nm1 = n - 1
    d[0] = xa[1] - xa[0]
    c[1] = (ya[1] - ya[0]) / d[0]
    for i in range(1, nm1):
        d[i] = xa[i + 1] - xa[i]
        b[i] = 2.0 * (d[i - 1] + d[i])
        c[i + 1] = (ya[i + 1] - ya[i]) / d[i]
        c[i] = c[i + 1] - c[i]
    b[0] = -d[0]
    b[nm1] = -d[n - 2]
    c[0] = c[nm1] = 0.0
    if n > 3:
        c[0] = c[2] / (xa[3] - xa[1]) - c[1] / (xa[2] - xa[0])
        c[nm1] = c[n - 2] / (xa[nm1] - xa[n - 3]) - c[n - 3] / (xa[n - 2] - xa[n - 4])
        c[0] = c[0] * d[0] ** 2 / (xa[3] - xa[0])
        c[nm1] = -c[nm1] * d[n - 2] ** 2 / (xa[nm1] - xa[n - 4])
    for i in range(1, n):
        t = d[i - 1] / b[i - 1]
        b[i] -= t * d[i - 1]
        c[i] -= t * c[i - 1]
    c[nm1] /= b[nm1]
    for i in range(n - 2, -1, -1):
        c[i] = (c[i] - d[i] * c[i + 1]) / b[i]
    b[nm1] = (ya[nm1] - ya[n - 2]) / d[n - 2] + d[n - 2] * (c[n - 2] + 2.0 * c[nm1])
    for i in range(nm1):
        b[i] = (ya[i + 1] - ya[i]) / d[i] - d[i] * (c[i + 1] + 2.0 * c[i])
        d[i] = (c[i + 1] - c[i]) / d[i]
        c[i] = 3.0 * c[i]
    c[nm1] = 3.0 * c[nm1]
    d[nm1] = d[n - 2]
    return b, c, d


def function_value(fn: Constant | Linear | Spline, q: ca.SX) -> ca.SX:
    """A plant-spec function of one coordinate, as an expression (linear outside a spline).

    A spline is evaluated as one cubic whose origin and coefficients are those of the piece ``q``
    falls in, picked by 0/1 masks (SX has no branch): ``sum_i m_i v_i`` with exactly one ``m_i``
    equal to 1 is that piece's ``v_i`` exactly, so the value is the piece's own, to the bit, and its
    derivatives are one cubic's, not every masked piece's (docs/plant.md, "Where the compiled
    backend's time goes"). Splines on the same knots share their masks."""
    if isinstance(fn, Constant):
        return ca.SX(fn.value)
    if isinstance(fn, Linear):
        return fn.slope * q + fn.intercept
    b, c, d = spline_coefficients(fn.x, fn.y)
    x, y = list(fn.x), list(fn.y)
    masks = _piece_masks(x, q)
    # the pieces: the line below the first knot, the cubics between knots, the line beyond the last
    pieces = [(x[0], y[0], b[0], 0.0, 0.0)] + [(x[i], y[i], b[i], c[i], d[i]) for i in range(len(x) - 1)] + \
        [(x[-1], y[-1], b[-1], 0.0, 0.0)]
    x0, y0, b0, c0, d0 = (_picked(masks, [pc[k] for pc in pieces]) for k in range(5))
    h = q - x0
    return y0 + h * (b0 + h * (c0 + h * d0))


def _piece_masks(x: list[float], q: ca.SX) -> list[ca.SX]:
    """0/1 expressions, one per piece of a spline on knots ``x`` (below the first knot, between
    each two, beyond the last), exactly one of them 1: ``q`` in ``[x_i, x_i+1)``."""
    above = [q >= xi for xi in x]
    return [1 - above[0]] + [above[i] - above[i + 1] for i in range(len(x) - 1)] + [above[-1]]


def _picked(masks: list[ca.SX], values: list[float]) -> ca.SX:
    """``sum_i masks_i values_i`` (zero values left out; one distinct value needs no mask)."""
    if len(set(values)) == 1:
        return ca.SX(values[0])
    out = ca.SX(0)
    for m, v in zip(masks, values, strict=True):
        if v != 0.0:
            out = out + m * v
    return out


def rotation_xyz(angles: list[float] | ca.SX) -> ca.SX:
    """Body-fixed X-Y-Z rotation matrix."""
    a, b, c = angles[0], angles[1], angles[2]
    rx = ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, ca.cos(a), -ca.sin(a)), ca.horzcat(0, ca.sin(a), ca.cos(a)))
    ry = ca.vertcat(ca.horzcat(ca.cos(b), 0, ca.sin(b)), ca.horzcat(0, 1, 0), ca.horzcat(-ca.sin(b), 0, ca.cos(b)))
    rz = ca.vertcat(ca.horzcat(ca.cos(c), -ca.sin(c), 0), ca.horzcat(ca.sin(c), ca.cos(c), 0), ca.horzcat(0, 0, 1))
    return ca.mtimes([rx, ry, rz])


def axis_rotation(axis: list[float], angle: ca.SX) -> ca.SX:
    """Rotation by ``angle`` about a unit ``axis`` (Rodrigues)."""
    k = np.asarray(axis, float)
    k = k / np.linalg.norm(k)
    kx = ca.DM([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return ca.DM.eye(3) + ca.sin(angle) * kx + (1 - ca.cos(angle)) * ca.mtimes(kx, kx)


@dataclass(frozen=True)
class Frame:
    """A body frame in ground: rotation ``R`` and origin ``o``."""

    R: ca.SX
    o: ca.SX

    def point(self, local: list[float] | ca.SX) -> ca.SX:
        return ca.mtimes(self.R, ca.vertcat(*local) if isinstance(local, list) else local) + self.o


@dataclass(frozen=True)
class Pin:
    """A pin that stands in for a custom joint's translations: the child origin, in the joint
    frame of the parent, is ``centre + R(angle) offset`` (a fixed axis at ``centre``)."""

    centre: tuple[float, float, float]
    offset: tuple[float, float, float]

    def translation(self, angle: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The child origin's x and y in the parent's joint frame at the joint angles ``angle``."""
        c, s = np.cos(angle), np.sin(angle)
        return (self.centre[0] + c * self.offset[0] - s * self.offset[1],
                self.centre[1] + s * self.offset[0] + c * self.offset[1])


def fit_pin(plant: PlantSpec, child: str, lo: float | None = None, hi: float | None = None, n: int = 400) -> tuple[Pin, float]:
    """Least-squares pin for the custom joint of ``child`` over its coordinate range.

    ``c + Rz(q) r`` is linear in ``c`` and ``r``, so the best fixed axis is one linear
    least-squares solve. Returns the pin and the largest error of the child origin (m).
    """
    j = plant.joints[child]
    (coord,) = j.coordinates
    rng = plant.coordinates[coord].range
    qs = np.linspace(rng[0] if lo is None else lo, rng[1] if hi is None else hi, n)
    qv = ca.SX.sym("q")
    trans = ca.SX.zeros(3)
    angle = ca.SX(0)
    for ax in j.transform:
        value = function_value(ax.function, qv if ax.coordinate else ca.SX(0))
        if ax.kind == "translation":
            trans = trans + value * ca.DM(ax.axis)
        elif ax.coordinate:
            angle = value
    f = ca.Function("t", [qv], [trans, angle])
    rows, rhs = [], []
    for qq in qs:
        t, a = (np.array(v, float).ravel() for v in f(qq))
        c, s = np.cos(a[0]), np.sin(a[0])
        rows += [[1, 0, c, -s], [0, 1, s, c]]
        rhs += [t[0], t[1]]
    A, b = np.array(rows), np.array(rhs)
    sol = np.linalg.lstsq(A, b, rcond=None)[0]
    err = np.linalg.norm((A @ sol - b).reshape(-1, 2), axis=1).max()
    z = float(np.array(f(0.0)[0]).ravel()[2])
    return Pin((float(sol[0]), float(sol[1]), z), (float(sol[2]), float(sol[3]), 0.0)), float(err)


@dataclass(frozen=True)
class Coupling:
    """A custom joint's translation that is a function of its coordinate (the knee's tibia
    sliding on the femur): ``function(coordinate)`` metres along ``axis`` of the parent's joint
    frame. A skeleton simulator holds it as a prismatic joint tied to the coordinate."""

    child: str
    coordinate: str
    axis: tuple[float, float, float]
    function: Constant | Linear | Spline


def couplings(plant: PlantSpec, pins: dict[str, Pin] | None = None) -> list[Coupling]:
    """Every coordinate-dependent translation of the custom joints not replaced by a pin, in
    joint then axis order."""
    pins = pins or {}
    out = []
    for child, j in plant.joints.items():
        if j.type != "custom" or child in pins:
            continue
        for ax in j.transform:
            if ax.kind == "translation" and ax.coordinate is not None and not plant.coordinates[ax.coordinate].locked:
                out.append(Coupling(child, ax.coordinate, tuple(ax.axis), ax.function))
    return out


def coupling_functions(plant: PlantSpec, ties: list[Coupling], h: float) -> tuple[ca.Function, ca.Function]:
    """Two functions of ``(q, qdot)`` (plant order) from the same expressions:

    - ``coupling -> (ratio, target)``: each tie linearized at the coordinate predicted one step
      ``h`` ahead, ``q* = q + h qdot``, as ``s + ratio c = target`` for the translation ``s`` and
      its coordinate ``c`` (``ratio = -f'(q*)``, ``target = f(q*) - f'(q*) q*``): the row a
      velocity-level constraint solver enforces at the step's end;
    - ``coupling_state -> (position, rate)``: each tie's translation ``f(c)`` and its rate
      ``f'(c) cdot`` at the state itself.
    """
    names = list(plant.coordinates)
    q, qd = ca.SX.sym("q", len(names)), ca.SX.sym("qdot", len(names))
    c = ca.SX.sym("c")
    ratio, target, position, rate = [], [], [], []
    for tie in ties:
        f = function_value(tie.function, c)
        df = ca.jacobian(f, c)
        k = names.index(tie.coordinate)
        at = q[k] + h * qd[k]
        fv, dv = ca.substitute(f, c, at), ca.substitute(df, c, at)
        ratio.append(-dv)
        target.append(fv - dv * at)
        position.append(ca.substitute(f, c, q[k]))
        rate.append(ca.substitute(df, c, q[k]) * qd[k])
    return (ca.Function("coupling", [q, qd], [ca.vertcat(*ratio), ca.vertcat(*target)], ["q", "qdot"], ["ratio", "target"]),
            ca.Function("coupling_state", [q, qd], [ca.vertcat(*position), ca.vertcat(*rate)], ["q", "qdot"],
                        ["position", "rate"]))


class Kinematics:
    """Forward kinematics of a plant spec over the coordinate vector ``q`` (spec order).

    ``pins`` replaces the translations of the named children's custom joints by a fixed axis
    (:class:`Pin`), as a simulator without spline joints has to.
    """

    def __init__(self, plant: PlantSpec, q: ca.SX, pins: dict[str, Pin] | None = None) -> None:
        self.plant = plant
        self.q = q
        self.names = list(plant.coordinates)
        self.pins = pins or {}
        self.frames: dict[str, Frame] = {}
        roots = [b for b in plant.bodies if b not in plant.joints]
        for r in roots:
            self.frames[r] = Frame(ca.SX.eye(3), ca.SX.zeros(3))
        pending = dict(plant.joints)
        while pending:
            ready = [c for c, j in pending.items() if j.parent in self.frames]
            if not ready:
                raise ValueError(f"bodies not connected to ground: {sorted(pending)}")
            for child in ready:
                self.frames[child] = self._child(pending.pop(child))

    def coord(self, name: str) -> ca.SX:
        return self.q[self.names.index(name)]

    def _motion(self, j: Joint) -> tuple[ca.SX, ca.SX]:
        """Rotation and translation of the joint's child frame in its parent frame."""
        R, t = ca.SX.eye(3), ca.SX.zeros(3)
        if j.type == "planar":
            rz, tx, ty = (self.coord(c) for c in j.coordinates)
            return axis_rotation([0, 0, 1], rz), ca.vertcat(tx, ty, 0)
        if j.type == "pin":
            return axis_rotation([0, 0, 1], self.coord(j.coordinates[0])), t
        if j.type == "weld":
            return R, t
        for ax in j.transform:  # custom: rotations in order, translations in the parent frame
            qv = ca.SX(0) if ax.coordinate is None else self.coord(ax.coordinate)
            value = function_value(ax.function, qv)
            if ax.kind == "rotation":
                R = ca.mtimes(R, axis_rotation(ax.axis, value))
            else:
                t = t + value * ca.DM(ax.axis)
        pin = self.pins.get(j.child)
        if pin is not None:
            t = ca.DM(pin.centre) + ca.mtimes(R, ca.DM(pin.offset))
        return R, t

    def _child(self, j: Joint) -> Frame:
        parent = self.frames[j.parent]
        r_pj = rotation_xyz(j.orientation_in_parent)
        r_cj = rotation_xyz(j.orientation)
        r_m, t_m = self._motion(j)
        # parent -> joint frame in parent -> motion -> inverse of the joint frame in the child
        R = ca.mtimes([parent.R, r_pj, r_m, r_cj.T])
        o = parent.point(ca.vertcat(*j.location_in_parent) + ca.mtimes(r_pj, t_m - ca.mtimes(r_m, ca.mtimes(r_cj.T, ca.vertcat(*j.location)))))
        return Frame(R, o)


def _moving_location(kin: Kinematics, pt: PathPoint, at: ca.SX | None = None) -> ca.SX:
    """A moving point's location in its body with its coordinate at ``at`` (default its value):
    OpenSim (3.3's MovingPathPoint and 4.x) evaluates the functions at the coordinate clamped to
    the coordinate's range."""
    lo, hi = kin.plant.coordinates[pt.coordinate].range
    qc = ca.fmin(ca.fmax(kin.coord(pt.coordinate) if at is None else at, lo), hi)
    return ca.vertcat(*(function_value(getattr(pt, a), qc) for a in "xyz"))


def mtu_length(kin: Kinematics, muscle: str, moving: Callable[[PathPoint], ca.SX] | None = None) -> ca.SX:
    """Length of one muscle-tendon unit (conditional points skipped when inactive; ``moving``
    gives a moving point's location in its body, by default :func:`_moving_location`)."""
    m = kin.plant.muscles[muscle]
    last = None
    length = ca.SX(0)
    for pt in m.path:
        if pt.kind == "moving":
            local = moving(pt) if moving is not None else _moving_location(kin, pt)
        else:
            local = ca.vertcat(*pt.location)
        p = kin.frames[pt.body].point(local)
        if last is None:
            last = p
            continue
        seg = ca.norm_2(p - last)
        if pt.kind == "conditional":
            qc = kin.coord(pt.coordinate)
            active = ca.logic_and(qc >= pt.range[0], qc <= pt.range[1])
            length = length + ca.if_else(active, seg, 0.0)
            last = ca.if_else(active, p, last)
        else:
            length = length + seg
            last = p
    return length


def force_jacobian(kin: Kinematics, muscles: list[str]) -> ca.SX:
    """``dL/dq`` of the muscles as OpenSim applies their tension to the skeleton
    (``tau = -J^T F``): the length's Jacobian, except that a moving point contributes the
    derivative of its functions at its coordinate's own value (OpenSim's ``getdPointdQ``), not at
    the clamped one its position uses; the two differ only past the coordinate's range, where the
    position stops moving but the force keeps the spline's slope. ``kin.q`` must be a symbol."""
    q = kin.q
    frozen = ca.SX.sym("frozen", q.shape[0])  # q as the derivative does not see it
    x = ca.SX.sym("x")

    def moving(pt: PathPoint) -> ca.SX:  # the clamped position, moving with the unclamped slope
        i = kin.names.index(pt.coordinate)
        slope = ca.vertcat(*(ca.substitute(ca.jacobian(function_value(getattr(pt, a), x), x), x, frozen[i]) for a in "xyz"))
        return _moving_location(kin, pt, frozen[i]) + slope * (q[i] - frozen[i])

    lengths = ca.vertcat(*(mtu_length(kin, m, moving) for m in muscles))
    return ca.substitute(ca.jacobian(lengths, q), frozen, q)


def geometry_function(plant: PlantSpec, pins: dict[str, Pin] | None = None) -> ca.Function:
    """``muscle_geometry(q) -> (lengths, moment_arms, body_origins)``; ``moment_arms[m, j] = -dL_m/dq_j``
    as the muscle's tension acts (:func:`force_jacobian`: past a coordinate's range a moving
    point keeps its spline's slope)."""
    q = ca.SX.sym("q", len(plant.coordinates))
    kin = Kinematics(plant, q, pins)
    lengths = ca.vertcat(*(mtu_length(kin, m) for m in plant.muscles))
    arms = -force_jacobian(kin, list(plant.muscles))
    origins = ca.horzcat(*(kin.frames[b].o for b in plant.bodies)).T
    return ca.Function("muscle_geometry", [q], [lengths, arms, origins], ["q"], ["lengths", "moment_arms", "body_origins"])
