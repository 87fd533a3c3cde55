"""Lowering to CasADi: exact solutions, parity with the numpy reference, gates, gradients."""

from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
from conftest import PAPER_SPEC

from compiler import compile_spec
from compiler.batch import imitation_function, rollout_function
from compiler.build import build
from compiler.lower import lower
from compiler.reference import ReferenceNetwork
from netspec.errors import SpecError

DT = 0.001

ONE = """\
netspec: 1
name: one
sides: {names: {right: {suffix: _r}}}
populations:
  SN_II: {kind: sensory, receptor: spindle_length, activation: relu, tau: 0.02}
  IN: {kind: inter, activation: identity, tau: 0.05}
  MN: {kind: motor}
muscles:
  a: {role: extensor, antagonists: [b], delay: DELAY}
  b: {role: flexor, antagonists: [a], delay: 0.0}
rules:
  to_in: {source: {role: agonist, population: SN_II}, action: excite, target: {role: agonist, population: IN}}
  to_mn: {source: {role: agonist, population: IN}, action: excite, target: {role: agonist, population: MN}}
  swing_only: {source: {role: agonist, population: SN_II}, action: inhibit, target: {role: antagonist, population: MN}, when: {states: [Swing]}}
"""

OSC = """\
netspec: 1
name: osc
sides: {names: {right: {suffix: _r}, left: {suffix: _l}}}
populations:
  MN: {kind: motor}
  PF: {kind: pattern, activation: identity}
muscles:
  a: {role: extensor, delay: 0.0}
cpg:
  omega: 4.5~0.1<3,7>
  coupling: COUPLING
  initial_phase: {right: 0.0, left: 0.5}
  phase_offset: 0~0.01<-0.5,0.5>
  patterns: {P0: {mean: 0.25, half_width: 0.2}}
  weights: {prior: "0.5~0.1<-1,1>"}
"""


def circuit_from(tmp_path, text, name="c.yaml"):
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return compile_spec(p)


def compiled(circuit, tmp_path):
    return build(lower(circuit, DT), cache=tmp_path / "cache")


@pytest.fixture(scope="module")
def paper_net(tmp_path_factory):
    c = compile_spec(PAPER_SPEC)
    return c, build(lower(c, DT), cache=tmp_path_factory.mktemp("cache"))


# ---------------------------------------------------------------- exact solutions


def test_leaky_integrator_matches_the_exact_solution(tmp_path):
    c = circuit_from(tmp_path, ONE.replace("DELAY", "0.0"))
    net = compiled(c, tmp_path)
    lay = net.layout
    sf = net.stepper()
    sf.reset(c.parameters.values(), np.zeros(len(lay.sensors)))
    current = 0.8
    sf.sensors[lay.sensors.index("a_r.fiber_length_norm")] = current
    i = lay.neuron_index("a_r.SN_II")
    ys = []
    for _ in range(200):
        sf.step()
        ys.append(sf.x[i])
    t = DT * np.arange(1, 201)
    assert np.max(np.abs(np.array(ys) - current * (1 - np.exp(-t / 0.02)))) < 1e-13


def test_a_step_reaches_the_sensory_neuron_exactly_delay_steps_later(tmp_path):
    c = circuit_from(tmp_path, ONE.replace("DELAY", "0.02"))
    net = compiled(c, tmp_path)
    lay = net.layout
    sf = net.stepper()
    sf.reset(c.parameters.values(), np.zeros(len(lay.sensors)))
    ch = lay.sensors.index("a_r.fiber_length_norm")
    i = lay.neuron_index("a_r.SN_II")
    trace = []
    for k in range(60):
        sf.sensors[ch] = 1.0 if k >= 10 else 0.0  # the receptor steps at step 10
        trace.append(sf.x[i])  # state before step k
        sf.step()
    first = next(k for k, v in enumerate(trace) if v != 0.0)
    assert first == 10 + 20 + 1  # input seen at step 30, so the state moves after it
    assert trace[first] == pytest.approx(1 - math.exp(-DT / 0.02), abs=1e-15)


def test_oscillators_lock_in_antiphase_at_omega(tmp_path):
    c = circuit_from(tmp_path, OSC.replace("COUPLING", "2.0"))
    net = compiled(c, tmp_path)
    lay = net.layout
    sf = net.stepper()
    p = c.parameters.values()
    sf.reset(p, np.zeros(len(lay.sensors)))
    ir, il = lay.phase_index("cpg_r.RG"), lay.phase_index("cpg_l.RG")
    for _ in range(8000):  # 8 s, locking rate 2 * coupling = 4 /s
        sf.step()
    diff = (sf.x[ir] - sf.x[il]) % (2 * math.pi)
    assert diff == pytest.approx(math.pi, abs=1e-6)
    before = sf.x[ir]
    sf.step()
    assert ((sf.x[ir] - before) % (2 * math.pi)) / DT == pytest.approx(4.5, abs=1e-6)


def test_heel_strike_resets_the_phase(tmp_path):
    c = circuit_from(tmp_path, OSC.replace("COUPLING", "1.0"))
    net = compiled(c, tmp_path)
    lay = net.layout
    sf = net.stepper()
    sf.reset(c.parameters.values(), np.zeros(len(lay.sensors)))
    for _ in range(100):
        sf.step()
    ir, il = lay.phase_index("cpg_r.RG"), lay.phase_index("cpg_l.RG")
    left_before = sf.x[il]
    sf.events[lay.event_index("right", "heel_strike")] = 1.0
    sf.step()
    assert sf.x[ir] == 0.0 and sf.x[il] != 0.0 and sf.x[il] != left_before
    sf.events[:] = 0.0
    sf.step()
    assert 0.0 < sf.x[ir] < 0.01


# ---------------------------------------------------------------- gates, balance, clamp


def test_a_signed_rule_takes_the_sign_of_its_weight(tmp_path, capsys):
    """action: signed (SCONE's weights signed by their prior): the same connection excites or
    inhibits as its parameter is positive or negative; without its own prior it is refused."""
    from runtime.cli import main

    text = ONE.replace("DELAY", "0.0").replace(
        "to_mn: {source: {role: agonist, population: IN}, action: excite, target: {role: agonist, population: MN}}",
        'to_mn: {source: {role: agonist, population: IN}, action: signed, target: {role: agonist, population: MN}, '
        'prior: "0~0.5<-1,1>"}')
    c = circuit_from(tmp_path, text)
    (name,) = {d["parameter"] for _, v, d in c.graph.edges(data=True) if d.get("rule") == "to_mn" and v == "a_r.MN"}
    assert c.parameters[name].prior.lower == -1 and c.parameters[name].prior.upper == 1
    assert {d["action"] for _, _, d in c.graph.edges(data=True) if d.get("rule") == "to_mn"} == {"signed"}
    net = compiled(c, tmp_path)
    lay = net.layout
    s = np.zeros(len(lay.sensors))
    s[lay.sensors.index("a_r.fiber_length_norm")] = 1.0
    reflex = len(lay.motors) + lay.motors.index("a_r.MN")
    probes = []
    for w in (0.4, -0.4):
        p = c.parameters.values().copy()
        p[c.parameters.index(name)] = w
        sf = net.stepper()
        sf.reset(p, s)
        for _ in range(100):
            sf.step()
        probes.append(sf.probes[reflex])
    assert probes[0] > 0.01 and probes[1] == pytest.approx(-probes[0], rel=1e-12)
    assert run_both(c, net) < 1e-9  # the numpy reference agrees
    bad = tmp_path / "bad.yaml"
    bad.write_text(text.replace(', prior: "0~0.5<-1,1>"', ""))
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "a signed connection takes its sign from its weight" in err and f"{bad}:" in err and "Traceback" not in err


def test_an_efferent_delay_holds_the_excitation_back(tmp_path):
    """A muscle's efferent_delay: its excitation reaches it that many steps later (the first steps
    at the least excitation, as if the motoneuron had been silent); the other muscle's is
    unchanged; the numpy reference agrees."""
    base = ONE.replace("DELAY", "0.0")
    c0 = circuit_from(tmp_path, base, "none.yaml")
    c5 = circuit_from(tmp_path, base.replace("delay: 0.0}", "delay: 0.0, efferent_delay: 0.005}", 1), "eff.yaml")
    assert c5.spec.muscles["a"].efferent_delay == 0.005 and c5.spec.muscles["b"].efferent_delay == 0.0
    runs = []
    for c in (c0, c5):
        net = compiled(c, tmp_path)
        lay = net.layout
        s = np.zeros(len(lay.sensors))
        s[lay.sensors.index("a_r.fiber_length_norm")] = 1.0
        sf = net.stepper()
        sf.reset(c.parameters.values(), s)
        exc = []
        for _ in range(60):
            sf.step()
            exc.append(sf.excitation.copy())
        runs.append((np.array(exc), lay, net, c))
    (e0, lay0, _, _), (e5, lay5, net5, _) = runs
    a, b = lay0.muscles.index("a_r"), lay0.muscles.index("b_r")
    assert [(d.channel, d.length) for d in lay5.efferent_lines] == [(a, 5)] and lay5.n_x == lay0.n_x + 5
    assert "a_r.excitation[t-5]" in lay5.state_names
    assert np.all(e5[:5, a] == 0.01) and np.array_equal(e5[5:, a], e0[:-5, a])
    assert np.array_equal(e5[:, b], e0[:, b]) and e0[-1, a] > 0.05
    assert run_both(c5, net5) < 1e-9


def test_gated_rule_conducts_only_in_its_state(tmp_path):
    c = circuit_from(tmp_path, ONE.replace("DELAY", "0.0"))
    net = compiled(c, tmp_path)
    lay = net.layout
    s = np.zeros(len(lay.sensors))
    s[lay.sensors.index("a_r.fiber_length_norm")] = 1.0
    p = c.parameters.values()

    def run(state: str | None) -> np.ndarray:
        sf = net.stepper()
        sf.reset(p, s)
        if state:
            sf.events[lay.event_index("right", state)] = 1.0
        for _ in range(50):
            sf.step()
        return sf.probes.copy()

    off, on, other = run(None), run("Swing"), run("EarlyStance")
    k = lay.motors.index("b_r.MN")
    reflex = len(lay.motors) + k
    assert off[reflex] == 0.0 and other[reflex] == 0.0
    assert on[reflex] < -0.1  # the inhibition reaches b's motoneuron in swing only


def test_balance_is_scone_pd_added_after_the_motoneuron(paper_net):
    """u = KP (P0 - q) - KV dq on the 5 ms delayed pelvis tilt, gated by the leg's stance,
    added to the motoneuron's output (eq. 4), then clamped."""
    c, net = paper_net
    lay = net.layout
    table = c.parameters.with_values({
        "S00011.glut_max-pelvis_tilt.P0": -0.05, "S00011.glut_max-pelvis_tilt.KP": 0.8,
        "S00011.glut_max-pelvis_tilt.KV": 0.3})
    p = table.values()
    sf = net.stepper()
    sf.reset(p, np.zeros(len(lay.sensors)))
    ia, ir = lay.sensors.index("pelvis_tilt.angle"), lay.sensors.index("pelvis_tilt.rate")
    sf.events[lay.event_index("right", "EarlyStance")] = 1.0
    m = lay.motors
    k = m.index("glut_max_r.MN")
    expected = 0.8 * (-0.05 - 0.2) - 0.3 * 0.4
    seen = []
    for step in range(8):
        sf.sensors[ia], sf.sensors[ir] = (0.2, 0.4) if step >= 1 else (0.0, 0.0)
        sf.step()
        seen.append(sf.probes[2 * len(m) + k])
    # the new angle is set at step 1 and read 5 steps later
    assert seen[5] == pytest.approx(0.8 * (-0.05 - 0.0))
    assert seen[6] == pytest.approx(expected)
    mn_out = min(max(sf.x[lay.neuron_index("glut_max_r.MN")], 0.0), 1.0)
    assert sf.excitation[k] == pytest.approx(min(max(max(0.0, expected + mn_out), 0.01), 1.0))
    assert sf.probes[2 * len(m) + m.index("glut_max_l.MN")] == 0.0  # left leg not in stance
    # on the right leg, stance in two states at once does not double the gain
    sf.events[lay.event_index("right", "LateStance")] = 1.0
    sf.step()
    assert sf.probes[2 * len(m) + k] == pytest.approx(expected)
    assert np.all(sf.excitation >= 0.01) and np.all(sf.excitation <= 1.0)


def test_raised_cosines_in_the_compiled_function(tmp_path):
    c = circuit_from(tmp_path, OSC.replace("COUPLING", "0.0").replace("{mean: 0.25, half_width: 0.2}", "{mean: 0.1, half_width: 0.2}"))
    net = compiled(c, tmp_path)
    lay = net.layout
    sf = net.stepper()
    sf.reset(c.parameters.values(), np.zeros(len(lay.sensors)))
    ir = lay.phase_index("cpg_r.RG")
    k = lay.motors.index("a_r.MN")
    cases = [(0.1, 1.0), (0.2, 0.5), (0.0, 0.5), (0.95, 0.5 * (1 + math.cos(math.pi * 0.15 / 0.2))),
             (0.5, 0.0), (0.35, 0.0), (0.85, 0.0)]
    for phase, expected in cases:
        sf.x[ir] = phase * 2 * math.pi
        sf.step()
        assert sf.probes[k] == pytest.approx(0.5 * expected, abs=1e-12), phase  # weight 0.5, wrap at 1


def test_reset_follows_the_spec(tmp_path):
    for reset, expect_reset in (("heel_strike", True), ("toe_off", False), ("null", False)):
        c = circuit_from(tmp_path, OSC.replace("COUPLING", "1.0").replace("  phase_offset:", f"  reset: {reset}\n  phase_offset:"),
                         name=f"{reset}.yaml")
        net = compiled(c, tmp_path)
        lay = net.layout
        sf = net.stepper()
        sf.reset(c.parameters.values(), np.zeros(len(lay.sensors)))
        sf.x[lay.phase_index("cpg_r.RG")] = 2.0
        sf.events[lay.event_index("right", "heel_strike")] = 1.0
        sf.step()
        assert bool(sf.x[lay.phase_index("cpg_r.RG")] == 0.0) is expect_reset, reset
        if reset == "toe_off":
            sf.events[:] = 0
            sf.events[lay.event_index("right", "toe_off")] = 1.0
            sf.step()
            assert sf.x[lay.phase_index("cpg_r.RG")] == 0.0


def test_step_arrays_cannot_be_rebound(paper_net):
    _, net = paper_net
    sf = net.stepper()
    with pytest.raises(AttributeError):
        sf.sensors = np.zeros(3)
    with pytest.raises(AttributeError):
        sf.x_next = np.zeros(3)


def test_delays_off_the_step_grid_warn(tmp_path):
    c = circuit_from(tmp_path, ONE.replace("DELAY", "0.0035"))
    with pytest.warns(RuntimeWarning, match="3.5 ms is not a whole number"):
        lower(c, DT)


# ---------------------------------------------------------------- parity with the reference


def run_both(c, net, steps=1000, seed=0):
    lay = net.layout
    ref = ReferenceNetwork(c, lay.dt)
    rng = np.random.default_rng(seed)
    lo, hi = c.parameters.bounds()
    p = np.clip(c.parameters.values() + rng.normal(0, 0.2, len(lay.parameters)), lo, hi)
    s0 = rng.uniform(0, 1, len(lay.sensors))
    sf = net.stepper()
    sf.reset(p, s0)
    x = ref.init(p, s0)
    worst = float(np.max(np.abs(x - sf.x)))
    for _ in range(steps):
        s = rng.uniform(-0.3, 1.5, len(lay.sensors))
        e = np.zeros(len(lay.events))
        for side in c.spec.sides.names:  # one or two gait-state flags per leg, rare events
            for st in rng.choice(["EarlyStance", "LateStance", "Liftoff", "Swing", "Landing"], size=int(rng.integers(1, 3))):
                e[lay.event_index(side, st)] = 1.0
            e[lay.event_index(side, "heel_strike")] = float(rng.uniform() < 0.01)
            e[lay.event_index(side, "toe_off")] = float(rng.uniform() < 0.01)
        sf.sensors[:], sf.events[:] = s, e
        sf.step()
        x, exc, probes = ref.step(x, s, e, p)
        worst = max(worst, float(np.max(np.abs(x - sf.x))), float(np.max(np.abs(exc - sf.excitation))),
                    float(np.max(np.abs(probes - sf.probes))))
    return worst


def test_parity_on_the_paper_circuit(paper_net):
    c, net = paper_net
    assert run_both(c, net) < 1e-9


def random_spec(seed: int) -> str:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 6))
    names = [f"m{i}" for i in range(n)]
    pops = {
        "SN_Ia": "{kind: sensory, receptor: spindle_velocity, activation: relu}",
        "SN_II": '{kind: sensory, receptor: spindle_length, activation: relu, offset: {prior: "-0.5~0.1<-1,0>"}}',
        "SN_Ib": "{kind: sensory, receptor: tendon_force, activation: relu, synaptic_input: true}",
        "SN_F": "{kind: sensory, receptor: foot_contact, activation: relu}",
        "IN_A": f"{{kind: inter, activation: {rng.choice(['clip01', 'sigmoid', 'relu'])}, tau: {rng.uniform(0.005, 0.05):.4f}}}",
        "IN_B": "{kind: inter, activation: clip01}",
        "MN": "{kind: motor, activation: clip01}",
        "PF": "{kind: pattern, activation: identity}",
    }
    sides = "{right: {suffix: _r}}" if seed % 3 == 2 else "{right: {suffix: _r}, left: {suffix: _l}}"
    phases = "{right: 0.0}" if seed % 3 == 2 else "{right: 0.0, left: 3.14}"
    lines = ["netspec: 1", f"name: random{seed}", "sides: {names: " + sides + ", share_parameters: " + ("true" if seed % 2 else "false") + "}", "populations:"]
    lines += [f"  {k}: {v}" for k, v in pops.items()]
    lines.append("muscles:")
    for i, m in enumerate(names):
        ants = [x for x in names if x != m and rng.uniform() < 0.5] or [names[(i + 1) % n]]
        syn = names[(i + 2) % n] if n > 2 and names[(i + 2) % n] not in ants else ""  # never both (a contradiction)
        lines.append(f"  {m}: {{role: {rng.choice(['extensor', 'flexor', 'both'])}, antagonists: [{', '.join(ants)}], "
                     f"synergists: [{syn}], delay: {rng.choice([0.0, 0.005, 0.01, 0.02])}, "
                     f"efferent_delay: {rng.choice([0.0, 0.0, 0.003])}}}".replace("synergists: [], ", ""))
    lines.append("rules:")
    sources, targets = ["SN_Ia", "SN_II", "SN_Ib", "SN_F", "IN_A", "IN_B", "MN"], ["IN_A", "IN_B", "MN", "SN_Ib"]
    for r in range(int(rng.integers(4, 12))):
        action = rng.choice(["excite", "inhibit", "signed"])
        prior = {"excite": '"0.5~0.2<0,2>"', "inhibit": '"-0.5~0.2<-2,0>"', "signed": '"0.1~0.5<-2,2>"'}[action]
        when = ", when: {states: [Swing, Landing]}" if rng.uniform() < 0.3 else ""
        lines.append(f"  r{r}: {{source: {{role: {rng.choice(['agonist', 'antagonist', 'synergist'])}, population: {rng.choice(sources)}}}, "
                     f"action: {action}, target: {{role: {rng.choice(['agonist', 'antagonist', 'extensor', 'flexor'])}, population: {rng.choice(targets)}}}, prior: {prior}{when}, "
                     "parameter: '{src}.{src_pop}->{dst}.{dst_pop}.{rule}'}")
    lines += ["  base: {source: {role: agonist, population: SN_Ia}, action: excite, target: {role: agonist, population: MN}}"]
    lines += ["cpg:", "  omega: 4.5~0.3<3,7>", f"  coupling: {rng.uniform(0, 3):.3f}", f"  initial_phase: {phases}",
              "  phase_offset: 0~0.1<-0.5,0.5>", "  patterns:"]
    lines += [f"    P{k}: {{mean: {rng.uniform(0, 1):.3f}, half_width: {rng.uniform(0.05, 0.4):.3f}, periodic: {str(bool(rng.uniform() < 0.7)).lower()}}}" for k in range(3)]
    lines += ['  weights: {muscles: ["*"], prior: "0~0.3<-1,1>"}']
    lines += ["balance:", "  delay: 0.005", "  gate: [EarlyStance, LateStance]", "  muscles:",
              f"    {names[0]}: {{P0: \"0~0.1<-0.5,0.5>\", KP: \"1~0.5<-10,10>\", KV: \"0.5~0.5<-10,10>\"}}"]
    lines += ["patches:", f"  - {{op: scale, rules: [base], factor: {rng.uniform(0.2, 3):.3f}}}"]
    return "\n".join(lines) + "\n"


@pytest.mark.parametrize("seed", range(6))
def test_parity_on_random_circuits(tmp_path, seed):
    c = circuit_from(tmp_path, random_spec(seed))
    net = compiled(c, tmp_path)
    assert run_both(c, net, seed=seed) < 1e-9


def test_the_virtual_machine_fallback_gives_the_same_numbers(tmp_path):
    c = circuit_from(tmp_path, random_spec(3))
    with pytest.warns(RuntimeWarning, match="virtual machine"):
        import compiler.build as b

        b._warned_no_compiler = False
        vm = build(lower(c, DT), compiler="no-such-compiler-cc", cache=tmp_path / "cache")
    assert vm.info.backend == "casadi-vm"
    assert run_both(c, vm, steps=200, seed=3) < 1e-9


# ---------------------------------------------------------------- building


def test_build_is_cached_by_circuit(tmp_path):
    c = circuit_from(tmp_path, ONE.replace("DELAY", "0.01"))
    cache = tmp_path / "cache"
    first = build(lower(c, DT), cache=cache)
    again = build(lower(c, DT), cache=cache)
    assert not first.info.cached and again.info.cached and first.info.key == again.info.key
    assert again.info.library.exists() and (again.info.library.parent / "network.c").exists()
    other = build(lower(c, 0.002), cache=cache)  # another dt is another circuit
    assert other.info.key != first.info.key
    flags = build(lower(c, DT), cache=cache, flags=("-O3",))
    assert flags.info.key != first.info.key


def test_signature_is_named_and_stable(paper_net):
    _, net = paper_net
    f = net.lowered.step
    assert f.name() == "network_step"
    assert [f.name_in(i) for i in range(4)] == ["x", "sensors", "events", "p"]
    assert [f.name_out(i) for i in range(3)] == ["x_next", "excitation", "probes"]
    lay = net.layout
    assert f.size1_in(3) == len(lay.parameters) == 240
    assert f.size1_out(1) == 18 and f.size1_out(2) == 54
    assert lay.sensors[-2:] == ("pelvis_tilt.angle", "pelvis_tilt.rate")


# ---------------------------------------------------------------- batch forms


def test_rollout_equals_repeated_steps(paper_net):
    c, net = paper_net
    lay = net.layout
    n = 50
    rng = np.random.default_rng(5)
    s = rng.uniform(0, 1, (len(lay.sensors), n))
    e = np.zeros((len(lay.events), n))
    e[lay.event_index("right", "EarlyStance"), :] = 1
    p = c.parameters.values()
    x0 = np.array(net.lowered.init(p, s[:, 0])).ravel()
    X, E, _ = rollout_function(net.lowered, n)(x0, s, e, p)
    sf = net.stepper()
    sf.reset(p, s[:, 0])
    for t in range(n):
        sf.sensors[:], sf.events[:] = s[:, t], e[:, t]
        sf.step()
    assert np.max(np.abs(np.array(X)[:, -1] - sf.x)) < 1e-12
    assert np.max(np.abs(np.array(E)[:, -1] - sf.excitation)) < 1e-12


def test_imitation_gradient_matches_finite_differences(paper_net):
    c, net = paper_net
    lay = net.layout
    n = 120
    rng = np.random.default_rng(7)
    s = rng.uniform(0.5, 1.5, (len(lay.sensors), n))  # fiber lengths above the II offsets
    s[lay.sensors.index("pelvis_tilt.angle")] = rng.uniform(-0.1, -0.05, n)  # forward lean: hip extensors on
    s[lay.sensors.index("pelvis_tilt.rate")] = rng.uniform(-0.2, 0.0, n)
    e = np.zeros((len(lay.events), n))
    e[lay.event_index("right", "EarlyStance"), : n // 2] = 1
    e[lay.event_index("left", "Swing"), :] = 1
    e[lay.event_index("right", "heel_strike"), 60] = 1
    target = rng.uniform(0, 0.5, (len(lay.motors), n))
    f = imitation_function(net.lowered, n)
    lo, hi = c.parameters.bounds()
    p = np.clip(c.parameters.values() + rng.normal(0, 0.05, len(lay.parameters)), lo, hi)
    j, g, _ = f(p, s, e, target)
    g = np.array(g).ravel()
    idx = [c.parameters.index(n) for n in (
        "phase_oscillator.omega", "phase_right.offset", "S00011.glut_max-pelvis_tilt.KP",
        "gastroc.L5.SN_II.w0", "gastroc.L5.SN_Ia->gastroc.L5.MN.w", "vasti.L5.IN_RC->hamstrings.L5.IN_Ia.w",
        "P2.ALL.PF->tib_ant.ALL.MN.w")]
    h = 1e-6
    for i in idx:
        up, dn = p.copy(), p.copy()
        up[i] += h
        dn[i] -= h
        fd = (float(f(up, s, e, target)[0]) - float(f(dn, s, e, target)[0])) / (2 * h)
        assert abs(g[i]) > 1e-6, c.parameters.names[i]  # every checked path is active
        assert g[i] == pytest.approx(fd, rel=1e-4, abs=1e-6), c.parameters.names[i]
    assert np.count_nonzero(g) > 100


# ---------------------------------------------------------------- the fork's reset: delayed load onset
ONSET = OSC.replace("COUPLING", "0.0").replace("  initial_phase:", "  reset: load_onset\n  reset_delay: 0.005\n"
                                                "  reset_threshold: 0.1\n  initial_phase:")


def test_load_onset_resets_the_phase_the_delay_after_the_load_rises(tmp_path):
    """The leg load crosses 0.1 upward at step 10: the phase resets at the step that sees it 5 ms
    late (step 15) and at no other; a machine heel strike does nothing to it."""
    c = circuit_from(tmp_path, ONSET)
    net = compiled(c, tmp_path)
    lay = net.layout
    ch = lay.sensors.index("right.leg_load")
    sf = net.stepper()
    p = c.parameters.values()
    s = np.zeros(len(lay.sensors))
    sf.reset(p, s)
    ix = lay.phase_index("cpg_r.RG")
    resets = []
    for k in range(40):
        s[ch] = 0.5 if k >= 10 else 0.05
        sf.sensors[:] = s
        sf.events[:] = 0.0
        sf.events[lay.event_index("right", "heel_strike")] = 1.0 if k == 3 else 0.0
        before = float(sf.x[ix])
        sf.step()
        if sf.x[ix] == 0.0 and before != 0.0:
            resets.append(k)
    assert resets == [15]


def test_load_onset_parity_with_the_reference(tmp_path):
    c = circuit_from(tmp_path, ONSET)
    assert run_both(c, compiled(c, tmp_path), steps=2000) < 1e-9


def test_reset_options_without_load_onset_are_refused(tmp_path):
    text = OSC.replace("COUPLING", "1.0").replace("  initial_phase:", "  reset_delay: 0.05\n  initial_phase:")
    with pytest.raises(SpecError) as err:
        circuit_from(tmp_path, text)
    (d,) = [d for d in err.value.diagnostics if "reset_delay" in d.message]
    assert d.location is not None and d.location.line > 0 and "load_onset" in d.allowed
