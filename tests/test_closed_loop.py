"""The closed loop: parameters of the scenario, a replay that ends cleanly, failure handling."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import INIT, ROOT, reference_file

from compiler.scone_par import apply, match, read_par
from runtime.closed_loop import ClosedLoop

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"


@pytest.fixture(scope="module")
def loop(tmp_path_factory):
    reference_file(INIT / "f0918_init_walk_20170205.sto")
    cl = ClosedLoop(SCENARIO, cache=tmp_path_factory.mktemp("cache"))
    yield cl
    cl.close()


def test_scenario_parameters_are_the_256_rows_of_spinal_par(loop):
    pf = read_par(reference_file(INIT / "spinal.par"))
    m = match(pf, loop.table)
    assert len(loop.table) == 256
    assert m.summary() == {"matched": 256, "scenario": 0, "removed": 0, "unmatched": 0, "missing": 0}
    assert loop.table.counts()["scenario"] == 16


def test_replay_runs_and_ends_on_a_fall_or_the_duration(loop):
    table = apply(loop.table, read_par(INIT / "spinal.par"))
    r = loop.run(table, duration=2.0)
    assert r.failed is None
    assert len(r.time) > 100 and np.all(np.isfinite(r.q))
    if r.fell:
        assert r.fall_time is not None and r.com[-1, 1] < 0.85 * r.info["initial_com_height"]
    assert np.all(r.excitation >= 0.01) and np.all(r.excitation <= 1.0)
    assert r.grf[0, 1] > 0  # the right foot carries the initial load
    # SCONE's initial load: the contact forces' magnitudes sum to 0.5 BW within 10 %
    from runtime.initial_state import read_sto, vertical_load_function

    q0 = np.array(r.info["q0"])
    _, u0 = read_sto(loop.assembly.state_file, loop.plant)
    u0 = u0 + [table[f"{n}_u.offset"].value if f"{n}_u.offset" in table else 0.0 for n in loop.names]
    load = float(vertical_load_function(loop.plant, loop.lowered_plant.pins, magnitude=True)(q0, u0))
    assert load == pytest.approx(0.5 * 75.1646 * 9.80665, rel=0.1)
    assert 0.900 < q0[loop.names.index("pelvis_ty")] < 0.915  # DESIGN.md: SCONE lands "near 0.907 m" (no offsets)


def test_non_finite_state_is_a_failed_evaluation(loop):
    table = loop.table.with_values({"vasti.L5.SN_Ia->vasti.L5.MN.w": float("nan")})
    r = loop.run(table, duration=0.5)
    assert r.failed is not None and "non-finite" in r.failed
    assert len(r.time) == 0 or np.abs(r.com[-1]).max() > 0  # no half-filled row at the end


def test_simulate_command_writes_summary_and_trajectories(tmp_path, capsys):
    import json

    from runtime.cli import main

    out = tmp_path / "run"
    par = reference_file(INIT / "spinal.par")
    assert main(["simulate", str(SCENARIO), "--params", str(par), "--out", str(out), "--duration", "0.3"]) == 0
    s = json.loads((out / "summary.json").read_text())
    for key in ("fell", "fall_time", "duration", "speed", "step_length", "step_duration", "stance_fraction", "cycles",
                "wall_time", "realtime_factor"):
        assert key in s
    assert s["duration"] == pytest.approx(0.3) and not s["fell"]
    data = np.load(out / "trajectories.npz")
    assert data["q"].shape == (300, 10) and data["excitation"].shape == (300, 18)
    bad = tmp_path / "bad.par"
    bad.write_text("no_such.L5.SN_Ia->x.L5.MN.w\t1\t1\t0.1\t\n")
    assert main(["simulate", str(SCENARIO), "--params", str(bad), "--out", str(tmp_path / "bad")]) == 2
    assert not (tmp_path / "bad").exists()
    assert "error[unmatched-parameter]" in capsys.readouterr().err


def test_excitations_reach_the_muscles_by_name(loop):
    """The network orders muscles by side then muscle, the plant as the model file does: the
    excitation of each motoneuron must drive the muscle of the same name."""
    assert list(loop.layout.muscles) != list(loop.lowered_plant.muscles)  # the orders do differ
    table = apply(loop.table, read_par(INIT / "spinal.par"))
    r = loop.run(table, duration=0.15)
    act = loop.backend.view.activation  # plant order
    exc = r.excitation[-40:].mean(axis=0)  # network order
    by_name = np.array([exc[list(loop.layout.muscles).index(m)] for m in loop.lowered_plant.muscles])
    assert np.corrcoef(by_name, act)[0, 1] > 0.9


def test_report_is_self_contained(tmp_path):
    from runtime.cli import main

    out = tmp_path / "run"
    assert main(["simulate", str(SCENARIO), "--params", str(reference_file(INIT / "spinal.par")), "--out", str(out),
                 "--duration", "0.2"]) == 0
    text = (out / "report.html").read_text()
    assert text.count("data:image/png;base64,") == 4 and "data:image/gif;base64," in text
    assert "http" not in text.replace("http-equiv", "")  # nothing fetched from outside
    for heading in ("Joint angles", "Vertical ground reaction force", "Muscle activations", "figure 8", "Stick figure"):
        assert heading in text


def test_report_renders_in_headless_chromium(tmp_path):
    """The simulate report as a browser shows it: four plots and the stick-figure animation decoded,
    no script error (skipped, saying so, where no Chromium is installed)."""
    from conftest import render_in_chromium

    from runtime.cli import main

    out = tmp_path / "run"  # bundled files only (no ../shared), so that a fresh clone runs it where Chromium is
    assert main(["simulate", str(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"), "--params",
                 str(ROOT / "results" / "native_stability" / "best.par"), "--out", str(out), "--duration", "0.3",
                 "--backend", "compiled"]) == 0
    seen = render_in_chromium(out / "report.html", tmp_path)
    assert seen["errors"] == [] and seen["images"] == 5 and seen["decoded"] == 5
    assert all(w >= 200 and h >= 200 for w, h in seen["sizes"]), seen["sizes"]



def test_replay_of_the_papers_solution_does_not_regress(loop):
    """Where the replay stands (docs/fidelity.md): it falls at about 1.4 s. A change that makes
    it fall earlier is a regression; one that makes it walk longer should update this bound."""
    r = loop.run(apply(loop.table, read_par(INIT / "spinal.par")), duration=3.0)
    assert r.failed is None
    assert not r.fell or r.fall_time > 1.3


def test_a_network_that_misses_plant_muscles_is_a_clean_error(tmp_path, capsys):
    from runtime.cli import main

    net = tmp_path / "net.yaml"
    net.write_text(f"extends: {ROOT / 'specs' / 'networks' / 'dirusso2023.yaml'}\nname: no_ta\nmuscles:\n  tib_ant: null\n"
                   "  gastroc: {antagonists: [soleus]}\n  soleus: {antagonists: [gastroc]}\n")
    text = SCENARIO.read_text().replace("../networks/dirusso2023.yaml", str(net)).replace(
        "../plants/", str(ROOT / "specs" / "plants") + "/").replace("../initial_states/", str(ROOT / "specs" / "initial_states") + "/")
    scen = tmp_path / "s.yaml"
    scen.write_text(text)
    assert main(["simulate", str(scen), "--out", str(tmp_path / "out")]) == 2
    assert "error[unknown-muscle]" in capsys.readouterr().err and not (tmp_path / "out").exists()


def test_the_papers_solution_walks_on_the_papers_plant():
    """spinal.par on `dirusso2023_native` (the paper's plant, Flen 1.4, skeleton at 0.25 ms): 10 s
    at 0.90-1.0 m/s in steps of 0.6-0.75 m, as on OpenSim 3.3 itself (0.926 m/s); on the plant
    stated with OpenSim 2.x's Flen 1.8 it fell at 1.77 s, and at 3.23 s on OpenSim 3.3
    (docs/fidelity.md)."""
    from compiler.scone_par import read_params

    loop = ClosedLoop(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml")
    try:
        r = loop.run(apply(loop.table, read_params(ROOT / "specs" / "params" / "spinal.par"), removed=loop.circuit.removed),
                     10.0)
        g = loop.gait(r)
    finally:
        loop.close()
    assert not r.fell and len(r.time) == 10000 and 0.90 < g.speed < 1.0 and 0.6 < g.step_length < 0.75
