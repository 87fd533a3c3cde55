"""A wider (or narrower) initial step for chosen parameters (`netspec optimize --step-scale`, a
sweep's `search.step_scale`): the CMA-ES initial standard deviations of the parameters a pattern
selects are multiplied by its factor and by nothing else, the option is checked (located, exit 2)
and kept on resume. No optimization runs more than one generation of two 0.2 s candidates."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import ROOT
from test_sweep import _sweep as tiny_sweep

from netspec.errors import SpecError
from netspec.study import load_sweep
from runtime.cli import main
from runtime.optimize import Optimization, Settings, select_scaled

SPECS = ROOT / "specs"
SCENARIO = str(SPECS / "scenarios" / "dirusso2023_stability.yaml")
INIT = str(SPECS / "params" / "spinal.par")
OMEGA = "phase_oscillator.omega"


def _stds(tmp_path, name: str, **kw) -> tuple[list[str], np.ndarray]:
    opt = Optimization(Settings(scenario=SCENARIO, init=INIT, generations=1, popsize=2, sigma=0.3, **kw), tmp_path / name)
    try:
        return list(opt.free), np.asarray(opt.state["es"].result.stds)
    finally:
        opt.close()


def test_the_factor_multiplies_the_initial_step_of_the_selected_parameters_only(tmp_path):
    free, plain = _stds(tmp_path, "plain")
    free2, wide = _stds(tmp_path, "wide", step_scale=((OMEGA, 10.0), ("*.SN_II.w0", 0.5)))
    assert free == free2
    ratio = wide / plain
    i = free.index(OMEGA)
    w0 = [k for k, n in enumerate(free) if n.endswith(".SN_II.w0")]
    assert ratio[i] == pytest.approx(10.0) and len(w0) == 9  # one per muscle, both legs alike
    assert np.allclose(ratio[w0], 0.5)
    rest = [k for k in range(len(free)) if k != i and k not in w0]
    assert np.allclose(ratio[rest], 1.0)
    # the prior's std (0.1 rad/s for omega) times sigma times the factor
    assert wide[i] == pytest.approx(0.1 * 0.3 * 10.0)


def test_selection_reports_empty_patterns_names_selected_twice_and_bad_factors():
    free = ["a.x", "a.y", "b.x"]
    groups = {"a.x": "cpg", "a.y": "cpg", "b.x": "reflex"}
    factor, empty, twice, bad = select_scaled(free, groups, (("a.*", 2.0), ("@reflex", 3.0), ("zz*", 4.0), ("*.x", -1.0)))
    assert factor == {"a.x": 2.0, "a.y": 2.0, "b.x": 3.0}  # the first pattern that selects a name gives its factor
    assert empty == ["zz*"] and twice == ["a.x", "b.x"] and bad == ["*.x=-1.0"]


@pytest.mark.parametrize("extra, words", [
    (["--step-scale", "nope.*=10"], "--step-scale 'nope.*' selects no free parameter"),
    (["--step-scale", f"{OMEGA}=10", "--freeze", OMEGA], f"--step-scale '{OMEGA}' selects no free parameter"),
    (["--step-scale", "phase_oscillator.*=2", "--step-scale", f"{OMEGA}=3"], f"{OMEGA} is selected by two patterns"),
    (["--step-scale", OMEGA], "is not PATTERN=FACTOR"),
    (["--step-scale", f"{OMEGA}=0"], "0 is not above 0"),
    (["--step-scale", f"{OMEGA}=inf"], "is not a finite number"),
])
def test_command_line_errors_are_exit_2_and_write_nothing(tmp_path, capsys, extra, words):
    out = tmp_path / "run"
    args = ["optimize", SCENARIO, "--out", str(out), "--generations", "1", "--executor", "serial", "--popsize", "2",
            "--duration", "0.2", "--init", INIT, *extra]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert words in err and "Traceback" not in err
    assert not out.exists() or not any(out.iterdir())


def test_the_option_is_recorded_and_a_resume_must_keep_it(tmp_path, capsys):
    out = tmp_path / "run"
    args = ["optimize", SCENARIO, "--out", str(out), "--generations", "1", "--executor", "serial", "--popsize", "2",
            "--duration", "0.2", "--init", INIT, "--step-scale", f"{OMEGA}=10"]
    assert main(args) == 0
    assert "initial step x10 for 1 parameter\n" in capsys.readouterr().err
    s = json.loads((out / "summary.json").read_text())
    assert s["settings"]["step_scale"] == [[OMEGA, 10.0]]
    assert main([*args[:-2], "--resume"]) == 2  # without it
    assert "other settings" in capsys.readouterr().err
    assert main([*args[:-1], f"{OMEGA}=5", "--resume"]) == 2  # another factor
    assert "other settings" in capsys.readouterr().err
    assert main([*args[:5], "2", *args[6:], "--resume"]) == 0


def _sweep(tmp_path, search: str, full: str = "{name: full}"):
    """test_sweep's tiny sweep (compiled, 0.4 s runs) at one target, with full control (or
    ``full``) and the CPG frequency frozen, and this ``search``."""
    return tiny_sweep(tmp_path, f"targets: [1.0]\nconditions:\n  - {full}\n"
                      f"  - {{name: fixed_freq, freeze: [{OMEGA}]}}\nsearch: {search}\n")


def test_a_sweep_gives_each_condition_the_patterns_that_select_its_free_parameters(tmp_path):
    from runtime.sweep import _frozen_names

    path = _sweep(tmp_path, f"{{generations: 1, popsize: 2, step_scale: {{{OMEGA}: 10, '*.SN_II.w0': 2}}}}")
    spec, folder = load_sweep(path)
    frozen, _, scale = _frozen_names(spec, str(folder / spec.scenario), folder / spec.base)
    assert OMEGA in frozen["fixed_freq"]
    assert scale == {"full": ((OMEGA, 10.0), ("*.SN_II.w0", 2.0)), "fixed_freq": (("*.SN_II.w0", 2.0),)}


@pytest.mark.parametrize("search, full, words", [
    ("{generations: 1, step_scale: {nope.*: 10}}", "{name: full}", "search.step_scale 'nope.*' selects no parameter free in any"),
    (f"{{generations: 1, step_scale: {{{OMEGA}: 10}}}}", f"{{name: full, freeze: [{OMEGA}]}}",
     "selects no parameter free in any"),  # frozen in both conditions
    (f"{{generations: 1, step_scale: {{{OMEGA}: 0}}}}", "{name: full}", "is not a finite number above 0"),
    (f"{{generations: 1, step_scale: {{phase_oscillator.*: 2, {OMEGA}: 3}}}}", "{name: full}", "selected by two patterns"),
])
def test_sweep_errors_are_located_with_exit_code_2(tmp_path, capsys, search, full, words):
    path, out = _sweep(tmp_path, search, full=full), tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and f"{path}:" in err and "Traceback" not in err
    assert not out.exists()


def test_a_sweep_from_before_the_option_resumes_and_another_scale_is_refused(tmp_path):
    from runtime.sweep import check_same_sweep

    spec, _ = load_sweep(_sweep(tmp_path, "{generations: 1, popsize: 2}"))
    before = spec.model_dump()
    before["search"].pop("step_scale")  # a manifest written before the option existed
    check_same_sweep(spec, before, tmp_path)
    other, _ = load_sweep(_sweep(tmp_path, f"{{generations: 1, popsize: 2, step_scale: {{{OMEGA}: 10}}}}"))
    with pytest.raises(SpecError) as err:
        check_same_sweep(other, before, tmp_path)
    assert "search (its generations aside) differs" in str(err.value)
