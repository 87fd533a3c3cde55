"""The imitation stage (eq. 12): the closed loop's inputs from a recorded run, J and its gradient,
recovery of known parameters, CMA-ES on the same problem, and the command's errors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import ROOT

from compiler.scone_par import apply, read_params
from runtime.cli import main
from runtime.closed_loop import ClosedLoop
from runtime.imitation import Imitation

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
SPINAL = ROOT / "specs" / "params" / "spinal.par"
DURATION = 0.2


@pytest.fixture(scope="module")
def recorded(tmp_path_factory):
    """A 0.2 s closed-loop run of spinal.par, written by `netspec simulate`, and a second run of the
    same parameters whose final network state holds the sensors the closed loop fed it."""
    out = tmp_path_factory.mktemp("replay")
    assert main(["simulate", str(SCENARIO), "--params", str(SPINAL), "--out", str(out), "--duration", str(DURATION),
                 "--no-report"]) == 0
    loop = ClosedLoop(SCENARIO)
    try:
        run = loop.run(apply(loop.table, read_params(SPINAL)), DURATION)
        state = {"x": loop.backend.a["x"].copy(), "sensors0": loop.backend.a["sensors0"].copy()}
    finally:
        loop.close()
    return out, run, state


@pytest.fixture(scope="module")
def imitation():
    return Imitation(SCENARIO)


@pytest.fixture(scope="module")
def problem(imitation, recorded):
    """Target: the network's own excitations at p* = spinal.par (the recorded run)."""
    ref = imitation.reference(recorded[0])
    table = apply(imitation.circuit.parameters, read_params(SPINAL))
    return ref, table


def test_sensors_and_events_of_a_recorded_run_are_the_closed_loops(imitation, recorded):
    out, run, state = recorded
    ref = imitation.reference(out / "trajectories.npz")
    lay = imitation.layout
    n = ref.n_steps
    assert n == round(DURATION / imitation.spec.dt) == len(run.time)
    # the delay lines at the start, and after the last step the newest sensor samples, as the closed loop had them
    assert np.array_equal(ref.sensors0, state["sensors0"])
    for d in lay.delay_lines:
        held = state["x"][d.start:d.start + d.length]
        fed = ref.sensors[d.channel, n - 1::-1][: d.length]
        np.testing.assert_allclose(held, fed, rtol=0, atol=1e-12, err_msg=lay.sensors[d.channel])
    # every delayed channel is checked that way; the gait flags against the recorded ground forces
    assert {d.channel for d in lay.delay_lines} == set(range(len(lay.sensors)))
    weight = sum(b.mass for b in imitation.plant.bodies.values()) * abs(imitation.plant.gravity[1])
    stance = run.grf[:, [1, 3]] > imitation.spec.stance_threshold * weight
    for side, spec in imitation.circuit.spec.sides.names.items():
        foot = 0 if spec.suffix.endswith("r") else 1
        assert np.array_equal(ref.events[lay.event_index(side, "EarlyStance")], stance[:, foot].astype(float))
        assert np.array_equal(ref.events[lay.event_index(side, "Swing")], 1.0 - stance[:, foot])
    assert ref.events[lay.event_index("right", "heel_strike"), 0] == 0.0  # no event on the first step


def test_a_reference_of_another_network_order_is_matched_by_muscle_name(imitation, recorded, tmp_path):
    npz = recorded[0] / "trajectories.npz"
    d = dict(np.load(npz))
    order = np.arange(len(d["muscles"]))[::-1]
    np.savez(tmp_path / "r.npz", **{**d, "muscles": d["muscles"][order], "excitation": d["excitation"][:, order]})
    assert np.array_equal(imitation.reference(tmp_path / "r.npz").target, imitation.reference(npz).target)
    # activations as the target: the plant's order turned into the network's
    act = imitation.reference(npz, target="activation").target
    plant = [str(m) for m in d["plant_muscles"]]
    assert np.array_equal(act, d["activation"][:, [plant.index(m) for m in imitation.layout.muscles]].T)


def test_the_network_replays_the_recorded_excitations_exactly(imitation, problem):
    ref, table = problem
    prob = imitation.problem(ref, table, compiled=False)
    np.testing.assert_allclose(prob.excitation(prob.start), ref.excitation, rtol=0, atol=1e-12)
    assert prob.objective(np.zeros(prob.n_free)) < 1e-20


def test_with_scones_gait_machine_the_replay_is_exact_too(tmp_path):
    """The paper's circuit with SCONE's five-state machine: gait states carry over from step to step."""
    scenario = ROOT / "specs" / "scenarios" / "dirusso2023_walk_scone_gait.yaml"
    if not scenario.exists():
        pytest.skip("no scenario with SCONE's gait machine in this checkout")
    assert main(["simulate", str(scenario), "--params", str(SPINAL), "--out", str(tmp_path), "--duration", "0.3",
                 "--no-report"]) == 0
    im = Imitation(scenario)
    assert im.machine is not None
    table = apply(im.circuit.parameters, read_params(SPINAL))
    ref = im.reference(tmp_path, p=table.values())
    prob = im.problem(ref, table, compiled=False)
    assert not set(prob.free_names) & set(im.gait_parameters)
    np.testing.assert_allclose(prob.excitation(prob.start), ref.excitation, rtol=0, atol=1e-12)


def test_gradient_matches_central_differences(imitation, problem):
    ref, table = problem
    rng = np.random.default_rng(3)
    prob = imitation.problem(ref, table, compiled=False)
    z = rng.normal(0.0, 0.5, prob.n_free)
    j, g = prob.gradient(z)
    assert j > 0
    picks = [int(i) for i in np.argsort(-np.abs(g))[:4]] + [int(i) for i in rng.choice(np.flatnonzero(np.abs(g) > 1e-6), 4, replace=False)]
    h = 1e-5
    for i in picks:
        e = np.zeros(prob.n_free)
        e[i] = h
        fd = (prob.objective(z + e) - prob.objective(z - e)) / (2 * h)
        assert fd == pytest.approx(g[i], rel=1e-4, abs=1e-8), prob.free_names[i]


PERTURBED = ["tib_ant.L5.SN_II.w0", "P0.ALL.PF->tib_ant.ALL.MN.w", "gastroc.L5.SN_II.w0", "P2.ALL.PF->gastroc.ALL.MN.w"]


def test_ipopt_recovers_known_parameters(imitation, problem):
    ref, table = problem
    truth = table.values()
    start = table.with_values({n: table[n].value + 0.5 * table[n].prior.std * (-1) ** k for k, n in enumerate(PERTURBED)})
    others = [n for n in imitation.layout.parameters if n not in PERTURBED]
    prob = imitation.problem(ref, start, freeze=others, compiled=False)
    assert sorted(prob.free_names) == sorted(PERTURBED)
    res = prob.solve_ipopt(max_iter=100, tol=1e-12)
    assert res.objective_start > 1e-2
    assert res.objective < 1e-9
    idx = [imitation.layout.parameters.index(n) for n in PERTURBED]
    np.testing.assert_allclose(res.p[idx], truth[idx], atol=1e-5)
    assert np.array_equal(np.delete(res.p, idx), np.delete(truth, idx))  # the frozen ones did not move


def test_cma_runs_on_the_same_problem_and_keeps_its_bounds(imitation, problem):
    ref, table = problem
    start = table.with_values({n: table[n].value + 0.5 * table[n].prior.std for n in PERTURBED})
    others = [n for n in imitation.layout.parameters if n not in PERTURBED]
    prob = imitation.problem(ref, start, freeze=others, compiled=False)
    res = prob.solve_cma(max_evals=120, popsize=8, sigma0=0.5, seed=2)
    assert res.method == "cma" and res.evaluations >= 120
    assert res.objective < res.objective_start
    lo, hi = np.array([start[n].prior.lower for n in PERTURBED]), np.array([start[n].prior.upper for n in PERTURBED])
    idx = [imitation.layout.parameters.index(n) for n in PERTURBED]
    assert np.all(res.p[idx] >= lo) and np.all(res.p[idx] <= hi)


def test_imitate_command_writes_best_par_yaml_and_summary(recorded, tmp_path, capsys):
    out = tmp_path / "fit"
    rc = main(["imitate", str(SCENARIO), "--reference", str(recorded[0]), "--init", str(SPINAL), "--out", str(out),
               "--window", "0.05", "0.1", "--max-iter", "2", "--no-compile", "--freeze", "@reflex", "*.KP"])
    assert rc == 0, capsys.readouterr().err
    s = json.loads((out / "summary.json").read_text())
    assert s["method"] == "ipopt" and s["window"] == [0.05, 0.1] and s["steps"] == 101 and s["scored_steps"] == 51
    assert s["objective_start"] == pytest.approx(0.0, abs=1e-20) and s["iterations"] <= 2
    assert set(s) >= {"objective", "iterations", "wall_time", "freeze", "free_parameters", "rms"}
    best = read_params(out / "best.par")
    assert best.names() == read_params(SPINAL).names()  # the file's rows, offsets included, in its order
    assert read_params(out / "best.yaml").values() == best.values()
    assert not list(out.glob(".*.tmp"))


def _npz(path, **changes):
    data = dict(np.load(path))
    for k, v in changes.items():
        if v is None:
            data.pop(k)
        else:
            data[k] = v
    return data


@pytest.mark.parametrize("case, code, words", [
    ("missing", "io-error", "no such file"),
    ("not-npz", "io-error", "not an npz archive"),
    ("no-fiber-length", "missing-key", "fiber_length"),
    ("muscles", "unknown-muscle", "muscles"),
    ("coordinates", "unknown-coordinate", "coordinates"),
    ("window", "bad-value", "window"),
    ("freeze", "patch-selects-nothing", "nothing*"),
    ("init", "io-error", "cannot read"),
])
def test_imitate_command_errors_are_located_with_exit_code_2(recorded, tmp_path, capsys, case, code, words):
    npz = recorded[0] / "trajectories.npz"
    ref, extra, init = tmp_path / "ref.npz", [], str(SPINAL)
    if case == "missing":
        ref = tmp_path / "nowhere"
    elif case == "not-npz":
        ref.write_text("not an archive")
    elif case == "no-fiber-length":
        np.savez(ref, **_npz(npz, fiber_length=None))
    elif case == "muscles":
        d = _npz(npz)
        np.savez(ref, **_npz(npz, muscles=np.array(["nobody_r", *d["muscles"][1:]])))
    elif case == "coordinates":
        d = _npz(npz)
        np.savez(ref, **_npz(npz, coordinates=np.array([f"x{i}" for i in range(len(d["coordinates"]))])))
    else:
        ref = npz
        if case == "window":
            extra = ["--window", "0.5", "0.1"]
        elif case == "freeze":
            extra = ["--freeze", "nothing*"]
        else:
            init = str(tmp_path / "missing.par")
    rc = main(["imitate", str(SCENARIO), "--reference", str(ref), "--init", init, "--out", str(tmp_path / "o"),
               "--no-compile", "--max-iter", "1", *extra])
    err = capsys.readouterr().err
    assert rc == 2
    assert f"error[{code}]" in err and words in err
    if case not in ("window", "freeze", "init"):
        assert str(ref if case == "missing" else ref) in err  # located at the file
    assert "Traceback" not in err
    assert not (tmp_path / "o").exists()
