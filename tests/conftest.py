"""Shared paths and fixtures."""

from __future__ import annotations

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SPECS = ROOT / "specs"
PAPER_SPEC = SPECS / "networks" / "dirusso2023.yaml"
REFERENCE = ROOT.parent / "shared" / "reference" / "dirusso2023"
INIT = REFERENCE / "import" / "initializations"
#: the paper's OpenSim model (the referee's plant)
MODEL = REFERENCE / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"


def reference_file(path: Path) -> Path:
    """A file of the paper's repository (in ../shared); skip when this checkout has none."""
    if not path.exists():
        pytest.skip(f"reference data not available: {path}")
    return path


@pytest.fixture(scope="session")
def paper_circuit():
    from compiler import compile_spec

    return compile_spec(PAPER_SPEC)
