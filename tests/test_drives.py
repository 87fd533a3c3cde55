"""Drives: descending and tonic inputs (constants, steps, ramps, pulse trains), set by the network
or by name from a scenario, onto neurons and onto the CPG's frequency; the examples that use them."""

from __future__ import annotations

import json

import numpy as np
import pytest
from conftest import ROOT, reference_parity

from compiler.expand import compile_spec
from compiler.lower import lower
from compiler.schedules import schedule_value, step_time
from netspec.errors import SpecError
from runtime.cli import main

EXAMPLES = ROOT / "specs" / "examples"
SCENARIOS = ROOT / "specs" / "scenarios"
BEST = ROOT / "results" / "native_stability_117" / "best.par"

ALL_KINDS = f"""extends: {EXAMPLES / 'dirusso2023_native.yaml'}
name: every_drive
populations:
  SN_Ia: {{synaptic_input: true}}
drives:
  pad: {{schedule: {{kind: step, at: 0.05, initial: 0.0, final: 1.0}}}}
  tone: {{scope: side, schedule: {{kind: pulses, start: 0.01, period: 0.02, width: 0.005, amplitude: "0.2~0.1<0,1>"}}}}
  mlr: {{schedule: {{kind: ramp, start: 0.02, stop: 0.08, initial: 0, final: 2}}}}
  bias: {{schedule: {{kind: constant, value: 0.3}}}}
rules:
  pad_on_triceps_Ia:
    source: {{drive: pad}}
    action: inhibit
    target: {{role: agonist, population: SN_Ia}}
    when: {{muscles: [soleus, gastroc]}}
  tone_to_ta:
    source: {{drive: tone}}
    action: excite
    target: {{role: agonist, population: MN}}
    when: {{muscles: [tib_ant]}}
  bias_to_vasti_ia_in:
    source: {{drive: bias}}
    action: excite
    target: {{role: antagonist, population: IN_Ia}}
    when: {{muscles: [hamstrings], states: [Swing]}}
cpg:
  frequency_drive: {{drive: mlr, gain: "0.5~0.1<0,2>"}}
"""


def _spec(tmp_path, text: str, name: str = "net.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_drives_expand_to_nodes_parameters_and_connections(tmp_path):
    c = compile_spec(_spec(tmp_path, ALL_KINDS))
    g = c.graph
    drives = sorted(n for n, d in g.nodes(data=True) if d["kind"] == "drive")
    assert drives == ["bias.DRV", "mlr.DRV", "pad.DRV", "tone_l.DRV", "tone_r.DRV"]  # tone is per side
    out = {(u, v) for u, v, d in g.edges(data=True) if g.nodes[u]["kind"] == "drive"}
    assert {("pad.DRV", f"{m}_{s}.SN_Ia") for m in ("soleus", "gastroc") for s in "rl"} <= out
    assert ("tone_r.DRV", "tib_ant_r.MN") in out and ("tone_l.DRV", "tib_ant_l.MN") in out
    assert ("tone_r.DRV", "tib_ant_l.MN") not in out  # a side's drive reaches its own side
    assert {("bias.DRV", f"{m}_{s}.IN_Ia") for m in ("rect_fem", "vasti") for s in "rl"} <= out  # hamstrings' antagonists
    gated = [d["states"] for u, v, d in g.edges(data=True) if u == "bias.DRV"]
    assert all(st == ("Swing",) for st in gated)
    assert {(u, v) for u, v, d in g.edges(data=True) if d["action"] == "frequency"} == {("mlr.DRV", "cpg_r.RG"),
                                                                                        ("mlr.DRV", "cpg_l.RG")}
    names = {p.name: p for p in c.parameters}
    assert names["pad.at"].fixed and names["pad.final"].value == 1.0 and names["pad.at"].group == "drive"
    assert not names["tone.amplitude"].fixed and names["tone.amplitude"].prior.mean == 0.2  # shared by both sides
    assert "pad->soleus.L5.SN_Ia.w" in names and "S01000.bias->vasti.L5.IN_Ia.w" in names
    assert not names["mlr->phase_oscillator.omega.w"].fixed


def test_the_lowering_matches_the_reference_with_every_kind_of_drive(tmp_path):
    c = compile_spec(_spec(tmp_path, ALL_KINDS))
    lay = lower(c, 0.001).layout
    assert lay.has_clock and lay.probe_kinds == ("cpg", "reflex", "balance", "drive")
    at_start, worst, x = reference_parity(c, steps=150, seed=1, jitter=0.01)
    assert at_start == 0.0 and worst < 1e-12 and x[lay.clock_index] == 150


def test_schedules_change_on_whole_steps():
    dt = 0.001
    vals = [schedule_value("step", [0.05, 0.0, 1.0], step_time(k, dt)) for k in range(100)]
    assert vals.index(1.0) == 50 and set(vals[:50]) == {0.0}  # the first step that starts at 50 ms
    on = [schedule_value("pulses", [0.01, 1.0, 0.02, 0.005, 1.0, 0.0], step_time(k, dt)) for k in range(200)]
    assert sum(on) == 10 * 5 - 5 * 0  # 5 steps per 20 ms from 10 ms: pulses at 10, 30, ..., 190 ms
    assert on[10:15] == [1.0] * 5 and on[15] == 0.0 and on[9] == 0.0
    ramp = [schedule_value("ramp", [0.02, 0.08, 0.0, 2.0], step_time(k, dt)) for k in range(100)]
    assert ramp[19] == 0.0 and ramp[80] == 2.0 and abs(ramp[50] - 2.0 * 30.5 / 60) < 1e-12


def test_the_papers_circuit_has_no_clock_and_three_probe_blocks():
    """Everything the paper's circuit needs is unchanged: no drives, no clock, the same vectors."""
    for name in ("dirusso2023_native.yaml", "../networks/dirusso2023.yaml"):
        lay = lower(compile_spec(EXAMPLES / name), 0.001).layout
        assert not lay.has_clock and lay.probe_kinds == ("cpg", "reflex", "balance") and "clock" not in lay.state_names


@pytest.mark.parametrize("body, words", [
    ("rules:\n  r: {source: {drive: nope}, action: excite, target: {role: agonist, population: MN}}\n",
     "source drive 'nope': no such drive"),
    ("rules:\n  r: {source: {drive: pad, role: agonist}, action: excite, target: {role: agonist, population: MN}}\n",
     "either a drive or a role and a population"),
    ("rules:\n  r: {source: {drive: pad}, action: excite, target: {drive: pad}}\n", "a drive has no inputs"),
    ("drives:\n  p2: {schedule: {kind: pulses, period: 0.01, width: 0.02, amplitude: 1}}\n", "may last longer than its period"),
    ("drives:\n  p2: {schedule: {kind: ramp, start: 2, stop: 1, final: 1}}\n", "may stop"),
    ("drives:\n  p2: {schedule: {kind: step, at: -1, final: 1}}\n", "times are not negative"),
    ("drives:\n  p2: {schedule: {kind: sine, value: 1}}\n", "kind"),
    ("cpg:\n  frequency_drive: {drive: nope, gain: 1}\n", "cpg.frequency_drive.drive 'nope'"),
])
def test_drive_mistakes_are_located_with_exit_code_2(tmp_path, capsys, body, words):
    base = f"extends: {EXAMPLES / 'descending_presynaptic.yaml'}\nname: bad\n"
    path = _spec(tmp_path, base + body)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert words in err and f"{path}:" in err and "Traceback" not in err


@pytest.mark.parametrize("inputs, words", [
    ("  NOPE: {kind: constant, value: 1}\n", "inputs.NOPE: the network"),
    ("  PAD: {kind: pulses, period: 0, width: 0, amplitude: 1}\n", "inputs.PAD.schedule: the period and width"),
])
def test_a_scenarios_inputs_are_checked_where_they_are_written(tmp_path, capsys, inputs, words):
    path = _spec(tmp_path, f"extends: {SCENARIOS / 'dirusso2023_native_pad_step.yaml'}\nname: bad\ninputs:\n{inputs}",
                 "scenario.yaml")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert words in err and f"{path}:" in err


def test_a_scenario_replaces_a_drives_schedule_by_name():
    from runtime.assembly import assemble

    a = assemble(SCENARIOS / "dirusso2023_native_pad_step.yaml")
    d = a.circuit.graph.nodes["PAD.DRV"]
    assert d["schedule"] == "step" and [a.table[n].value for n in d["schedule_parameters"]] == [5.0, 0.0, 1.0]
    plain = compile_spec(EXAMPLES / "descending_presynaptic.yaml")
    assert plain.graph.nodes["PAD.DRV"]["schedule"] == "constant"
    with pytest.raises(SpecError, match="no drive of that name"):
        compile_spec(EXAMPLES / "descending_presynaptic.yaml", {"MLR": a.spec.inputs["PAD"]})


def test_example_presynaptic_inhibition_from_a_descending_drive(tmp_path):
    """The triceps surae's Ia neurons lose one unit of input when the scenario's PAD steps to 1 at
    5 s; the gait walks on."""
    c = compile_spec(EXAMPLES / "descending_presynaptic.yaml")
    pad = [(u, v) for u, v, d in c.graph.edges(data=True) if u == "PAD.DRV"]
    assert sorted(v for _, v in pad) == ["gastroc_l.SN_Ia", "gastroc_r.SN_Ia", "soleus_l.SN_Ia", "soleus_r.SN_Ia"]
    assert len(c.parameters) == 240 + 3  # the paper's 240, the drive's value, a weight per muscle (shared by the sides)
    out = tmp_path / "run"
    assert main(["simulate", str(SCENARIOS / "dirusso2023_native_pad_step.yaml"), "--params", str(BEST), "--out",
                 str(out), "--duration", "6", "--no-report"]) == 0
    d = np.load(out / "trajectories.npz")
    t, names = d["time"], list(d["neuron_names"])
    assert list(d["drive_names"]) == ["PAD.DRV"] and d["drives"][t < 5, 0].max() == 0 and d["drives"][t >= 5, 0].min() == 1
    sol = d["neurons"][:, names.index("soleus_r.SN_Ia")]
    assert sol[(t > 1) & (t < 5)].mean() > 0.05 and sol[t > 5.5].max() < 0  # silenced (its output is relu(y))
    s = json.loads((out / "summary.json").read_text())
    assert not s["fell"] and s["filled_from_priors"] == []  # the drive's parameters are fixed by the spec


def test_example_a_speed_command_changes_the_gait_mid_run(tmp_path):
    """MLR steps from 0 to 0.6 rad/s on omega at 5 s (the scenario's inputs alone): the strides
    shorten and the gait slows (docs/tutorial.md, "Drives")."""
    c = compile_spec(EXAMPLES / "descending_speed.yaml")
    assert sum(d["action"] == "frequency" for *_, d in c.graph.edges(data=True)) == 2 and len(c.parameters) == 242
    out = tmp_path / "run"
    assert main(["simulate", str(SCENARIOS / "dirusso2023_native_speed_step.yaml"), "--params", str(BEST), "--out",
                 str(out)]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert not s["fell"]
    d = np.load(out / "trajectories.npz")
    strikes = np.array(s["heel_strikes"]["right"])
    x = np.interp(strikes, d["time"], d["com"][:, 0])
    speed = np.diff(x) / np.diff(strikes)
    mid = 0.5 * (strikes[1:] + strikes[:-1])
    before, after = speed[(mid > 1) & (mid < 5)].mean(), speed[mid > 7].mean()
    assert before > 1.0 and after < 0.85, (before, after)
    assert "Drives, and the walk stride by stride" in (out / "report.html").read_text()
