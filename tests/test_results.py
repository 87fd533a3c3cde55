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
    if s["backend"] in ("pybullet", "compiled"):  # our own compiled plant: the same numbers (to what another CPU may round)
        assert objective == pytest.approx(s["measures"]["objective"], rel=1e-4)
        assert speed == pytest.approx(s["speed"], abs=1e-4)
    else:  # another library's integrator: the walk, not the digits
        assert objective == pytest.approx(s["measures"]["objective"], rel=0.02)
        assert speed == pytest.approx(s["speed"], abs=0.02)

