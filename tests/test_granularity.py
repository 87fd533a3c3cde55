"""Populations per muscle group, per leg and per body; commissural pathways; the two examples
that need them (a shared triceps Ib interneuron, a half-centre CPG with commissural interneurons)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT, reference_parity

from compiler.expand import compile_spec
from compiler.lower import lower
from runtime.cli import main

EXAMPLES = ROOT / "specs" / "examples"


def _parity(c) -> float:
    return reference_parity(c)[1]


def test_a_group_neuron_is_shared_by_its_muscles():
    c = compile_spec(EXAMPLES / "triceps_Ib_shared.yaml")
    g = c.graph
    assert (len(c.parameters), g.number_of_nodes(), g.number_of_edges()) == (244, 172, 464)
    assert sorted(u for u, _ in g.in_edges("triceps_surae_r.IN_Ib_TS")) == ["gastroc_r.SN_Ib", "soleus_r.SN_Ib"]
    assert sorted(v for _, v in g.out_edges("triceps_surae_r.IN_Ib_TS")) == ["gastroc_r.MN", "soleus_r.MN"]
    assert not any("tib_ant" in u and "TS" in v for u, v in g.edges())  # a muscle of no group: no connection
    names = [p.name for p in c.parameters if "IN_Ib_TS" in p.name]
    assert names == ["gastroc.L5.SN_Ib->triceps_surae.ALL.IN_Ib_TS.w", "soleus.L5.SN_Ib->triceps_surae.ALL.IN_Ib_TS.w",
                     "triceps_surae.ALL.IN_Ib_TS->gastroc.L5.MN.w", "triceps_surae.ALL.IN_Ib_TS->soleus.L5.MN.w"]
    assert _parity(c) < 1e-12


def test_half_centres_per_leg_alternate_within_and_across_legs():
    c = compile_spec(EXAMPLES / "half_centre_cpg.yaml")
    g = c.graph
    assert (len(c.parameters), g.number_of_nodes(), g.number_of_edges()) == (221, 174, 403)
    assert not any(d["kind"] == "rhythm" for _, d in g.nodes(data=True))  # the phase oscillators are out
    # commissural: each leg's CIN inhibits the other leg's flexor centre, one shared weight
    assert {(u, v) for u, v, d in g.edges(data=True) if d["rule"] == "CIN_crosses"} == {("leg_r.CIN", "leg_l.RG_F"),
                                                                                         ("leg_l.CIN", "leg_r.RG_F")}
    assert "leg.ALL.CIN->contra.leg.ALL.RG_F.w" in c.parameters.names
    # a leg's pattern neuron reaches the motoneurons of its role, on its side
    assert sorted(v for _, v in g.out_edges("leg_r.PF_E")) == sorted(f"{m}_r.MN" for m in
                                                                     ("gastroc", "soleus", "glut_max", "hamstrings",
                                                                      "vasti", "rect_fem"))
    assert _parity(c) < 1e-12
    # open loop, without sensory input: a rhythm near the stride's 1.3 s, flexion and extension
    # alternating in each leg, the legs half a cycle apart
    ln = lower(c, 0.001)
    lay = ln.layout
    p = np.array(c.parameters.values())
    s, e = np.zeros(len(lay.sensors)), np.zeros(len(lay.events))
    x = np.array(ln.init(p, s)).ravel()
    idx = [lay.neurons.index(n) for n in ("leg_r.RG_F", "leg_r.RG_E", "leg_l.RG_F")]
    trace = []
    for _ in range(8000):
        x = np.array(ln.step(x, s, e, p)[0]).ravel()
        trace.append(np.maximum(x[idx], 0))
    y = np.array(trace)

    def onsets(v: np.ndarray) -> np.ndarray:
        return np.where(np.diff((v > 0.05).astype(int)) == 1)[0] * 0.001

    r, left = onsets(y[:, 0])[1:], onsets(y[:, 2])[1:]
    period = float(np.diff(r).mean())
    assert 1.0 < period < 1.7 and np.diff(r).std() < 0.01
    lag = np.mean([(t - r[r <= t].max()) / period for t in left if (r <= t).any()])
    assert abs(lag - 0.5) < 0.05
    assert np.mean((y[2000:, 0] > 0.05) & (y[2000:, 1] > 0.05)) < 0.15  # flexor and extensor seldom together


@pytest.mark.parametrize("example", ["triceps_Ib_shared.yaml", "half_centre_cpg.yaml"])
def test_the_examples_run_in_the_closed_loop(tmp_path, example):
    """Each runs on the paper's plant: the triceps variant with the re-optimized solution, the
    half-centre circuit (whose CPG the solution does not know, and which is not optimized, so it
    need not walk) with its priors' means."""
    out = tmp_path / "run"
    params = [] if example == "half_centre_cpg.yaml" else ["--params", str(ROOT / "results" / "native_stability_117" / "best.par")]
    assert main(["simulate", str(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"), *params,
                 "--network", str(EXAMPLES / example), "--out", str(out), "--duration", "1", "--no-report"]) == 0
    d = np.load(out / "trajectories.npz")
    assert np.isfinite(d["q"]).all() and len(d["time"]) > 100


@pytest.mark.parametrize("body, words", [
    ("populations:\n  SN_Ia: {scope: leg}\n", "reads spindle_velocity, a muscle signal"),
    ("groups: null\n", "per group but the spec has no groups"),
    ("groups: {g: [gastroc, nope]}\n", "groups.g[1] 'nope' is not a muscle"),
    ("populations:\n  MN: {scope: leg}\n", "a motor population is per muscle"),
    ("populations:\n  L: {kind: sensory, receptor: leg_load, scope: leg}\n", "has no muscle to take its delay from"),
    ("rules:\n  r: {source: {role: agonist, population: MN, side: contralateral}, action: excite, "
     "target: {role: agonist, population: IN_Ia}}\n", "side is the target's"),
])
def test_granularity_mistakes_are_located_with_exit_code_2(tmp_path, capsys, body, words):
    path = tmp_path / "bad.yaml"
    path.write_text(f"extends: {EXAMPLES / 'triceps_Ib_shared.yaml'}\nname: bad\n" + body)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    # located where the mistake is written: this file, or the base's population it leaves without groups
    where = "triceps_Ib_shared.yaml:" if body.startswith("groups: null") else f"{path}:"
    assert words in err and where in err and "Traceback" not in err


def test_drawings_show_coarse_neurons_and_drives(tmp_path):
    from compiler.draw import draw

    g = draw(compile_spec(EXAMPLES / "half_centre_cpg.yaml"), tmp_path / "hc.svg", side="all")
    assert {"leg_r.RG_F", "leg_l.CIN", "brainstem.DRV", "kick.DRV"} <= set(g)
    assert "drive (descending or tonic input)" in (tmp_path / "hc.svg").read_text()
    g = draw(compile_spec(EXAMPLES / "descending_speed.yaml"), tmp_path / "speed.dot")
    assert any(d["action"] == "frequency" for *_, d in g.edges(data=True))


def test_scone_spinal_controller_in_the_language(tmp_path):
    """SCONE's SpinalController (5d): groups with antagonist groups, per-group IA and IB, weights
    normalised by their sources, per-side VES and LD (LD also to the other side), RC, CPG neurons,
    a bias drive onto the motoneurons (a fourth probe block)."""
    c = compile_spec(EXAMPLES / "scone_spinal_controller.yaml")
    g = c.graph
    assert (len(c.parameters), g.number_of_nodes(), g.number_of_edges()) == (159, 107, 316)
    ins = {(u, d["rule"]): d["gain"] for u, _, d in g.in_edges("ankle_extensors_r.IA", data=True)}
    assert ins[("gastroc_r.L", "L_IA")] == ins[("soleus_r.L", "L_IA")] == 0.5  # 1/n over the group's muscles
    # group to group by the groups' own relation: the ankle extensors' IA hears only the ankle flexors' IA
    assert [u for (u, r) in ins if r == "IA_IA_ant"] == ["ankle_flexors_r.IA"]
    assert ("leg_l.LD", "LD_IA_com") in ins and ("leg_r.LD", "LD_IA") in ins
    assert sorted(u for u, _, d in g.in_edges("rect_fem_r.MN", data=True) if d["rule"] == "IA_MN_ant") == \
        ["hip_extensors_r.IA", "knee_flexors_r.IA"]  # rect_fem is in two groups: both antagonists, no other joint's
    assert _parity(c) < 1e-12
    out = tmp_path / "run"
    assert main(["simulate", str(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"), "--network",
                 str(EXAMPLES / "scone_spinal_controller.yaml"), "--out", str(out), "--duration", "0.3", "--no-report",
                 "--backend", "compiled"]) == 0
    d = np.load(out / "trajectories.npz")
    assert d["probes"].shape[1] == 4 * 18 and str(d["probe_names"][-1]).endswith(".MN.drive")
    assert np.allclose(d["probes"][5:, -18:], d["probes"][5, -18:])  # the bias: constant


def test_a_group_relation_names_another_group(tmp_path, capsys):
    path = tmp_path / "bad.yaml"
    path.write_text(f"extends: {EXAMPLES / 'scone_spinal_controller.yaml'}\nname: bad\n"
                    "groups:\n  ankle_flexors: {muscles: [tib_ant], antagonists: [ankle_extensor]}\n")
    assert main(["check", str(path)]) == 2
    assert "groups.ankle_flexors.antagonists[0] 'ankle_extensor' is not another group" in capsys.readouterr().err
