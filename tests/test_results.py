"""Every committed result replays as its replay summary says: a change to the plant, the network
or the measures that moves a committed gait is caught here (and its replay summary regenerated
with ``netspec simulate``, saying what changed in the commit)."""

from __future__ import annotations

import importlib.util
import json

import pytest
from conftest import MODEL, ROOT

from compiler.scone_par import apply, read_params
from runtime.closed_loop import ClosedLoop

#: the mimic stage's reference is regenerated on first use (its scenario's generate:), never stored
SUMMARIES = sorted((ROOT / "results").rglob("*replay*.json"))


def replay(summary: dict) -> tuple:
    loop = ClosedLoop(ROOT / summary["scenario"], backend=summary["backend"])
    try:
        r = loop.run(apply(loop.table, read_params(ROOT / summary["params"]), removed=loop.circuit.removed),
                     summary["requested_duration"])
        return r, loop.gait(r).speed, float(loop.score(r).objective)
    finally:
        loop.close()


@pytest.mark.parametrize("path", SUMMARIES, ids=[str(p.relative_to(ROOT / "results")) for p in SUMMARIES])
def test_a_committed_result_replays_as_recorded(path):
    s = json.loads(path.read_text())
    if s["backend"] == "opensim" and (importlib.util.find_spec("opensim") is None or not MODEL.exists()):
        pytest.skip("the OpenSim referee needs opensim and the paper's model (../shared/reference)")
    r, speed, objective = replay(s)
    assert r.fell == s["fell"] and r.failed is None
    if s["backend"] in ("pybullet", "compiled"):
        # our own plant: on the machine that recorded it, the same digits (scripts/replay_table.py
        # checks that before and after a change); on another, its C library rounds exp and pow in
        # the last bit and a 10 s walk amplifies that to about 1e-3 (measured: at most 7e-4 in the
        # objective, 8e-4 m/s in the speed, between two of our machines), well below what a
        # change to the model moves (docs/fidelity.md: 3e-3 m/s and 0.5 % for the smallest)
        assert objective == pytest.approx(s["measures"]["objective"], rel=2e-3)
        assert speed == pytest.approx(s["speed"], abs=2e-3)
    else:  # another library's integrator: the walk, not the digits
        assert objective == pytest.approx(s["measures"]["objective"], rel=0.02)
        assert speed == pytest.approx(s["speed"], abs=0.02)

