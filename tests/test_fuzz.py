"""`netspec check` on randomly mutated bundled specs never raises, never prints a traceback, and
exits 0 or 2 (seeded and bounded here; `python scripts/fuzz_check.py --runs 10000` for a long run)."""

from __future__ import annotations

import sys

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
from fuzz_check import fuzz


def test_check_survives_mutated_specs():
    # 300 runs take about 12 s on an idle core; the budget is for a slow or shared machine (with a
    # sweep on both cores, 20 s gave 80 runs), and 100 runs are the least this test accepts
    out = fuzz(runs=300, seed=20261215, budget_s=60.0)
    assert out["runs"] >= 100
    assert not out["failures"], [(f["seed"], f["spec"], f["error"]) for f in out["failures"][:3]]
    assert out["exit_2"] > 0 and out["exit_0"] > 0  # mutants that break the spec, and some that do not
