"""The PyBullet backend: a planar multibody built from a plant spec, driven by generalized forces.

PyBullet integrates the skeleton (semi-implicit Euler at the control step); muscles, contact and
joint limits are computed in the compiled plant step (:mod:`compiler.plant.step`) and applied as
joint forces, so one control step costs three PyBullet calls: ``getJointStates``,
``setJointMotorControlArray`` (torques) and ``stepSimulation``. PyBullet's own collisions,
motors and damping are off. The knee is the model's own: the tibia translates on the femur as the
knee's splines say, through one massless prismatic link per translation, each tied to the knee
angle by a gear constraint relinearized every step (:meth:`BulletPlant.apply`); with ``pins`` it is
a pin at the least-squares axis instead (``compiler.plant.geometry.fit_pin``).

- :class:`BulletPlant`: the multibody alone;
- :class:`PlantSimulator`: the plant open loop (excitations in, for parity checks);
- :class:`PyBulletBackend`: the closed-loop backend, with the network fused into the compiled step.

``plant_substeps`` > 1 steps the skeleton at ``dt / plant_substeps`` with the contact and limit
forces recomputed each substep and the muscle forces held (the muscles and the network advance
once per ``dt``; with ``muscle_forces: substep`` the muscles step with each substep instead): at
1 ms the explicit contact chatters, at 0.5 ms it does not (docs/fidelity.md).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from pathlib import Path

import casadi as ca
import numpy as np

from compiler.build import bind
from compiler.plant.geometry import Pin, coupling_functions, couplings, function_value
from netspec.plant import PlantSpec
from runtime.assembly import Assembly
from runtime.backends import PLANT_BACKENDS
from runtime.backends.base import View
from runtime.backends.fused import FusedBackend, closed_loop_function
from runtime.backends.quiet import import_quietly

pb = import_quietly("pybullet")  # its import prints its build time on stderr, on every run


class BulletPlant:
    """A PyBullet multibody (DIRECT mode) of a planar plant spec.

    ``q`` and ``qdot`` are in the plant spec's coordinate order; locked coordinates are welded
    at their default value and stay at it.

    A custom joint whose translations are functions of its coordinate (the knee) gets a massless
    prismatic link per such translation, between the parent and the child, tied to the
    coordinate ``c`` by a gear constraint ``s + ratio c = target``: the tie ``s = f(c)``
    linearized at the coordinate predicted ``horizon`` ahead (``c + horizon cdot``, the next
    relinearization: every ``relinearize_every`` steps) and enforced in full at every step (error
    reduction 1). The translation then follows the spline to ``f'' (horizon dc)^2 / 2`` (1e-7 m at
    10 rad/s and 1 ms), and the constraint's force does the virtual work of the coupled knee: the
    skeleton's mass matrix is the spline-knee Lagrangian's, its accelerations the Lagrangian's to
    the solver's tolerance (``tests/test_plant.py``).
    """

    #: the solver's global error reduction; the ties' own factor makes their correction complete
    ERP = 0.2
    #: the ties' solver: iterations and residual (200 / 1e-10 cost what the defaults 50 / 1e-7 do
    #: here, with accelerations 10-60x closer to the Lagrangian's)
    SOLVER = {"numSolverIterations": 200, "solverResidualThreshold": 1e-10}

    def __init__(self, plant: PlantSpec, dt: float = 0.001, pins: dict[str, Pin] | None = None,
                 relinearize_every: int = 1) -> None:
        self.plant = plant
        self.dt = dt
        self.horizon = dt * relinearize_every
        self.pins = pins or {}
        self.names = list(plant.coordinates)
        self.ties = couplings(plant, self.pins)
        self.client = pb.connect(pb.DIRECT)
        c = self.client
        pb.setGravity(*plant.gravity, physicsClientId=c)
        pb.setTimeStep(dt, physicsClientId=c)
        pb.setPhysicsEngineParameter(numSubSteps=0, erp=self.ERP, **self.SOLVER, physicsClientId=c)
        self._build()
        self._tie()

    # ---------------------------------------------------------------- construction
    def _build(self) -> None:
        plant, c = self.plant, self.client
        masses, inertial_pos, parents, positions, orientations, types, axes = [], [], [], [], [], [], []
        link_of: dict[str, int] = {}
        offset: dict[str, np.ndarray] = {}  # body origin in its link frame
        self.joint_of: dict[str, int] = {}  # coordinate -> PyBullet joint index
        inertias = []

        def add(mass: float, com: list[float], inertia: list[float], parent: int, pos: np.ndarray, orn: list[float], jtype: int, axis: list[float]) -> int:
            masses.append(mass)
            inertial_pos.append(list(com))
            inertias.append(inertia)
            parents.append(parent)
            positions.append(list(map(float, pos)))
            orientations.append(orn)
            types.append(jtype)
            axes.append(axis)
            return len(masses) - 1

        ident = [0.0, 0.0, 0.0, 1.0]
        self.tie_links: list[int] = []  # the prismatic link of each tie, in self.ties order
        pelvis_joint = next(j for j in plant.joints.values() if j.type == "planar")
        rz, tx, ty = pelvis_joint.coordinates
        i_tx = add(0.0, [0, 0, 0], [0, 0, 0], 0, np.zeros(3), ident, pb.JOINT_PRISMATIC, [1, 0, 0])
        i_ty = add(0.0, [0, 0, 0], [0, 0, 0], i_tx + 1, np.zeros(3), ident, pb.JOINT_PRISMATIC, [0, 1, 0])
        root = pelvis_joint.child
        b = plant.bodies[root]
        link_of[root] = add(b.mass, b.com, b.inertia[:3], i_ty + 1, np.zeros(3), ident, pb.JOINT_REVOLUTE, [0, 0, 1])
        offset[root] = np.zeros(3)
        self.joint_of.update({tx: i_tx, ty: i_ty, rz: link_of[root]})
        children: dict[str, list[str]] = {}
        for ch, j in plant.joints.items():
            if j.type != "planar":
                children.setdefault(j.parent, []).append(ch)

        def visit(parent: str) -> None:
            # depth first: PyBullet orders links depth first, so indices then match ours
            for child in children.get(parent, []):
                j = plant.joints[child]
                body = plant.bodies[child]
                if body.mass == 0.0 and not children.get(child):
                    continue  # a massless leaf (the head) changes nothing
                parent_link = link_of[j.parent] + 1
                base = np.asarray(j.location_in_parent) + offset[j.parent] - np.asarray(j.location)
                orn = ident
                if j.type == "custom" and child in self.pins:
                    pin = self.pins[child]
                    pos, origin = np.asarray(pin.centre) + offset[j.parent], np.asarray(pin.offset)
                    jt = pb.JOINT_REVOLUTE
                elif j.type == "custom" and not plant.coordinates[j.coordinates[0]].locked:
                    pos, origin, jt = self._custom(j, base), np.zeros(3), pb.JOINT_REVOLUTE
                    for tie in (t for t in self.ties if t.child == child):  # the translations, then the rotation
                        k = add(0.0, [0, 0, 0], [0, 0, 0], parent_link, pos, ident, pb.JOINT_PRISMATIC, list(tie.axis))
                        self.tie_links.append(k)
                        parent_link, pos = k + 1, np.zeros(3)
                elif j.type in ("pin", "custom") and not plant.coordinates[j.coordinates[0]].locked:
                    pos, origin, jt = base, np.zeros(3), pb.JOINT_REVOLUTE
                else:  # weld, or a locked coordinate welded at its value
                    pos, origin, jt = base, np.zeros(3), pb.JOINT_FIXED
                    if j.coordinates:
                        orn = list(pb.getQuaternionFromEuler([0, 0, plant.coordinates[j.coordinates[0]].default]))
                idx = add(body.mass, list(np.asarray(body.com) + origin), body.inertia[:3], parent_link, pos, orn, jt, [0, 0, 1])
                link_of[child], offset[child] = idx, origin
                if jt == pb.JOINT_REVOLUTE:
                    self.joint_of[j.coordinates[0]] = idx
                visit(child)

        visit(root)
        self.links = link_of
        n = len(masses)
        self.body = pb.createMultiBody(
            baseMass=0.0, baseCollisionShapeIndex=-1, baseVisualShapeIndex=-1, basePosition=[0, 0, 0],
            linkMasses=masses, linkCollisionShapeIndices=[-1] * n, linkVisualShapeIndices=[-1] * n,
            linkPositions=positions, linkOrientations=orientations, linkInertialFramePositions=inertial_pos,
            linkInertialFrameOrientations=[ident] * n, linkParentIndices=parents, linkJointTypes=types,
            linkJointAxis=axes, useMaximalCoordinates=False, physicsClientId=c)
        for i in range(n):
            pb.changeDynamics(self.body, i, linearDamping=0.0, angularDamping=0.0, jointDamping=0.0,
                              localInertiaDiagonal=inertias[i], physicsClientId=c)
        self.free = [k for k in self.names if k in self.joint_of]
        self.indices = [self.joint_of[k] for k in self.free]
        self.map = np.array([self.names.index(k) for k in self.free])
        # the free coordinates are usually the first ones, in order: a slice then, not a gather
        self._take = slice(0, len(self.map)) if np.array_equal(self.map, np.arange(len(self.map))) else self.map
        pb.setJointMotorControlArray(self.body, self.indices + self.tie_links, pb.VELOCITY_CONTROL,
                                     forces=[0.0] * (len(self.indices) + len(self.tie_links)), physicsClientId=c)
        self.q = np.array([self.plant.coordinates[k].default for k in self.names], float)
        self.qdot = np.zeros(len(self.names))

    def _custom(self, j: object, base: np.ndarray) -> np.ndarray:
        """Where a custom joint's rotation sits before its tied translations: ``base`` plus its
        constant translations. Only a rotation about z equal to the coordinate is supported."""
        from netspec.plant import Constant, Linear

        pos = np.array(base, float)
        for ax in j.transform:
            if ax.kind == "translation" and ax.coordinate is None:  # as the kinematics read it: at 0
                pos += float(ca.evalf(function_value(ax.function, ca.SX(0)))) * np.asarray(ax.axis)
            elif ax.kind == "rotation":
                about_z = list(ax.axis) == [0, 0, 1] and isinstance(ax.function, Linear) and ax.function.slope == 1 \
                    and ax.function.intercept == 0
                still = ax.coordinate is None and isinstance(ax.function, Constant) and ax.function.value == 0
                if not (about_z or still):
                    raise ValueError(f"joint {j.name}: the PyBullet skeleton supports a custom joint's rotation only as "
                                     f"its coordinate about z (axis {ax.axis}, {ax.function})")
        return pos

    def _tie(self) -> None:
        """One gear constraint per tie, and the compiled linearization they are updated from."""
        c = self.client
        self.constraints = []
        for tie, link in zip(self.ties, self.tie_links, strict=True):
            k = pb.createConstraint(self.body, link, self.body, self.joint_of[tie.coordinate], pb.JOINT_GEAR, [1, 0, 0],
                                    [0, 0, 0], [0, 0, 0], physicsClientId=c)
            self.constraints.append(k)
        self.ratio, self.target = np.zeros(len(self.ties)), np.zeros(len(self.ties))
        if self.ties:
            self._cfn, self._state_fn = coupling_functions(self.plant, self.ties, self.horizon)
            self._cbuf, self._couple = bind(self._cfn, (self.q, self.qdot), (self.ratio, self.target))
            self._couple()
            self._update_ties()

    def _update_ties(self) -> None:
        for k, r, t in zip(self.constraints, self.ratio.tolist(), self.target.tolist(), strict=True):
            pb.changeConstraint(k, gearRatio=r, relativePositionTarget=t, erp=1.0 / self.ERP, maxForce=1e7,
                                physicsClientId=self.client)

    # ---------------------------------------------------------------- state
    def tie_state(self, q: np.ndarray, qdot: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Each tie's translation (m) and its rate where the splines put them at ``q``, ``qdot``."""
        if not self.ties:
            return np.zeros(0), np.zeros(0)
        return tuple(np.array(v).ravel() for v in self._state_fn(q, qdot))

    def set_state(self, q: np.ndarray, qdot: np.ndarray) -> None:
        for k, j in zip(self.free, self.indices, strict=True):
            i = self.names.index(k)
            pb.resetJointState(self.body, j, float(q[i]), float(qdot[i]), physicsClientId=self.client)
        if self.ties:  # the tied translations where the splines put them
            for link, s, v in zip(self.tie_links, *self.tie_state(q, qdot), strict=True):
                pb.resetJointState(self.body, link, float(s), float(v), physicsClientId=self.client)
        self.read()

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """Call 1 of 3: joint positions and speeds into :attr:`q` and :attr:`qdot`."""
        states = pb.getJointStates(self.body, self.indices, physicsClientId=self.client)
        self.q[self._take] = [s[0] for s in states]
        self.qdot[self._take] = [s[1] for s in states]
        return self.q, self.qdot

    def apply(self, tau: np.ndarray, relinearize: bool = True) -> None:
        """Calls 2 and 3: the generalized forces for this step, then one step (the ties
        relinearized first at the state last read, unless told not to)."""
        pb.setJointMotorControlArray(self.body, self.indices, pb.TORQUE_CONTROL, forces=tau[self._take].tolist(),
                                     physicsClientId=self.client)
        if self.ties and relinearize:
            self._couple()
            self._update_ties()
        pb.stepSimulation(physicsClientId=self.client)

    def substeps(self, held: np.ndarray, contact: np.ndarray, limits: np.ndarray, forces: Callable[[], None],
                 count: int, scratch: np.ndarray) -> None:
        """``count`` more skeleton steps within a control step: each reads the state, recomputes the
        contact and limit forces into ``contact`` and ``limits`` (``forces``: a buffered compiled
        call) and applies them with the muscle forces ``held``."""
        for _ in range(count):
            self.read()
            forces()
            np.add(held, contact, out=scratch)  # (held + contact) + limits: one order of sums everywhere
            scratch += limits
            self.apply(scratch, relinearize=False)  # the ties hold their linearization over the control step

    def close(self) -> None:
        if pb.isConnected(self.client):
            pb.disconnect(self.client)

    def total_mass(self) -> float:
        return float(sum(pb.getDynamicsInfo(self.body, i, physicsClientId=self.client)[0] for i in range(pb.getNumJoints(self.body, physicsClientId=self.client))))

    def link_position(self, body: str) -> np.ndarray:
        """World position of a body's link frame (for checks)."""
        s = pb.getLinkState(self.body, self.links[body], computeForwardKinematics=True, physicsClientId=self.client)
        return np.array(s[4])


class PlantSimulator:
    """The compiled plant step and the PyBullet skeleton, stepped together at ``dt``, open loop:
    set :attr:`excitation`, call :meth:`step`."""

    def __init__(self, plant: PlantSpec, dt: float = 0.001, substeps: int = 4, cache: Path | None = None,
                 plant_substeps: int = 1, scheme: str = "trapezoidal", pins: dict[str, Pin] | None = None,
                 muscle_forces: str = "held") -> None:
        from compiler.build import compile_functions
        from compiler.plant.step import lower_plant_stepped, pinned_forces_function

        self.plant = plant
        self.plant_substeps = plant_substeps
        self.coupled = muscle_forces == "substep"  # the muscles step with each skeleton substep
        self.lowered = lower_plant_stepped(plant, dt, substeps, plant_substeps, muscle_forces, pins, scheme)
        funcs, self.build_info = compile_functions([self.lowered.step, pinned_forces_function(plant, self.lowered.pins)], cache=cache)
        self.bullet = BulletPlant(plant, dt / plant_substeps, self.lowered.pins, plant_substeps)
        n, nm = len(self.lowered.coordinates), len(self.lowered.muscles)
        self.q, self.qdot = self.bullet.q, self.bullet.qdot  # PyBullet's reads land here
        self.muscles, self.excitation = np.zeros(2 * nm), np.zeros(nm)
        self.tau, self.muscles_next = np.zeros(n), np.zeros(2 * nm)
        self.sensors, self.grf, self.tau_muscles = np.zeros(3 * nm), np.zeros(4), np.zeros(n)
        self.tau_contact, self.tau_limits, self._scratch = np.zeros(n), np.zeros(n), np.zeros(n)
        self._spheres = np.zeros(funcs["plant_forces"].size_out(2), order="F")
        # raw pointers: the arrays live with self
        self._buf, self._trigger = bind(funcs["plant_step"], (self.q, self.qdot, self.muscles, self.excitation),
                                        (self.tau, self.muscles_next, self.sensors, self.grf, self.tau_muscles))
        self._fbuf, self._ftrigger = bind(funcs["plant_forces"], (self.q, self.qdot),
                                          (self.tau_contact, self.tau_limits, self._spheres.reshape(-1, order="F")))

    def reset(self, q: np.ndarray, qdot: np.ndarray, activation: float = 0.01, fiber_lengths: np.ndarray | None = None) -> None:
        """Set the skeleton's state and the muscles' (fibers at equilibrium unless given)."""
        self.bullet.set_state(q, qdot)
        lce = self.lowered.equilibrium(self.q, activation) if fiber_lengths is None else np.asarray(fiber_lengths)
        self.muscles[0::2] = activation
        self.muscles[1::2] = lce

    def step(self) -> None:
        """One control step with :attr:`excitation`: three PyBullet calls per (sub)step."""
        self.bullet.read()
        self._trigger()
        np.copyto(self.muscles, self.muscles_next)
        self.bullet.apply(self.tau)
        if self.coupled:  # the plant step again at each substep: muscles, contact and limits
            for _ in range(self.plant_substeps - 1):
                self.bullet.read()
                self._trigger()
                np.copyto(self.muscles, self.muscles_next)
                self.bullet.apply(self.tau, relinearize=False)
            return
        self.bullet.substeps(self.tau_muscles, self.tau_contact, self.tau_limits, self._ftrigger, self.plant_substeps - 1,
                             self._scratch)

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        """The skeleton's coordinates and speeds now (read from PyBullet)."""
        return self.bullet.read()

    def close(self) -> None:
        self.bullet.close()


@PLANT_BACKENDS.implement("pybullet")
class PyBulletBackend(FusedBackend):
    """The closed loop's fast path: network, muscles, geometry, contact and limits in one compiled
    step (``closed_loop_step``), called through buffers bound once to preallocated arrays, then
    PyBullet's three calls per (sub)step."""

    name = "pybullet"

    def __init__(self, assembly: Assembly, cache: Path | None = None) -> None:
        from compiler.build import compile_functions
        from compiler.plant.step import pinned_forces_function

        super().__init__(assembly, cache)
        asm, spec, lp = assembly, assembly.spec, assembly.lowered_plant
        plant = asm.plant
        # for plant substeps: contact and limits again at each substep, muscle forces held
        # (muscle_forces: substep) or the muscles with them, under the excitation held
        self.coupled = spec.muscle_forces == "substep"

        def build() -> tuple:
            fused = closed_loop_function(asm)
            funcs, info = compile_functions([fused.step, asm.network.init, pinned_forces_function(plant, lp.pins)]
                                            + ([lp.step] if self.coupled else []), cache=cache)
            return fused.sense, fused.channels, funcs, info

        t0 = time.perf_counter()
        self.sense, self.channels, funcs, info = asm.derived(("pybullet", str(cache), tuple(asm.pushes)), build)
        self.build_seconds, self.build_backend = time.perf_counter() - t0, info.backend
        self.step_fn, self.init_fn, self.forces_fn = funcs["closed_loop_step"], funcs["network_init"], funcs["plant_forces"]
        self.plant_fn = funcs.get("plant_step")
        self.bullet = BulletPlant(plant, spec.dt / spec.plant_substeps, lp.pins, spec.plant_substeps)
        self.substep_count = spec.plant_substeps - 1
        self._arrays()

    def _arrays(self) -> None:
        lay, n, nm = self.assembly.layout, len(self.assembly.coordinates), len(self.assembly.lowered_plant.muscles)
        sides = len(self.assembly.sides)
        self.q, self.qdot = self.bullet.q, self.bullet.qdot
        a = self.a = {
            "x": np.zeros(lay.n_x), "muscles": np.zeros(2 * nm), "prev": np.zeros(sides), "p": np.zeros(len(lay.parameters)),
            "tau": np.zeros(n), "x_next": np.zeros(lay.n_x), "muscles_next": np.zeros(2 * nm), "stance": np.zeros(sides),
            "exc": np.zeros(nm), "probes": np.zeros(len(lay.probes)), "grf": np.zeros(4), "com": np.zeros(2),
            "com_v": np.zeros(2), "sensors0": np.zeros(len(lay.sensors)), "tau_held": np.zeros(n), "tau_c": np.zeros(n),
            "tau_l": np.zeros(n), "scratch": np.zeros(n), "tau_push": np.zeros(n), "u": np.zeros(nm),
            "tau_sub": np.zeros(n), "muscles_sub": np.zeros(2 * nm),
        }
        # raw pointers into self.a: keep them alive
        self._buf, self._trigger = bind(
            self.step_fn, (self.q, self.qdot, a["x"], a["muscles"], a["prev"], a["p"], self.perturbation.reshape(-1), self.noise),
            [a[k] for k in ("tau", "x_next", "muscles_next", "stance", "exc", "probes", "grf", "com", "com_v", "tau_held",
                            "tau_push", "u")])
        if self.plant_fn is not None:  # a coupled substep: the plant step's forces and muscles at the substep's state
            a["sensors_sub"], a["grf_sub"], a["tau_mus_sub"] = np.zeros(3 * nm), np.zeros(4), np.zeros(n)
            self._pbuf, self._ptrigger = bind(self.plant_fn, (self.q, self.qdot, a["muscles"], a["u"]),
                                              [a[k] for k in ("tau_sub", "muscles_sub", "sensors_sub", "grf_sub", "tau_mus_sub")])
        a["spheres"] = np.zeros(self.forces_fn.size_out(2), order="F")
        self._fbuf, self._ftrigger = bind(self.forces_fn, (self.q, self.qdot),
                                          (a["tau_c"], a["tau_l"], a["spheres"].reshape(-1, order="F")))
        self.view = View(self.q, self.qdot, a["grf"], a["com"], a["com_v"], a["exc"], a["probes"], a["muscles"][0::2],
                         a["muscles"][1::2], a["x"][: len(lay.neurons)], a["stance"])
        self._first = self.assembly.plant_order()

    def _place(self, q0: np.ndarray, u0: np.ndarray) -> None:
        self.bullet.set_state(q0, u0)

    def observe(self) -> None:
        self.bullet.read()
        self._trigger()

    def advance(self) -> None:
        a = self.a
        np.copyto(a["x"], a["x_next"])
        np.copyto(a["muscles"], a["muscles_next"])
        np.copyto(a["prev"], a["stance"])
        self.bullet.apply(a["tau"])
        if self.substep_count and self.coupled:  # muscles, contact and limits again at each substep
            for _ in range(self.substep_count):
                self.bullet.read()
                self._ptrigger()
                np.copyto(a["muscles"], a["muscles_sub"])
                np.add(a["tau_sub"], a["tau_push"], out=a["scratch"])
                self.bullet.apply(a["scratch"], relinearize=False)  # the ties hold their linearization
        elif self.substep_count:  # contact and limits again, muscle forces held
            self.bullet.substeps(a["tau_held"], a["tau_c"], a["tau_l"], self._ftrigger, self.substep_count, a["scratch"])

    def close(self) -> None:
        self.bullet.close()
