"""The benchmarks run and print what they promise (tiny sizes: figures come from full runs)."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys

import pytest

from tests.conftest import MODEL, ROOT


def run(script: str, *args: str) -> dict:
    out = subprocess.run([sys.executable, str(ROOT / "benchmarks" / script), "--json", *args], cwd=ROOT,
                         capture_output=True, text=True, timeout=600, stdin=subprocess.DEVNULL)
    assert out.returncode == 0, out.stderr[-2000:]
    return json.loads(out.stdout.strip().splitlines()[-1])


def test_closed_loop_benchmark_times_every_backend_on_the_same_walking_run():
    r = run("closed_loop.py", "--duration", "0.3", "--repeats", "1", "--no-opensim")
    for k in ("pybullet", "compiled"):
        assert r[k]["backend"] == k and r[k]["simulated_s"] == 0.3 and r[k]["wall_s"] > 0 and r[k]["realtime_factor"] > 0
        assert r[k]["walks"] is True and r[k]["goal_realtime_factor"] in (20.0, 100.0)
    prof = r["compiled"]["profile_us_per_step"]
    # measured inside one run: its blocks' compiled calls and the Python loop around them make up
    # that run's step (to the rounding); the lone call at one state is timed apart from any run
    assert prof["compiled_blocks"] > 0 and prof["python_loop"] > 0 and prof["one_step_call_at_one_state"] > 0
    assert abs(prof["compiled_blocks"] + prof["python_loop"] - prof["run"]) <= 0.02
    lanes = r["compiled"]["lanes"]  # four copies of the walking run side by side, each the run alone to the bit
    assert lanes["lanes"] == 4 and lanes["walks"] is True and lanes["runs_equal_to_the_run_alone"] is True
    assert lanes["wall_s_per_run"] > 0 and lanes["realtime_factor_per_run"] > 0 and r["compiled_lanes_over_pybullet"] > 0
    assert r["compiled_over_pybullet"] > 0 and r["params"] == "spinall_good_ankle_perturbations.par"


def test_optimizer_throughput_benchmark_reports_its_figures():
    r = run("optimizer_throughput.py", "--generations", "1", "--popsize", "2", "--duration", "0.1")
    for k in ("serial", "process_2_workers"):
        assert r[k]["evaluations"] == 2 and r[k]["evaluations_per_second"] > 0
        assert 0 <= r[k]["optimizer_overhead"] < 1
    assert r["same_candidates"] is True


@pytest.mark.skipif(importlib.util.find_spec("opensim") is None, reason="OpenSim is not installed (pip install opensim)")
@pytest.mark.skipif(not MODEL.exists(), reason=f"the paper's model {MODEL} is not present (../shared/reference)")
def test_plant_speed_benchmark_times_both_backends_on_the_same_walking_run():
    r = run("plant_speed.py", "--duration", "0.3")
    for k in ("pybullet", "opensim"):
        assert r[k]["backend"] == k and r[k]["simulated_s"] == 0.3 and r[k]["wall_s"] > 0
        assert r[k]["walks"] is True and r[k]["speed_m_s"] > 0
    assert r["both_walk"] is True and r["speedup"] > 1
    assert r["params"] == "spinall_good_ankle_perturbations.par"


def test_batched_evaluation_benchmark_times_each_way_on_the_same_candidates():
    r = run("batched_evaluation.py", "--batch", "2", "--duration", "0.2", "--repeats", "1")
    assert set(r["ways"]) == {"one_at_a_time", "map_serial", "map_thread", "two_processes", "lanes",
                              "lanes_two_processes"}
    assert all(w["wall_s"] > 0 and w["realtime_factor"] > 0 for w in r["ways"].values())
    # the batched calls step each candidate exactly as it steps alone
    assert r["batched_equal_to_one_at_a_time"] == {"map_serial": True, "map_thread": True, "lanes": True}
    assert r["candidates_walking"] == 2 and r["simulated_s_per_candidate"] == 0.2


def test_loop_builds_benchmark_times_a_sweeps_builds_with_and_without_the_memo():
    scenario = str(ROOT / "specs" / "scenarios" / "dirusso2023_native_stability.yaml")
    r = run("loop_builds.py", "--targets", "1.0", "1.2", "--repeats", "1", "--scenario", scenario, "--replay", scenario,
            "--replay-backend", "compiled")
    assert r["loops"] == 4 and r["without_memo_s"] > 0 and r["with_memo_s"] > 0 and r["ratio"] > 0
    assert r["per_loop_without_s"] == pytest.approx(r["without_memo_s"] / 4, abs=1e-3)
