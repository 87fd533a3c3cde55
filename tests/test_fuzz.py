"""`netspec check` on randomly mutated bundled specs never raises, never prints a traceback, and
exits 0 or 2 (seeded and bounded here; `python scripts/fuzz_check.py --runs 10000` for a long run)."""

from __future__ import annotations

import sys

from conftest import ROOT

sys.path.insert(0, str(ROOT / "scripts"))
from fuzz_check import fuzz


def test_check_survives_mutated_specs():
    out = fuzz(runs=300, seed=20261215, budget_s=20.0)
    assert out["runs"] >= 100  # the budget is for slow machines, not the usual case
    assert not out["failures"], [(f["seed"], f["spec"], f["error"]) for f in out["failures"][:3]]
    assert out["exit_2"] > 0 and out["exit_0"] > 0  # mutants that break the spec, and some that do not
