"""`scripts/speed_combined.py` (runtime/combined.py): several sweeps' solutions in one set of
tables, each replayed as its sweep replays it, one row per parameter file, the chains of starts
followed across sweeps; sweeps replayed otherwise are left out, with the reason."""

from __future__ import annotations

import csv
import dataclasses
import importlib.util
import json
from pathlib import Path

import pytest
from conftest import MODEL, ROOT, load_script
from test_sweep import BEST, SCENARIO, _sweep

from compiler.scone_par import read_params, write_par
from runtime.cli import main
from runtime.combined import EXTRA, combine
from runtime.sweep import TABLE2, chance_rate

ONE = """targets: [{target}]
conditions:
  - {{name: full}}
search: {{generations: 1, popsize: 2}}
reference:
  full: {{speed: [0.3, 1.9], step_length: [0.2, 1.0], step_duration: [0.5, 0.8]}}
"""


def _head(base, replay: str | None = None) -> str:
    return (f"netspec: 1\nkind: sweep\nname: tiny\nscenario: {SCENARIO}\nbackend: compiled\nbase: {base}\n"
            "base_speed: 1.1\nduration: 0.4\nreplay_duration: 0.4\n" + (f"replay_scenario: {replay}\n" if replay else ""))


def _moved(best: Path) -> None:
    """``best`` moved off its start by a small step in its first parameter. A search of two
    candidates keeps its start (the optimizer scores it, and a random step from an optimized start
    is worse: docs/optimize.md), and a best that repeats its start is counted once
    (:func:`test_a_best_that_repeats_its_start_is_counted_once_and_its_children_descend_from_the_start`);
    these sweeps stand for searches that found solutions of their own."""
    pf = read_params(best)
    first = pf.rows[0]
    write_par(dataclasses.replace(pf, rows=(dataclasses.replace(first, value=first.value + 0.01 * first.std), *pf.rows[1:])), best)


@pytest.fixture(scope="module")
def sweeps(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("combined")
    a, b, c = tmp / "a", tmp / "b", tmp / "c"
    for folder, base, target, replay in ((a, BEST, 1.0, None), (b, a / "out" / "full" / "1.00" / "best.par", 0.9, None),
                                         (c, BEST, 1.2, ROOT / "specs" / "scenarios" / "dirusso2023_native_stability_nopush.yaml")):
        folder.mkdir()
        spec = _sweep(folder, ONE.format(target=target), head=_head(base, replay))
        assert main(["sweep", str(spec), "--out", str(folder / "out"), "--executor", "serial"]) == 0
        _moved(folder / "out" / "full" / f"{target:.2f}" / "best.par")
        # a finished run is not run again: the resumed sweep replays the moved best afresh
        assert main(["sweep", str(spec), "--out", str(folder / "out"), "--executor", "serial", "--resume"]) == 0
    return tmp, a / "out", b / "out", c / "out"


def test_the_sweeps_solutions_in_one_table_with_their_chains(sweeps):
    tmp, a, b, c = sweeps
    said: list[str] = []
    got = combine([a, b, c], tmp / "both", ROOT, said.append)
    assert not said  # every solution's own replay is fresh: nothing is run again
    assert got["sweeps"] == ["out"] * 2 and list(got["left_out"]) == ["out"]
    assert "nopush" in next(iter(got["left_out"].values()))
    rows = got["rows"]
    # b's base is a's 1.00 solution: one row, not two
    by_target = {r["target_speed"]: r for r in rows}
    assert sorted(by_target) == [0.9, 1.0, 1.1] and len(rows) == 3
    assert by_target[0.9]["start"] == str(a.resolve() / "full" / "1.00" / "best.par")
    assert by_target[1.0]["start"] == str(BEST.relative_to(ROOT)) and by_target[1.1]["start"] is None
    assert all(r["finished"] for r in rows) and by_target[1.1]["base"] and by_target[0.9]["evaluations"] == 2
    with (tmp / "both" / "table2.csv").open() as f:
        table = list(csv.DictReader(f))
    assert list(table[0]) == [*TABLE2, *EXTRA] and [t["target_speed"] for t in table] == ["0.9000", "1.0000", "1.1000"]
    summary = got["summary"]["full"]  # one root: the lineage is the whole set
    assert summary["roots"] == 1 and list(summary["lineages"]) == [str(BEST.relative_to(ROOT))]
    assert summary["lineages"][str(BEST.relative_to(ROOT))]["solutions"] == summary["solutions"]
    for name in ("ranges.csv", "table3.csv", "table3.json", "speed_modulation.png"):
        assert (tmp / "both" / name).exists()


def test_a_changed_or_stopped_solution_is_replayed_in_the_combined_folder(sweeps):
    tmp, a, b, _ = sweeps
    folder = b / "full" / "0.90"
    summary = json.loads((folder / "summary.json").read_text())
    (folder / "summary.json").write_text(json.dumps({**summary, "generation": 0}))  # as a run stopped early
    (folder / "best.par").write_text((folder / "best.par").read_text() + "\n")  # its best file changed since its replay
    said: list[str] = []
    got = combine([a, b], tmp / "changed", ROOT, said.append)
    assert said == [f"replaying {(folder / 'best.par').resolve()}"]
    assert (tmp / "changed" / "replays" / "out" / "full" / "0.90" / "summary.json").exists()
    row = next(r for r in got["rows"] if r["target_speed"] == 0.9)
    assert row["finished"] is False
    said.clear()
    combine([a, b], tmp / "changed", ROOT, said.append)
    assert not said  # the combined folder's replay is fresh now


def test_the_script_prints_the_tables(sweeps, tmp_path, capsys):
    _, a, b, c = sweeps
    assert load_script("speed_combined").main([str(a), str(b), str(c), "--out", str(tmp_path / "md")]) == 0
    text = capsys.readouterr().out
    assert "Left out: out: its replay" in text and "| full | 3 (" in text and "within each lineage" in text
    assert load_script("speed_combined").main([str(a), str(b), "--out", str(tmp_path / "js"), "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert len(got["rows"]) == 3 and got["ranges"]["full"]["solutions"] == "3"


def test_the_script_refuses_a_folder_without_a_sweep(sweeps, tmp_path, capsys):
    _, a, _, _ = sweeps
    script = load_script("speed_combined")
    out = tmp_path / "never"
    assert script.main([str(a), str(tmp_path), "--out", str(out)]) == 2
    assert "holds no sweep" in capsys.readouterr().err and not out.exists()
    assert script.main([str(a), "--out", str(a)]) == 2
    assert "is one of the sweeps" in capsys.readouterr().err


def test_explicit_parents_give_the_continuation_s_chance_rate():
    speeds = [1.1, 1.3, 1.5, 1.7, 1.9]
    rows = [{"base": i == 0, "target_speed": v, "start": None if i == 0 else ("base" if i == 1 else f"{speeds[i - 1]:.2f}"),
             "achieved_speed": v, "step_length": 0.5 * v, "step_duration": 0.75 - 0.05 * v, "walks": True}
            for i, v in enumerate(speeds)]
    parents = [None, 0, 1, 2, 3]
    assert chance_rate(rows, 1.1, parents=parents) == chance_rate(rows, 1.1)
    shuffled = [rows[i] for i in (3, 0, 4, 1, 2)]  # parents after children: the same drift, other draws
    moved = {3: 0, 0: 1, 4: 2, 1: 3, 2: 4}  # old index -> new
    assert chance_rate(shuffled, 1.1, parents=[None if parents[i] is None else moved[parents[i]]
                                               for i in (3, 0, 4, 1, 2)]) == pytest.approx(chance_rate(rows, 1.1), abs=0.03)


def test_the_referee_takes_each_condition_s_slowest_and_fastest_walking_solutions():
    def row(cond, speed, walks="True"):
        return {"condition": cond, "achieved_speed": speed, "walks": walks}

    rows = [row("a", "1.0"), row("a", "0.4"), row("a", "0.2", "False"), row("a", "1.9"), row("b", "0.7"), row("c", "", "False")]
    got = [(end, r["condition"], r["achieved_speed"]) for end, r in load_script("speed_referee").ends(rows, 1)]
    assert got == [("slow", "a", "0.4"), ("fast", "a", "1.9"), ("slow", "b", "0.7")]  # b's one solution once; c walks none
    two = [(end, r["achieved_speed"]) for end, r in load_script("speed_referee").ends(rows, 2) if r["condition"] == "a"]
    assert two == [("slow", "0.4"), ("slow", "1.0"), ("fast", "1.9")]


def test_the_referee_refuses_a_missing_table_or_reference(sweeps, tmp_path, capsys):
    _, a, _, _ = sweeps
    out = tmp_path / "never"
    assert load_script("speed_referee").main(["--table", str(tmp_path / "none.csv"), "--out", str(out)]) == 2
    assert "no such table" in capsys.readouterr().err and not out.exists()
    table = tmp_path / "t.csv"
    table.write_text("condition,target_speed,achieved_speed,walks,params\n")
    assert load_script("speed_referee").main(["--table", str(table), "--out", str(out), "--reference", str(tmp_path)]) == 2
    assert "holds no sweep" in capsys.readouterr().err and not out.exists()
    assert load_script("speed_referee").main(["--table", str(table), "--out", str(out), "--reference", str(a), "--ends", "0"]) == 2
    assert not out.exists()


@pytest.mark.skipif(importlib.util.find_spec("opensim") is None, reason="OpenSim is not installed (pip install -e .[test])")
@pytest.mark.skipif(not MODEL.exists(), reason=f"the paper's model {MODEL} is not present (../shared/reference)")
def test_the_referee_replays_the_ends_on_opensim_and_reuses_its_replays(sweeps, tmp_path, capsys):
    tmp, a, b, _ = sweeps
    combine([a, b], tmp_path / "both", ROOT)
    args = ["--table", str(tmp_path / "both" / "table2.csv"), "--out", str(tmp_path / "ref"), "--reference", str(a)]
    assert load_script("speed_referee").main([*args, "--json"]) == 0
    captured = capsys.readouterr()
    got = json.loads(captured.out)
    assert [g["end"] for g in got] == ["slow", "fast"] and captured.err.count("on opensim") == 2
    with (tmp_path / "ref" / "referee.csv").open() as f:
        table = list(csv.DictReader(f))
    assert len(table) == 2 and table[0]["opensim_walks"] in ("True", "False") and float(table[0]["opensim_speed"]) != 0
    assert load_script("speed_referee").main(args) == 0
    captured = capsys.readouterr()
    assert "on opensim" not in captured.err and "| full | slow |" in captured.out  # the fresh replays are reused
    walked = sum(g["opensim_walks"] for g in got if g["end"] == "slow")
    assert f"slow ends: {walked} of 1 walk on OpenSim" in captured.out and "fast ends: " in captured.out


@pytest.mark.skipif(importlib.util.find_spec("opensim") is None, reason="OpenSim is not installed (pip install -e .[test])")
@pytest.mark.skipif(not MODEL.exists(), reason=f"the paper's model {MODEL} is not present (../shared/reference)")
def test_the_referee_s_integrator_is_its_own_replay(sweeps, tmp_path, capsys):
    tmp, a, b, _ = sweeps
    combine([a, b], tmp_path / "both", ROOT)
    args = ["--table", str(tmp_path / "both" / "table2.csv"), "--out", str(tmp_path / "ref"), "--reference", str(a)]
    assert load_script("speed_referee").main([*args, "--integrator", "RungeKuttaMerson", "--accuracy", "1e-4"]) == 0
    assert capsys.readouterr().err.count("on opensim") == 2
    summaries = [json.loads(p.read_text()) for p in (tmp_path / "ref").glob("*/summary.json")]
    assert [s["backend_options"] for s in summaries] == [{"integrator": "RungeKuttaMerson", "accuracy": 1e-4}] * 2
    assert load_script("speed_referee").main(args) == 0  # the paper's integrator: not the replays above
    assert capsys.readouterr().err.count("on opensim") == 2
    assert load_script("speed_referee").main([*args, "--accuracy", "0"]) == 2


def test_robustness_refuses_a_missing_table_or_a_bad_option(sweeps, tmp_path, capsys):
    _, a, _, _ = sweeps
    out = tmp_path / "never"
    assert load_script("speed_robustness").main(["--table", str(tmp_path / "none.csv"), "--out", str(out)]) == 2
    assert "no such table" in capsys.readouterr().err
    table = tmp_path / "t.csv"
    table.write_text("condition,target_speed,achieved_speed,walks,params\n")
    for bad, said in ((["--seeds", "0"], "--seeds 0"), (["--noise", "0"], "--noise 0.0"), (["--duration", "0"], "--duration 0.0"),
                      (["--reference", str(tmp_path)], "holds no sweep"), (["--backend", "nonesuch"], "nonesuch")):
        assert load_script("speed_robustness").main(["--table", str(table), "--out", str(out), "--reference", str(a), *bad]) == 2
        assert said in capsys.readouterr().err
    assert not out.exists()


def test_robustness_runs_each_end_under_noise_draws_and_reuses_its_rows(sweeps, tmp_path, capsys, monkeypatch):
    tmp, a, b, _ = sweeps
    combine([a, b], tmp_path / "both", ROOT)
    args = ["--table", str(tmp_path / "both" / "table2.csv"), "--out", str(tmp_path / "rob"), "--reference", str(a),
            "--seeds", "3"]
    assert load_script("speed_robustness").main([*args, "--json"]) == 0
    captured = capsys.readouterr()
    got = json.loads(captured.out)
    assert [g["end"] for g in got] == ["slow", "fast"] and captured.err.count("3 runs on compiled") == 2
    for g in got:  # every draw is a run of the sweep's replay duration, walked or fallen
        assert g["walks"] + len(g["fall_times"]) == 3 and g["duration"] == "0.4"
        assert (g["speed_min"] is None) == (g["walks"] == 0)
        if g["walks"]:
            assert g["speed_min"] <= g["speed_median"] <= g["speed_max"]
    # the draws differ: noise on the sensors moves the runs
    from compiler.scone_par import apply, read_params
    from runtime.closed_loop import ClosedLoop
    from runtime.combined import read_sweep

    ref = read_sweep(a, ROOT)
    scen = ref.path(ref.spec.replay_scenario or ref.spec.scenario)
    ends = [ClosedLoop(scen, backend="compiled", overrides={"sensor_noise": 0.01, "seed": k}) for k in (0, 1)]
    par = read_params(ROOT / got[0]["params"])
    runs = [lp.run(apply(lp.table, par, strict=True, removed=lp.circuit.removed), duration=0.4) for lp in ends]
    assert not (runs[0].q[-1] == runs[1].q[-1]).all()
    import runtime.closed_loop

    built = []

    class Counted(ClosedLoop):
        def __init__(self, *a, **k):
            built.append(k["overrides"]["seed"])
            super().__init__(*a, **k)

    monkeypatch.setattr(runtime.closed_loop, "ClosedLoop", Counted)
    assert load_script("speed_robustness").main(args) == 0
    captured = capsys.readouterr()
    assert "runs on compiled" not in captured.err and "| full | slow |" in captured.out  # its rows are reused
    assert built == [0]  # so only the first draw's loop is built
    with (tmp_path / "rob" / "robustness.csv").open() as f:
        assert len(list(csv.DictReader(f))) == 2
    assert load_script("speed_robustness").main([*args[:-1], "2"]) == 0  # other seeds: run again
    assert capsys.readouterr().err.count("2 runs on compiled") == 2
    assert load_script("speed_robustness").main([*args[:-1], "2", "--duration", "0.2", "--json"]) == 0  # another duration: again
    captured = capsys.readouterr()
    assert captured.err.count("2 runs on compiled") == 2 and {g["duration"] for g in json.loads(captured.out)} == {"0.2"}


def test_a_best_that_repeats_its_start_is_counted_once_and_its_children_descend_from_the_start(sweeps, tmp_path):
    """A search that finds nothing better than its start leaves the start as its best.par (the
    optimizer scores its start: docs/optimize.md); that file is the start again, not another
    solution, and a sweep started from it descends from the start."""
    import shutil

    _, a, b, _ = sweeps
    b2 = tmp_path / "b"  # b's copy, its base and start a's 1.00 solution
    shutil.copytree(b, b2)
    folder = b2 / "full" / "0.90"
    start = json.loads((folder / "start.json").read_text())
    (folder / "start.json").write_text(json.dumps({**start, "params": str(a / "full" / "1.00" / "best.par")}))
    shutil.copyfile(folder / "start.par", folder / "best.par")  # as the search left it: its start kept
    # a third sweep started from that unchanged best
    c2 = tmp_path / "c"
    c2.mkdir()
    spec = _sweep(c2, ONE.format(target=0.8), head=_head(folder / "best.par"))
    assert main(["sweep", str(spec), "--out", str(c2 / "out"), "--executor", "serial"]) == 0
    _moved(c2 / "out" / "full" / "0.80" / "best.par")
    assert main(["sweep", str(spec), "--out", str(c2 / "out"), "--executor", "serial", "--resume"]) == 0
    got = combine([a, c2 / "out", b2], tmp_path / "both", ROOT)
    assert list(got["unchanged"]) == [str(folder.resolve() / "best.par")]
    rows = {r["target_speed"]: r for r in got["rows"]}
    assert sorted(rows) == [0.8, 1.0, 1.1]  # no 0.9 row, and no base row for c's base: it is a's 1.00
    assert rows[0.8]["start"] == str((a / "full" / "1.00" / "best.par").resolve())
    assert got["summary"]["full"]["roots"] == 1
