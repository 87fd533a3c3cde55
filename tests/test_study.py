"""`netspec study`: variants x parameter sets, replayed and adapted, resumable; its errors."""

from __future__ import annotations

import csv
import json

import pytest
from conftest import ROOT

from runtime.cli import main

SPECS = ROOT / "specs"


def _study(tmp_path, body: str):
    path = tmp_path / "study.yaml"
    path.write_text(f"""netspec: 1
kind: study
name: tiny
scenario: {SPECS / 'scenarios' / 'dirusso2023_native_stability.yaml'}
backend: compiled
duration: 0.4
params:
  healthy: {ROOT / 'results' / 'native_stability' / 'best.par'}
{body}""")
    return path


VARIANTS = f"""variants:
  - {{name: healthy}}
  - {{name: hyper, network: {SPECS / 'pathologies' / 'hyperreflexia.yaml'}}}
  - {{name: lesion, parameters: {{soleus.L5.SN_Ia->soleus.L5.MN.w: 0.0}}}}
modes: [replay, adapt]
adapt: {{generations: 1, popsize: 2}}
"""


def test_a_study_runs_every_variant_both_ways_and_resumes(tmp_path, capsys):
    study, out = _study(tmp_path, VARIANTS), tmp_path / "out"
    assert main(["study", str(study), "--out", str(out), "--executor", "serial"]) == 0
    rows = list(csv.DictReader((out / "results.csv").open()))
    assert [(r["variant"], r["mode"]) for r in rows] == [(v, m) for v in ("healthy", "hyper", "lesion")
                                                          for m in ("replay", "adapt")]
    assert json.loads((out / "results.json").read_text())[0]["speed"] > 0
    page = (out / "compare.html").read_text()
    assert "healthy/healthy/replay" in page and "hyper/healthy/adapt" in page
    # the network variant ran with its overlay; the lesion's weight is in its start file, frozen in its adaptation
    assert json.loads((out / "hyper" / "healthy" / "replay" / "summary.json").read_text())["network"].endswith("hyperreflexia.yaml")
    start = (out / "lesion" / "healthy" / "start.par").read_text()
    assert any(line.split()[:2] == ["soleus.L5.SN_Ia->soleus.L5.MN.w", "0"] for line in start.splitlines())
    adapted = json.loads((out / "lesion" / "healthy" / "adapt" / "optimization" / "summary.json").read_text())
    assert "soleus.L5.SN_Ia->soleus.L5.MN.w" in adapted["settings"]["freeze"]
    # a second time: refused without --resume; with it nothing is run again
    assert main(["study", str(study), "--out", str(out), "--executor", "serial"]) == 2
    assert "holds a study already" in capsys.readouterr().err
    before = (out / "hyper" / "healthy" / "adapt" / "summary.json").stat().st_mtime_ns
    assert main(["study", str(study), "--out", str(out), "--executor", "serial", "--resume"]) == 0
    assert "replaying" not in capsys.readouterr().out
    assert (out / "hyper" / "healthy" / "adapt" / "summary.json").stat().st_mtime_ns == before


@pytest.mark.parametrize("body, words", [
    ("variants:\n  - {name: a, network: nope.yaml}\n", "variants.0.network: 'nope.yaml' does not exist"),
    ("variants:\n  - {name: a}\n  - {name: a}\n", "variants[1].name 'a' is used twice"),
    ("variants:\n  - {name: a}\nmodes: [replay, adapted]\n", "modes"),
    ("variants:\n  - {name: a, parameters: {nope.w: 1}}\n", "variants[0].parameters: nope.w not in"),
])
def test_study_errors_are_located_with_exit_code_2(tmp_path, capsys, body, words):
    study, out = _study(tmp_path, body), tmp_path / "out"
    assert main(["study", str(study), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and f"{study}:" in err and "Traceback" not in err
    assert not (out / "results.csv").exists()


def test_the_bundled_study_checks():
    assert main(["check", str(SPECS / "studies" / "pathologies.yaml")]) == 0


@pytest.mark.parametrize("overlay, warned", [("hyperreflexia.yaml", True), ("native/hyperreflexia.yaml", False)])
def test_an_overlay_for_another_circuit_is_a_warning(tmp_path, capsys, overlay, warned):
    """The paper's-circuit overlays on a native scenario change its gait machine and phase reset
    too: said on standard error and in summary.json; the native overlay changes only the lesion."""
    out = tmp_path / "run"
    assert main(["simulate", str(SPECS / "scenarios" / "dirusso2023_native_stability.yaml"), "--params",
                 str(ROOT / "results" / "native_stability" / "best.par"), "--out", str(out), "--duration", "0.05",
                 "--no-report", "--network", str(SPECS / "pathologies" / overlay)]) == 0
    err = capsys.readouterr().err
    summary = json.loads((out / "summary.json").read_text())
    assert ("warning[overlay-scope]" in err) is warned and bool(summary["warnings"]) is warned
    if warned:
        assert "in cpg, gait, not only in its patches" in err and "specs/pathologies/native/" in err
