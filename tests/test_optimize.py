"""The optimizer: determinism across executors, checkpoints that survive SIGKILL, freezing,
failure accounting and the command line's errors. Runs are tiny (0.2 s walks, 4 candidates)."""

from __future__ import annotations

import csv
import json
import os
import signal
import subprocess
import sys
import time

import pytest

from runtime.cli import main
from runtime.executors import EvalResult
from runtime.optimize import Optimization, Settings, reason_of
from tests.conftest import ROOT, SPECS

SCENARIO = str(SPECS / "scenarios" / "dirusso2023_stability.yaml")  # sensor noise on
INIT = str(SPECS / "params" / "spinal.par")
SMALL = ["--popsize", "4", "--duration", "0.2", "--init", INIT, "--seed", "7"]


def history(folder) -> list[dict]:
    with open(folder / "history.csv") as fh:
        return list(csv.DictReader(fh))


def search(rows: list[dict]) -> list[tuple]:
    """The columns that the search determines (not timings)."""
    return [(r["generation"], r["best"], r["median"], r["worst"], r["sigma"]) for r in rows]


@pytest.fixture(scope="module")
def serial_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("opt") / "serial"
    assert main(["optimize", SCENARIO, "--out", str(out), "--generations", "3", "--executor", "serial", *SMALL]) == 0
    return out


def test_a_run_writes_its_artefacts(serial_run):
    rows = history(serial_run)
    assert [int(r["generation"]) for r in rows] == [1, 2, 3]
    assert [int(r["evaluations"]) for r in rows] == [4, 8, 12]
    s = json.loads((serial_run / "summary.json").read_text())
    assert s["generation"] == 3 and s["evaluations"] == 12
    # the start is scored once before the first generation, not one of the evaluations
    assert s["start"]["objective"] > 0 and s["start"]["seconds"] > 0
    assert s["best"]["objective"] == pytest.approx(min([s["start"]["objective"]] + [float(r["best"]) for r in rows]))
    assert s["final"]["objective"] == pytest.approx(s["best"]["objective"])  # the replay of the best scores the same
    for name in ("best.par", "best.yaml", "convergence.png", "checkpoint.pkl"):
        assert (serial_run / name).stat().st_size > 0
    # best.par holds every parameter, and the best values
    from compiler.scone_par import read_params

    pf = read_params(serial_run / "best.par")
    assert len(pf.rows) == 256
    assert 0 < s["optimizer_overhead"] < 1


@pytest.mark.parametrize("executor", ["process", "dask"])
def test_same_seed_same_result_on_any_executor(serial_run, tmp_path, executor):
    if executor == "dask":
        pytest.importorskip("distributed")
    out = tmp_path / executor
    assert main(["optimize", SCENARIO, "--out", str(out), "--generations", "3", "--executor", executor,
                 "--workers", "2", *SMALL]) == 0
    assert search(history(out)) == search(history(serial_run))


def test_sigkill_loses_at_most_a_generation_and_resume_reaches_the_same_result(serial_run, tmp_path):
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "runtime.cli", "optimize", SCENARIO, "--out", str(out), "--generations", "3",
           "--executor", "serial", *SMALL]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, stdin=subprocess.DEVNULL)
    try:
        deadline = time.time() + 120
        while time.time() < deadline and not ((out / "history.csv").exists() and len(history(out)) >= 1):
            time.sleep(0.05)
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
    done = len(history(out))
    assert 1 <= done < 3, "the run was not killed mid-way"
    assert main(["optimize", SCENARIO, "--out", str(out), "--generations", "3", "--executor", "serial", "--resume", *SMALL]) == 0
    assert search(history(out)) == search(history(serial_run))
    a = json.loads((out / "summary.json").read_text())["best"]
    b = json.loads((serial_run / "summary.json").read_text())["best"]
    assert a["x"] == b["x"]


def test_resume_continues_to_more_generations(serial_run, tmp_path):
    import shutil

    out = tmp_path / "more"
    shutil.copytree(serial_run, out)
    assert main(["optimize", SCENARIO, "--out", str(out), "--generations", "4", "--executor", "serial", "--resume", *SMALL]) == 0
    rows = history(out)
    assert len(rows) == 4 and search(rows[:3]) == search(history(serial_run))


def test_freezing_by_group_keeps_those_parameters(tmp_path):
    from compiler.scone_par import read_params

    out = tmp_path / "frozen"
    assert main(["optimize", SCENARIO, "--out", str(out), "--generations", "1", "--executor", "serial",
                 "--freeze", "@reflex", "--freeze", "phase_oscillator.omega", *SMALL]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["free_parameters"] == 256 - 183 - 1
    start, best = read_params(INIT).values(), read_params(out / "best.par").values()
    reflex = [n for n in best if n.endswith(".w") and "->" in n and not n.startswith("P")]
    assert reflex and all(best[n] == start[n] for n in reflex)
    assert best["phase_oscillator.omega"] == start["phase_oscillator.omega"]
    assert any(best[n] != start[n] for n in best if n.startswith("P0."))


def test_failures_are_counted_by_reason():
    assert reason_of("non-finite state at t = 1.234 s") == reason_of("non-finite state at t = 0.5 s")
    opt = Optimization(Settings(scenario=SCENARIO, popsize=4, duration=0.1), "/nonexistent/never-written")
    try:
        xs = opt.state["es"].ask()
        results = [EvalResult(10.0), EvalResult(5.0, fell=True), EvalResult(1e4, failed="non-finite state at t = 0.2 s"),
                   EvalResult(1e4, failed="non-finite state at t = 0.9 s")]
        opt._account(xs, results)
        assert dict(opt.state["failures"]) == {"non-finite state at t = # s": 2}
        assert opt.state["falls"] == 1
        assert opt.state["best"]["objective"] == 5.0
        assert opt.state["history"][-1]["failed"] == 2
    finally:
        opt.close()


def test_seed_zero_is_reproducible():
    a = Optimization(Settings(scenario=SCENARIO, popsize=4, seed=0), "/nonexistent/a")
    b = Optimization(Settings(scenario=SCENARIO, popsize=4, seed=0), "/nonexistent/b")
    try:
        assert [list(x) for x in a.state["es"].ask()] == [list(x) for x in b.state["es"].ask()]
    finally:
        a.close()
        b.close()


def test_resume_refuses_a_changed_problem(tmp_path, capsys):
    scenario = tmp_path / "walk.yaml"
    text = (SPECS / "scenarios" / "dirusso2023_walk.yaml").read_text()
    for name in ("plant", "network"):
        text = text.replace(f"{name}: ../", f"{name}: {SPECS}/")
    text = text.replace("file: ../", f"file: {SPECS}/")
    scenario.write_text(text)
    out = tmp_path / "run"
    args = ["optimize", str(scenario), "--out", str(out), "--generations", "1", "--executor", "serial", *SMALL]
    assert main(args) == 0
    scenario.write_text(text.replace("fall_height: 0.85", "fall_height: 0.8"))
    assert main([*args[:5], "2", *args[6:], "--resume"]) == 2
    err = capsys.readouterr().err
    assert "the problem changed since the checkpoint" in err and "walk.yaml" in err


@pytest.mark.parametrize("bad, message", [
    (["--duration", "0"], "argument --duration: 0 is not above 0"),
    (["--duration", "-1"], "argument --duration: -1 is not above 0"),
    (["--workers", "0"], "argument --workers: 0 is below 1"),
    (["--sigma", "nan"], "argument --sigma: 'nan' is not a finite number"),
    (["--seed", "-1"], "argument --seed: -1 is below 0"),
    (["--generations", "0"], "argument --generations: 0 is below 1"),
])
def test_bad_options_exit_2_before_anything_runs(tmp_path, capsys, bad, message):
    out = tmp_path / "x"
    assert main(["optimize", SCENARIO, "--out", str(out), "--executor", "serial", "--init", INIT, *bad]) == 2
    assert message in capsys.readouterr().err
    assert not out.exists()


def test_command_line_errors_exit_2_and_change_nothing(serial_run, tmp_path, capsys):
    before = (serial_run / "checkpoint.pkl").read_bytes()
    # an existing run without --resume
    assert main(["optimize", SCENARIO, "--out", str(serial_run), "--generations", "3", *SMALL]) == 2
    assert "--resume" in capsys.readouterr().err
    # a resume with another seed
    args = ["optimize", SCENARIO, "--out", str(serial_run), "--generations", "3", "--resume", "--executor", "serial",
            "--popsize", "4", "--duration", "0.2", "--init", INIT, "--seed", "8"]
    assert main(args) == 2
    assert "seed 7 (now 8)" in capsys.readouterr().err
    assert (serial_run / "checkpoint.pkl").read_bytes() == before
    # a pattern that selects nothing, an unknown executor, nothing to resume
    assert main(["optimize", SCENARIO, "--out", str(tmp_path / "a"), "--freeze", "*.KPP", *SMALL]) == 2
    assert "selects no free parameter" in capsys.readouterr().err
    assert main(["optimize", SCENARIO, "--out", str(tmp_path / "b"), "--executor", "mpi", *SMALL]) == 2
    assert "unknown executor 'mpi'" in capsys.readouterr().err
    assert main(["optimize", SCENARIO, "--out", str(tmp_path / "c"), "--resume", *SMALL]) == 2
    assert "no checkpoint" in capsys.readouterr().err
    assert not any((tmp_path / x).exists() for x in "abc")


def test_a_crashed_worker_is_replaced_and_its_candidate_evaluated_again(tmp_path):
    from runtime.executors import Problem, ProcessExecutor
    from tests.crashing_worker import evaluate

    ex = ProcessExecutor(2)
    try:
        problem = Problem(str(tmp_path), {}, ("a",))
        out = ex.map(problem, [[1.0], [13.0], [2.0], [66.0], [3.0]], fn=evaluate)
    finally:
        ex.close()
    assert [r.objective for r in out[:3]] == [1.0, 13.0, 2.0] and out[4].objective == 3.0
    assert out[3].failed == "the worker process died during the evaluation"


def test_history_csv_takes_the_columns_later_rows_add(tmp_path):
    """A run resumed from an older checkpoint gains history columns: the CSV keeps them all."""
    opt = Optimization(Settings(scenario=SCENARIO, popsize=4, duration=0.1), tmp_path / "o")
    try:
        opt.state["best"] = {"objective": 1.0, "x": [float(v) for v in opt.state["es"].mean], "generation": 1, "result": {}}
        opt.state["history"] = [{"generation": 1, "best": 1.0}, {"generation": 2, "best": 0.5, "seconds": 3.0}]
        opt.out.mkdir(parents=True)
        opt._write_artifacts()
    finally:
        opt.close()
    rows = history(tmp_path / "o")
    assert rows == [{"generation": "1", "best": "1.0", "seconds": ""}, {"generation": "2", "best": "0.5", "seconds": "3.0"}]


class _Scripted:
    """An executor whose candidates all score worse than the start (the start scores 1, every
    other point 5): what a search at the edge of falling sees."""

    def __init__(self, x0):
        self.x0, self.calls = x0, []

    def map(self, problem, xs):
        import numpy as np

        self.calls.append(len(xs))
        return [EvalResult(objective=1.0 if np.allclose(x, self.x0) else 5.0) for x in xs]

    def close(self):
        pass


def test_a_search_whose_candidates_are_all_worse_keeps_its_start(tmp_path):
    from compiler.scone_par import read_params

    settings = Settings(scenario=SCENARIO, init=INIT, generations=2, popsize=4, duration=0.2, seed=7)
    opt = Optimization(settings, tmp_path / "o")
    try:
        ex = _Scripted(opt.state["x0"])
        s = opt.run(executor=ex)
    finally:
        opt.close()
    assert ex.calls == [1, 4, 4]  # the start once, then two generations
    assert s["start"]["objective"] == 1.0 and s["evaluations"] == 8
    assert s["best"]["generation"] == 0 and s["best"]["objective"] == 1.0
    best, start = read_params(tmp_path / "o" / "best.par").values(), read_params(INIT).values()
    assert all(best[n] == pytest.approx(start[n], abs=1e-12) for n in opt.free)  # best.par is the start
    assert [float(r["best_so_far"]) for r in history(tmp_path / "o")] == [1.0, 1.0]
    # resumed for more generations, the start is not scored again
    settings2 = Settings(scenario=SCENARIO, init=INIT, generations=3, popsize=4, duration=0.2, seed=7)
    opt = Optimization(settings2, tmp_path / "o", resume=True)
    try:
        ex = _Scripted(opt.state["x0"])
        assert opt.run(executor=ex)["evaluations"] == 12 and ex.calls == [4]
    finally:
        opt.close()
