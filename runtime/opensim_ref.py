"""Run :mod:`runtime.opensim_worker` in a subprocess and read its arrays (netspec side)."""

from __future__ import annotations

import importlib.util
import json
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def opensim_available() -> bool:
    """Whether the ``opensim`` package is installed (checked without importing it here)."""
    return importlib.util.find_spec("opensim") is not None


def run(request: dict, timeout: float = 600.0) -> dict[str, np.ndarray]:
    """Send ``request`` to an OpenSim worker process; returns its arrays."""
    with tempfile.TemporaryDirectory() as tmp:
        req, out = Path(tmp) / "request.json", Path(tmp) / "out.npz"
        req.write_text(json.dumps(request))
        res = subprocess.run([sys.executable, "-m", "runtime.opensim_worker", str(req), str(out)],
                             cwd=ROOT, capture_output=True, text=True, timeout=timeout, stdin=subprocess.DEVNULL)
        if res.returncode != 0:
            raise RuntimeError(f"OpenSim worker failed ({res.returncode}):\n{res.stderr[-3000:]}")
        with np.load(out, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}
