"""The whole model released from the paper's initial state with minimal excitation: our plant
(PyBullet skeleton with the exact knee, compiled muscles, contact and limits) against OpenSim 4.6's
forward simulation of the same .osim (variable-step, accuracy 1e-6 unless ``--accuracy``), both
starting from OpenSim's equilibrated fiber lengths. Reports every coordinate's largest deviation
and its deviation at the end; ``--plant-substeps`` and ``--muscle-substeps`` set our steps.

    python scripts/release_parity.py [--json] [--duration S] [--accuracy A] [--plant-substeps N] [--muscle-substeps N]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

sys.path.insert(0, str(ROOT / "scripts"))

from step_size_table import opensim, ours  # noqa: E402

from netspec.plant import load_plant  # noqa: E402
from runtime.initial_state import read_sto  # noqa: E402

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
REF = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import"
STO = REF / "initializations" / "f0918_init_walk_20170205.sto"


def compare(duration: float = 0.5, plant_substeps: int = 2, accuracy: float = 1e-6, muscle_substeps: int = 4,
            engine: str = "pybullet", muscle_forces: str = "held") -> dict:
    """The release at 1 ms control steps, both plants from OpenSim's equilibrated fibers (the
    runs themselves are :mod:`step_size_table`'s)."""
    plant = load_plant(PLANT)
    names = list(plant.coordinates)
    q0, u0 = read_sto(STO, plant)
    case = {"q0": q0, "u0": u0, "activation": 0.01}  # pelvis as in the file: no initial load
    ref, osim_s = opensim(case, names, plant, duration, "RungeKuttaMerson", accuracy, None)
    ours_q, ours_s = ours(case, plant, duration, ref["fiber_lengths"], plant_substeps, muscle_substeps, "trapezoidal", False,
                          engine, muscle_forces)
    dev = np.abs(ours_q - ref["q"])
    out = {"engine": engine, "muscle_forces": muscle_forces, "duration_s": duration, "plant_substeps": plant_substeps, "muscle_substeps": muscle_substeps,
           "opensim_accuracy": accuracy, "opensim_wall_s": round(osim_s, 3), "ours_wall_s": round(ours_s, 3),
           "max_deviation": {}, "deviation_at_end": {}}
    for j, n in enumerate(names):
        unit, scale = ("deg", 180 / np.pi) if plant.coordinates[n].motion == "rotational" else ("mm", 1000.0)
        out["max_deviation"][n] = f"{dev[:, j].max() * scale:.2f} {unit}"
        out["deviation_at_end"][n] = f"{dev[-1, j] * scale:.2f} {unit}"
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--duration", type=float, default=0.5)
    ap.add_argument("--plant-substeps", type=int, default=2)
    ap.add_argument("--muscle-substeps", type=int, default=4)
    ap.add_argument("--accuracy", type=float, default=1e-6)
    ap.add_argument("--engine", choices=["pybullet", "compiled"], default="pybullet",
                    help="the skeleton: PyBullet's, or the compiled backend's")
    ap.add_argument("--muscle-forces", choices=["held", "substep"], default="held",
                    help="the muscles stepped once per control step (held) or with each skeleton substep")
    args = ap.parse_args()
    out = compare(args.duration, plant_substeps=args.plant_substeps, accuracy=args.accuracy, muscle_substeps=args.muscle_substeps,
                  engine=args.engine, muscle_forces=args.muscle_forces)
    print(json.dumps(out, indent=None if args.json else 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
