"""`netspec sweep`: target speeds x controller conditions, continued outward from the base
speed, resumable; `--speed`; the tables; the errors."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest
from conftest import ROOT

import runtime.sweep as sweep_module
from netspec.errors import SpecError
from netspec.study import SweepSpec, load_sweep
from runtime.assembly import with_speed_window
from runtime.cli import main
from runtime.sweep import correlations, plan, start_for, write_tables

SPECS = ROOT / "specs"
SCENARIO = SPECS / "scenarios" / "dirusso2023_native_stability.yaml"
BEST = ROOT / "results" / "native_stability" / "best.par"


def _sweep(tmp_path, body: str, head: str | None = None):
    path = tmp_path / "sweep.yaml"
    path.write_text((head or f"""netspec: 1
kind: sweep
name: tiny
scenario: {SCENARIO}
backend: compiled
base: {BEST}
base_speed: 1.1
duration: 0.4
replay_duration: 0.4
""") + body)
    return path


TINY = """targets: [1.0, 1.3, 0.8]
conditions:
  - {name: full}
  - {name: fixed_freq, freeze: [phase_oscillator.omega]}
search: {generations: 1, popsize: 2}
reference:
  full: {speed: [0.3, 1.9], step_length: [0.2, 1.0], step_duration: [0.5, 0.8]}
"""


def test_targets_run_ring_by_ring_and_continue_from_the_nearest_walking_solution():
    spec = SweepSpec.model_validate({"name": "s", "scenario": "x", "base": "y", "base_speed": 1.17,
                                     "targets": [0.3, 0.5, 0.7, 0.9, 1.1, 1.3, 1.5, 2.0],
                                     "conditions": [{"name": "a"}, {"name": "b"}]})
    order = [(c.name, t) for c, t in plan(spec)]
    assert [t for _, t in order[::2]] == [1.1, 1.3, 0.9, 1.5, 0.7, 0.5, 2.0, 0.3]
    assert [c for c, _ in order[:4]] == ["a", "b", "a", "b"]  # every condition at a ring before the next
    walked = {1.1: True, 0.9: False, 1.3: True, 1.5: True}
    assert start_for(spec, 0.7, walked) == 1.1  # 0.9 fell: the nearest solved below the base that walks
    assert start_for(spec, 2.0, walked) == 1.5  # never across the base, never from farther out
    assert start_for(spec, 1.1, walked) is None and start_for(spec, 0.5, {}) is None  # the base solution


def test_the_speed_window_moves_every_gait_measure_and_is_checked():
    from netspec.scenario import load_scenario

    spec, _ = load_scenario(SCENARIO)
    moved = with_speed_window(spec, [0.45, 0.55])
    gait = [m for m in moved.measures if m.kind == "gait"]
    assert [(m.min_velocity, m.max_velocity) for m in gait] == [(0.45, 0.55)]
    # the window binds: the scenario's 0.05 threshold would forgive a speed 5 % below it
    assert [m.threshold for m in spec.measures if m.kind == "gait"] == [0.05] and [m.threshold for m in gait] == [0.0]
    assert [m.model_dump() for m in moved.measures if m.kind != "gait"] == \
        [m.model_dump() for m in spec.measures if m.kind != "gait"]
    with pytest.raises(SpecError, match="is not a speed window"):
        with_speed_window(spec, [0.6, 0.5])
    no_gait = spec.replace({"measures": [m.model_dump() for m in spec.measures if m.kind != "gait"]})
    with pytest.raises(SpecError, match="no gait measure"):
        with_speed_window(no_gait, [0.4, 0.6])


def test_simulate_scores_with_the_speed_window(tmp_path):
    """The same run scored for 1.10-1.25 m/s and for a window it misses: only the gait term differs."""
    args = ["simulate", str(SCENARIO), "--params", str(BEST), "--duration", "1.5", "--no-report", "--backend", "compiled"]
    assert main([*args, "--out", str(tmp_path / "a")]) == 0
    assert main([*args, "--out", str(tmp_path / "b"), "--speed", "0.45", "0.55"]) == 0
    a, b = (json.loads((tmp_path / d / "summary.json").read_text()) for d in "ab")
    assert a["speed_window"] is None and b["speed_window"] == [0.45, 0.55]
    ta, tb = ({k: t["weighted"] for k, t in s["measures"]["terms"].items()} for s in (a, b))
    assert tb["Gait"] > ta["Gait"] and {k: v for k, v in ta.items() if k != "Gait"} == \
        {k: v for k, v in tb.items() if k != "Gait"}
    assert main([*args, "--out", str(tmp_path / "c"), "--speed", "0.6", "0.5"]) == 2


def test_a_sweep_runs_every_condition_and_target_and_resumes(tmp_path, capsys, monkeypatch):
    sweep, out = _sweep(tmp_path, TINY), tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out), "--executor", "serial"]) == 0
    rows = list(csv.DictReader((out / "table2.csv").open()))
    assert list(rows[0]) == ["condition", "target_speed", "achieved_speed", "walks", "step_length", "step_duration",
                             "objective"]
    assert [(r["condition"], r["target_speed"]) for r in rows] == \
        [(c, t) for c in ("full", "fixed_freq") for t in ("1.1000", "0.8000", "1.0000", "1.3000")]
    # each optimization's window is its target's, its start the nearest solved; the frozen stay the base's
    s = json.loads((out / "full" / "0.80" / "summary.json").read_text())
    assert s["settings"]["speed"] == [0.75, 0.85] and s["settings"]["freeze"] == []
    assert json.loads((out / "full" / "0.80" / "start.json").read_text())["from"] == "1.00"
    assert json.loads((out / "full" / "1.30" / "start.json").read_text())["from"] == "base"
    replay = json.loads((out / "fixed_freq" / "1.30" / "replay" / "summary.json").read_text())
    assert replay["speed_window"] == [1.25, 1.35] and replay["params"].endswith("fixed_freq/1.30/best.par")
    from compiler.scone_par import read_params

    omega = {d: read_params(out / "fixed_freq" / d / "best.par").values()["phase_oscillator.omega"]
             for d in ("0.80", "1.00", "1.30")}
    assert len(set(omega.values())) == 1 and omega["1.00"] == read_params(BEST).values()["phase_oscillator.omega"]
    ranges = list(csv.DictReader((out / "ranges.csv").open()))
    assert ranges[0]["condition"] == "full" and ranges[0]["reference_speed_max"] == "1.9000"
    assert (out / "table3.csv").read_text().startswith("condition,parameter,solutions,r_speed")
    assert (out / "speed_modulation.png").stat().st_size > 1000
    page = (out / "full" / "solutions.html").read_text()  # the condition's solutions side by side
    assert all(f"{label}</th>" in page for label in ("base 1.1", "0.80 m/s", "1.00 m/s", "1.30 m/s"))
    # a second time: refused without --resume; with it nothing is run again; more generations continue
    assert main(["sweep", str(sweep), "--out", str(out), "--executor", "serial"]) == 2
    assert "holds a sweep already" in capsys.readouterr().err
    before = (out / "full" / "1.00" / "checkpoint.pkl").stat().st_mtime_ns
    page_before = (out / "full" / "solutions.html").stat().st_mtime_ns
    assert main(["sweep", str(sweep), "--out", str(out), "--executor", "serial", "--resume"]) == 0
    assert "generation" not in capsys.readouterr().err
    assert (out / "full" / "1.00" / "checkpoint.pkl").stat().st_mtime_ns == before
    assert (out / "full" / "solutions.html").stat().st_mtime_ns == page_before  # its replays unchanged
    (out / "table3.json").unlink()
    assert main(["sweep", str(sweep), "--out", str(out), "--tables"]) == 0  # the tables alone, nothing run
    assert "generation" not in capsys.readouterr().err
    t3 = json.loads((out / "table3.json").read_text())
    # 0.4 s runs have no gait cycle to measure a step on: no solution enters the correlations
    assert t3["summary"]["full"]["solutions"] == 0 and t3["summary"]["full"]["chance_rate"] is None
    more = _sweep(tmp_path, TINY.replace("generations: 1", "generations: 2"))
    written = []  # the tables as each optimization leaves them: every finished run in them from the first

    def counted(*args, **kwargs):
        rows = write_tables(*args, **kwargs)
        written.append(sorted((r["condition"], r["target_speed"]) for r in rows))
        return rows

    monkeypatch.setattr(sweep_module, "write_tables", counted)
    full_runs = ("1.00", "0.80", "1.30")
    # as a sweep stopped in its first ring and resumed: the outer rings' runs are finished already
    for d in full_runs[1:]:
        s = json.loads((out / "full" / d / "summary.json").read_text())
        (out / "full" / d / "summary.json").write_text(json.dumps({**s, "generation": 2}))
    assert main(["sweep", str(more), "--out", str(out), "--executor", "serial", "--resume", "--condition", "full"]) == 0
    every = sorted([("full", 1.1), ("fixed_freq", 1.1)] + [("full", float(d)) for d in full_runs])
    assert len(written) >= 2 and all(w == every for w in written), written
    assert json.loads((out / "full" / "1.00" / "summary.json").read_text())["generation"] == 2  # continued
    assert json.loads((out / "fixed_freq" / "0.80" / "summary.json").read_text())["generation"] == 1
    assert json.loads((out / "full" / "0.80" / "start.json").read_text())["from"] == "1.00"  # kept on resume


def test_correlations_find_what_varies_with_speed():
    spec = SweepSpec.model_validate({"name": "s", "scenario": "x", "base": "y", "base_speed": 1.0, "targets": [0.5],
                                     "conditions": [{"name": "a"}]})
    rng = np.random.default_rng(0)
    speeds = np.linspace(0.4, 1.8, 8)
    rows = [{"condition": "a", "target_speed": float(v), "base": False, "walks": True, "achieved_speed": float(v),
             "step_length": float(0.4 * v + 0.2), "step_duration": float(0.9 - 0.15 * v)} for v in speeds]
    values = {("a", r["target_speed"]): {"omega": 3 * r["achieved_speed"] + 0.01 * rng.normal(), "noise": rng.normal(),
                                         "frozen": 1.0} for r in rows}
    found = correlations(spec, rows, values)["a"]
    assert [name for name, _, _ in found] == ["omega"]
    name, n, (rs, rl, rd) = found[0]
    assert n == 8 and rs > 0.99 and rl > 0.99 and rd < -0.99
    rows[0]["walks"] = rows[1]["walks"] = rows[2]["walks"] = rows[3]["walks"] = rows[4]["walks"] = rows[5]["walks"] = False
    assert correlations(spec, rows, values)["a"] == []  # fewer than three walking solutions: nothing claimed


@pytest.mark.parametrize("body, words", [
    (TINY + "replay_backend: pybulet\n", "replay_backend"),
    (TINY.replace("[1.0, 1.3, 0.8]", "[1.0, 1.0]"), "targets[1] 1 is listed twice"),
    (TINY.replace("[1.0, 1.3, 0.8]", "[0.02]"), "reaches below 0 m/s"),
    (TINY.replace("{name: fixed_freq,", "{name: full,"), "conditions[1].name 'full' is used twice"),
    (TINY.replace("  full: {speed", "  fast: {speed"), "reference.fast: no condition of that name"),
    (TINY.replace("[phase_oscillator.omega]", "[nope.*]"), "conditions[1].freeze 'nope.*' selects no free parameter"),
    (TINY + "window: -1\n", "window"),
    (TINY + "start_speed: target\nstart_coordinate: lumbar_extension\n",
     "start_coordinate 'lumbar_extension' is not a free coordinate"),
    (TINY + "start_speed: fast\n", "start_speed"),
])
def test_sweep_errors_are_located_with_exit_code_2(tmp_path, capsys, body, words):
    sweep, out = _sweep(tmp_path, body), tmp_path / "out"
    assert main(["sweep", str(sweep), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert words in err and f"{sweep}:" in err and "Traceback" not in err
    assert not (out / "table2.csv").exists()


def test_a_resume_with_another_window_or_freeze_is_refused(tmp_path, capsys):
    """The finished runs were optimized for the spec the sweep started with: continuing it with
    another window, duration or a condition that freezes other parameters would tabulate them as
    the new spec's. More generations and more targets are a continuation."""
    from runtime.sweep import check_same_sweep

    spec, _ = load_sweep(_sweep(tmp_path, TINY))
    before = spec.model_dump()
    check_same_sweep(spec, before, tmp_path)  # the same spec
    more, _ = load_sweep(_sweep(tmp_path, TINY.replace("generations: 1", "generations: 5").replace("1.3, 0.8]", "1.3, 0.8, 0.6]")))
    check_same_sweep(more, before, tmp_path)
    head = _sweep(tmp_path, "").read_text()
    cases = ((head, TINY + "window: 0.1\n", "window differs from the sweep in"),
             (head.replace("base_speed: 1.1", "base_speed: 1.2"), TINY, "base_speed differs"),
             (head, TINY.replace("[phase_oscillator.omega]", "[phase_oscillator.*]"),
              "conditions[1].freeze of 'fixed_freq' differs"),
             (head, TINY + "start_speed: target\n", "start_speed differs"))
    for text_head, body, words in cases:
        path = _sweep(tmp_path, body, head=text_head)
        other, _ = load_sweep(path)
        with pytest.raises(SpecError) as err:
            check_same_sweep(other, before, tmp_path)
        text = str(err.value)
        assert words in text and f"{path}:" in text, text


def test_an_unknown_condition_on_the_command_line_is_refused(tmp_path, capsys):
    assert main(["sweep", str(_sweep(tmp_path, TINY)), "--out", str(tmp_path / "o"), "--condition", "slow"]) == 2
    assert "--condition 'slow' is not a condition" in capsys.readouterr().err


def test_the_bundled_sweep_checks():
    assert main(["check", str(SPECS / "studies" / "speed_modulation.yaml")]) == 0
    spec, _ = load_sweep(SPECS / "studies" / "speed_modulation.yaml")
    assert min(spec.targets) <= 0.3 and max(spec.targets) >= 2.0
    assert max(np.diff(sorted(spec.targets))) <= 0.2 + 1e-9


def test_the_chance_rate_counts_drift_along_the_continuation():
    """A parameter that only drifts from solution to solution correlates with speed along a chain
    (each solution starts from its neighbour) far more often than across independent starts."""
    from runtime.sweep import chance_rate

    speeds = [1.1, 1.3, 1.5, 1.7, 1.9, 2.1, 2.3]

    def rows(start_of):
        out = [{"base": True, "target_speed": 1.1, "start": None, "achieved_speed": 1.1, "step_length": 0.7,
                "step_duration": 0.68, "walks": True}]
        for i, v in enumerate(speeds[1:], 1):
            out.append({"base": False, "target_speed": v, "start": start_of(i), "achieved_speed": v,
                        "step_length": 0.5 * v, "step_duration": 0.75 - 0.05 * v, "walks": True})
        return out

    def along(i):
        return "base" if i == 1 else f"{speeds[i - 1]:.2f}"

    chain = chance_rate(rows(along), 1.1)
    star = chance_rate(rows(lambda i: "base"), 1.1)
    assert 0 < star < chain < 1 and chain > 0.3
    assert chance_rate(rows(lambda i: "base")[:2], 1.1) is None
    # the order of the rows does not matter (the slow side is listed slowest first in the tables)
    assert chance_rate(rows(along)[::-1], 1.1) == pytest.approx(chain, abs=0.03)
    # a solution that fell still passed its drift on to the one started from it
    fell = rows(along)
    fell[3]["walks"] = False
    assert chance_rate(fell, 1.1) > star


def test_a_replay_is_reused_by_its_parameters_digest_not_their_file_time(tmp_path):
    """A fresh clone gives every file the checkout's time: a committed replay stays fresh while its
    parameters' bytes are the same, and is stale once they change or another expectation differs."""
    import os

    from runtime.simulate import file_digest, fresh_replay

    params, folder = tmp_path / "best.par", tmp_path / "replay"
    params.write_text("a 1 0 1\n")
    folder.mkdir()
    summary = {"params": str(params), "params_sha256": file_digest(params), "scenario": str(SCENARIO),
               "backend": "pybullet", "speed_window": [1.25, 1.35]}
    (folder / "summary.json").write_text(json.dumps(summary))
    later = (folder / "summary.json").stat().st_mtime_ns + 10**9
    os.utime(params, ns=(later, later))  # the parameters newer than their replay, as after a checkout
    assert fresh_replay(folder, params, scenario=SCENARIO, backend="pybullet") == summary
    assert fresh_replay(folder, params, backend="compiled") is None
    assert fresh_replay(folder, params, scenario=SPECS / "scenarios" / "dirusso2023_native.yaml") is None
    assert fresh_replay(folder, tmp_path / "other.par") is None
    params.write_text("a 2 0 1\n")
    assert fresh_replay(folder, params) is None
    # a summary from before the digest: fresh only while newer than its parameters
    del summary["params_sha256"]
    (folder / "summary.json").write_text(json.dumps(summary))
    os.utime(params, ns=(later, later))
    assert fresh_replay(folder, params) is None
    earlier = later - 10**10
    os.utime(params, ns=(earlier, earlier))
    assert fresh_replay(folder, params) == summary


def test_start_speeds_replace_the_state_files_and_are_checked(tmp_path):
    """``initial_state.speeds`` (and the sweep's per-target start) set a coordinate's speed in place
    of the state file's and leave every other value; the paper's speed-scaled state files are its
    state file with ``pelvis_tx_u`` changed, so the start they give is this one."""
    from runtime.assembly import START_SPEEDS, assemble
    from runtime.initial_state import read_sto

    plain, fast = assemble(SCENARIO), assemble(SCENARIO, {START_SPEEDS: {"pelvis_tx": 1.9}})
    (_, u0), (_, u1) = plain.initial_state(), fast.initial_state()  # (the load's pelvis height depends on the speeds)
    j = plain.coordinates.index("pelvis_tx")
    assert u1[j] == 1.9 and u0[j] != 1.9 and np.array_equal(np.delete(u0, j), np.delete(u1, j))
    assert fast.spec.initial_state.speeds == {"pelvis_tx": 1.9}
    scaled = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "initializations" / \
        "f0918_init_walk_20170205_050txu.sto"
    if scaled.exists():  # the paper's 0.5 m/s start
        q, u = read_sto(scaled, plain.plant)
        qs, us = read_sto(plain.state_file, plain.plant)
        us[j] = 0.5
        assert np.array_equal(q, qs) and np.array_equal(u, us)
    for bad, words in (({"knee_angle": 1.0}, "'knee_angle' is not a coordinate of the plant"),
                       ({"lumbar_extension": 1.0}, "'lumbar_extension' is a locked coordinate")):
        with pytest.raises(SpecError, match=words):
            assemble(SCENARIO, {START_SPEEDS: bad})
    own = tmp_path / "scenario.yaml"
    own.write_text(f"netspec: 1\nkind: scenario\nextends: {SCENARIO}\nname: own\n"
                   "initial_state:\n  file: " + str(plain.state_file) + "\n  speeds: {pelvis_tx: 2.5, knee: 1}\n")
    with pytest.raises(SpecError) as err:
        assemble(own)
    assert "'knee' is not a coordinate" in str(err.value) and f"{own}:" in str(err.value)
    assert main(["check", str(own)]) == 2  # netspec check finds it too, before any run


def test_a_sweep_can_start_each_target_at_its_speed(tmp_path):
    body = TINY.replace("[1.0, 1.3, 0.8]", "[0.8]").replace("  - {name: fixed_freq, freeze: [phase_oscillator.omega]}\n", "")
    out = tmp_path / "out"
    assert main(["sweep", str(_sweep(tmp_path, body + "start_speed: target\n")), "--out", str(out),
                 "--executor", "serial"]) == 0
    s = json.loads((out / "full" / "0.80" / "summary.json").read_text())
    assert s["settings"]["start_speeds"] == {"pelvis_tx": 0.8}
    replay = json.loads((out / "full" / "0.80" / "replay" / "summary.json").read_text())
    assert replay["start_speeds"] == {"pelvis_tx": 0.8} and replay["speed_window"] == [0.75, 0.85]
    base = json.loads((out / "base" / "replay" / "summary.json").read_text())
    assert "start_speeds" not in base  # the base solution as it was found


def test_simulate_and_optimize_take_start_speeds_on_the_command_line(tmp_path, capsys):
    """``--start-speed COORDINATE=SPEED`` replays a ``start_speed: target`` row by hand: the run
    starts at that speed and records it; a malformed pair, an unknown coordinate or one given
    twice exit 2 before anything is written."""
    out = tmp_path / "run"
    assert main(["simulate", str(SCENARIO), "--out", str(out), "--duration", "0.05", "--no-report",
                 "--backend", "compiled", "--start-speed", "pelvis_tx=0.8"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["start_speeds"] == {"pelvis_tx": 0.8}
    run = np.load(out / "trajectories.npz")
    assert run["qdot"][0][list(run["coordinates"]).index("pelvis_tx")] == pytest.approx(0.8, abs=0.1)
    for bad, words in ((["pelvis_tx"], "is not COORDINATE=SPEED"), (["pelvis_tx=fast"], "'fast' is not a number"),
                       (["knee=1"], "<command line>: error[unknown-coordinate]: start speed: 'knee' is not a coordinate"),
                       (["pelvis_tx=1", "pelvis_tx=2"], "--start-speed pelvis_tx is given twice")):
        other = tmp_path / "bad"
        flags = [f for b in bad for f in ("--start-speed", b)]
        assert main(["simulate", str(SCENARIO), "--out", str(other), "--duration", "0.05", "--no-report", *flags]) == 2
        err = capsys.readouterr().err
        assert words in err and "Traceback" not in err, err
        assert not other.exists()
    opt = tmp_path / "opt"
    assert main(["optimize", str(SCENARIO), "--out", str(opt), "--generations", "1", "--popsize", "2", "--duration",
                 "0.05", "--executor", "serial", "--backend", "compiled", "--init", str(BEST),
                 "--start-speed", "pelvis_tx=0.8"]) == 0
    assert json.loads((opt / "summary.json").read_text())["settings"]["start_speeds"] == {"pelvis_tx": 0.8}

