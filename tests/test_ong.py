"""The Ong 2019 reflex controller: the spec, its parameters against ong_best.par, SCONE's gait-state
machine on synthetic inputs, direct-reflex semantics in the compiled step, and a short closed loop."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest
from conftest import INIT, SPECS, reference_file

from compiler import compile_spec
from compiler.lower import lower
from compiler.plant.gait import THRESHOLDS, scone_events, scone_function
from compiler.scone_par import apply, match, read_par
from netspec.errors import SpecError
from netspec.registry import GAIT_STATES

ONG = SPECS / "networks" / "ong2019.yaml"
SCENARIO = SPECS / "scenarios" / "ong2019_walk.yaml"
PAR = SPECS / "params" / "ong_best.par"
E, L, LO, SW, LA, UNK = 0, 1, 2, 3, 4, -1


@pytest.fixture(scope="module")
def ong():
    return compile_spec(ONG)


# ------------------------------------------------------------------ the spec and its parameters


def test_spec_compiles_to_scone_counts(ong):
    c = ong.parameters.counts()
    assert (c["reflex"], c["balance"], c["gait"], c["cpg"], c["total"]) == (61, 9, 4, 0, 74)
    s = ong.summary()
    # per side: 9 muscles x 3 feed-forward groups + 20 reflex instances
    assert s["edges"]["by_action"] == {"reflex": 2 * (27 + 20)}
    assert s["edges"]["gated"] == s["edges"]["total"]
    assert ong.graph.graph["gait"]["machine"] == "scone"


def test_parameter_table_is_ong_best_par_row_for_row(ong):
    pf = read_par(PAR)
    m = match(pf, ong.parameters)
    assert m.summary() == {"matched": 74, "scenario": 16, "removed": 0, "unmatched": 0, "missing": 0}
    # the network's rows in the file's own order; the 16 others are the scenario's initial-state offsets
    assert [r.name for r in pf.rows if r.name not in m.scenario] == list(ong.parameters.names)
    assert all(n.endswith(".offset") for n in m.scenario)


def test_bundled_par_is_the_reference_file():
    assert PAR.read_bytes() == reference_file(INIT / "ong_best.par").read_bytes()


def test_scone_names_and_state_masks(ong):
    names = set(ong.parameters.names)
    for n in ("S00111.tib_ant.KL", "S11111.tib_ant-soleus.KF", "S00110.gastroc.KF", "S01000.iliopsoas.L0",
              "S10000.iliopsoas.KL", "S11000.tib_ant.C0", "S00011.glut_max-pelvis_tilt.P0", "late_stance_threshold"):
        assert n in names
    assert "S00011.vasti.V0" not in names  # an offset not given is SCONE's default, not a parameter


def _spec(tmp_path, text: str):
    base = ONG.read_text().split("\ngait:")[0]
    path = tmp_path / "x.yaml"
    path.write_text(base + "\n" + text)
    return path


def test_reference_errors_are_located_with_hints(tmp_path):
    path = _spec(tmp_path, "gait: {machine: scon}\nreflexes:\n  a: {target: [tib_ant], source: solues, force: {gain: 1}}\n"
                 "  b: {target: [vasti], source: pelvis_tilt, length: {gain: 1}}\n  c: {target: [vasti], delay: 0.01}\n")
    with pytest.raises(SpecError) as exc:
        compile_spec(path)
    text = "\n".join(d.format() for d in exc.value.diagnostics)
    assert "x.yaml:" in text and "did you mean 'scone'" in text.replace('"', "'") or "did you mean scone" in text
    assert "'solues' is neither a muscle nor a balance signal" in text and "soleus" in text
    assert "a DofReflex has no length term" in text
    assert "reflexes.c has no term" in text
    assert all(d.location and d.location.line > 0 for d in exc.value.diagnostics)


def test_unknown_state_in_a_nested_instance(tmp_path):
    path = _spec(tmp_path, "reflexes:\n  a: {target: [vasti], states: [[Swing], [Landin]], constant: 0.1}\n")
    with pytest.raises(SpecError) as exc:
        compile_spec(path)
    (d,) = exc.value.diagnostics
    assert d.code == "unknown-state" and d.location.line > 0


# ------------------------------------------------------------------ SCONE's gait-state machine

TH = {"stance_load_threshold": 0.1, "swing_load_threshold": 0.3, "landing_threshold": 0.2,
      "late_stance_threshold": 0.05, "liftoff_threshold": -0.4}
LEG = 1.0  # leg length: positions below are in leg lengths


GAIT = scone_function()


def step(prev, load, pos, th=TH):
    out = GAIT(ca.DM(prev), ca.DM(load), ca.DM(pos), ca.DM([th[t] for t in THRESHOLDS]), ca.DM([LEG, LEG]))
    return [int(v) for v in np.array(out).ravel()]


@pytest.mark.parametrize(("prev", "load", "pos", "expected", "why"), [
    # Unknown: loaded legs -> Liftoff if the other is loaded and ahead, else Late/Early by position
    ([UNK, UNK], [0.5, 0.5], [-0.1, 0.2], [LO, E], "both loaded: the rear foot lifts off, the front one is in early stance"),
    ([UNK, UNK], [0.5, 0.0], [0.0, 0.3], [L, LA], "loaded behind the late-stance line; unloaded beyond the landing line"),
    ([UNK, UNK], [0.5, 0.0], [0.1, 0.1], [E, SW], "loaded ahead of the late-stance line; unloaded short of the landing line"),
    # EarlyStance
    ([E, SW], [0.5, 0.0], [0.1, 0.3], [E, LA], "stays; the swing leg passes the landing line"),
    ([E, SW], [0.5, 0.0], [0.0, 0.1], [L, SW], "behind the late-stance line (0.05)"),
    ([E, LA], [0.5, 0.2], [0.1, 0.3], [LO, E], "the other leg is loaded (0.2 > 0.1) and ahead: lift off; landing leg loaded"),
    ([E, LA], [0.5, 0.05], [0.1, 0.3], [E, LA], "0.05 is below the stance threshold: nothing yet"),
    # LateStance
    ([L, SW], [0.5, 0.0], [-0.3, 0.1], [L, SW], "behind the late line but not the liftoff line (-0.4)"),
    ([L, SW], [0.5, 0.0], [-0.45, 0.1], [LO, SW], "behind the liftoff line"),
    # Liftoff: only the load matters
    ([LO, E], [0.35, 0.8], [-0.3, 0.1], [LO, E], "0.35 above the swing threshold (0.3)"),
    ([LO, E], [0.3, 0.8], [-0.3, 0.1], [SW, E], "at the swing threshold: swing"),
    # Swing
    ([SW, E], [0.5, 0.8], [-0.2, 0.0], [SW, L], "loaded but behind the other foot: no stance; the other, ahead of it but "
     "behind the late-stance line, is in late stance"),
    ([SW, L], [0.5, 0.8], [0.1, 0.0], [E, LO], "loaded and ahead of the other foot: early stance"),
    ([SW, L], [0.0, 0.8], [0.25, -0.1], [LA, L], "unloaded beyond the landing line"),
    # Landing -> EarlyStance on load alone
    ([LA, L], [0.15, 0.8], [-0.1, 0.0], [E, L], "loaded, even behind the other foot (which, ahead, stays)"),
])
def test_transitions(prev, load, pos, expected, why):
    assert step(prev, load, pos) == expected, why


def test_a_walking_cycle_visits_the_five_states_in_order():
    """Right leg from heel strike to the next, left leg half a cycle later (synthetic signals)."""
    t = np.linspace(0.0, 1.1, 111)
    pos_r = 0.35 * np.cos(2 * np.pi * t)  # ahead at heel strike, behind at toe off
    pos_l = -pos_r
    load_r = np.where(t % 1.0 < 0.6, 0.8, 0.0)  # stance 60 %
    load_l = np.where((t % 1.0 > 0.5) | (t % 1.0 < 0.1), 0.8, 0.0)
    prev, seq_r, seq_l = [UNK, UNK], [], []
    for k in range(len(t)):
        prev = step(prev, [load_r[k], load_l[k]], [pos_r[k], pos_l[k]])
        for seq, s in ((seq_r, prev[0]), (seq_l, prev[1])):
            if not seq or seq[-1] != s:
                seq.append(s)
    # right: both feet loaded at t = 0 with the left behind, so the right starts in early stance
    assert seq_r == [E, L, LO, SW, LA, E], [GAIT_STATES[s] for s in seq_r]
    assert seq_l[:4] == [LO, SW, LA, E], [GAIT_STATES[s] for s in seq_l]


def test_heel_strike_and_toe_off_events():
    heel, toe = scone_events(ca.SX(LA), ca.SX(E))
    assert float(ca.evalf(heel)) == 1.0 and float(ca.evalf(toe)) == 0.0
    heel, toe = scone_events(ca.SX(LO), ca.SX(SW))
    assert float(ca.evalf(heel)) == 0.0 and float(ca.evalf(toe)) == 1.0
    heel, _ = scone_events(ca.SX(UNK), ca.SX(E))  # the first state is not a heel strike
    assert float(ca.evalf(heel)) == 0.0


# ------------------------------------------------------------------ direct reflexes in the compiled step


def test_direct_reflexes_follow_scone_formulas(ong):
    net = lower(ong, dt=0.001)
    lay = net.layout
    p = ong.parameters.values()
    pv = dict(zip(lay.parameters, p, strict=True))
    sensors = np.zeros(len(lay.sensors))
    ch = {n: i for i, n in enumerate(lay.sensors)}
    sensors[ch["tib_ant_r.fiber_length_norm"]] = 1.1
    sensors[ch["soleus_r.tendon_force_norm"]] = 0.3
    sensors[ch["hamstrings_r.fiber_length_norm"]] = 1.0   # below L0 = 1.1: no negative stretch term
    sensors[ch["hamstrings_r.fiber_velocity_norm"]] = -0.5  # shortening: no negative velocity term
    sensors[ch["pelvis_tilt.angle"]] = 0.1
    sensors[ch["pelvis_tilt.rate"]] = -0.2
    x = np.array(net.init(p, sensors)).ravel()  # delay lines hold these values
    events = np.zeros(len(lay.events))

    def excitation(side_states: dict[str, str]) -> dict[str, float]:
        events[:] = 0
        for side, st in side_states.items():
            events[lay.event_index(side, st)] = 1
        _, exc, _ = net.step(x, sensors, events, p)
        return dict(zip(lay.muscles, np.array(exc).ravel(), strict=True))

    swing = excitation({"right": "Swing", "left": "EarlyStance"})
    ta = pv["S11000.tib_ant.C0"] + pv["S01000.tib_ant.KL"] * (1.1 - pv["S01000.tib_ant.L0"]) + pv["S11111.tib_ant-soleus.KF"] * 0.3
    assert swing["tib_ant_r"] == pytest.approx(ta, abs=1e-12)
    stance = excitation({"right": "EarlyStance", "left": "Swing"})
    hams = pv["S00011.hamstrings.C0"] + pv["S00011.hamstrings-pelvis_tilt.KP"] * (pv["S00011.hamstrings-pelvis_tilt.P0"] - 0.1) \
        + pv["S00011.hamstrings-pelvis_tilt.KV"] * (0.0 + 0.2)
    assert stance["hamstrings_r"] == pytest.approx(min(max(hams, 0.01), 1.0), abs=1e-12)
    # the left leg in Swing: only its own feed-forward and TA reflexes (its sensors are 0)
    assert stance["gastroc_l"] == pytest.approx(max(pv["S11000.gastroc.C0"], 0.01), abs=1e-12)
    # the TA stretch reflex's min_control_value clamps at 0, and the SOL->TA force term may go negative
    ta_stance = pv["S00011.tib_ant.C0"] + pv["S00111.tib_ant.KL"] * (1.1 - pv["S00111.tib_ant.L0"]) + pv["S11111.tib_ant-soleus.KF"] * 0.3
    assert stance["tib_ant_r"] == pytest.approx(min(max(ta_stance, 0.01), 1.0), abs=1e-12)


def test_reflex_delay_is_exact(ong):
    net = lower(ong, dt=0.001)
    lay = net.layout
    p = ong.parameters.values()
    sensors = np.zeros(len(lay.sensors))
    x = np.array(net.init(p, sensors)).ravel()
    events = np.zeros(len(lay.events))
    events[lay.event_index("right", "LateStance")] = 1
    i = lay.sensors.index("soleus_r.tendon_force_norm")
    out = []
    for k in range(25):
        sensors[i] = 1.0 if k >= 1 else 0.0
        x_next, exc, _ = net.step(x, sensors, events, p)
        x = np.array(x_next).ravel()
        out.append(float(exc[lay.muscles.index("soleus_r")]))
    # the 20 ms SOL force reflex sees the step at k = 1 from k = 21 on
    assert out[20] == pytest.approx(out[0]) and out[21] > out[20] + 0.5


# ------------------------------------------------------------------ the closed loop


@pytest.fixture(scope="module")
def loop():
    from runtime.closed_loop import ClosedLoop

    reference_file(INIT / "f0918_init_walk_20170205.sto")
    cl = ClosedLoop(SCENARIO)  # the user's build cache: a cold build takes about 10 s, a cached one 0.1 s
    yield cl
    cl.close()


def test_scenario_table_is_the_90_rows_of_ong_best(loop):
    pf = read_par(PAR)
    assert loop.table.names == tuple(r.name for r in pf.rows) or set(loop.table.names) == {r.name for r in pf.rows}
    assert match(pf, loop.table).summary() == {"matched": 90, "scenario": 0, "removed": 0, "unmatched": 0, "missing": 0}
    assert loop.machine is not None and loop.machine.leg_lengths[0] == pytest.approx(0.8248, abs=1e-3)


def test_short_replay_steps_through_scone_states(loop):
    r = loop.run(apply(loop.table, read_par(PAR)), duration=0.6)
    assert r.failed is None and not r.fell
    right, left = r.gait_state[:, 0], r.gait_state[:, 1]
    # the initial state: right foot loaded in front, left foot unloaded behind
    assert (right[0], left[0]) == (E, SW)
    changes = lambda s: [int(v) for k, v in enumerate(s) if k == 0 or v != s[k - 1]]  # noqa: E731
    assert changes(right) == [E, L, LO, SW]
    assert changes(left) == [SW, LA, E]
    assert np.all(r.excitation >= 0.01) and np.all(r.excitation <= 1.0)


# ------------------------------------------------------------------ the paper's circuit


def test_paper_circuit_keeps_the_two_state_machine_and_its_parameters(paper_circuit):
    assert paper_circuit.graph.graph["gait"] is None  # the closed loop's two-state default
    scone = compile_spec(SPECS / "examples" / "dirusso2023_scone_gait.yaml")
    assert scone.graph.graph["gait"]["machine"] == "scone"
    assert scone.graph.graph["gait"]["stance_load_threshold"] == ("const", 0.1)
    assert scone.graph.graph["gait"]["swing_load_threshold"] == ("const", 0.1)  # SCONE: defaults to stance's
    assert scone.parameters.names == paper_circuit.parameters.names  # SCONE's defaults add no parameter


def test_compiled_reflexes_match_the_numpy_reference(ong):
    """1000 steps of random signals and random gait states: the compiled step against the
    reference semantics written from the graph (compiler/reference.py)."""
    from compiler.build import build
    from compiler.reference import ReferenceNetwork

    net = lower(ong, dt=0.001)
    step = build(net).stepper()
    ref = ReferenceNetwork(ong, dt=0.001)
    lay = net.layout
    rng = np.random.default_rng(3)
    p = ong.parameters.values() * rng.uniform(0.5, 1.5, len(lay.parameters))
    s = rng.uniform(0.5, 1.3, len(lay.sensors))
    step.reset(p, s)
    x = ref.init(p, s)
    worst = 0.0
    for _ in range(1000):
        s = np.clip(s + rng.normal(0, 0.05, len(s)), -1, 2)
        e = np.zeros(len(lay.events))
        for side in ("right", "left"):
            e[lay.event_index(side, GAIT_STATES[rng.integers(5)])] = 1
        step.sensors[:] = s
        step.events[:] = e
        step.step()
        x, exc, probes = ref.step(x, s, e, p)
        worst = max(worst, np.abs(step.excitation - exc).max(), np.abs(step.probes - probes).max())
    assert worst < 1e-9
