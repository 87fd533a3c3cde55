"""The OpenSim backend (the referee): OpenSim 4.6 in its own process, the network compiled here."""

import importlib.util
import json
from pathlib import Path

import numpy as np
import pytest
from conftest import MODEL

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
SPINAL = ROOT / "specs" / "params" / "spinal.par"

pytestmark = [
    pytest.mark.skipif(importlib.util.find_spec("opensim") is None, reason="OpenSim is not installed (pip install opensim)"),
    pytest.mark.skipif(not MODEL.exists(), reason=f"the paper's model {MODEL} is not present (../shared/reference)"),
]


@pytest.fixture(scope="module")
def runs():
    from compiler.scone_par import apply, read_params
    from runtime.closed_loop import ClosedLoop

    out = {}
    for backend in ("opensim", "pybullet", "compiled"):
        loop = ClosedLoop(SCENARIO, backend=backend)
        try:
            out[backend] = loop.run(apply(loop.table, read_params(SPINAL), removed=loop.circuit.removed), 0.3)
        finally:
            loop.close()
    return out


def test_the_referee_closes_the_loop_through_opensim(runs):
    r = runs["opensim"]
    assert r.info["plant_backend"] == "opensim" and len(r.time) == 300 and not r.failed
    assert np.all(r.excitation >= 0.01) and np.all(r.excitation <= 1.0)
    # the right foot carries the initial load, the left is in the air (the paper's initial state)
    assert r.grf[0, 1] > 100.0 and r.grf[0, 3] == 0.0


@pytest.mark.parametrize("ours", ["pybullet", "compiled"])
def test_both_backends_start_alike_and_stay_close(runs, ours):
    """Same start, same network: over 0.3 s each of our plants and the referee agree to 0.3 mm and
    0.7 deg (the exact knee and 4 trapezoidal muscle steps; the pinned knee with one Euler muscle
    step parted by 3.2 mm and 5.2 deg: docs/fidelity.md)."""
    a, b = runs["opensim"], runs[ours]
    np.testing.assert_allclose(a.q[0], b.q[0], atol=1e-9)  # one start for both
    names = ["pelvis_tilt", "pelvis_tx", "pelvis_ty", "hip_flexion_r", "knee_angle_r", "ankle_angle_r", "hip_flexion_l",
             "knee_angle_l", "ankle_angle_l"]
    err = np.abs(a.q - b.q).max(axis=0)
    assert err[2] < 5e-4  # pelvis height, m
    assert np.degrees(err[[0, 3, 4, 5, 6, 7, 8]]).max() < 1.0, dict(zip(names, np.degrees(err), strict=False))


def test_both_backends_start_with_the_fibers_moving(runs):
    """SCONE's start: fibers equilibrated for the initial joint speeds (OpenSim's own
    equilibrateMuscles on the referee, ours on PyBullet); with ``fibers: rest`` the referee's
    fibers differ by most of a millimetre."""
    from compiler.scone_par import apply, read_params
    from netspec.scenario import load_scenario
    from runtime.closed_loop import ClosedLoop

    a, b = runs["opensim"], runs["pybullet"]
    assert np.abs(a.fiber_length[0] - b.fiber_length[0]).max() < 1e-5  # m
    spec, _ = load_scenario(SCENARIO)
    rest = {"initial_state": {**spec.initial_state.model_dump(), "fibers": "rest"}}
    loop = ClosedLoop(SCENARIO, backend="opensim", overrides=rest)
    try:
        r = loop.run(apply(loop.table, read_params(SPINAL), removed=loop.circuit.removed), 0.002)
    finally:
        loop.close()
    assert np.abs(r.fiber_length[0] - a.fiber_length[0]).max() > 5e-4  # 0.88 mm at the first output


def test_simulate_writes_the_backend(tmp_path):
    from runtime.cli import main

    assert main(["simulate", str(SCENARIO), "--params", str(SPINAL), "--out", str(tmp_path), "--duration", "0.05",
                 "--backend", "opensim", "--no-report"]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    assert s["backend"] == "opensim" and s["duration"] == pytest.approx(0.05)


def test_unknown_backend_exits_2(tmp_path, capsys):
    from runtime.cli import main

    assert main(["simulate", str(SCENARIO), "--out", str(tmp_path), "--backend", "opensimm"]) == 2
    assert "did you mean 'opensim'" in capsys.readouterr().err
    assert not any(tmp_path.iterdir())


def test_a_pinned_scenario_runs_the_pinned_model_on_the_referee(tmp_path):
    """``custom_joints: pinned`` on the referee: a copy of the model whose knee translations are
    the pin's, whose geometry is our pinned kinematics' (body origins and MTU lengths to 1e-6 m
    at random postures), so that the referee can show what the pin alone changes."""
    from compiler.plant.geometry import geometry_function
    from compiler.plant.step import default_pins
    from netspec.plant import load_plant
    from runtime.backends.opensim import pinned_model
    from runtime.opensim_ref import run

    plant = load_plant(ROOT / "specs" / "plants" / "gait9dof18musc.yaml")
    pins = default_pins(plant)
    model = pinned_model(MODEL, pins, tmp_path / "pinned.osim")
    rng = np.random.default_rng(0)
    postures = [[c.default if c.locked else rng.uniform(*c.range) for c in plant.coordinates.values()] for _ in range(20)]
    ref = run({"task": "geometry", "model": str(model), "coordinates": list(plant.coordinates), "postures": postures})
    ours = geometry_function(plant, pins)
    bodies = list(plant.bodies)
    for k, q in enumerate(postures):
        lengths, _, origins = (np.array(v) for v in ours(q))
        order = [list(ref["muscles"]).index(m) for m in plant.muscles]
        assert np.abs(lengths.ravel() - ref["lengths"][k, order]).max() < 1e-6
        named = [i for i, b in enumerate(bodies) if b in list(ref["bodies"])]  # OpenSim 4 lists ground apart
        rows = [list(ref["bodies"]).index(bodies[i]) for i in named]
        assert len(named) == len(bodies) - 1
        assert np.abs(origins[named] - ref["body_positions"][k, rows]).max() < 1e-6


def test_a_start_opensim_cannot_equilibrate_is_a_failed_run_not_a_dead_worker():
    """The paper's spinal_fixed_reflexes_slow.par starts iliopsoas_l where OpenSim finds no fiber
    equilibrium: the run fails with its reason, and the same worker runs the next start."""
    from compiler.scone_par import apply, read_params
    from runtime.closed_loop import ClosedLoop

    bad = MODEL.parents[1] / "initializations" / "spinal_fixed_reflexes_slow.par"
    if not bad.exists():
        pytest.skip(f"{bad} is not present")
    loop = ClosedLoop(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml", backend="opensim")
    try:
        failed = loop.run(apply(loop.table, read_params(bad), strict=False, removed=loop.circuit.removed), 0.01)
        assert failed.failed and "non-finite" in failed.failed
        ok = loop.run(apply(loop.table, read_params(SPINAL), removed=loop.circuit.removed), 0.01)
        assert not ok.failed and np.isfinite(ok.q).all()
    finally:
        loop.close()


def test_the_referees_integrator_is_an_option(tmp_path):
    from runtime.cli import main

    out = tmp_path / "acc"
    assert main(["simulate", str(SCENARIO), "--params", str(SPINAL), "--out", str(out), "--duration", "0.05",
                 "--backend", "opensim", "--integrator", "RungeKuttaMerson", "--accuracy", "1e-6", "--no-report"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["backend_options"] == {"integrator": "RungeKuttaMerson", "accuracy": 1e-6} and not s["fell"]
