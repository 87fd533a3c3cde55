"""Importing OpenSim models into plant specs."""

from __future__ import annotations

import textwrap

import pytest
from conftest import MODEL, ROOT, reference_file

from netspec.errors import SpecError
from netspec.osim import THELEN_DEFAULTS_33, import_osim, plant_yaml
from netspec.plant import load_plant
from runtime.cli import main

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"


def test_the_paper_model():
    spec = import_osim(reference_file(MODEL))
    assert len(spec.bodies) == 14 and len(spec.muscles) == 18 and len(spec.coordinates) == 10
    assert sum(b.mass for b in spec.bodies.values()) == pytest.approx(75.1646)
    assert spec.coordinates["lumbar_extension"].locked and spec.coordinates["lumbar_extension"].default == pytest.approx(-0.0872665)
    assert spec.joints["tibia_r"].type == "custom" and [a.function.kind for a in spec.joints["tibia_r"].transform][3:5] == ["spline", "spline"]
    assert spec.joints["head"].name == spec.joints["torso"].name == "back"  # keyed by child: no clash
    gas = spec.muscles["gastroc_r"]
    assert gas.FmaxTendonStrain == 0.1 and gas.Flen == 1.4 and "Flen" in gas.defaults_used  # OpenSim 3.3 default
    vas = spec.muscles["vasti_r"]
    assert vas.KshapePassive == 9 and [p.kind for p in vas.path] == ["fixed", "fixed", "conditional", "moving"]
    assert spec.contact_forces["foot_r"].geometry == ["platform", "r_heel", "r_toe1", "r_toe2"]
    assert spec.contact_forces["foot_r"].stiffness == 5e5 and spec.contact_forces["foot_r"].transition_velocity == 0.1
    assert spec.limit_forces["KneeLimit_r"].lower_limit == -140
    assert set(THELEN_DEFAULTS_33) >= set(gas.defaults_used)


def test_committed_plant_spec_is_the_import(tmp_path):
    spec = import_osim(reference_file(MODEL))
    assert PLANT.read_text() == plant_yaml(spec), "re-run: netspec import-osim MODEL -o specs/plants/gait9dof18musc.yaml"
    assert load_plant(PLANT) == spec


def test_cli_import(tmp_path):
    out = tmp_path / "p.yaml"
    assert main(["import-osim", str(reference_file(MODEL)), "-o", str(out)]) == 0
    assert load_plant(out).name == "gait9dof18musc_Thelen_20170320"


SMALL = """\
<?xml version="1.0" encoding="UTF-8" ?>
<OpenSimDocument Version="30000">
  <Model name="m">
    <gravity> 0 -9.81 0</gravity>
    <BodySet><objects>
      <Body name="ground"><mass>0</mass><mass_center>0 0 0</mass_center></Body>
      <Body name="b"><mass>1</mass><mass_center>0 0 0</mass_center>
        <Joint><BallJoint name="j"><parent_body>ground</parent_body></BallJoint></Joint>
        <WrapObjectSet><objects><WrapCylinder name="w"/></objects></WrapObjectSet>
      </Body>
    </objects></BodySet>
    <ForceSet><objects>
      <Millard2012EquilibriumMuscle name="m1"/>
    </objects></ForceSet>
  </Model>
</OpenSimDocument>
"""


def test_unsupported_elements_are_named_with_their_lines(tmp_path):
    p = tmp_path / "m.osim"
    p.write_text(SMALL)
    with pytest.raises(SpecError) as exc:
        import_osim(p)
    found = {(d.code, d.location.line) for d in exc.value.diagnostics}
    assert found == {("unsupported-element", 8), ("unsupported-element", 9), ("unsupported-element", 13)}
    msgs = " ".join(d.message for d in exc.value.diagnostics)
    assert "BallJoint 'j'" in msgs and "WrapCylinder 'w'" in msgs and "Millard2012EquilibriumMuscle 'm1'" in msgs


def test_malformed_model(tmp_path):
    p = tmp_path / "m.osim"
    p.write_text(textwrap.dedent("""\
        <OpenSimDocument>
          <Model>
            <gravity>0 -9.81 0</grav>
        """))
    with pytest.raises(SpecError) as exc:
        import_osim(p)
    d = exc.value.diagnostics[0]
    assert d.code == "bad-model" and d.location.line == 3
    assert main(["import-osim", str(tmp_path / "none.osim"), "-o", str(tmp_path / "x.yaml")]) == 2
    assert not (tmp_path / "x.yaml").exists()


def test_plant_reference_checks(tmp_path):
    text = PLANT.read_text().replace("body: tibia_r", "body: tibia_rr", 1)
    p = tmp_path / "bad.yaml"
    p.write_text(text)
    with pytest.raises(SpecError) as exc:
        load_plant(p)
    (d,) = exc.value.diagnostics
    assert d.code == "unknown-body" and "tibia_rr" in d.message and d.location.line > 10


def test_the_thelen_defaults_are_opensims():
    """OpenSim 3.3's Thelen2003Muscle defaults, which the import fills in, are OpenSim 4.6's too
    (Flen 1.4, FmaxTendonStrain 0.04: both changed from OpenSim 2.x's 1.8 and 0.033 in 3.0).
    tests/test_opensim3_backend.py checks them against OpenSim 3.3 itself where it is built.
    (OpenSim cannot share this process with casadi: asked in a subprocess.)"""
    import importlib.util
    import json
    import subprocess
    import sys

    if importlib.util.find_spec("opensim") is None:
        pytest.skip("OpenSim 4.6 is not installed (pip install opensim)")
    code = ("import json, opensim; m = opensim.Thelen2003Muscle(); "
            f"print(json.dumps({{k: getattr(m, 'get_' + k)() for k in {sorted(THELEN_DEFAULTS_33)!r}}}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120, check=True)
    theirs = json.loads(out.stdout.strip().splitlines()[-1])
    for k, v in THELEN_DEFAULTS_33.items():
        assert theirs[k] == pytest.approx(v, rel=1e-12), k
