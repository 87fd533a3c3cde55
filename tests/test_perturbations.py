"""Perturbations push the body they name, at the point they state, in every backend; a body the
plant lacks is a located error in ``check`` and in ``simulate``."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest
from conftest import MODEL, ROOT

from compiler.scone_par import apply, read_params
from netspec.errors import SpecError
from runtime.cli import main
from runtime.closed_loop import ClosedLoop

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"  # the two plants agree closest here
PARAMS = ROOT / "specs" / "params" / "spinal.par"


def push(body: str, point: list[float] | None = None, force: float = 150.0) -> dict:
    p = {"body": body, "start": 0.05, "duration": 0.15, "force": [force, 0.0]}
    if point is not None:
        p["point"] = point
    return p


def run(pushes: list[dict], backend: str = "pybullet", duration: float = 0.3) -> np.ndarray:
    loop = ClosedLoop(SCENARIO, backend=backend, overrides={"perturbations": pushes})
    try:
        r = loop.run(apply(loop.table, read_params(PARAMS), removed=loop.circuit.removed), duration)
    finally:
        loop.close()
    assert not r.failed and not r.fell
    return r.q


@pytest.fixture(scope="module")
def pybullet_runs():
    return {"none": run([]), "pelvis": run([push("pelvis")]), "torso": run([push("torso")]),
            "torso_high": run([push("torso", [0.0, 0.4, 0.0])]),
            "two": run([push("pelvis"), push("torso")])}


def test_each_body_pushed_moves_the_model_differently(pybullet_runs):
    r = pybullet_runs
    for a, b in [("none", "pelvis"), ("none", "torso"), ("pelvis", "torso"), ("torso", "torso_high"), ("torso", "two")]:
        assert np.abs(r[a] - r[b]).max() > 1e-3, (a, b)  # m or rad: each push has its own motion
    # the first 50 ms, before any push, are the same run
    assert np.abs(r["none"][:50] - r["torso_high"][:50]).max() == 0.0


def test_a_push_high_on_the_torso_tilts_the_trunk_more_than_one_at_its_centre(pybullet_runs):
    r = pybullet_runs
    tilt = 0  # pelvis_tilt
    assert np.abs(r["torso_high"][:, tilt] - r["none"][:, tilt]).max() > np.abs(r["torso"][:, tilt] - r["none"][:, tilt]).max()


def test_an_unknown_body_is_a_located_error(tmp_path, capsys):
    text = SCENARIO.read_text().replace("\nduration: 10\n", "\nduration: 10\nperturbations:\n  - {body: pelvs, start: 1, duration: 0.1, force: [50, 0]}\n")
    bad = SCENARIO.parent / "_bad_push_test.yaml"  # beside the scenario: its relative paths hold
    bad.write_text(text)
    try:
        assert main(["check", str(bad)]) == 2
        err = capsys.readouterr()
        msg = err.out + err.err
        assert "unknown-body" in msg and "pelvs" in msg and "did you mean 'pelvis'" in msg
        line = text.splitlines().index("  - {body: pelvs, start: 1, duration: 0.1, force: [50, 0]}") + 1
        assert f"{bad.name}:{line}:" in msg
        with pytest.raises(SpecError):
            ClosedLoop(bad)
        z = text.replace("body: pelvs", "body: pelvis").replace("force: [50, 0]", "force: [50, 0, 10]")
        bad.write_text(z)
        assert main(["check", str(bad)]) == 2
        assert "x-y plane" in "".join(capsys.readouterr())
    finally:
        bad.unlink()


@pytest.mark.skipif(importlib.util.find_spec("opensim") is None, reason="OpenSim is not installed (pip install opensim)")
@pytest.mark.skipif(not MODEL.exists(), reason=f"the paper's model {MODEL} is not present (../shared/reference)")
def test_the_referee_pushes_the_same_body_at_the_same_point(pybullet_runs):
    """A 150 N push high on the torso, on OpenSim (a PrescribedForce) and in PyBullet: the two plants
    stay within 0.5 mm and 1 deg of each other over 0.3 s, while the push moves either by more."""
    osim = run([push("torso", [0.0, 0.4, 0.0])], backend="opensim")
    osim_none = run([], backend="opensim")
    ours = pybullet_runs["torso_high"]
    rot = [0, 3, 4, 5, 6, 7, 8]
    err = np.abs(osim - ours).max(axis=0)
    assert err[2] < 5e-4 and np.degrees(err[rot]).max() < 1.0
    moved = np.abs(osim - osim_none).max(axis=0)
    assert np.degrees(moved[rot]).max() > 2.0 * np.degrees(err[rot]).max()
