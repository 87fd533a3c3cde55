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

    # netspec's YAML reader: 0.60e6 is a number there (PyYAML reads a string)
    from netspec.yamlpos import load_yaml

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
    for kind, folder in (("plant", SPECS / "plants"), ("scenario", SPECS / "scenarios"),
                         ("parameters", ROOT / "results")):  # every kind's schema, its bundled files
        assert main(["schema", "--kind", kind, "-o", str(out)]) == 0
        validator = jsonschema.Draft202012Validator(json.loads(out.read_text()))
        files = sorted(folder.rglob("*.yaml"))
        assert files
        for f in files:
            data = load_yaml(f)[0]
            if "extends" in data:  # completed by its base (the schema describes a whole file)
                continue
            errors = list(validator.iter_errors(data))
            assert not errors, (f, errors[:3])
        bad = load_yaml(files[0])[0]
        bad["colour"] = "red"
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


NUMERIC_OPTIONS = [  # every numeric option of every command, and values each must refuse
    (["simulate", "SCENARIO", "--out", "OUT"], "--duration", ["-1", "0", "nan", "inf", "x"]),
    (["optimize", "SCENARIO", "--out", "OUT"], "--generations", ["0", "-3", "1.5", "x"]),
    (["optimize", "SCENARIO", "--out", "OUT"], "--popsize", ["1", "nan"]),
    (["optimize", "SCENARIO", "--out", "OUT"], "--sigma", ["0", "-1", "nan", "inf"]),
    (["optimize", "SCENARIO", "--out", "OUT"], "--seed", ["-1", "x"]),
    (["optimize", "SCENARIO", "--out", "OUT"], "--duration", ["0", "nan"]),
    (["optimize", "SCENARIO", "--out", "OUT"], "--workers", ["0", "2.5"]),
    (["imitate", "SCENARIO", "--reference", "R", "--init", "I", "--out", "OUT"], "--max-iter", ["0", "x"]),
    (["imitate", "SCENARIO", "--reference", "R", "--init", "I", "--out", "OUT"], "--max-evals", ["0"]),
    (["imitate", "SCENARIO", "--reference", "R", "--init", "I", "--out", "OUT"], "--max-time", ["0", "nan"]),
    (["imitate", "SCENARIO", "--reference", "R", "--init", "I", "--out", "OUT"], "--sigma", ["-1"]),
    (["imitate", "SCENARIO", "--reference", "R", "--init", "I", "--out", "OUT"], "--popsize", ["1"]),
    (["imitate", "SCENARIO", "--reference", "R", "--init", "I", "--out", "OUT"], "--seed", ["-2"]),
    (["draw", str(PAPER_SPEC), "-o", "OUT.svg"], "--per-row", ["0", "x"]),
]


@pytest.mark.parametrize("command, option, values", NUMERIC_OPTIONS, ids=[f"{c[0]} {o}" for c, o, _ in NUMERIC_OPTIONS])
def test_every_numeric_option_is_checked(tmp_path, capsys, command, option, values):
    """A bad number exits 2 with a message naming the option, before anything runs or is written."""
    out = tmp_path / "out"
    base = [str(out) if a == "OUT" else str(out) + ".svg" if a == "OUT.svg" else a for a in command]
    for v in values:
        assert main([*base, option, v]) == 2, (option, v)
        err = capsys.readouterr().err
        assert f"argument {option}" in err and "Traceback" not in err, err
        assert not out.exists() and not (tmp_path / "out.svg").exists()


def test_simulate_prints_no_library_noise(tmp_path):
    """pybullet prints its build time at import; the command line keeps stderr for the user."""
    scenario = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
    r = subprocess.run([sys.executable, "-m", "runtime.cli", "simulate", str(scenario), "--out", str(tmp_path / "o"),
                        "--duration", "0.05", "--no-report"], cwd=ROOT, capture_output=True, text=True,
                       stdin=subprocess.DEVNULL, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "pybullet build time" not in r.stderr and "pybullet build time" not in r.stdout
    assert r.stderr.strip() == "", r.stderr


def test_compile_json_reports_errors_as_json(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text("netspec: 1\nkind: network\nname: x\nmuscles: [a\n")
    assert main(["compile", str(bad), "--json"]) == 2
    out = json.loads(capsys.readouterr().out)
    assert out["ok"] is False and out["diagnostics"][0]["code"] == "yaml-syntax"
    assert out["diagnostics"][0]["file"] == str(bad) and out["diagnostics"][0]["line"] == 4  # the [ left open


def test_simulate_says_which_parameters_it_filled_and_strict_refuses(tmp_path, capsys):
    scenario = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
    full = (ROOT / "specs" / "params" / "spinal.par").read_text().splitlines(keepends=True)
    partial = tmp_path / "partial.par"
    partial.write_text("".join(full[:250]))
    out = tmp_path / "run"
    assert main(["simulate", str(scenario), "--params", str(partial), "--out", str(out), "--duration", "0.05",
                 "--no-report"]) == 0
    err = capsys.readouterr().err
    assert "warning[missing-parameter]" in err and "6 of the circuit's 256 parameters" in err
    filled = json.loads((out / "summary.json").read_text())["filled_from_priors"]
    assert len(filled) == 6 and all(n in err or "more" in err for n in filled[:5])
    strict = tmp_path / "strict"
    assert main(["simulate", str(scenario), "--params", str(partial), "--out", str(strict), "--duration", "0.05",
                 "--strict"]) == 2
    assert "error[missing-parameter]" in capsys.readouterr().err and not strict.exists()


def _scenario_with(tmp_path, **swap: str):
    """The native scenario copied to tmp_path with its file keys made absolute, then ``swap``ped."""
    src = (ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml").read_text()
    files = {"plant": "../plants/gait9dof18musc.yaml", "network": "../examples/dirusso2023_native.yaml",
             "file": "../initial_states/f0918_init_walk_20170205.sto"}
    for key, rel in files.items():
        src = src.replace(f"{key}: {rel}", f"{key}: {swap.get(key, (ROOT / 'specs' / 'scenarios' / rel).resolve())}")
    path = tmp_path / "scenario.yaml"
    path.write_text(src)
    return path, src.splitlines()


@pytest.mark.parametrize("command", ["check", "simulate"])
@pytest.mark.parametrize("key, value, code, words", [
    ("network", str(ROOT / "specs" / "plants" / "gait9dof18musc.yaml"), "wrong-kind", "is a plant spec (kind: plant); a network"),
    ("plant", str(PAPER_SPEC), "wrong-kind", "is a network spec (its keys populations, rules, sides); a plant"),
    ("network", "missing/net.yaml", "io-error", "network: 'missing/net.yaml' does not exist"),
    ("plant", "missing/plant.yaml", "io-error", "plant: 'missing/plant.yaml' does not exist"),
    ("file", "missing/start.sto", "io-error", "initial_state.file: 'missing/start.sto' does not exist"),
])
def test_a_scenario_naming_the_wrong_file_is_one_error_at_its_line(tmp_path, capsys, command, key, value, code, words):
    scenario, lines = _scenario_with(tmp_path, **{key: value})
    line = next(i for i, t in enumerate(lines, 1) if t.strip().startswith(f"{key}: {value}"))
    args = [command, str(scenario)] + (["--out", str(tmp_path / "out")] if command == "simulate" else [])
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err  # one root error, not hundreds
    assert err[0].startswith(f"{scenario}:{line}:") and f"error[{code}]" in err[0] and words in err[0], err[0]
    assert not (tmp_path / "out").exists()


def test_simulate_on_a_network_spec_is_one_error(tmp_path, capsys):
    assert main(["simulate", str(PAPER_SPEC), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "error[wrong-kind]" in err[0] and "a scenario spec is expected here" in err[0]


@pytest.mark.parametrize("command", ["check", "simulate"])
def test_a_plant_muscle_the_network_does_not_drive_is_refused_by_check_too(tmp_path, capsys, command):
    plant_src = (ROOT / "specs" / "plants" / "gait9dof18musc.yaml").read_text()
    start = plant_src.index("\n  soleus_r:\n") + 1
    end = plant_src.index("\n  ", plant_src.index("\n  soleus_r:\n") + 12)
    while plant_src[end + 3] == " ":  # to the end of soleus_r's block
        end = plant_src.index("\n  ", end + 1)
    block = plant_src[start:end + 1].replace("soleus_r:", "soleus2_r:", 1)
    plant = tmp_path / "plant.yaml"
    plant.write_text(plant_src[:start] + block + plant_src[start:])
    scenario, lines = _scenario_with(tmp_path, plant=str(plant))
    line = next(i for i, t in enumerate(lines, 1) if t.startswith("network:"))
    args = [command, str(scenario)] + (["--out", str(tmp_path / "out")] if command == "simulate" else [])
    assert main(args) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"{scenario}:{line}:") and "error[unknown-muscle]" in err[0], err
    assert "soleus2_r" in err[0] and not (tmp_path / "out").exists()


BUNDLED = sorted(p for d in ("networks", "plants", "scenarios", "examples", "studies", "pathologies", "pathologies/native",
                              "pathologies/plants")
                 for p in (ROOT / "specs" / d).glob("*.yaml"))


@pytest.mark.parametrize("spec", BUNDLED, ids=[str(p.relative_to(ROOT / "specs")) for p in BUNDLED])
def test_every_bundled_spec_passes_check(spec, capsys):
    """From a clean clone: nothing to generate first (the mimic scenario's reference is made by its
    generate: replay when a run needs it)."""
    assert main(["check", str(spec)]) == 0, capsys.readouterr().err


def _check_overlay(tmp_path, capsys, body: str) -> tuple:
    """Check an overlay of the paper's network whose own text is ``body`` (after its extends: line);
    it must be refused: returns the overlay's path and what check printed on stderr."""
    spec = tmp_path / "overlay.yaml"
    spec.write_text(f"extends: {PAPER_SPEC}\n{body}\n")
    assert main(["check", str(spec)]) == 2
    return spec, capsys.readouterr().err


def test_a_look_alike_character_is_named_by_its_code_point(tmp_path, capsys):
    _, err = _check_overlay(tmp_path, capsys, "rul\u0435s: {}")  # a Cyrillic e in 'rules'
    assert "did you mean 'rules'" in err and "U+0435 CYRILLIC SMALL LETTER IE" in err


NETWORKS = sorted(p for d in ("networks", "examples", "pathologies") for p in (ROOT / "specs" / d).glob("*.yaml"))


@pytest.mark.parametrize("spec", NETWORKS, ids=[p.name for p in NETWORKS])
def test_params_export_import_round_trips_for_every_bundled_network(spec, tmp_path, capsys):
    first, table, second = tmp_path / "a.par", tmp_path / "a.yaml", tmp_path / "b.par"
    assert main(["params", "export", "--spec", str(spec), "-o", str(first)]) == 0
    assert main(["params", "import", str(first), "--spec", str(spec), "-o", str(table)]) == 0
    assert main(["params", "export", str(table), "-o", str(second)]) == 0
    assert first.read_bytes() == second.read_bytes()
    capsys.readouterr()


@pytest.mark.parametrize("body, words", [
    ('defaults: {segment: "L 5"}', "defaults.segment"),
    ('sides: {names: {right: {suffix: "_r x"}}}', "sides.names.right.suffix"),
    ('naming: {omega: "phase oscillator.omega"}', "'phase oscillator.omega' (from cpg.omega) cannot be written to a .par file"),
])
def test_a_name_a_par_file_cannot_hold_is_refused(tmp_path, capsys, body, words):
    assert words in _check_overlay(tmp_path, capsys, body)[1]


@pytest.mark.parametrize("body, code, words", [
    ("muscles:\n  soleus: {antagonists: [tib_ant, tib_ant]}", "duplicate-name", "'tib_ant' is listed twice"),
    ("muscles:\n  gastroc: {synergists: [tib_ant]}", "contradiction", "'tib_ant' is also one of its antagonists"),
])
def test_contradictions_in_lists_are_errors(tmp_path, capsys, body, code, words):
    spec, err = _check_overlay(tmp_path, capsys, body)
    assert f"{spec}:3:" in err and f"error[{code}]" in err and words in err


def test_a_spline_with_more_values_than_knots_is_an_error(tmp_path, capsys):
    src = (ROOT / "specs" / "plants" / "gait9dof18musc.yaml").read_text()
    i = src.index("y: [", src.index("kind: spline"))
    j = src.index("]", i)
    plant = tmp_path / "plant.yaml"
    plant.write_text(src[:j] + ", 0.5" + src[j:])
    assert main(["check", str(plant)]) == 2
    assert "one value per knot" in capsys.readouterr().err


@pytest.mark.parametrize("text, code, line, words", [
    ("", "empty-file", 1, "the file is empty"),
    ("# only a comment\n\n", "empty-file", 1, "the file is empty"),
    (f"extends: {PAPER_SPEC}\ndefaults: {{excite: '0.5~0.1'}}\n", "sign-conflict", 2, "the default of 8 excitatory rules"),
    (f"extends: {PAPER_SPEC}\nnaming: {{weight: '{{src}}.{{src_pop}}->{{dst}}.w'}}\n", "duplicate-parameter", 2,
     "naming.weight gives 90 parameters the name of another"),
])
def test_one_root_error_at_the_roots_line(tmp_path, capsys, text, code, line, words):
    spec = tmp_path / "spec.yaml"
    spec.write_text(text)
    assert main(["check", str(spec)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    assert err[0].startswith(f"{spec}:{line}:") and f"error[{code}]" in err[0] and words in err[0], err[0]


@pytest.mark.parametrize("body, code, words", [
    ("muscles:\n  bifemsh: null", "unknown-muscle", "muscles.bifemsh is deleted here, but 2 reference(s) to it remain"),
    ("populations:\n  IN_Ib+: null", "unknown-population", "populations.IN_Ib+ is deleted here, but 2 reference(s)"),
])
def test_a_deletion_is_reported_at_the_overlays_line(tmp_path, capsys, body, code, words):
    spec, printed = _check_overlay(tmp_path, capsys, body)
    err = printed.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"{spec}:3:3:") and f"error[{code}]" in err[0] and words in err[0], err
    assert "did you mean" not in err[0]


def test_variants_without_copied_files(tmp_path, capsys):
    """A scenario that extends another and changes a few keys; simulate and optimize --network."""
    walk = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
    variant = tmp_path / "short.yaml"  # in another folder: the base's paths stay relative to the base
    variant.write_text(f"extends: {walk}\nname: short\nduration: 0.1\n")
    assert main(["check", str(variant)]) == 0
    spinal = ROOT / "specs" / "params" / "spinal.par"
    assert main(["simulate", str(variant), "--params", str(spinal), "--out", str(tmp_path / "a"), "--no-report"]) == 0
    a = json.loads((tmp_path / "a" / "summary.json").read_text())
    assert a["requested_duration"] == 0.1
    overlay = ROOT / "specs" / "pathologies" / "no_renshaw.yaml"
    assert main(["simulate", str(variant), "--params", str(spinal), "--network", str(overlay), "--out", str(tmp_path / "b"),
                 "--no-report"]) == 0
    b = json.loads((tmp_path / "b" / "summary.json").read_text())
    assert b["network"] == str(overlay) and b["speed"] != a["speed"]  # another circuit, another gait
    bad = tmp_path / "typo.yaml"
    bad.write_text(f"extends: {walk}\nduraton: 0.1\n")
    assert main(["check", str(bad)]) == 2
    assert f"{bad}:2:1:" in capsys.readouterr().err
    assert main(["simulate", str(variant), "--network", "nope.yaml", "--out", str(tmp_path / "c")]) == 2
    assert "--network: 'nope.yaml' does not exist" in capsys.readouterr().err
    out = tmp_path / "opt"
    assert main(["optimize", str(variant), "--network", str(overlay), "--out", str(out), "--generations", "1",
                 "--popsize", "2", "--executor", "serial", "--init", str(spinal)]) == 0
    assert json.loads((out / "summary.json").read_text())["settings"]["network"] == str(overlay)


def test_referee_options_need_the_referee(tmp_path, capsys):
    scenario = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
    assert main(["simulate", str(scenario), "--out", str(tmp_path / "o"), "--accuracy", "1e-6"]) == 2
    assert "--backend opensim or opensim3 with them" in capsys.readouterr().err and not (tmp_path / "o").exists()
    assert main(["simulate", str(scenario), "--out", str(tmp_path / "o"), "--backend", "opensim", "--integrator", "Euler"]) == 2
    assert "argument --integrator" in capsys.readouterr().err


def test_a_plant_overlay_changes_the_plant_and_the_gait(tmp_path, capsys):
    """specs/pathologies/plants/plantar_flexor_weakness.yaml: the right soleus and gastrocnemius
    at 40 % of their force, merged onto the paper's plant; a scenario names it in plant:."""
    from netspec.plant import load_plant

    weak = ROOT / "specs" / "pathologies" / "plants" / "plantar_flexor_weakness.yaml"
    base, plant = load_plant(ROOT / "specs" / "plants" / "gait9dof18musc.yaml"), load_plant(weak)
    for m in plant.muscles:
        ratio = plant.muscles[m].max_isometric_force / base.muscles[m].max_isometric_force
        assert ratio == pytest.approx(0.4 if m in ("soleus_r", "gastroc_r") else 1.0, abs=1e-6), m
    scenario = tmp_path / "weak.yaml"
    stability = ROOT / "specs" / "scenarios" / "dirusso2023_native_stability.yaml"
    scenario.write_text(f"extends: {stability}\nname: weak\nplant: {weak}\nduration: 2\n")
    best = ROOT / "results" / "native_stability" / "best.par"
    for name, path in (("healthy", stability), ("weak", scenario)):
        assert main(["simulate", str(path), "--params", str(best), "--out", str(tmp_path / name), "--duration", "2",
                     "--no-report"]) == 0
    healthy, weakened = (json.loads((tmp_path / n / "summary.json").read_text()) for n in ("healthy", "weak"))
    assert abs(healthy["speed"] - weakened["speed"]) > 0.02
    bad = tmp_path / "typo.yaml"
    bad.write_text(f"extends: {weak}\nmuscles:\n  soleus_r: {{max_isometric_forse: 1}}\n")
    assert main(["check", str(bad)]) == 2
    assert f"{bad}:3:" in capsys.readouterr().err


def test_a_network_overlay_changes_the_delays():
    """specs/pathologies/native/slowed_conduction.yaml: every muscle's sensory delay doubled (halved
    conduction velocity); each sensory neuron's delay line is twice as long, and nothing else in the
    circuit changes."""
    from compiler import compile_spec
    from compiler.layout import make_layout
    from runtime.assembly import overlay_scope

    healthy = compile_spec(ROOT / "specs" / "examples" / "dirusso2023_native.yaml")
    slowed = compile_spec(ROOT / "specs" / "pathologies" / "native" / "slowed_conduction.yaml")
    a, b = make_layout(healthy, 0.001), make_layout(slowed, 0.001)
    assert a.neurons == b.neurons and a.parameters == b.parameters
    before, after = ({n: lay.delay_lines[line].length for n, (_, line) in lay.sensor_input.items() if line >= 0}
                     for lay in (a, b))
    assert before.keys() == after.keys() and len(before) >= 18 * 3
    assert {after[n] / before[n] for n in before} == {2.0}
    assert set(before.values()) == {5, 10, 20}  # the paper's Table 1, in 1 ms steps
    assert a.balance_input == b.balance_input and a.reset_input == b.reset_input  # the trunk and load signals as they were
    # a delay is a lesion of the circuit, not another circuit: no overlay-scope warning
    native = ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"
    assert overlay_scope(native, ROOT / "specs" / "pathologies" / "native" / "slowed_conduction.yaml") is None
    assert "gait" in overlay_scope(native, ROOT / "specs" / "pathologies" / "no_renshaw.yaml").message

