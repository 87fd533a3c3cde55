"""The PyBullet plant, its compiled step, initial states, and the release against OpenSim."""

from __future__ import annotations

import sys

import casadi as ca
import numpy as np
import pytest
from conftest import MODEL, REFERENCE, ROOT

from compiler.plant.geometry import Kinematics
from compiler.plant.step import default_pins
from netspec.plant import load_plant
from runtime.backends.pybullet import BulletPlant, PlantSimulator
from runtime.initial_state import apply_offsets, read_sto, set_initial_load
from runtime.opensim_ref import opensim_available

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
STO = REFERENCE / "import" / "initializations" / "f0918_init_walk_20170205.sto"


@pytest.fixture(scope="module")
def plant():
    return load_plant(PLANT)


@pytest.fixture(scope="module", params=["exact", "pinned"])
def pins(plant, request):
    """The skeleton's knee: the model's own (no pins) or the least-squares pin."""
    return {} if request.param == "exact" else default_pins(plant)


def test_bullet_skeleton_matches_the_kinematics(plant, pins):
    bp = BulletPlant(plant, 0.001, pins)
    try:
        assert bp.total_mass() == pytest.approx(75.1646)
        assert bp.free == [n for n, c in plant.coordinates.items() if not c.locked]
        names = list(plant.coordinates)
        q = ca.SX.sym("q", len(names))
        kin = Kinematics(plant, q, pins)
        bodies = ["pelvis", "femur_r", "talus_r", "calcn_r", "toes_r", "femur_l", "talus_l", "toes_l", "torso"]
        if not pins:  # the exact knee's tibia link sits at the body's origin (a pin's, on its axis)
            bodies += ["tibia_r", "tibia_l"]
        f = ca.Function("o", [q], [ca.horzcat(*[kin.frames[b].o for b in bodies]).T])
        rng = np.random.default_rng(1)
        for _ in range(10):
            qq = np.array([c.default if c.locked else rng.uniform(*c.range) for c in plant.coordinates.values()])
            bp.set_state(qq, np.zeros(len(names)))
            ours = np.array(f(qq))
            for i, b in enumerate(bodies):
                assert np.abs(bp.link_position(b) - ours[i]).max() < 1e-5, b
    finally:
        bp.close()


def test_free_fall(plant, pins):
    bp = BulletPlant(plant, 0.001, pins)
    try:
        names = list(plant.coordinates)
        q = np.array([c.default for c in plant.coordinates.values()])
        q[names.index("pelvis_ty")] = 3.0
        bp.set_state(q, np.zeros(len(names)))
        for _ in range(200):
            bp.read()
            bp.apply(np.zeros(len(names)))
        bp.read()
        assert bp.qdot[names.index("pelvis_ty")] == pytest.approx(-9.80665 * 0.2, rel=1e-9)
        assert bp.q[names.index("pelvis_tilt")] == pytest.approx(0.0, abs=1e-9)  # no spurious torques
    finally:
        bp.close()


def test_initial_state_and_load(plant):
    q, u = read_sto(STO, plant) if STO.exists() else pytest.skip("reference data not available")
    names = list(plant.coordinates)
    assert q[names.index("pelvis_ty")] == pytest.approx(0.894461) and u[names.index("pelvis_tx")] == pytest.approx(1.25)
    assert q[names.index("lumbar_extension")] == pytest.approx(-0.0872665)  # locked: the model's value
    q2, u2 = apply_offsets(plant, q, u, {"pelvis_tilt.offset": 0.1, "knee_angle_r_u.offset": -0.2})
    assert q2[0] - q[0] == pytest.approx(0.1) and u2[names.index("knee_angle_r")] - u[names.index("knee_angle_r")] == pytest.approx(-0.2)
    # SCONE's initial load: 0.5 body weight of vertical ground force at the state's speeds
    loaded = set_initial_load(plant, q, u, 0.5)
    assert loaded[names.index("pelvis_ty")] == pytest.approx(0.9038, abs=5e-4)


def test_compiled_step_holds_a_standing_posture_and_muscles_at_rest(plant, tmp_path):
    sim = PlantSimulator(plant, 0.001, cache=tmp_path)
    try:
        names = list(plant.coordinates)
        q = np.array([c.default for c in plant.coordinates.values()])
        q[names.index("pelvis_ty")] = 0.935
        sim.reset(q, np.zeros(len(names)), 0.05)
        lce0 = sim.muscles[1::2].copy()
        sim.excitation[:] = 0.05
        sim.bullet.read()
        sim._trigger()  # one evaluation at rest: fibers in equilibrium barely move
        assert np.abs(sim.muscles_next[1::2] - lce0).max() < 1e-5
        assert np.all(np.isfinite(sim.tau)) and sim.grf[1] > 0 and sim.grf[3] > 0
        for _ in range(200):
            sim.step()
        assert np.all(np.isfinite(sim.q)) and np.all(np.isfinite(sim.muscles))
    finally:
        sim.close()


@pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")
@pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")
def test_release_matches_opensim_within_the_issues_bounds():
    """Released from the paper's initial state (excitation 0.01) for 0.5 s, against OpenSim 4.6 at
    accuracy 1e-10: pelvis height within 5 mm and every angle within 2 deg (docs/plant.md)."""
    sys.path.insert(0, str(ROOT / "scripts"))
    from release_parity import compare

    out = compare(0.5, accuracy=1e-10)
    dev = {k: float(v.split()[0]) for k, v in out["max_deviation"].items()}
    assert dev["pelvis_ty"] < 5.0  # mm
    assert max(dev[k] for k in dev if k not in ("pelvis_tx", "pelvis_ty")) < 2.0  # deg


@pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")
@pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")
def test_step_size_table_orders_the_integrators():
    """From the paper's initial load, 0.5 s: ours at the scenarios' step within the issue's bounds
    of the 1e-10 reference; OpenSim's own integrators ordered by their accuracy."""
    sys.path.insert(0, str(ROOT / "scripts"))
    from step_size_table import PLANT, STO, table

    from netspec.plant import load_plant
    from runtime.initial_state import read_sto, set_initial_load

    plant = load_plant(PLANT)
    q0, u0 = read_sto(STO, plant)
    native = "ours, muscles with each substep, 0.25 ms"  # dirusso2023_native's skeleton step (measured 0.57 mm, 0.43 deg)
    held = "ours, skeleton 0.5 ms (the scenarios')"  # the Flen 1.8 scenarios' (1.29 mm, 0.82 deg)
    fine, coarse = "OpenSim RungeKuttaMerson 1e-6", "OpenSim RungeKuttaMerson 1e-3"
    case = {"q0": set_initial_load(plant, q0, u0, 0.5), "u0": u0, "activation": 0.01}
    rows = table("release", case, 0.5, only={native, held, fine, coarse}, jobs=3)["rows"]
    for label in (native, held):
        assert rows[label]["pelvis_ty_mm"] < 5.0 and rows[label]["largest_angle_deg"] < 2.0, (label, rows[label])
    assert rows[native]["largest_angle_deg"] < rows[held]["largest_angle_deg"]  # the finer step is nearer
    assert rows[fine]["largest_angle_deg"] < 0.1 < rows[coarse]["largest_angle_deg"]


@pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")
@pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")
def test_fiber_equilibrium_matches_opensim(plant):
    from compiler.plant.step import lower_plant
    from runtime.opensim_ref import run

    q0, u0 = read_sto(STO, plant)
    ref = run({"task": "forward", "model": str(MODEL), "coordinates": list(plant.coordinates), "q0": q0.tolist(),
               "u0": (0 * u0).tolist(), "excitation": 0.05, "activation": 0.05, "dt": 0.001, "duration": 0.0,
               "overrides": {m: {"Flen": plant.muscles[m].Flen} for m in plant.muscles}})
    ours = lower_plant(plant, pins={}).equilibrium(q0, 0.05)  # exact (spline-knee) geometry
    assert np.abs(ours - ref["fiber_lengths"]).max() < 1e-6  # m


@pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")
@pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")
@pytest.mark.parametrize("activation", [0.05, 0.3])
def test_moving_fiber_equilibrium_matches_opensims_equilibrate_muscles(plant, activation):
    """At the paper's initial joint speeds, the fibers move: OpenSim's equilibrateMuscles shares
    each MTU's lengthening speed between tendon and fiber; ours solves the same condition."""
    from compiler.plant.step import lower_plant
    from runtime.opensim_ref import run

    q0, u0 = read_sto(STO, plant)
    ref = run({"task": "forward", "model": str(MODEL), "coordinates": list(plant.coordinates), "q0": q0.tolist(),
               "u0": u0.tolist(), "excitation": activation, "activation": activation, "dt": 0.001, "duration": 0.0,
               "overrides": {m: {"Flen": plant.muscles[m].Flen} for m in plant.muscles}})
    lp = lower_plant(plant, pins={})  # exact (spline-knee) geometry
    moving, rest = lp.equilibrium(q0, activation, u0), lp.equilibrium(q0, activation)
    assert np.abs(moving - ref["fiber_lengths"]).max() < 1e-6  # m
    assert np.abs(rest - ref["fiber_lengths"]).max() > 1e-3  # the speeds matter: at rest up to 2-2.5 mm off


def _lagrangian(plant, pins):
    """``(M(q), tau - bias(q, qdot))`` of the spline-knee (or pinned) skeleton
    (:func:`compiler.plant.dynamics.lagrangian`)."""
    from compiler.plant.dynamics import lagrangian

    names = list(plant.coordinates)
    q, qd, tau = (ca.SX.sym(n, len(names)) for n in ("q", "qd", "tau"))
    M, rhs = lagrangian(Kinematics(plant, q, pins), qd, tau)
    return ca.Function("lagrangian", [q, qd, tau], [M, rhs])


def _bullet_mass_matrix(bp, qq):
    """PyBullet's mass matrix over the plant's free coordinates: its own matrix (every movable
    joint, the knees' tied translations included) projected through the ties' Jacobian."""
    import pybullet as pb

    names = list(bp.plant.coordinates)
    bp.set_state(qq, np.zeros(len(names)))
    movable = [j for j in range(pb.getNumJoints(bp.body, physicsClientId=bp.client))
               if pb.getJointInfo(bp.body, j, physicsClientId=bp.client)[2] != pb.JOINT_FIXED]
    positions = [pb.getJointState(bp.body, j, physicsClientId=bp.client)[0] for j in movable]
    mb = np.array(pb.calculateMassMatrix(bp.body, positions, physicsClientId=bp.client))
    jc = np.zeros((len(movable), len(bp.free)))
    for k, name in enumerate(bp.free):
        dq = np.zeros(len(names))
        dq[names.index(name)] = 1.0
        _, rates = bp.tie_state(qq, dq)
        for r, j in enumerate(movable):
            jc[r, k] = rates[bp.tie_links.index(j)] if j in bp.tie_links else float(j == bp.joint_of[name])
    return jc.T @ mb @ jc


def test_bullet_mass_matrix_matches_the_lagrangian(plant, pins):
    """At random postures PyBullet's mass matrix, projected onto the plant's coordinates, is the
    Lagrangian's of the same knee (the exact knee: the spline-knee Lagrangian)."""
    names = list(plant.coordinates)
    f = _lagrangian(plant, pins)
    bp = BulletPlant(plant, 0.001, pins)
    try:
        assert len(bp.ties) == (0 if pins else 4)
        rng = np.random.default_rng(3)
        free = [names.index(k) for k in bp.free]
        for _ in range(5):
            qq = np.array([c.default if c.locked else rng.uniform(*c.range) for c in plant.coordinates.values()])
            ours = np.array(f(qq, np.zeros(len(names)), np.zeros(len(names)))[0])[np.ix_(free, free)]
            assert np.abs(_bullet_mass_matrix(bp, qq) - ours).max() < 1e-9
    finally:
        bp.close()


def test_bullet_accelerations_match_the_lagrangian(plant, pins):
    """One 0.5 ms step from random states under random joint forces: PyBullet's velocity change
    is the Lagrangian's acceleration (with the exact knee, the tied translations enforced by the
    constraint solver; at speed, within the semi-implicit step's share of the ties' curvature),
    and the ties stay on the splines."""
    import pybullet as pb

    names = list(plant.coordinates)
    f = _lagrangian(plant, pins)
    dt = 5e-4
    bp = BulletPlant(plant, dt, pins)
    try:
        rng = np.random.default_rng(1)
        free = [names.index(k) for k in bp.free]
        locked = np.array([c.locked for c in plant.coordinates.values()])
        for trial in range(4):
            qq = np.array([c.default if c.locked else rng.uniform(*c.range) for c in plant.coordinates.values()])
            vv = np.zeros(len(names)) if trial < 2 else np.where(locked, 0.0, rng.normal(0.0, 2.0, len(names)))
            tau = rng.normal(0.0, 20.0, len(names))
            M, rhs = (np.array(v) for v in f(qq, vv, tau))
            acc = np.linalg.solve(M[np.ix_(free, free)], rhs.ravel()[free])
            bp.set_state(qq, vv)
            bp.read()
            bp.apply(tau)
            q1, v1 = (a.copy() for a in bp.read())
            err = np.abs((v1 - vv)[free] / dt - acc).max()
            assert err < (1e-4 if trial < 2 else 2e-4) * np.abs(acc).max(), (trial, err)
            if bp.ties:
                spline, _ = bp.tie_state(q1, v1)
                held = [pb.getJointState(bp.body, j, physicsClientId=bp.client)[0] for j in bp.tie_links]
                assert np.abs(np.array(held) - spline).max() < 1e-8  # m
    finally:
        bp.close()


def test_the_fiber_equilibrium_stops_at_its_fixed_point_with_the_hundred_halvings_result():
    """LoweredPlant.equilibrium stops bisecting when a halving leaves every bracket as it was
    (about 60 halvings): the same fiber lengths, to the bit, as all 100 halvings, at random
    postures, speeds and activations."""
    from compiler.build import bind
    from compiler.plant.muscle import Thelen
    from runtime.assembly import assemble

    lp = assemble(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml").lowered_plant
    nm = len(lp.muscles)

    def hundred(q: np.ndarray, act: np.ndarray, qd: np.ndarray) -> np.ndarray:
        lo = np.array([Thelen(lp.plant.muscles[m]).min_fiber_length for m in lp.muscles])
        hi = np.array([3.0 * lp.plant.muscles[m].optimal_fiber_length for m in lp.muscles])
        mid, v = np.zeros(nm), np.zeros(nm)
        buf, trigger = bind(lp.fiber_mismatch, (q, qd, act, mid), (v,))  # buf holds the pointers
        for _ in range(100):
            mid[:] = 0.5 * (lo + hi)
            trigger()
            lo, hi = np.where(v > 0, mid, lo), np.where(v > 0, hi, mid)
        del buf
        return 0.5 * (lo + hi)

    rng = np.random.default_rng(4)
    q0 = np.array([c.default for c in lp.plant.coordinates.values()])
    for i in range(40):
        q, qd = q0 + rng.uniform(-0.4, 0.4, q0.size), rng.uniform(-3, 3, q0.size) * (i % 2)
        act = rng.uniform(0.01, 1.0, nm)
        got = lp.equilibrium(q, act, qd if i % 2 else None)
        assert np.array_equal(got.view(np.int64), hundred(q, act, qd).view(np.int64))
