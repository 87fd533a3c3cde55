"""Scoring every candidate on more than one scenario (`netspec optimize --also-score`, a sweep's
`also_score:`): the objective is the mean, a fall in any is a fall, and the option is checked and
kept on resume. Runs are tiny (0.2-0.4 s, 2-4 candidates)."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import pytest
from conftest import ROOT

from runtime.cli import main
from runtime.executors import EvalResult, combined

SPECS = ROOT / "specs"
SCENARIO = str(SPECS / "scenarios" / "dirusso2023_stability.yaml")  # sensor noise 1 %, seed 0
INIT = str(SPECS / "params" / "spinal.par")


def variant(tmp_path: Path, name: str, body: str, of: str = SCENARIO) -> str:
    path = tmp_path / f"{name}.yaml"
    path.write_text(f"netspec: 1\nkind: scenario\nextends: {of}\nname: {name}\n{body}")
    return str(path)


def test_results_combine_as_a_mean_with_the_earliest_fall_and_the_first_failure():
    a = EvalResult(10.0, simulated=2.0, terms={"Gait": 1.0}, speed=1.1)
    b = EvalResult(30.0, fell=True, fall_time=1.5, failed=None, simulated=1.5)
    c = EvalResult(50.0, fell=True, fall_time=0.7, failed="non-finite state at t = 0.7 s", simulated=0.7)
    r = combined([a, b, c], ["one", "two", "three"])
    assert r.objective == pytest.approx(30.0) and r.fell and r.fall_time == 0.7
    assert r.failed == "non-finite state at t = 0.7 s" and r.simulated == pytest.approx(4.2) and r.speed == 1.1
    assert r.terms == {"Gait": 1.0, "objective (one)": 10.0, "objective (two)": 30.0, "objective (three)": 50.0}
    assert combined([a], ["one"]) is a  # one scenario: its own result
    assert not combined([a, a], ["one", "two"]).fell


def test_an_optimization_records_the_option_and_its_best_on_each_scenario(tmp_path, capsys):
    seed3 = variant(tmp_path, "seed3", "seed: 3\n")
    out = tmp_path / "run"
    args = ["optimize", SCENARIO, "--out", str(out), "--generations", "1", "--executor", "serial", "--popsize", "2",
            "--duration", "0.2", "--init", INIT, "--also-score", seed3]
    assert main(args) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["settings"]["also_score"] == [seed3]
    assert set(s["final_also"]) == {"seed3"} and s["final_also"]["seed3"]["backend"] == s["final"]["backend"]
    # the best's objective is the mean of its replays on the two scenarios, which differ (other noise)
    assert s["final"]["objective"] != s["final_also"]["seed3"]["objective"]
    assert s["best"]["objective"] == pytest.approx((s["final"]["objective"] + s["final_also"]["seed3"]["objective"]) / 2)
    # resumed: without the option, or with another scenario, refused; with it, continued
    assert main([*args[:-2], "--resume"]) == 2
    assert "other settings" in capsys.readouterr().err
    seed4 = variant(tmp_path, "seed4", "seed: 4\n")
    assert main([*args[:-1], seed4, "--resume"]) == 2
    assert "other settings" in capsys.readouterr().err
    assert main([*args[:5], "2", *args[6:], "--resume"]) == 0
    with open(out / "history.csv") as fh:
        assert [r["generation"] for r in csv.DictReader(fh)] == ["1", "2"]


def test_bad_also_score_scenarios_exit_2_and_write_nothing(tmp_path, capsys):
    other_network = str(SPECS / "scenarios" / "ong2019_walk.yaml")
    cases = [(str(tmp_path / "nope.yaml"), "nope.yaml"),
             (SCENARIO, "this scenario is scored already"),
             (other_network, "has other parameters than")]
    for path, words in cases:
        out = tmp_path / "o"
        assert main(["optimize", SCENARIO, "--out", str(out), "--generations", "1", "--executor", "serial",
                     "--popsize", "2", "--duration", "0.2", "--init", INIT, "--also-score", path]) == 2
        err = capsys.readouterr().err
        assert words in err and "Traceback" not in err, err
        assert not out.exists()


BEST = ROOT / "results" / "native_stability" / "best.par"
STABILITY = SPECS / "scenarios" / "dirusso2023_native_stability.yaml"


def _sweep(tmp_path: Path, also: str) -> Path:
    path = tmp_path / "sweep.yaml"
    path.write_text(f"""netspec: 1
kind: sweep
name: tiny
scenario: {STABILITY}
backend: compiled
base: {BEST}
base_speed: 1.1
duration: 0.3
replay_duration: 0.3
targets: [1.0]
conditions:
  - {{name: full}}
search: {{generations: 1, popsize: 2}}
{also}""")
    return path


def test_a_sweep_scores_its_candidates_and_its_base_on_every_scenario(tmp_path, capsys):
    quiet = SPECS / "scenarios" / "dirusso2023_native_stability_unperturbed.yaml"
    sweep, out = _sweep(tmp_path, f"also_score: [{quiet}]\n"), tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--executor", "serial"]) == 0
    s = json.loads((out / "full" / "1.00" / "summary.json").read_text())
    assert s["settings"]["also_score"] and s["settings"]["also_score"][0].endswith(quiet.name)
    assert s["best"]["objective"] == pytest.approx(
        (s["final"]["objective"] + s["final_also"]["dirusso2023_native_stability_unperturbed"]["objective"]) / 2)
    scored = [json.loads((out / "base" / d / "summary.json").read_text())["measures"]["objective"]
              for d in ("scored", f"scored_{quiet.stem}")]
    assert scored[0] != scored[1]
    base = next(r for r in json.loads((out / "table2.json").read_text()) if r["base"])
    assert base["objective"] == pytest.approx(sum(scored) / 2)
    # a resume with another list is refused, at the spec's line
    again = _sweep(tmp_path, "")
    assert main(["sweep", str(again), "--out", str(out), "--executor", "serial", "--resume"]) == 2
    err = capsys.readouterr().err
    assert "also_score differs" in err and f"{again}:" in err


@pytest.mark.parametrize("also, words", [
    ("also_score: [nope.yaml]\n", "also_score[0]: 'nope.yaml' does not exist"),
    (f"also_score: [{STABILITY}]\n", "is scored already"),
    (f"also_score: [{SPECS / 'scenarios' / 'ong2019_walk.yaml'}]\n", "has other (or other free) parameters"),
])
def test_bad_also_score_in_a_sweep_is_located(tmp_path, capsys, also, words):
    sweep = _sweep(tmp_path, also)
    assert main(["sweep", str(sweep), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert words in err and f"{sweep}:" in err and "Traceback" not in err, err
    assert not (tmp_path / "out" / "table2.csv").exists()


def test_the_seed_variant_is_the_scenario_but_for_its_seed():
    from runtime.assembly import assemble

    a = assemble(str(SPECS / "scenarios" / "dirusso2023_paper_stability.yaml"))
    b = assemble(str(SPECS / "scenarios" / "dirusso2023_paper_stability_seed1.yaml"))
    da, db = a.spec.model_dump(), b.spec.model_dump()
    assert {k for k in da if da[k] != db[k]} == {"name", "seed"} and db["seed"] == 1
