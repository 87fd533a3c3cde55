"""The OpenSim 3.3 backend: SCONE's own engine (its patched OpenSim 3.3 on Simbody 3.5.4) in a
worker of its own, stepped as SCONE's fixed control step steps it.

The worker is built by ``scripts/opensim3/build.sh`` (about an hour on two cores), so these
tests skip, saying so, where it is not built; the error a user gets without it is tested always.
"""

import json
from pathlib import Path

import numpy as np
import pytest
from conftest import MODEL

ROOT = Path(__file__).resolve().parent.parent
SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"
SPINAL = ROOT / "specs" / "params" / "spinal.par"


def _worker():
    from runtime.backends.opensim import osim3_worker

    return osim3_worker()


needs_worker = [
    pytest.mark.skipif(_worker() is None, reason="the OpenSim 3.3 worker is not built (scripts/opensim3/build.sh)"),
    pytest.mark.skipif(not MODEL.exists(), reason=f"the paper's model {MODEL} is not present (../shared/reference)"),
]


def test_without_the_worker_the_backend_is_a_clear_error(tmp_path, monkeypatch, capsys):
    from runtime.cli import main

    monkeypatch.setenv("NETSPEC_OSIM3_WORKER", str(tmp_path / "missing"))
    assert main(["simulate", str(SCENARIO), "--out", str(tmp_path / "run"), "--backend", "opensim3"]) == 2
    err = capsys.readouterr().err
    assert "OpenSim 3.3 worker" in err and "scripts/opensim3/build.sh" in err and "Traceback" not in err
    assert not (tmp_path / "run").exists() or not any((tmp_path / "run").iterdir())


def test_a_stepping_the_worker_does_not_know_is_an_error(tmp_path, capsys):
    from runtime.cli import main

    assert main(["simulate", str(SCENARIO), "--out", str(tmp_path), "--backend", "pybullet", "--stepping", "scone"]) == 2
    assert "opensim3" in capsys.readouterr().err


@pytest.fixture(scope="module")
def runs():
    from compiler.scone_par import apply, read_params
    from runtime.closed_loop import ClosedLoop

    out = {}
    for backend, options in (("opensim3", {}), ("opensim3-fresh", {"stepping": "fresh"}), ("pybullet", {})):
        loop = ClosedLoop(SCENARIO, backend=backend.split("-")[0], backend_options=options)
        try:
            out[backend] = loop.run(apply(loop.table, read_params(SPINAL), removed=loop.circuit.removed), 0.3)
            out[backend].facts = loop.backend.facts()
        finally:
            loop.close()
    return out


class TestWithTheWorker:
    pytestmark = needs_worker

    def test_the_plant_states_opensim33s_own_constants(self, tmp_path):
        """Every Thelen constant the plant spec states is the one OpenSim 3.3 reads from the
        model file or defaults to: the worker reports each constant it changes, and it changes
        none (until 2026-12-20 the plant said Flen 1.8, OpenSim 2.x's value; 3.3 has 1.4)."""
        import subprocess

        from netspec.plant import load_plant
        from runtime.backends.opensim import MUSCLE_CONSTANTS

        plant = load_plant(ROOT / "specs" / "plants" / "gait9dof18musc.yaml")
        lines = [f"model {MODEL}", f"coordinates {len(plant.coordinates)} {' '.join(plant.coordinates)}",
                 f"muscles {len(plant.muscles)} {' '.join(plant.muscles)}"]
        lines += [f"override {m} {k} {getattr(mu, k)!r}" for m, mu in plant.muscles.items() for k in MUSCLE_CONSTANTS]
        (tmp_path / "req.txt").write_text("\n".join(lines) + "\n")
        p = subprocess.run([str(_worker()), str(tmp_path / "req.txt")], input=b"Q", capture_output=True, timeout=60)
        assert p.returncode == 0 and p.stdout.startswith(b"ready "), p.stderr.decode()
        assert p.stderr.decode().strip() == ""
        flen18 = load_plant(ROOT / "specs" / "plants" / "gait9dof18musc_flen18.yaml")
        lines[-len(plant.muscles) * len(MUSCLE_CONSTANTS):] = [
            f"override {m} {k} {getattr(mu, k)!r}" for m, mu in flen18.muscles.items() for k in MUSCLE_CONSTANTS]
        (tmp_path / "req.txt").write_text("\n".join(lines) + "\n")
        p = subprocess.run([str(_worker()), str(tmp_path / "req.txt")], input=b"Q", capture_output=True, timeout=60)
        assert "Flen set to 1.8 (OpenSim 3.3 has 1.4) in 18 muscles:" in p.stderr.decode()

    def test_the_loop_closes_through_opensim3(self, runs):
        r = runs["opensim3"]
        assert r.info["plant_backend"] == "opensim3" and len(r.time) == 300 and not r.failed
        assert np.all(r.excitation >= 0.01) and np.all(r.excitation <= 1.0)
        assert r.grf[0, 1] > 100.0 and r.grf[0, 3] == 0.0  # the right foot carries the initial load
        assert r.facts["stepping"] == "scone" and r.facts["integrator_steps"] >= 300

    def test_opensim3_and_our_plant_start_alike_and_stay_close(self, runs):
        """Over the first 0.3 s of spinal.par, OpenSim 3.3 at the paper's settings and our plant at
        the scenario's 0.25 ms stay within 0.5 mm and 1 deg (measured: 0.11 mm, 0.28 deg)."""
        a, b = runs["opensim3"], runs["pybullet"]
        np.testing.assert_allclose(a.q[0], b.q[0], atol=1e-9)
        err = np.abs(a.q - b.q).max(axis=0)
        assert err[2] < 5e-4 and np.degrees(err[[0, 3, 4, 5, 6, 7, 8]]).max() < 1.0

    def test_the_two_steppings_differ_only_in_the_integrators_history(self, runs):
        """SCONE's stepping (one stepper, its step size and its controls cache carried over) and a
        stepper re-initialized each control step start alike and part by hundredths of a degree
        (measured: 0.03 mm, 0.06 deg over 0.3 s)."""
        a, b = runs["opensim3"], runs["opensim3-fresh"]
        np.testing.assert_allclose(a.q[0], b.q[0], atol=1e-12)
        deg = np.degrees(np.abs(a.q - b.q).max(axis=0)[[0, 3, 4, 5, 6, 7, 8]]).max()
        assert 1e-4 < deg < 0.5
        assert b.facts["stepping"] == "fresh" and b.facts["max_time_drift"] < 1e-9

    def test_simulate_records_the_backend_and_its_facts(self, tmp_path):
        from runtime.cli import main

        assert main(["simulate", str(SCENARIO), "--params", str(SPINAL), "--out", str(tmp_path), "--duration", "0.05",
                     "--backend", "opensim3", "--no-report"]) == 0
        s = json.loads((tmp_path / "summary.json").read_text())
        assert s["backend"] == "opensim3" and s["duration"] == pytest.approx(0.05)
        assert set(s["backend_facts"]) == {"stepping", "max_time_drift", "integrator_steps"}

