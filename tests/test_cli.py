"""The command line, as a user runs it."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest
from conftest import INIT, PAPER_SPEC, ROOT, SPECS, reference_file

from runtime.cli import main


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "runtime.cli", *args], capture_output=True, text=True, cwd=ROOT, stdin=subprocess.DEVNULL)


def test_compile_json_counts():
    r = run("compile", str(PAPER_SPEC), "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["parameters"]["reflex"] == 183 and s["parameters"]["cpg"] == 48 and s["parameters"]["balance"] == 9
    assert s["parameters"]["total"] == 240
    assert s["edges"]["by_action"]["excite"] + s["edges"]["by_action"]["inhibit"] == 2 * 174
    assert s["edges"]["by_rule"]["Ib_extensor_MN"] == 12
    assert s["neurons"]["by_kind"]["motor"] == 18


def test_compile_with_parameter_table(capsys):
    assert main(["compile", str(PAPER_SPEC), "--json", "--params"]) == 0
    table = json.loads(capsys.readouterr().out)["parameter_table"]
    assert table[0] == {"name": "phase_oscillator.omega", "group": "cpg", "kind": "omega", "prior": "4.5~0.1<3,7>",
                        "value": 4.5, "fixed": False, "sides": ["right", "left"], "origin": "cpg.omega"}


def test_check_good_and_bad(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    text = PAPER_SPEC.read_text().replace("antagonists: [tib_ant],  ", "antagonists: [TAA],      ", 1)
    bad.write_text(text.replace("delay: 0.020}", "delay: 0.020, colour: red}", 1))
    code = main(["check", str(PAPER_SPEC), str(bad)])
    captured = capsys.readouterr()
    assert code == 2
    assert "dirusso2023.yaml: ok" in captured.out
    lines = captured.err.strip().splitlines()
    # a schema error and a reference error in the same entry, reported together
    assert any("error[unknown-key]" in x and "colour" in x for x in lines)
    assert any("error[unknown-muscle]" in x and "'TAA'" in x and "allowed: bifemsh, gastroc" in x for x in lines)
    assert len(lines) == 2
    assert "Traceback" not in captured.err


def test_check_missing_file_is_a_clean_error():
    r = run("check", "no/such/spec.yaml")
    assert r.returncode == 2
    assert r.stderr.startswith("no/such/spec.yaml: error[io-error]") and "Traceback" not in r.stderr


def test_draw_and_selection_errors(tmp_path):
    out = tmp_path / "g.svg"
    r = run("draw", str(PAPER_SPEC), "-o", str(out), "--pair", "gastroc")
    assert r.returncode == 0 and out.exists()
    r = run("draw", str(PAPER_SPEC), "-o", str(tmp_path / "g2.svg"), "--muscles", "gastroc,nope")
    assert r.returncode == 2 and "error[unknown-muscle]" in r.stderr and not (tmp_path / "g2.svg").exists()
    r = run("draw", str(PAPER_SPEC), "-o", str(tmp_path / "g.txt"))
    assert r.returncode == 2 and "allowed: .svg" in r.stderr


def test_params_import_export_round_trip(tmp_path):
    par = reference_file(INIT / "spinal.par")
    y = tmp_path / "spinal.yaml"
    r = run("params", "import", str(par), "--spec", str(PAPER_SPEC), "-o", str(y), "--json")
    assert r.returncode == 0, r.stderr
    report = json.loads(r.stdout)
    assert (report["matched"], report["scenario"], report["unmatched"]) == (240, 16, 0)
    back = tmp_path / "back.par"
    r = run("params", "export", str(y), "--spec", str(PAPER_SPEC), "-o", str(back))
    assert r.returncode == 0, r.stderr
    assert back.read_bytes() == par.read_bytes()


def test_params_import_refuses_foreign_files(tmp_path):
    par = reference_file(INIT / "ong_best.par")
    out = tmp_path / "o.yaml"
    r = run("params", "import", str(par), "-o", str(out))
    assert r.returncode == 2 and "error[unmatched-parameter]" in r.stderr and not out.exists()
    assert ":90:1:" in r.stderr  # the line of the last unmatched name


def test_params_import_into_overlay_reports_removed(tmp_path):
    par = reference_file(INIT / "spinal.par")
    r = run("params", "import", str(par), "--spec", str(SPECS / "pathologies" / "no_renshaw.yaml"), "-o", str(tmp_path / "n.yaml"), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["removed"] == 48


def test_export_priors_of_a_spec(tmp_path):
    out = tmp_path / "priors.par"
    assert main(["params", "export", "--spec", str(PAPER_SPEC), "-o", str(out)]) == 0
    assert len(out.read_text().splitlines()) == 240
    assert main(["params", "export", "-o", str(out)]) == 2


def test_schema_accepts_the_bundled_specs(tmp_path):
    jsonschema = pytest.importorskip("jsonschema")
    import yaml

    out = tmp_path / "s.json"
    assert main(["schema", "-o", str(out)]) == 0
    schema = json.loads(out.read_text())
    validator = jsonschema.Draft202012Validator(schema)
    for f in [PAPER_SPEC, *sorted((SPECS / "pathologies").glob("*.yaml"))]:
        data = yaml.safe_load(f.read_text())
        if "extends" not in data:
            errors = list(validator.iter_errors(data))
            assert not errors, (f, errors[:3])
    bad = yaml.safe_load(PAPER_SPEC.read_text())
    bad["muscles"]["gastroc"]["colour"] = "red"
    assert list(validator.iter_errors(bad))


def test_usage_errors_exit_2():
    r = run("draw")
    assert r.returncode == 2 and "Traceback" not in r.stderr


def test_import_into_an_extended_spec_writes_every_parameter(tmp_path):
    par = reference_file(INIT / "spinal.par")
    spec = SPECS / "examples" / "group_II_synergist.yaml"
    y = tmp_path / "sub" / "s.yaml"
    r = run("params", "import", str(par), "--spec", str(spec), "-o", str(y))
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("warning[missing-parameter]") == 2
    text = y.read_text()
    assert "gastroc.L5.IN_II->soleus.L5.MN.w" in text and text.count("group:") == 258
    assert 'spec: "../' in text  # stored relative to the written file
    back = tmp_path / "s.par"
    r = run("params", "export", str(y), "--spec", str(spec), "-o", str(back))
    assert r.returncode == 0 and len(back.read_text().splitlines()) == 258


def test_compile_text_shows_the_pathology():
    r = run("compile", str(SPECS / "pathologies" / "hyperreflexia.yaml"))
    assert r.returncode == 0 and "78 connections scaled" in r.stdout


def test_check_dispatches_on_kind(tmp_path):
    r = run("check", str(SPECS / "plants" / "gait9dof18musc.yaml"), str(SPECS / "scenarios" / "dirusso2023_walk.yaml"))
    assert r.returncode == 0, r.stderr
    assert "plant: 14 bodies" in r.stdout and "scenario: 10 s" in r.stdout
    bad = tmp_path / "s.yaml"
    bad.write_text((SPECS / "scenarios" / "dirusso2023_walk.yaml").read_text().replace("duration: 10", "duraton: 10")
                   .replace("../plants/", str(SPECS / "plants") + "/").replace("../networks/", str(SPECS / "networks") + "/"))
    r = run("check", str(bad))
    assert r.returncode == 2 and "error[unknown-key]" in r.stderr and "did you mean 'duration'" in r.stderr
