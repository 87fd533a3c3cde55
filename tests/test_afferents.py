"""The afferents beyond the muscles': foot load, vestibular trunk tilt and rate, joint angles and
velocities; each registered with its signal, scope and delay, and read from the plant."""

from __future__ import annotations

import json

import numpy as np
from conftest import ROOT

from compiler.expand import compile_spec
from compiler.lower import lower
from netspec.registry import RECEPTORS
from runtime.cli import main

EXAMPLE = ROOT / "specs" / "examples" / "load_and_vestibular.yaml"


def test_the_new_receptors_are_registered_with_scope_and_delay():
    assert RECEPTORS["leg_load"].scope == "leg" and RECEPTORS["leg_load"].delay is None
    assert RECEPTORS["trunk_tilt"].scope == RECEPTORS["trunk_tilt_rate"].scope == "body"
    assert RECEPTORS["trunk_tilt"].delay == 0.005
    for joint in ("hip", "knee", "ankle"):
        assert RECEPTORS[f"{joint}_angle"].scope == RECEPTORS[f"{joint}_velocity"].scope == "leg"


def test_the_example_compiles_with_shared_channels_and_its_delays():
    c = compile_spec(EXAMPLE)
    assert (len(c.parameters), c.graph.number_of_nodes(), c.graph.number_of_edges()) == (249, 186, 472)
    lay = lower(c).layout
    # one channel per leg for the load (shared with the CPG's load-onset reset), one for the body's tilt rate
    assert {"right.leg_load", "left.leg_load", "pelvis_tilt.rate", "right.knee_angle.angle",
            "left.knee_angle.angle"} <= set(lay.sensors)
    g = c.graph
    assert g.nodes["soleus_r.SN_load"]["delay"] == 0.02  # the population's own
    assert g.nodes["iliopsoas_r.SN_vest"]["delay"] == 0.005  # the receptor's own
    assert g.nodes["vasti_r.SN_knee"]["delay"] == 0.010  # the muscle's (Table 1: VAS 10 ms)
    assert {v for _, v in g.out_edges("soleus_r.SN_load")} == {"soleus_r.MN"}


def test_the_afferents_read_the_plant(tmp_path):
    """In a closed-loop run each new sensory neuron follows its plant signal (its leaky integration
    of it, seen through its delay and relu)."""
    out = tmp_path / "run"
    assert main(["simulate", str(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"), "--params",
                 str(ROOT / "results" / "native_stability_117" / "best.par"), "--network", str(EXAMPLE),
                 "--out", str(out), "--duration", "2.5", "--no-report"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert not s["fell"] and not any("overlay-scope" in w for w in s["warnings"])  # adding pathways is the variant
    d = np.load(out / "trajectories.npz")
    names, coords = list(d["neuron_names"]), list(d["coordinates"])
    from netspec.plant import load_plant

    weight = load_plant(ROOT / "specs" / "plants" / "gait9dof18musc.yaml").weight
    load = np.hypot(d["grf"][:, 0], d["grf"][:, 1]) / weight

    def follows(neuron: str, signal: np.ndarray, lag: int) -> float:
        y = d["neurons"][:, names.index(neuron)]
        return float(np.corrcoef(y[200:], signal[200 - lag:len(signal) - lag])[0, 1])

    assert follows("soleus_r.SN_load", load, 20) > 0.95
    assert follows("iliopsoas_r.SN_vest", d["qdot"][:, coords.index("pelvis_tilt")], 5) > 0.9
    assert follows("vasti_r.SN_knee", d["q"][:, coords.index("knee_angle_r")], 10) > 0.95
