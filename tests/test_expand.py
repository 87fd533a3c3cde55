"""Expansion of specs into graphs and parameter tables."""

from __future__ import annotations

import textwrap
from pathlib import Path

import pytest
from conftest import INIT, PAPER_SPEC, SPECS, reference_file

from compiler import compile_spec
from netspec.errors import SpecError


def write(tmp_path: Path, name: str, text: str) -> Path:
    p = tmp_path / name
    p.write_text(textwrap.dedent(text))
    return p


MINI = """\
netspec: 1
name: mini
sides: {names: {right: {suffix: _r}, left: {suffix: _l}}}
populations:
  SN_Ia: {kind: sensory, receptor: spindle_velocity, activation: relu}
  SN_Ib: {kind: sensory, receptor: tendon_force, activation: relu}
  IN_Ia: {kind: inter}
  MN: {kind: motor}
muscles:
  ext: {role: extensor, antagonists: [flx], delay: 0.02, tags: [ankle]}
  flx: {role: flexor, antagonists: [ext], delay: 0.02, tags: [ankle]}
  bi: {role: both, antagonists: [ext], synergists: [flx], delay: 0.01}
rules:
  mono: {source: {role: agonist, population: SN_Ia}, action: excite, target: {role: agonist, population: MN}}
  to_in: {source: {role: agonist, population: SN_Ia}, action: excite, target: {role: agonist, population: IN_Ia}}
  recip: {source: {role: agonist, population: IN_Ia}, action: inhibit, target: {role: antagonist, population: MN}}
"""


# ------------------------------------------------------------------ the paper's circuit


def test_paper_parameter_counts(paper_circuit):
    c = paper_circuit.parameters.counts()
    kinds = paper_circuit.parameters.counts_by_kind()
    assert (c["reflex"], c["cpg"], c["balance"], c["total"]) == (183, 48, 9, 240)
    assert kinds == {"weight": 174, "offset": 9, "pattern_weight": 45, "omega": 1, "phase_offset": 2, "balance_gain": 9}


def test_weights_follow_table_1(paper_circuit):
    """Per muscle: 8 + 6 x antagonists + 2 if extensor weights (the 16 rules)."""
    spec = paper_circuit.spec
    expected = sum(8 + 6 * len(m.antagonists) + (2 if m.role in ("extensor", "both") else 0) for m in spec.muscles.values())
    assert expected == 174
    weights = [p for p in paper_circuit.parameters if p.kind == "weight"]
    assert len(weights) == expected
    # each rule's edge count, both sides
    g = paper_circuit.graph
    n_ant = sum(len(m.antagonists) for m in spec.muscles.values())
    n_ext = sum(m.role in ("extensor", "both") for m in spec.muscles.values())
    per_rule = {}
    for _, _, d in g.edges(data=True):
        per_rule[d["rule"]] = per_rule.get(d["rule"], 0) + 1
    assert per_rule["Ia_monosynaptic"] == 2 * 9
    assert per_rule["Ia_reciprocal_MN"] == 2 * n_ant == 30
    assert per_rule["Ib_extensor_MN"] == 2 * n_ext == 12


def test_names_map_one_to_one_onto_spinal_par(paper_circuit):
    par = reference_file(INIT / "spinal.par")
    names = [line.split()[0] for line in par.read_text().splitlines() if line.strip()]
    assert len(names) == len(set(names)) == 256
    ours = set(paper_circuit.parameters.names)
    assert ours <= set(names)
    rest = sorted(set(names) - ours)
    assert len(rest) == 16 and all(n.endswith(".offset") for n in rest)


def test_node_names_and_attributes(paper_circuit):
    g = paper_circuit.graph
    n = g.nodes["gastroc_r.SN_Ia"]
    assert (n["kind"], n["muscle"], n["side"], n["receptor"], n["activation"]) == ("sensory", "gastroc", "right", "spindle_velocity", "relu")
    assert n["delay"] == 0.02 and n["tau"] == 0.01
    assert g.nodes["vasti_l.SN_II"]["offset_parameter"] == "vasti.L5.SN_II.w0"
    assert g.nodes["hamstrings_l.MN"]["activation"] == "clip01"
    assert "tib_ant_r.IN_Ib+" not in g  # Ib+ only for extensors
    assert "soleus_r.IN_Ib+" in g
    assert g.nodes["P2_l.PF"]["mean"] == 0.5
    assert g.nodes["cpg_l.RG"]["initial_phase"] == pytest.approx(3.14)


def test_edge_sign_derives_from_action(paper_circuit):
    for _, _, d in paper_circuit.graph.edges(data=True):
        if d["action"] == "excite":
            assert d["sign"] == 1
        elif d["action"] == "inhibit":
            assert d["sign"] == -1
    edges = paper_circuit.graph.get_edge_data("gastroc_r.IN_Ia", "tib_ant_r.MN")
    (d,) = edges.values()
    assert d["parameter"] == "gastroc.L5.IN_Ia->tib_ant.L5.MN.w"
    assert paper_circuit.parameters[d["parameter"]].prior.upper <= 0


def test_shared_parameters_serve_both_sides(paper_circuit):
    p = paper_circuit.parameters["gastroc.L5.SN_Ia->gastroc.L5.MN.w"]
    assert p.shared and set(p.sides) == {"right", "left"}
    users = [(u, v) for u, v, d in paper_circuit.graph.edges(data=True) if d["parameter"] == p.name]
    assert sorted(users) == [("gastroc_l.SN_Ia", "gastroc_l.MN"), ("gastroc_r.SN_Ia", "gastroc_r.MN")]


def test_balance_is_gated_and_named_like_scone(paper_circuit):
    edges = [d for _, v, d in paper_circuit.graph.edges(data=True) if d["action"] == "balance"]
    assert len(edges) == 6
    assert all(d["states"] == ("EarlyStance", "LateStance") for d in edges)
    assert "S00011.iliopsoas-pelvis_tilt.KP" in paper_circuit.parameters
    assert paper_circuit.parameters["S00011.iliopsoas-pelvis_tilt.KP"].prior.mean == -1.0


def test_every_muscle_and_side_has_a_motoneuron(paper_circuit):
    mns = [n for n, d in paper_circuit.graph.nodes(data=True) if d["kind"] == "motor"]
    assert len(mns) == 18


# ------------------------------------------------------------------ language semantics


def test_roles_extensor_and_synergist(tmp_path):
    spec = MINI + """\
  ext_only: {source: {role: extensor, population: SN_Ib}, action: excite, target: {role: extensor, population: MN}}
  syn: {source: {role: agonist, population: SN_Ia}, action: excite, target: {role: synergist, population: MN}}
"""
    c = compile_spec(write(tmp_path, "m.yaml", spec))
    ext_edges = sorted(u for u, v, d in c.graph.edges(data=True) if d["rule"] == "ext_only")
    assert ext_edges == ["bi_l.SN_Ib", "bi_r.SN_Ib", "ext_l.SN_Ib", "ext_r.SN_Ib"]  # 'both' counts as extensor
    syn = [(u, v) for u, v, d in c.graph.edges(data=True) if d["rule"] == "syn"]
    assert sorted(syn) == [("bi_l.SN_Ia", "flx_l.MN"), ("bi_r.SN_Ia", "flx_r.MN")]


def test_conditions_on_muscles_tags_roles_and_states(tmp_path):
    spec = MINI + """\
  tagged: {source: {role: agonist, population: SN_Ib}, action: excite, target: {role: agonist, population: MN}, when: {tags: [ankle], roles: [flexor]}}
  globbed: {source: {role: agonist, population: SN_Ib}, action: inhibit, target: {role: antagonist, population: MN}, when: {muscles: ["b*"], states: [Swing, Landing]}}
"""
    c = compile_spec(write(tmp_path, "m.yaml", spec))
    tagged = {u for u, v, d in c.graph.edges(data=True) if d["rule"] == "tagged"}
    assert tagged == {"flx_r.SN_Ib", "flx_l.SN_Ib"}
    gl = [d for u, v, d in c.graph.edges(data=True) if d["rule"] == "globbed"]
    assert len(gl) == 2 and all(d["states"] == ("Swing", "Landing") for d in gl)
    assert gl[0]["parameter"] == "S11000.bi.L5.SN_Ib->ext.L5.MN.w"  # SCONE's state-set prefix


def test_unshared_sides_double_the_weights(tmp_path):
    shared = compile_spec(write(tmp_path, "a.yaml", MINI))
    unshared = compile_spec(write(tmp_path, "b.yaml", MINI.replace("left: {suffix: _l}}}", "left: {suffix: _l}}, share_parameters: false}")))
    assert len(unshared.parameters) == 2 * len(shared.parameters)
    assert "ext_r.L5.SN_Ia->ext_r.L5.MN.w" in unshared.parameters


def test_rule_prior_override_and_default_inhibit_mirror(tmp_path):
    c = compile_spec(write(tmp_path, "m.yaml", MINI.replace("action: inhibit, target: {role: antagonist, population: MN}}", 'action: inhibit, target: {role: antagonist, population: MN}, prior: "-1~0.2<-3,0>"}')))
    assert c.parameters["ext.L5.IN_Ia->flx.L5.MN.w"].prior.to_scone() == "-1~0.2<-3,0>"
    assert c.parameters["ext.L5.SN_Ia->ext.L5.MN.w"].prior.to_scone() == "0.5~0.1<0,2>"
    c2 = compile_spec(write(tmp_path, "n.yaml", MINI))
    assert c2.parameters["ext.L5.IN_Ia->flx.L5.MN.w"].prior.to_scone() == "-0.5~0.1<-2,0>"  # mirror of excite


def test_new_population_and_rule_need_no_python(tmp_path):
    """A presynaptic-inhibition interneuron written in YAML only."""
    base = write(tmp_path, "base.yaml", MINI)
    overlay = write(tmp_path, "pre.yaml", f"""\
        extends: {base.name}
        name: presyn
        populations:
          IN_PSI: {{kind: inter, activation: clip01}}
        rules:
          Ib_to_PSI: {{source: {{role: agonist, population: SN_Ib}}, action: excite, target: {{role: antagonist, population: IN_PSI}}}}
          PSI_on_Ia: {{source: {{role: agonist, population: IN_PSI}}, action: inhibit, target: {{role: agonist, population: IN_Ia}}}}
        """)
    c = compile_spec(overlay)
    assert "flx_r.IN_PSI" in c.graph
    assert c.parameters["flx.L5.IN_PSI->flx.L5.IN_Ia.w"].prior.upper <= 0
    # bi is nobody's antagonist: its IN_PSI gets no input and is dropped, with a warning
    assert "bi_r.IN_PSI" not in c.graph
    assert len(c.parameters) == len(compile_spec(base).parameters) + 3 + 2
    (w,) = [w for w in c.warnings if w.code == "pruned-neuron"]
    assert "2 IN_PSI" in w.message and w.location.line == 4


# ------------------------------------------------------------------ overlays


def test_extends_merges_by_name_and_null_deletes(tmp_path):
    base = write(tmp_path, "base.yaml", MINI)
    overlay = write(tmp_path, "o.yaml", f"""\
        extends: {base.name}
        name: over
        muscles:
          ext: {{delay: 0.04}}
        rules:
          recip: null
        """)
    c = compile_spec(overlay)
    assert c.spec.muscles["ext"].delay == 0.04 and c.spec.muscles["ext"].antagonists == ["flx"]
    assert "recip" not in c.spec.rules
    assert c.files == ("o.yaml", "base.yaml") or c.files[-1].endswith("base.yaml")


def test_patches_scale_set_remove_add(tmp_path):
    base = write(tmp_path, "base.yaml", MINI)
    overlay = write(tmp_path, "o.yaml", f"""\
        extends: {base.name}
        name: over
        patches:
          - {{op: scale, rules: [mono], factor: 2.5}}
          - {{op: scale, edges: ["ext_r.*->*"], factor: 2}}
          - {{op: set, parameters: ["*.IN_Ia->*.MN.w"], prior: "-1~0.1<-2,0>"}}
          - {{op: set, parameters: ["ext.L5.SN_Ia->ext.L5.IN_Ia.w"], value: 1.5, fixed: true}}
          - op: add
            edges:
              - {{source: ext_r.SN_Ib, target: flx_r.MN, action: excite}}
          - {{op: remove, rules: [to_in]}}
        """)
    c = compile_spec(overlay)
    g = c.graph
    (mono_r,) = g.get_edge_data("ext_r.SN_Ia", "ext_r.MN").values()
    (mono_l,) = g.get_edge_data("ext_l.SN_Ia", "ext_l.MN").values()
    assert mono_r["gain"] == 5.0 and mono_l["gain"] == 2.5
    assert "flx.L5.IN_Ia->ext.L5.MN.w" in c.removed  # set, then removed with IN_Ia below
    # to_in was removed afterwards, so IN_Ia lost its input and was pruned, with its weights
    assert not any(d["population"] == "IN_Ia" for _, d in g.nodes(data=True))
    assert "ext.L5.SN_Ia->ext.L5.IN_Ia.w" in c.removed
    added = c.parameters["ext_r.L5.SN_Ib->flx_r.L5.MN.w"]
    assert added.sides == ("right",) and added.prior.lower >= 0
    assert "ext_r.SN_Ib" in g


def test_set_prior_value_fixed(tmp_path):
    base = write(tmp_path, "base.yaml", MINI)
    overlay = write(tmp_path, "o.yaml", f"""\
        extends: {base.name}
        name: over
        patches:
          - {{op: set, parameters: ["*.IN_Ia->*.MN.w"], prior: "-1~0.1<-2,0>"}}
          - {{op: set, parameters: ["ext.L5.SN_Ia->ext.L5.IN_Ia.w"], value: 1.5, fixed: true}}
          - {{op: set, rules: [mono], prior: 0.3}}
        """)
    c = compile_spec(overlay)
    p = c.parameters["flx.L5.IN_Ia->ext.L5.MN.w"]
    assert (p.prior.mean, p.value, p.fixed) == (-1.0, -1.0, False)
    q = c.parameters["ext.L5.SN_Ia->ext.L5.IN_Ia.w"]
    assert (q.value, q.fixed, q.prior.mean) == (1.5, True, 0.5)
    m = c.parameters["bi.L5.SN_Ia->bi.L5.MN.w"]
    assert m.fixed and m.value == 0.3


def test_remove_population_and_prune(tmp_path):
    base = write(tmp_path, "base.yaml", MINI)
    overlay = write(tmp_path, "o.yaml", f"extends: {base.name}\nname: o\npatches:\n  - {{op: remove, populations: [IN_Ia]}}\n")
    c = compile_spec(overlay)
    assert {d["population"] for _, d in c.graph.nodes(data=True)} == {"SN_Ia", "MN"}
    assert all(p.origin == "mono" for p in c.parameters)


def test_patch_value_must_respect_bounds(tmp_path):
    base = write(tmp_path, "base.yaml", MINI)
    overlay = write(tmp_path, "o.yaml", f"extends: {base.name}\nname: o\npatches:\n  - {{op: set, parameters: [ext.L5.SN_Ia->ext.L5.MN.w], value: 5}}\n")
    with pytest.raises(SpecError) as exc:
        compile_spec(overlay)
    assert exc.value.diagnostics[0].code == "bad-value"
    assert exc.value.diagnostics[0].location.line == 4


def test_patch_prior_must_respect_sign(tmp_path):
    base = write(tmp_path, "base.yaml", MINI)
    overlay = write(tmp_path, "o.yaml", f"extends: {base.name}\nname: o\npatches:\n  - {{op: set, rules: [recip], prior: \"0.5~0.1<0,1>\"}}\n")
    with pytest.raises(SpecError) as exc:
        compile_spec(overlay)
    assert {d.code for d in exc.value.diagnostics} == {"sign-conflict"}


# ------------------------------------------------------------------ the bundled overlays


@pytest.mark.parametrize(
    "name, total, fixed, scaled, removed",
    [
        ("hyperreflexia", 240, 0, 18 + 60, 0),
        ("hyperreflexia_right", 240, 0, 9 + 30, 0),
        ("no_cpg", 195, 0, 0, 45),
        ("hip_cpg_only", 240, 25, 0, 0),
        ("no_renshaw", 192, 0, 0, 48),
        ("reciprocal_inhibition_loss", 186, 0, 0, 54),
    ],
)
def test_pathology_overlays(name, total, fixed, scaled, removed):
    c = compile_spec(SPECS / "pathologies" / f"{name}.yaml")
    s = c.summary()
    assert s["parameters"]["total"] == total
    assert s["parameters"]["fixed"] == fixed
    assert s["edges"]["scaled"] == scaled
    assert len(c.removed) == removed
    assert len(c.parameters) + len(c.removed) == 240


def test_hyperreflexia_gains(paper_circuit):
    c = compile_spec(SPECS / "pathologies" / "hyperreflexia.yaml")
    (d,) = c.graph.get_edge_data("soleus_l.SN_Ia", "soleus_l.MN").values()
    (r,) = c.graph.get_edge_data("soleus_r.IN_Ia", "tib_ant_r.MN").values()
    assert (d["gain"], r["gain"]) == (3.0, 0.25)
    assert c.parameters.names == paper_circuit.parameters.names  # same parameter vector


def test_no_cpg_keeps_oscillators(paper_circuit):
    c = compile_spec(SPECS / "pathologies" / "no_cpg.yaml")
    assert "cpg_r.RG" in c.graph and "P0_r.PF" not in c.graph
    assert c.parameters.counts()["cpg"] == 3


def test_compile_is_deterministic():
    a = compile_spec(PAPER_SPEC)
    b = compile_spec(PAPER_SPEC)
    assert a.parameters.names == b.parameters.names
    assert list(a.graph.edges(keys=True)) == list(b.graph.edges(keys=True))


def test_an_interneuron_loop_fed_by_nothing_is_pruned_with_a_warning(tmp_path):
    """Without the Ia afferents' and the Renshaw cells' inputs, the Ia interneurons only inhibit
    each other: they can never fire, so they are dropped (a structural prune keeps them: each has
    an input)."""
    from compiler.expand import compile_spec

    paper = PAPER_SPEC
    spec = tmp_path / "loop.yaml"
    spec.write_text(f"extends: {paper}\nrules:\n  Ia_to_interneuron: null\n  RC_reciprocal_Ia: null\n")
    c = compile_spec(spec)
    assert not any(d["population"] == "IN_Ia" for _, d in c.graph.nodes(data=True))
    assert c.graph.number_of_nodes() == compile_spec(paper).graph.number_of_nodes() - 18
    assert any(w.code == "pruned-neuron" and "18 IN_Ia" in w.message and "never fire" in w.message for w in c.warnings)
