"""Reference checks beyond the fixture table of test_checker.py."""

from __future__ import annotations

import textwrap

import pytest

from compiler import compile_spec
from netspec.errors import SpecError

BASE = """\
netspec: 1
name: t
sides: {names: {right: {suffix: _r}, left: {suffix: _l}}}
populations:
  SN_Ia: {kind: sensory, receptor: spindle_velocity, activation: relu}
  MN: {kind: motor}
  PF: {kind: pattern, activation: identity}
muscles:
  a: {role: extensor, antagonists: [b], delay: 0.01}
  b: {role: flexor, antagonists: [a], delay: 0.01}
rules:
  mono: {source: {role: agonist, population: SN_Ia}, action: excite, target: {role: agonist, population: MN}}
"""


def errors(tmp_path, text: str) -> list:
    p = tmp_path / "s.yaml"
    p.write_text(textwrap.dedent(text))
    with pytest.raises(SpecError) as exc:
        compile_spec(p)
    return [(d.code, d.location.line, d.location.col) for d in exc.value.errors]


def test_base_is_valid(tmp_path):
    p = tmp_path / "s.yaml"
    p.write_text(BASE)
    assert len(compile_spec(p).parameters) == 2


def test_side_suffixes_must_differ(tmp_path):
    assert errors(tmp_path, BASE.replace("left: {suffix: _l}", "left: {suffix: _r}")) == [("duplicate-name", 3, 53)]


def test_rules_cannot_wire_pattern_neurons(tmp_path):
    text = BASE + "  pf: {source: {role: agonist, population: PF}, action: excite, target: {role: agonist, population: MN}}\n"
    assert errors(tmp_path, text) == [("bad-value", 13, 44)]


def test_balance_must_feed_the_motor_population(tmp_path):
    text = BASE + "balance:\n  delay: 0.005\n  gate: [EarlyStance]\n  population: SN_Ia\n  muscles:\n    a: {P0: 0, KP: 1, KV: 1}\n"
    assert errors(tmp_path, text) == [("bad-value", 16, 15)]


def test_template_conversion_is_checked(tmp_path):
    text = BASE + "naming:\n  weight: '{src!z}.{dst}'\n"
    assert errors(tmp_path, text) == [("bad-template", 14, 11)]


def test_explicit_edge_into_a_rhythm_generator_is_refused(tmp_path):
    text = BASE + textwrap.dedent("""\
        cpg:
          omega: 4.5~0.1<3,7>
          coupling: 1
          initial_phase: {right: 0, left: 3.14}
          phase_offset: 0~0.01<-0.5,0.5>
          patterns: {P0: {mean: 0.5, half_width: 0.2}}
          weights: {prior: "0.1~0.1<-1,1>"}
        patches:
          - op: add
            edges: [{source: a_r.SN_Ia, target: cpg_r.RG, action: excite}]
        """)
    assert errors(tmp_path, text) == [("unknown-node", 22, 41)]


def test_scale_factor_cannot_flip_the_sign(tmp_path):
    text = BASE + "patches:\n  - {op: scale, rules: [mono], factor: -1}\n"
    assert errors(tmp_path, text) == [("bad-value", 14, 40)]


def test_errors_inside_an_unreadable_rule_are_reported_together(tmp_path):
    text = BASE + "  bad: {source: {role: antagonists, population: SN_Ia}, action: excite, target: {role: agonist, population: MNs}, when: {states: [swing]}}\n"
    p = tmp_path / "s.yaml"
    p.write_text(text)
    with pytest.raises(SpecError) as exc:
        compile_spec(p)
    msgs = {d.code: d.message for d in exc.value.errors}
    assert set(msgs) == {"bad-value", "unknown-population", "unknown-state"}
    assert "did you mean 'antagonist'?" in msgs["bad-value"]
    assert "did you mean 'MN'?" in msgs["unknown-population"]
    assert "did you mean 'Swing'?" in msgs["unknown-state"]


def test_unknown_key_suggests_the_nearest(tmp_path):
    text = BASE.replace("action: excite,", "acton: excite,")
    p = tmp_path / "s.yaml"
    p.write_text(text)
    with pytest.raises(SpecError) as exc:
        compile_spec(p)
    (d,) = [d for d in exc.value.errors if d.code == "unknown-key"]
    assert "did you mean 'action'?" in d.message and (d.location.line, d.location.col) == (12, 54)
