"""Wall time of the plant alone (constant excitations) against OpenSim 4.6, in one run.

Both start from the paper's initial state (pelvis lowered to the 0.5 BW initial load) with all
excitations constant; ours is the PyBullet skeleton with the compiled muscle, contact and limit
step at 1 ms; OpenSim integrates the same .osim with its default variable-step integrator
(accuracy 1e-3, as SCONE's settings) in a subprocess. Goal (issue 4): at least 15x faster.

    python benchmarks/plant_speed.py [--json] [--duration S] [--excitation U]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from netspec.plant import load_plant  # noqa: E402
from runtime.backends.pybullet import PlantSimulator  # noqa: E402
from runtime.initial_state import read_sto, set_initial_load  # noqa: E402
from runtime.opensim_ref import run  # noqa: E402

REF = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--excitation", type=float, default=0.05)
    ap.add_argument("--accuracy", type=float, default=1e-3)
    args = ap.parse_args()
    plant = load_plant(ROOT / "specs" / "plants" / "gait9dof18musc.yaml")
    names = list(plant.coordinates)
    q0, u0 = read_sto(REF / "initializations" / "f0918_init_walk_20170205.sto", plant)
    q0 = set_initial_load(plant, q0, u0, 0.5)
    dt = 0.001
    steps = int(round(args.duration / dt))
    with tempfile.TemporaryDirectory() as cache:
        t0 = time.perf_counter()
        sim = PlantSimulator(plant, dt, cache=Path(cache))
        setup = time.perf_counter() - t0
        sim.reset(q0, u0, args.excitation)
        sim.excitation[:] = args.excitation
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step()
        ours = time.perf_counter() - t0
        final = sim.bullet.read()[0].copy()
        sim.close()
    t0 = time.perf_counter()
    ref = run({"task": "forward", "model": str(REF / "models" / "gait9dof18musc_Thelen_20170320.osim"), "coordinates": names,
               "q0": q0.tolist(), "u0": u0.tolist(), "excitation": args.excitation, "activation": args.excitation,
               "dt": 0.01, "duration": args.duration, "accuracy": args.accuracy,
               "overrides": {m: {"Flen": plant.muscles[m].Flen} for m in plant.muscles}}, timeout=3600)
    osim = time.perf_counter() - t0
    out = {
        "duration_s": args.duration, "excitation": args.excitation,
        "ours_wall_s": round(ours, 3), "ours_setup_s (lower + build)": round(setup, 3),
        "ours_step_us": round(ours / steps * 1e6, 1), "ours_realtime_factor": round(args.duration / ours, 1),
        "opensim_wall_s (subprocess, incl. load)": round(osim, 2), "opensim_accuracy": args.accuracy,
        "speedup": round(osim / ours, 1), "goal_speedup_min": 15.0, "meets_goal": bool(osim / ours >= 15.0),
        "final_pelvis_height_ours_m": round(float(final[names.index("pelvis_ty")]), 3),
        "final_pelvis_height_opensim_m": round(float(np.asarray(ref["q"])[-1, names.index("pelvis_ty")]), 3),
    }
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
