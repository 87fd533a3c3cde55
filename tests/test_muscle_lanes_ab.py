"""`scripts/muscle_lanes_ab.py`: the muscles' step written as lane code from CasADi's instruction
lists equals CasADi's own scalar code to the bit, at two scenarios' plants and step settings
(`dirusso2023_native`: two muscle steps per 0.25 ms skeleton substep; `dirusso2023_stability`:
one per 1 ms control step, the Flen 1.8 plant)."""

from __future__ import annotations

import json
import shutil

import pytest
from conftest import ROOT, load_script

pytestmark = pytest.mark.skipif(shutil.which("gcc") is None, reason="needs gcc")


@pytest.mark.parametrize("scenario", ["dirusso2023_native.yaml", "dirusso2023_stability.yaml"])
def test_the_lanes_equal_casadis_code_to_the_bit(scenario, capsys):
    path = ROOT / "specs" / "scenarios" / scenario
    assert load_script("muscle_lanes_ab").main(["--scenario", str(path), "--states", "40", "--calls", "10",
                                                "--repeats", "1", "--json"]) == 0
    got = json.loads(capsys.readouterr().out)
    assert got["groups_not_equal_to_the_bit"] == 0 and got["states_checked"] == 40
    assert sorted(m for g in got["groups"] for m in g) == sorted(got["instructions_per_muscle"])  # each muscle once
    assert len(got["groups"]) < len(got["instructions_per_muscle"])  # muscles do share lanes


def test_it_refuses_a_bad_option_or_scenario(tmp_path, capsys):
    script = load_script("muscle_lanes_ab")
    assert script.main(["--states", "0"]) == 2
    assert "--states 0" in capsys.readouterr().err
    bad = tmp_path / "bad.yaml"
    bad.write_text("netspec: 1\nkind: scenario\nname: bad\nnetwork: nowhere.yaml\n")
    assert script.main(["--scenario", str(bad)]) == 2
    assert "bad.yaml" in capsys.readouterr().err
