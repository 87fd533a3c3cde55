"""The PyBullet plant, its compiled step, initial states, and the release against OpenSim."""

from __future__ import annotations

import sys

import casadi as ca
import numpy as np
import pytest
from conftest import REFERENCE, ROOT

from compiler.plant.geometry import Kinematics
from compiler.plant.step import default_pins
from netspec.plant import load_plant
from runtime.backends.pybullet import BulletPlant, PlantSimulator
from runtime.initial_state import apply_offsets, read_sto, set_initial_load
from runtime.opensim_ref import opensim_available

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
STO = REFERENCE / "import" / "initializations" / "f0918_init_walk_20170205.sto"
MODEL = REFERENCE / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"


@pytest.fixture(scope="module")
def plant():
    return load_plant(PLANT)


@pytest.fixture(scope="module")
def pins(plant):
    return default_pins(plant)


def test_bullet_skeleton_matches_the_kinematics(plant, pins):
    bp = BulletPlant(plant, 0.001, pins)
    try:
        assert bp.total_mass() == pytest.approx(75.1646)
        assert bp.free == [n for n, c in plant.coordinates.items() if not c.locked]
        names = list(plant.coordinates)
        q = ca.SX.sym("q", len(names))
        kin = Kinematics(plant, q, pins)
        bodies = ["pelvis", "femur_r", "talus_r", "calcn_r", "toes_r", "femur_l", "talus_l", "toes_l", "torso"]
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
def test_release_against_opensim_is_reported():
    """The deviations are reported in docs/plant.md; the bounds here only catch regressions."""
    sys.path.insert(0, str(ROOT / "scripts"))
    from release_parity import compare

    out = compare(0.3)
    dev = {k: float(v.split()[0]) for k, v in out["max_deviation"].items()}
    assert dev["pelvis_ty"] < 30 and dev["pelvis_tx"] < 30  # mm
    assert max(dev[k] for k in dev if k not in ("pelvis_tx", "pelvis_ty")) < 20  # deg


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


def test_bullet_mass_matrix_matches_the_lagrangian(plant, pins):
    """M(q) = sum over bodies of m Jv^T Jv + Jw^T I Jw (COM Jacobians, inertia about the COM)
    from the CasADi kinematics, against PyBullet's, at random postures."""
    import pybullet as pb

    names = list(plant.coordinates)
    q = ca.SX.sym("q", len(names))
    kin = Kinematics(plant, q, pins)
    M = ca.SX.zeros(len(names), len(names))
    for name, b in plant.bodies.items():
        if b.mass == 0 or name not in kin.frames:
            continue
        jv = ca.jacobian(kin.frames[name].point(list(b.com)), q)
        R = kin.frames[name].R
        jw = ca.jacobian(ca.atan2(R[1, 0], R[0, 0]), q)  # planar: rotation about z
        M = M + b.mass * ca.mtimes(jv.T, jv) + b.inertia[2] * ca.mtimes(jw.T, jw)
    f = ca.Function("M", [q], [M])
    bp = BulletPlant(plant, 0.001, pins)
    try:
        rng = np.random.default_rng(3)
        free = [names.index(k) for k in bp.free]
        for _ in range(5):
            qq = np.array([c.default if c.locked else rng.uniform(*c.range) for c in plant.coordinates.values()])
            bp.set_state(qq, np.zeros(len(names)))
            positions = [float(qq[names.index(k)]) for k in bp.free]
            order = np.argsort(bp.indices)  # PyBullet's matrix is in joint-index order
            mb = np.array(pb.calculateMassMatrix(bp.body, [positions[i] for i in order], physicsClientId=bp.client))
            ours = np.array(f(qq))[np.ix_(free, free)][np.ix_(order, order)]
            assert np.abs(mb - ours).max() < 1e-9
    finally:
        bp.close()
