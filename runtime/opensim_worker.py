"""Reference data from OpenSim 4.6, computed in its own process.

``casadi`` and ``opensim`` cannot be imported in one process (the OpenSim wheel bundles its own
libcasadi), so netspec never imports opensim: it runs this file as a script,
``python -m runtime.opensim_worker REQUEST.json OUT.npz``, and reads the arrays back. This module
imports nothing from netspec, compiler or casadi.

Requests (JSON): ``{"task": "geometry", "model": PATH, "coordinates": [names], "postures": [[q..]]}``
returns MTU lengths, moment arms about every listed coordinate, and body origins and rotations
in ground.
"""

from __future__ import annotations

import json
import sys

import numpy as np


def _load(req: dict):  # noqa: ANN202 - an opensim.Model
    """The model, with per-muscle property ``overrides`` applied (e.g. OpenSim 3.3's Flen)."""
    import opensim as osim

    model = osim.Model(req["model"])
    for name, props in req.get("overrides", {}).items():
        m = osim.Thelen2003Muscle.safeDownCast(model.getMuscles().get(name))
        for k, v in props.items():
            getattr(m, f"set_{k}")(float(v))
    return model


def geometry(req: dict) -> dict[str, np.ndarray]:
    import opensim as osim

    model = osim.Model(req["model"])
    state = model.initSystem()
    cs = model.getCoordinateSet()
    names = req["coordinates"]
    coords = [cs.get(n) for n in names]
    muscles = model.getMuscles()
    mnames = [muscles.get(i).getName() for i in range(muscles.getSize())]
    bodies = model.getBodySet()
    bnames = [bodies.get(i).getName() for i in range(bodies.getSize())]
    postures = np.asarray(req["postures"], dtype=float)
    n = len(postures)
    lengths = np.zeros((n, len(mnames)))
    arms = np.zeros((n, len(mnames), len(names)))
    pos = np.zeros((n, len(bnames), 3))
    rot = np.zeros((n, len(bnames), 3, 3))
    for k, q in enumerate(postures):
        for c, v in zip(coords, q, strict=True):
            c.setValue(state, float(v), False)
        model.realizePosition(state)
        for i in range(len(mnames)):
            m = muscles.get(i)
            lengths[k, i] = m.getLength(state)
            for j, c in enumerate(coords):
                arms[k, i, j] = m.computeMomentArm(state, c)
        for b in range(len(bnames)):
            body = bodies.get(b)
            p = body.getPositionInGround(state)
            pos[k, b] = [p.get(0), p.get(1), p.get(2)]
            r = body.getTransformInGround(state).R()
            rot[k, b] = [[r.get(i, j) for j in range(3)] for i in range(3)]
    return {"muscles": np.array(mnames), "bodies": np.array(bnames), "lengths": lengths, "moment_arms": arms,
            "body_positions": pos, "body_rotations": rot}


def muscle_states(req: dict) -> dict[str, np.ndarray]:
    """Tendon force and fiber velocity of Thelen2003Muscle at given states.

    ``samples``: ``[muscle, activation, fiber_length, [q...], [u...]]``; ``overrides``: per
    muscle, properties to set before the system is built (e.g. OpenSim 3.3's Flen).
    """
    import opensim as osim

    model = _load(req)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    coords = [cs.get(n) for n in req["coordinates"]]
    muscles = model.getMuscles()
    out = np.zeros((len(req["samples"]), 6))
    for k, (name, a, lce, q, u) in enumerate(req["samples"]):
        for c, v, w in zip(coords, q, u, strict=True):
            c.setValue(state, float(v), False)
            c.setSpeedValue(state, float(w))
        m = osim.Thelen2003Muscle.safeDownCast(muscles.get(name))
        m.setActivation(state, float(a))
        m.setFiberLength(state, float(lce))
        model.realizeDynamics(state)
        out[k] = [m.getLength(state), m.getLengtheningSpeed(state), m.getActivation(state), m.getFiberLength(state),
                  m.getTendonForce(state), m.getFiberVelocity(state)]
    return {"values": out, "columns": np.array(["length", "lengthening_speed", "activation", "fiber_length", "tendon_force", "fiber_velocity"])}


def derivatives(req: dict) -> dict[str, np.ndarray]:
    """The whole model's state derivative at given states: coordinate accelerations and fiber
    velocities (every force of the model acting: muscles, contact, limits, gravity).

    ``samples``: ``[[q...], [u...], [activation...], [fiber_length...]]``, muscles in the
    model's order; locked coordinates keep their value.
    """
    import opensim as osim

    model = _load(req)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    coords = [cs.get(n) for n in req["coordinates"]]
    muscles = [osim.Thelen2003Muscle.safeDownCast(model.getMuscles().get(i)) for i in range(model.getMuscles().getSize())]
    udot = np.zeros((len(req["samples"]), len(coords)))
    vce = np.zeros((len(req["samples"]), len(muscles)))
    for k, (q, u, act, lce) in enumerate(req["samples"]):
        for c, v, w in zip(coords, q, u, strict=True):
            if not c.getLocked(state):
                c.setValue(state, float(v), False)
                c.setSpeedValue(state, float(w))
        for m, a, x in zip(muscles, act, lce, strict=True):
            m.setActivation(state, float(a))
            m.setFiberLength(state, float(x))
        model.realizeAcceleration(state)
        udot[k] = [c.getAccelerationValue(state) for c in coords]
        vce[k] = [m.getFiberVelocity(state) for m in muscles]
    return {"udot": udot, "fiber_velocity": vce, "muscles": np.array([m.getName() for m in muscles])}


def muscle_pulse(req: dict) -> dict[str, np.ndarray]:
    """One Thelen muscle pulling a prescribed slider: forward simulation under an excitation.

    ``muscle``: properties (OpenSim names); ``length``: MTU length samples at ``times`` (a
    natural cubic spline through them prescribes the slider); ``excitation``: piecewise constant
    values at ``times``. Returns tendon force, fiber length and activation every ``dt``.
    """
    import opensim as osim

    t, lengths, exc = (np.asarray(req[k], float) for k in ("times", "length", "excitation"))
    model = osim.Model()
    model.setGravity(osim.Vec3(0, 0, 0))
    block = osim.Body("block", 1.0, osim.Vec3(0), osim.Inertia(1, 1, 1))
    model.addBody(block)
    slider = osim.SliderJoint("slider", model.getGround(), block)
    model.addJoint(slider)
    x = slider.upd_coordinates(0)
    x.setRangeMin(-10)
    x.setRangeMax(10)
    spline = osim.SimmSpline()
    for ti, li in zip(t, lengths, strict=True):
        spline.addPoint(float(ti), float(li))
    x.setPrescribedFunction(spline)
    x.setDefaultIsPrescribed(True)
    p = req["muscle"]
    m = osim.Thelen2003Muscle("m", p["max_isometric_force"], p["optimal_fiber_length"], p["tendon_slack_length"], p["pennation_angle_at_optimal"])
    for k, v in p.items():
        if k not in ("max_isometric_force", "optimal_fiber_length", "tendon_slack_length", "pennation_angle_at_optimal"):
            getattr(m, f"set_{k}")(float(v))
    m.addNewPathPoint("origin", model.getGround(), osim.Vec3(0, 0, 0))
    m.addNewPathPoint("insertion", block, osim.Vec3(0, 0, 0))
    model.addForce(m)
    ctrl = osim.PrescribedController()
    ctrl.addActuator(m)
    step = osim.PiecewiseConstantFunction()
    for ti, ei in zip(t, exc, strict=True):
        step.addPoint(float(ti), float(ei))
    ctrl.prescribeControlForActuator("m", step)
    model.addController(ctrl)
    state = model.initSystem()
    m.setActivation(state, float(req.get("initial_activation", exc[0])))
    model.equilibrateMuscles(state)
    manager = osim.Manager(model)
    manager.setIntegratorAccuracy(float(req.get("accuracy", 1e-8)))
    state.setTime(float(t[0]))
    manager.initialize(state)
    dt = float(req["dt"])
    n = int(round((t[-1] - t[0]) / dt))
    out = np.zeros((n + 1, 5))
    for k in range(n + 1):
        if k:
            state = manager.integrate(t[0] + k * dt)
        model.realizeDynamics(state)
        out[k] = [state.getTime(), m.getLength(state), m.getTendonForce(state), m.getFiberLength(state), m.getActivation(state)]
    return {"values": out, "columns": np.array(["time", "length", "tendon_force", "fiber_length", "activation"])}


def contact_body_forces(contacts: list, state: object) -> list[tuple[str, tuple[float, float, float]]]:
    """Per contact force and body (not ground): the force on the body (x, y) and the torque z about
    its origin, in ground. Each HuntCrossleyForce reports one record per contact geometry with that
    body's total: each body is counted once per force."""
    out = []
    for hc in contacts:
        labels, values = hc.getRecordLabels(), hc.getRecordValues(state)
        seen = set()
        for i in range(0, labels.getSize(), 6):
            b = labels.get(i).split(".")[1]
            if b == "ground" or b in seen:
                continue
            seen.add(b)
            out.append((b, (values.get(i), values.get(i + 1), values.get(i + 5))))
    return out


def plant_forces(req: dict) -> dict[str, np.ndarray]:
    """Hunt-Crossley body forces (force x, y and torque z about the body origin, in ground, one
    row per contact body) and CoordinateLimitForce generalized forces at given ``(q, u)``."""
    import opensim as osim

    model = osim.Model(req["model"])
    state = model.initSystem()
    cs = model.getCoordinateSet()
    coords = [cs.get(n) for n in req["coordinates"]]
    fs = model.getForceSet()
    contacts = [fs.get(i) for i in range(fs.getSize()) if fs.get(i).getConcreteClassName() == "HuntCrossleyForce"]
    limits = [fs.get(i) for i in range(fs.getSize()) if fs.get(i).getConcreteClassName() == "CoordinateLimitForce"]
    bodies: list[str] = []
    for hc in contacts:
        labels = hc.getRecordLabels()
        for i in range(0, labels.getSize(), 6):
            b = labels.get(i).split(".")[1]
            if b != "ground" and b not in bodies:
                bodies.append(b)
    n = len(req["samples"])
    body_forces = np.zeros((n, len(bodies), 3))
    limit_values = np.zeros((n, len(limits)))
    for k, (q, u) in enumerate(req["samples"]):
        for c, v, w in zip(coords, q, u, strict=True):
            c.setValue(state, float(v), False)
            c.setSpeedValue(state, float(w))
        model.realizeDynamics(state)
        for b, f in contact_body_forces(contacts, state):
            body_forces[k, bodies.index(b)] = f
        for j, lf in enumerate(limits):
            limit_values[k, j] = lf.getRecordValues(state).get(0)
    return {"bodies": np.array(bodies), "body_forces": body_forces,
            "limits": np.array([lf.getName() for lf in limits]), "limit_values": limit_values}


def forward(req: dict) -> dict[str, np.ndarray]:
    """Forward simulation of the whole model from ``q0, u0`` with constant excitations.

    ``excitation_table`` (``{"times", "values": {muscle: [...]}}``, linear between samples)
    replaces the constant; ``activation`` is one value or one per muscle (the model's order);
    ``integrator`` names an OpenSim ``Manager`` method (default OpenSim's RungeKuttaMerson) and
    ``max_step`` caps its step. Returns the coordinates every ``dt`` and the muscles' fiber
    lengths after OpenSim's equilibration (so that another simulator can start from the same
    muscle state); also the speeds, activations and fiber lengths every ``dt``.
    """
    import opensim as osim

    model = _load(req)
    ctrl = osim.PrescribedController()
    muscles = model.getMuscles()
    table = req.get("excitation_table")  # {"times": [...], "values": {muscle: [...]}}: linear between samples
    for i in range(muscles.getSize()):
        ctrl.addActuator(muscles.get(i))
        name = muscles.get(i).getName()
        if table is not None:
            fn = osim.PiecewiseLinearFunction()
            for t, v in zip(table["times"], table["values"][name], strict=True):
                fn.addPoint(float(t), float(v))
        else:
            fn = osim.Constant(float(req["excitation"]))
        ctrl.prescribeControlForActuator(name, fn)
    model.addController(ctrl)
    state = model.initSystem()
    cs = model.getCoordinateSet()
    names = req["coordinates"]
    for n, v, w in zip(names, req["q0"], req["u0"], strict=True):
        c = cs.get(n)
        if not c.getLocked(state):
            c.setValue(state, float(v), False)
            c.setSpeedValue(state, float(w))
    model.assemble(state)
    act = np.broadcast_to(np.asarray(req["activation"], float), (muscles.getSize(),))
    for i in range(muscles.getSize()):
        osim.Thelen2003Muscle.safeDownCast(muscles.get(i)).setActivation(state, float(act[i]))
    model.equilibrateMuscles(state)
    fibers = np.array([muscles.get(i).getFiberLength(state) for i in range(muscles.getSize())])
    manager = osim.Manager(model)
    if "integrator" in req:
        manager.setIntegratorMethod(getattr(osim.Manager, f"IntegratorMethod_{req['integrator']}"))
    if "max_step" in req:
        manager.setIntegratorMaximumStepSize(float(req["max_step"]))
    manager.setIntegratorAccuracy(float(req.get("accuracy", 1e-6)))
    manager.initialize(state)
    dt, n = float(req["dt"]), int(round(float(req["duration"]) / float(req["dt"])))
    out, speeds = np.zeros((n + 1, len(names))), np.zeros((n + 1, len(names)))
    muscle_states = np.zeros((n + 1, 2, muscles.getSize()))
    for k in range(n + 1):
        if k:
            state = manager.integrate(k * dt)
        out[k] = [cs.get(c).getValue(state) for c in names]
        speeds[k] = [cs.get(c).getSpeedValue(state) for c in names]
        muscle_states[k] = [[muscles.get(i).getActivation(state) for i in range(muscles.getSize())],
                            [muscles.get(i).getFiberLength(state) for i in range(muscles.getSize())]]
    return {"q": out, "u": speeds, "activation": muscle_states[:, 0], "fiber_length": muscle_states[:, 1],
            "fiber_lengths": fibers}


class Session:
    """The OpenSim plant of a closed loop, stepped one control step per command (``serve``).

    Readings, one float64 vector: ``q`` and ``qdot`` (the request's coordinate order), per muscle
    (the request's muscle order) normalized fiber velocity (``dlce / lopt``, SCONE's), fiber
    length and tendon force (the layout of :mod:`compiler.plant.layout`), then activations, fiber
    lengths (m), the ground force per foot (right x, y, left x, y: the Hunt-Crossley forces on the
    bodies named ``*_r`` / ``*_l``), the centre of mass (x, y) and its velocity (x, y).
    """

    def __init__(self, req: dict) -> None:
        import opensim as osim

        self.osim = osim
        model = self.model = _load(req)
        self.ctrl = osim.PrescribedController()
        muscles = model.getMuscles()
        by_name = {muscles.get(i).getName(): i for i in range(muscles.getSize())}
        self.muscles = [osim.Thelen2003Muscle.safeDownCast(muscles.get(by_name[m])) for m in req["muscles"]]
        self.functions = []
        for m in self.muscles:
            self.ctrl.addActuator(m)
            fn = osim.Constant(0.01)
            self.ctrl.prescribeControlForActuator(m.getName(), fn)
        model.addController(self.ctrl)
        # pushes: a force in ground (x, y) at a point of a body (its frame; default its centre of mass)
        self.pushes = req.get("pushes", [])
        for k, push in enumerate(self.pushes):
            body = model.getBodySet().get(push["body"])
            point = push.get("point")
            if point is None:
                com = body.getMassCenter()
                point = [com.get(0), com.get(1), com.get(2)]
            pf = osim.PrescribedForce(f"netspec_push_{k}", body)
            pf.setPointIsInGlobalFrame(False)
            pf.setForceIsInGlobalFrame(True)
            pf.setForceFunctions(osim.Constant(0.0), osim.Constant(0.0), osim.Constant(0.0))
            pf.setPointFunctions(*(osim.Constant(float(v)) for v in point))
            model.addForce(pf)
        self.state = model.initSystem()
        fcs = self.ctrl.get_ControlFunctions()
        self.functions = [osim.Constant.safeDownCast(fcs.get(i)) for i in range(fcs.getSize())]
        self.push_functions = []
        for k in range(len(self.pushes)):
            ff = osim.PrescribedForce.safeDownCast(model.getForceSet().get(f"netspec_push_{k}")).get_forceFunctions()
            self.push_functions += [osim.Constant.safeDownCast(ff.get(0)), osim.Constant.safeDownCast(ff.get(1))]
        cs = model.getCoordinateSet()
        self.coords = [cs.get(n) for n in req["coordinates"]]
        fs = model.getForceSet()
        self.contacts = [osim.HuntCrossleyForce.safeDownCast(fs.get(i)) for i in range(fs.getSize())
                         if fs.get(i).getConcreteClassName() == "HuntCrossleyForce"]
        self.dt = float(req["dt"])
        self.method = req.get("integrator", "SemiExplicitEuler2")
        self.accuracy = float(req.get("accuracy", 1e-3))
        self.lopt = np.array([m.getOptimalFiberLength() for m in self.muscles])
        self.fmax = np.array([m.getMaxIsometricForce() for m in self.muscles])
        self.manager = None

    def _readings(self) -> np.ndarray:
        model, st = self.model, self.state
        model.realizeDynamics(st)
        q = [c.getValue(st) for c in self.coords]
        u = [c.getSpeedValue(st) for c in self.coords]
        sens = np.empty((len(self.muscles), 3))
        act, lce = np.empty(len(self.muscles)), np.empty(len(self.muscles))
        for i, m in enumerate(self.muscles):
            lce[i], act[i] = m.getFiberLength(st), m.getActivation(st)
            sens[i] = m.getFiberVelocity(st) / self.lopt[i], lce[i] / self.lopt[i], m.getTendonForce(st) / self.fmax[i]
        grf = np.zeros(4)
        for b, (fx, fy, _) in contact_body_forces(self.contacts, st):
            k = 0 if b.endswith("_r") else 1 if b.endswith("_l") else -1
            if k >= 0:
                grf[2 * k] += fx
                grf[2 * k + 1] += fy
        com, vcom = model.calcMassCenterPosition(st), model.calcMassCenterVelocity(st)
        return np.concatenate([q, u, sens.ravel(), act, lce, grf, [com.get(0), com.get(1)], [vcom.get(0), vcom.get(1)]])

    def _restart(self) -> None:
        osim = self.osim
        self.manager = osim.Manager(self.model)
        self.manager.setIntegratorMethod(getattr(osim.Manager, f"IntegratorMethod_{self.method}"))
        self.manager.setIntegratorAccuracy(self.accuracy)
        self.manager.setIntegratorMaximumStepSize(self.dt)
        self.manager.initialize(self.state)

    def reset(self, x: np.ndarray) -> np.ndarray:
        """``q0, u0, activation, moving``: the state, every activation, fibers equilibrated by
        OpenSim's equilibrateMuscles, at the state's speeds when ``moving`` is 1, else at rest (the
        speeds zeroed for the equilibrium and then restored)."""
        n = len(self.coords)
        self.moving = bool(x[2 * n + 1])
        self.state = self.model.initializeState()
        for c, v, w in zip(self.coords, x[:n], x[n:2 * n], strict=True):
            if not c.getLocked(self.state):
                c.setValue(self.state, float(v), False)
                c.setSpeedValue(self.state, float(w))
        self.model.assemble(self.state)
        return self.activate(np.full(len(self.muscles), x[2 * n]))

    def activate(self, a: np.ndarray) -> np.ndarray:
        """Set the activations (and the excitations to them), equilibrate the fibers again."""
        for m, f, v in zip(self.muscles, self.functions, a, strict=True):
            m.setActivation(self.state, float(v))
            f.setValue(float(v))
        if self.moving:
            self.model.equilibrateMuscles(self.state)
        else:
            speeds = self.osim.Vector(self.state.getU())
            self.state.setU(self.osim.Vector(speeds.size(), 0.0))
            self.model.equilibrateMuscles(self.state)
            self.state.setU(speeds)
        self._restart()
        return self._readings()

    def step(self, e: np.ndarray) -> np.ndarray:
        """One control step with excitations ``e`` (then each push's force x, y) held over it."""
        nm = len(self.muscles)
        for f, v in zip(self.functions, e[:nm], strict=True):
            f.setValue(float(v))
        for f, v in zip(self.push_functions, e[nm:], strict=True):
            f.setValue(float(v))
        # a fresh integration from the current state, so no control cached at this time is reused
        # (the integrator is single-step: it keeps no history across control steps to lose)
        self.manager.initialize(self.state)
        self.state = self.manager.integrate(self.state.getTime() + self.dt)
        return self._readings()


def serve(req: dict) -> int:
    """Answer commands on stdin until ``Q`` (``python -m runtime.opensim_worker --serve REQUEST.json``).

    A command is one byte and its float64 payload: ``R`` (q0, u0, activation), ``A``
    (activations), ``S`` (excitations, then the force x, y of each of the request's ``pushes``):
    each answered by the readings; ``Q`` ends. The first line written is ``ready N`` (N: the
    readings' length).
    """
    session = Session(req)
    inp, out = sys.stdin.buffer, sys.stdout.buffer
    nq, nm = len(session.coords), len(session.muscles)
    sizes = {b"R": 2 * nq + 2, b"A": nm, b"S": nm + 2 * len(session.pushes)}
    width = len(session._readings())
    out.write(f"ready {width}\n".encode())
    out.flush()
    handlers = {b"R": session.reset, b"A": session.activate, b"S": session.step}
    while True:
        cmd = inp.read(1)
        if not cmd or cmd == b"Q":
            return 0
        payload = np.frombuffer(inp.read(8 * sizes[cmd]), dtype=np.float64)
        try:
            r = handlers[cmd](payload)
        except RuntimeError as exc:  # OpenSim refused this state (e.g. no muscle equilibrium): say so, answer NaN
            first = next((ln.strip() for ln in str(exc).splitlines() if ln.strip()), "error")
            where = next((ln.strip() for ln in str(exc).splitlines() if "In Object" in ln), "")
            print(f"opensim worker: command {cmd.decode()}: {first} {where}".strip(), file=sys.stderr, flush=True)
            r = np.full(width, np.nan)
        out.write(np.ascontiguousarray(r, dtype=np.float64).tobytes())
        out.flush()


TASKS = {"geometry": geometry, "forward": forward, "muscle_states": muscle_states, "muscle_pulse": muscle_pulse, "plant_forces": plant_forces,
         "derivatives": derivatives}


def main(argv: list[str]) -> int:
    import opensim as osim

    osim.Logger.removeFileSink()  # no opensim.log in the working directory
    osim.Logger.setLevelString("error")
    if len(argv) == 3 and argv[1] == "--serve":
        with open(argv[2]) as fh:
            return serve(json.load(fh))
    if len(argv) != 3:
        print("usage: python -m runtime.opensim_worker REQUEST.json OUT.npz", file=sys.stderr)
        return 2
    with open(argv[1]) as fh:
        req = json.load(fh)
    out = TASKS[req["task"]](req)
    np.savez(argv[2], **out)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
