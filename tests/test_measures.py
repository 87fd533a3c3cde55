"""Measures against values worked out by hand on synthetic trajectories."""

from __future__ import annotations

import math

import numpy as np
import pytest

from compiler.plant.step import default_pins
from netspec.errors import SpecError
from netspec.plant import load_plant
from netspec.scenario import (
    BodyMeasure,
    DofLimitMeasure,
    EffortMeasure,
    GaitMeasure,
    MimicMeasure,
)
from runtime.measures import Evaluator, Trajectory, range_violation, time_average, uchida2016
from tests.conftest import SPECS

DT = 0.001


@pytest.fixture(scope="module")
def plant():
    p = load_plant(SPECS / "plants" / "gait9dof18musc.yaml")
    return p, default_pins(p)


def still(plant, seconds: float, speed: float = 0.0, activation: float = 0.1) -> Trajectory:
    """Standing posture translated forward at ``speed``; no ground force."""
    p = plant[0]
    N = int(round(seconds / DT))
    t = np.arange(N) * DT
    n, m = len(p.coordinates), len(p.muscles)
    q, qd = np.zeros((N, n)), np.zeros((N, n))
    ix, iy = list(p.coordinates).index("pelvis_tx"), list(p.coordinates).index("pelvis_ty")
    q[:, ix], qd[:, ix], q[:, iy] = speed * t, speed, 0.94
    com = np.column_stack([speed * t, np.full(N, 0.9)])
    lopt = np.array([x.optimal_fiber_length for x in p.muscles.values()])
    return Trajectory(t, q, qd, np.zeros((N, 4)), com, np.full((N, m), activation), np.full((N, m), activation),
                      np.tile(lopt, (N, 1)), duration=seconds)


def evaluate(plant, measure, tr, tmp_path=None):
    ev = Evaluator([measure], plant[0], plant[1], tmp_path or SPECS)
    return ev.evaluate(tr).terms[0]


# ------------------------------------------------------------------ helpers
def test_range_violation_follows_scone_including_an_inverted_range():
    assert range_violation(0.5, 1.0, 2.0) == pytest.approx(-0.5)
    assert range_violation(2.5, 1.0, 2.0) == pytest.approx(0.5)
    assert range_violation(1.5, 1.0, 2.0) == 0.0
    # the paper's gait measure: min 1.09 above max 1.01, so 1.17 m/s is 0.16 over the maximum
    assert range_violation(1.17, 1.09, 1.01) == pytest.approx(0.16)
    assert range_violation(1.00, 1.09, 1.01) == pytest.approx(-0.09)


def test_time_average_is_the_trapezoid_integral_over_the_time_covered():
    t = np.array([0.0, 1.0, 3.0])
    y = np.array([0.0, 2.0, 2.0])
    assert time_average(t, y) == pytest.approx((1.0 + 4.0) / 3.0)


# ------------------------------------------------------------------ gait
def gait_run(plant, speed: float, end: float, complete: bool) -> Trajectory:
    tr = still(plant, end, speed)
    weight = sum(b.mass for b in plant[0].bodies.values()) * 9.80665
    # right foot loaded from 0.6 s and 1.8 s, left from 1.2 s and 2.4 s, right again from 3.0 s (0.4 s each)
    for start, col in ((0.6, 1), (1.2, 3), (1.8, 1), (2.4, 3), (3.0, 1)):
        k = int(round(start / DT))
        tr.grf[k:k + 400, col] = 0.5 * weight
    tr.complete = complete
    tr.duration = 10.0
    return tr


def test_gait_measure_by_hand(plant):
    m = GaitMeasure(kind="gait", min_velocity=1.09, max_velocity=1.01)
    # steps end at 0.6, 1.2, 1.8, 2.4, 3.0 and at the last sample (3.499 s): six steps; with two
    # initiation steps the last four are scored. Every step is walked at 1.0 m/s (the posture
    # translates rigidly), 0.09 below the minimum: each scores 1 - 0.09 / 1.09.
    r = evaluate(plant, m, gait_run(plant, 1.0, 3.5, True))
    norm = 1 - 0.09 / 1.09
    assert r.details["steps"] == 6
    assert r.result == pytest.approx(1 - norm, rel=1e-6)
    assert r.details["speed"] == pytest.approx(1.0, rel=1e-6)


def test_gait_measure_scores_only_the_steps_after_initiation(plant):
    # 0.5 m/s until 1.5 s, then 1.2 m/s: steps 1-2 are slow but not scored; step 3 (1.2-1.8 s)
    # averages (0.5 + 1.2) / 2 = 0.85 m/s, 0.15 below the window [1.0, 1.5]: it scores 0.85;
    # steps 4-6 are in the window and score 1
    tr = gait_run(plant, 1.0, 3.5, True)
    ix = list(plant[0].coordinates).index("pelvis_tx")
    x = np.where(tr.time < 1.5, 0.5 * tr.time, 0.75 + 1.2 * (tr.time - 1.5))
    tr.q[:, ix], tr.qdot[:, ix], tr.com[:, 0] = x, np.where(tr.time < 1.5, 0.5, 1.2), x
    r = evaluate(plant, GaitMeasure(kind="gait", min_velocity=1.0, max_velocity=1.5), tr)
    scored = 0.6 * 0.85 + 0.6 + 0.6 + 0.499
    assert r.result == pytest.approx(1 - scored / (0.6 * 3 + 0.499), rel=1e-6)


def test_gait_measure_counts_the_time_left_after_a_fall(plant):
    m = GaitMeasure(kind="gait", min_velocity=1.09, max_velocity=1.01)
    r = evaluate(plant, m, gait_run(plant, 1.0, 3.5, False))
    norm = 1 - 0.09 / 1.09
    scored = 0.6 + 0.6 + 0.6 + 0.499  # steps 3 to 6
    left = 10.0 - 3.499
    assert r.result == pytest.approx(1 - norm * scored / (scored + left), rel=1e-6)


def test_gait_measure_threshold_and_weight(plant):
    # at 1.10 m/s the paper's measure gives 0.09 / 1.09 = 0.083 (over its maximum of 1.01), above
    # its 0.05 threshold; from 1.09 m/s up every step pays at least 0.08 / 1.09 (its window is in
    # effect 1.04-1.09 m/s, see docs/measures.md)
    m = GaitMeasure(kind="gait", min_velocity=1.09, max_velocity=1.01, weight=100, threshold=0.05)
    r = evaluate(plant, m, gait_run(plant, 1.10, 3.5, True))
    assert r.result == pytest.approx(0.09 / 1.09, rel=1e-6)
    assert r.weighted == pytest.approx(100 * 0.09 / 1.09, rel=1e-6)
    # a window that holds 1.10 m/s: the result (0) is below the threshold, so the term is 0
    ok = GaitMeasure(kind="gait", min_velocity=1.0, max_velocity=1.2, weight=100, threshold=0.05)
    assert evaluate(plant, ok, gait_run(plant, 1.10, 3.5, True)).weighted == 0.0
    # 1.04 m/s, 0.05 too slow: 0.05 / 1.0 = 0.05 is not below the threshold, so it counts
    slow = GaitMeasure(kind="gait", min_velocity=1.0, max_velocity=1.2, weight=100, threshold=0.04)
    assert evaluate(plant, slow, gait_run(plant, 0.95, 3.5, True)).weighted == pytest.approx(5.0, rel=1e-6)


def test_gait_measure_ignores_contacts_closer_than_min_step_duration(plant):
    tr = gait_run(plant, 1.0, 3.5, True)
    weight = sum(b.mass for b in plant[0].bodies.values()) * 9.80665
    k = int(round(0.65 / DT))
    tr.grf[k:k + 100, 3] = 0.5 * weight  # the left foot touches 0.05 s after the right heel strike
    r = evaluate(plant, GaitMeasure(kind="gait", min_velocity=1.0), tr)
    assert r.details["steps"] == 6


# ------------------------------------------------------------------ effort
def test_squared_activation_cost_of_transport_by_hand(plant):
    tr = still(plant, 2.0, speed=1.0, activation=0.2)
    mass = sum(b.mass for b in plant[0].bodies.values())
    r = evaluate(plant, EffortMeasure(kind="effort", measure_type="squared_activation", use_cost_of_transport=True), tr)
    T = 1.999
    assert r.result == pytest.approx(18 * 0.04 * T / (mass * max(1.0, T)), rel=1e-9)
    avg = evaluate(plant, EffortMeasure(kind="effort", measure_type="squared_activation"), tr)
    assert avg.result == pytest.approx(18 * 0.04, rel=1e-9)


def test_uchida2016_isometric_by_hand():
    # e = 0.5 > a = 0.3: A = 0.5; slow-twitch share 0.5 recruited: ratio = sin(pi/4) / (sin(pi/4) + 1 - cos(pi/4))
    s45 = math.sqrt(0.5)
    ratio = 0.5 * s45 / (0.5 * s45 + 0.5 * (1 - s45))
    am = 1.5 * 0.5 ** 0.6 * (128 * (1 - ratio) + 25)
    one = np.array([[1.0]])
    out = uchida2016(0.5 * one, 0.3 * one, 0.9 * one, 0.99 * one, 0.0 * one, 1000 * one,
                     np.array([0.1]), np.array([10.0]), np.array([0.5]), np.array([0.5]))
    assert out[0, 0] == pytest.approx(am * 0.5, rel=1e-12)  # heat only, per kg times 0.5 kg


def test_uchida2016_shortening_by_hand():
    # shortening at 0.2 optimal lengths/s, e = a = 0.4 (A = 0.4), all slow twitch (ratio 1)
    one = np.array([[1.0]])
    lopt, vmax, mass, f = 0.1, 10.0, 0.5, 800.0
    v = -0.2 * lopt
    A = 0.4
    am = 1.5 * A ** 0.6 * 25
    alpha_slow = 100 / (vmax / 2.5)
    s = 1.5 * A * A * (alpha_slow * 0.2)
    w = f * 0.2 * lopt / mass
    expected = (am + s + w) * mass
    out = uchida2016(A * one, A * one, 0.95 * one, 0.99 * one, v * one, f * one, np.array([lopt]), np.array([vmax]),
                     np.array([mass]), np.array([1.0]))
    assert out[0, 0] == pytest.approx(expected, rel=1e-12)


def test_uchida2016_measure_adds_basal_rate_and_divides_by_mass_and_distance(plant):
    from compiler.plant.step import lower_plant

    tr = still(plant, 1.0, speed=0.5, activation=0.0)
    tr.fiber_length[:] = lower_plant(plant[0], pins=plant[1]).equilibrium(tr.q[0], 0.01)  # fibres at rest
    mass = sum(b.mass for b in plant[0].bodies.values())
    m = EffortMeasure(kind="effort", measure_type="uchida2016", use_cost_of_transport=True)
    r = evaluate(plant, m, tr)
    # with zero excitation every muscle's heat rate is held at its floor of 1 W/kg and its work
    # is -F v: the fibres are at rest (equilibrium length) in a posture that does not change
    mus = plant[0].muscles.values()
    muscle_mass = sum(x.max_isometric_force / 0.25e6 * 1059.7 * x.optimal_fiber_length for x in mus)
    rate = 1.2 * mass + 1.0 * muscle_mass
    assert r.details["distance"] == pytest.approx(1.0)  # 0.4995 m walked, below min_distance
    assert r.result == pytest.approx(rate * 0.999 / (mass * 1.0), rel=1e-3)


# ------------------------------------------------------------------ limits and body
def test_dof_limit_force_penalty_by_hand(plant):
    tr = still(plant, 0.5)
    iknee = list(plant[0].coordinates).index("knee_angle_r")
    tr.q[:, iknee] = math.radians(15.0)  # 15 degrees past the upper limit (0), past the 10-degree transition
    r = evaluate(plant, DofLimitMeasure(kind="dof_limit", dofs=["knee_angle_r", "knee_angle_l"], squared_force_penalty=1), tr)
    assert r.details["knee_angle_r"] == pytest.approx((20.0 * 15.0) ** 2, rel=1e-9)  # 20 Nm/deg
    assert r.details["knee_angle_l"] == pytest.approx(0.0, abs=1e-12)
    rng = evaluate(plant, DofLimitMeasure(kind="dof_limit", dofs=["knee_angle_r"], min_deg=-10, max_deg=10, abs_range_penalty=2), tr)
    assert rng.result == pytest.approx(2 * 5.0, rel=1e-9)


def test_head_acceleration_band_by_hand(plant):
    tr = still(plant, 2.0)
    iy = list(plant[0].coordinates).index("pelvis_ty")
    A, w = 0.02, 2 * math.pi * 4.0  # 2 cm at 4 Hz: peak acceleration 12.6 m/s^2
    tr.q[:, iy] = 0.94 + A * np.sin(w * tr.time)
    tr.qdot[:, iy] = A * w * np.cos(w * tr.time)
    m = BodyMeasure(kind="body", body="head", direction=[0, 1, 0],
                    acceleration={"min": -4.903325, "max": 4.903325, "squared_penalty": 1})
    r = evaluate(plant, m, tr)
    acc = -A * w * w * np.sin(w * tr.time)
    viol = np.clip(np.abs(acc) - 4.903325, 0, None)
    assert r.result == pytest.approx(time_average(tr.time, viol ** 2), rel=2e-2)
    pos = BodyMeasure(kind="body", body="head", direction=[0, 1, 0], position={"min": 0, "max": 10, "abs_penalty": 1})
    assert evaluate(plant, pos, tr).result == 0.0


# ------------------------------------------------------------------ mimic
def write_reference(tmp_path, plant, tr):
    p = plant[0]
    np.savez(tmp_path / "ref.npz", time=tr.time, q=tr.q, qdot=tr.qdot, activation=tr.activation,
             fiber_length=tr.fiber_length, excitation=tr.excitation, coordinates=np.array(list(p.coordinates)),
             plant_muscles=np.array(list(p.muscles)), muscles=np.array(list(p.muscles)))


def test_mimic_error_by_hand(plant, tmp_path):
    ref = still(plant, 1.0, activation=0.3)
    write_reference(tmp_path, plant, ref)
    run = still(plant, 1.0, activation=0.3)
    run.activation[:, 0] += 0.1  # one of the 18 activation channels off by 0.1
    m = MimicMeasure(kind="mimic", file="ref.npz", include=["*.activation"])
    r = evaluate(plant, m, run, tmp_path)
    assert r.details["channels"] == 18
    assert r.result == pytest.approx(0.01 / 18, rel=1e-9)


def test_a_mimic_npz_reference_is_read_as_the_recorder_reads_it(plant, tmp_path):
    """An npz without the recorder's arrays is the recorder's located error, at the scenario's entry."""
    ref = still(plant, 1.0, activation=0.3)
    p = plant[0]
    np.savez(tmp_path / "ref.npz", time=ref.time, q=ref.q, qdot=ref.qdot, activation=ref.activation,
             coordinates=np.array(list(p.coordinates)), plant_muscles=np.array(list(p.muscles)),
             muscles=np.array(list(p.muscles)))  # no excitation
    m = MimicMeasure(kind="mimic", file="ref.npz", include=["*.activation"])
    with pytest.raises(SpecError) as err:
        evaluate(plant, m, ref, tmp_path)
    (d,) = err.value.diagnostics
    assert d.code == "missing-key" and "excitation" in d.message and str(tmp_path / "ref.npz") in d.message
    write_reference(tmp_path, plant, ref)
    bad = dict(np.load(tmp_path / "ref.npz"))
    bad["q"] = bad["q"][:, :3]
    np.savez(tmp_path / "ref.npz", **bad)
    with pytest.raises(SpecError) as err:
        evaluate(plant, m, ref, tmp_path)
    assert err.value.diagnostics[0].code == "bad-value" and "shape" in err.value.diagnostics[0].message


def test_mimic_ends_the_scoring_past_its_peak_limit(plant, tmp_path):
    ref = still(plant, 1.0, activation=0.3)
    write_reference(tmp_path, plant, ref)
    run = still(plant, 1.0, activation=0.3)
    run.activation[500:, :] = 1.3  # every channel off by 1.0 from 0.5 s: error 1.0 ... not over 1
    run.activation[600:, :] = 1.5  # ... over 1 (1.2^2 = 1.44) from 0.6 s
    m = MimicMeasure(kind="mimic", file="ref.npz", include=["*.activation"], peak_error_limit=1.0)
    ev = Evaluator([m, GaitMeasure(kind="gait")], plant[0], plant[1], tmp_path)
    out = ev.evaluate(run)
    assert out.scored_until == pytest.approx(0.6)
    t = run.time[:601]
    err = np.where(t >= 0.6 - 1e-12, 1.44, np.where(t >= 0.5 - 1e-12, 1.0, 0.0))
    expected = time_average(t, err) + 1.0 * (0.999 - 0.6)  # 1 per second not scored, to the reference's end (0.999 s)
    assert out.terms[0].result == pytest.approx(expected, rel=1e-6)
    assert out.terms[1].details["time_left"] == pytest.approx(1.0 - 0.6)  # the gait measure: to the duration


# ------------------------------------------------------------------ errors
def test_unknown_names_are_located_errors(plant, tmp_path):
    from netspec.scenario import load_scenario

    text = (SPECS / "scenarios" / "dirusso2023_walk.yaml").read_text()
    text = text.replace("body: head, direction: [0, 1, 0]", "body: haed, direction: [0, 1, 0]")
    text = text.replace("dofs: [knee_angle_l, knee_angle_r]", "dofs: [knee_angle_l, knee_angel_r]")
    for name in ("plant", "network"):
        text = text.replace(f"{name}: ../", f"{name}: {SPECS}/")
    text = text.replace("file: ../", f"file: {SPECS}/")
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    spec, base = load_scenario(f)
    with pytest.raises(SpecError) as err:
        Evaluator(spec.measures, plant[0], plant[1], base, spec.where)
    msgs = [d.format() for d in err.value.diagnostics]
    assert any("unknown body 'haed'" in s and "did you mean 'head'" in s for s in msgs), msgs
    assert any("knee_angel_r" in s and "knee_angle_r" in s for s in msgs), msgs
    lines = text.splitlines()
    for d in err.value.diagnostics:
        assert d.location.file == str(f) and d.location.line > 0
        assert ("haed" in lines[d.location.line - 1]) or ("knee_angel_r" in lines[d.location.line - 1])


def test_duplicate_names_and_overlapping_slow_twitch_patterns_are_errors(plant):
    from runtime.measures import check_measures

    two = [EffortMeasure(kind="effort", measure_type="squared_activation"),
           EffortMeasure(kind="effort", measure_type="uchida2016", slow_twitch_ratios={"soleus*": 0.8, "*_r": 0.5})]
    codes = sorted(d.code for d in check_measures(two, plant[0], SPECS))
    assert codes == ["bad-value", "duplicate-name"], codes


def test_unknown_measure_kind_is_a_located_schema_error(tmp_path):
    from netspec.scenario import load_scenario

    f = tmp_path / "s.yaml"
    f.write_text("netspec: 1\nkind: scenario\nname: x\nplant: p.yaml\nnetwork: n.yaml\n"
                 "initial_state: {file: s.sto}\nmeasures:\n  - {kind: gaitt, weight: 1}\n")
    with pytest.raises(SpecError) as err:
        load_scenario(f)
    d = err.value.diagnostics[0]
    assert d.location.line == 8, d.format()
    assert "gait" in (d.allowed or "") + d.message


def test_uchida2016_measure_per_muscle_against_the_muscle_model(plant):
    """Every muscle with its own activation, excitation and fibre length: the measure's compiled,
    mapped and reshaped signals against the muscle model evaluated muscle by muscle."""
    import casadi as ca

    from compiler.plant.geometry import Kinematics, mtu_length
    from compiler.plant.muscle import Thelen

    p, pins = plant
    tr = still(plant, 0.2)
    names = list(p.muscles)
    m = len(names)
    act = 0.05 + 0.04 * np.arange(m)
    exc = act[::-1].copy()
    lopt = np.array([p.muscles[x].optimal_fiber_length for x in names])
    lce = lopt * (0.85 + 0.02 * np.arange(m))
    tr.activation[:], tr.excitation[:], tr.fiber_length[:] = act, exc, lce
    q = ca.SX.sym("q", len(p.coordinates))
    kin = Kinematics(p, q, pins)
    rows = []
    for i, x in enumerate(names):
        th, mm = Thelen(p.muscles[x]), p.muscles[x]
        lmt = float(ca.Function("l", [q], [mtu_length(kin, x)])(tr.q[0]))
        lce_c, cos_phi, tl = (float(v) for v in th.kinematics(ca.DM(lce[i]), ca.DM(lmt)))
        lce_n = lce_c / mm.optimal_fiber_length
        fal = float(th.fal(ca.DM(lce_n)))
        f_active = mm.max_isometric_force * (float(th.fse(ca.DM(tl / mm.tendon_slack_length))) / cos_phi - float(th.fpe(ca.DM(lce_n))))
        v = float(th.fiber_velocity(ca.DM(act[i]), ca.DM(lce[i]), ca.DM(lmt)))
        rows.append((lce_n, fal, v, f_active, mm.max_isometric_force / 0.25e6 * 1059.7 * mm.optimal_fiber_length))
    lce_n, fal, v, f_active, mass = (np.array(c) for c in zip(*rows, strict=True))
    one = np.ones((1, m))
    per = uchida2016(exc * one, act * one, lce_n * one, fal * one, v * one, f_active * one, lopt,
                     np.array([p.muscles[x].max_contraction_velocity for x in names]), mass, np.full(m, 0.5))
    body = sum(b.mass for b in p.bodies.values())
    rate = 1.2 * body + per.sum()
    r = evaluate(plant, EffortMeasure(kind="effort", measure_type="uchida2016"), tr)
    assert r.result == pytest.approx(rate, rel=1e-9)


def test_a_mimic_sto_reference_is_read_with_located_errors(tmp_path):
    from netspec.errors import Location
    from runtime.measures import read_sto_table

    good = tmp_path / "ref.sto"
    good.write_text("ref\nendheader\ntime\tsoleus_r.activation\n0.0\t0.1\n\n0.1\t0.2\n")
    t, v = read_sto_table(good, Location("s.yaml"))["soleus_r.activation"]
    assert list(t) == [0.0, 0.1] and list(v) == [0.1, 0.2]
    bad = tmp_path / "bad.sto"
    bad.write_text("ref\nendheader\ntime\tsoleus_r.activation\n0.0\t0.1\n0.1\tx\n")
    with pytest.raises(SpecError) as err:
        read_sto_table(bad, Location("s.yaml"))
    d = err.value.diagnostics[0]
    assert (d.location.file, d.location.line) == (str(bad), 5) and "not a number" in d.message


def test_every_measure_kind_of_the_scenario_model_has_an_implemented_registry_entry():
    import typing

    from netspec.scenario import AnyMeasure
    from runtime.measures import MEASURES, MeasureKind

    union, *_ = typing.get_args(AnyMeasure)  # Annotated[Union[...], Field(discriminator="kind")]
    models = typing.get_args(union)
    assert models, AnyMeasure
    kinds = {}
    for model in models:
        (kind,) = typing.get_args(model.model_fields["kind"].annotation)
        kinds[kind] = model
    assert set(MEASURES) == set(kinds), (list(MEASURES), sorted(kinds))
    for kind, model in kinds.items():
        impl = MEASURES.get(kind)  # raises LookupError for an entry without behaviour
        assert isinstance(impl, MeasureKind), kind
        assert impl.model is model, (kind, impl.model, model)
        assert type(impl).evaluate is not MeasureKind.evaluate, f"{kind} does not implement evaluate"
