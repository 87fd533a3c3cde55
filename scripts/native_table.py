"""A run's figures side by side with the native replay of spinal.par (the paper's SCONE fork on
OpenSim 3.3, as the exact-plant issue records it), term by term.

Give one or more ``netspec simulate`` output folders (each with ``summary.json`` and
``trajectories.npz``); every figure is computed the way the record states it: the objective and
its terms, the gait measure's step velocity and steps, the effort's total over the distance, the
limit and head terms (unweighted), the pelvis height range, the stance fraction per side (ground
force above 0.1 body weight), the peak vertical ground force per side (body weights), the right
knee's range and the pelvis tilt's range (deg).

    python scripts/native_table.py RUN_DIR [RUN_DIR ...] [--json]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from netspec.plant import load_plant  # noqa: E402

#: the native replay's figures (issue 10: spinal.par on simgait/SCONE 58ea6876, OpenSim 3.3)
NATIVE = {
    "objective": 17.2411, "gait_term": 0.14253, "step_velocity_m_s": 1.16636, "steps": 16, "distance_m": 11.57,
    "effort_total": 2550.36, "squared_activation_cot": 0.00376, "ankle_limits": 0.0028, "knee_limits": 0.0091,
    "hip_limits": 0.0, "head_y": 0.0156, "head_x": 0.1479, "pelvis_height_m": [0.856, 0.918], "stance_fraction_left": 0.548,
    "stance_fraction_right": 0.602, "peak_vgrf_left_bw": 1.25, "peak_vgrf_right_bw": 1.41, "knee_r_range_deg": [-72.5, 2.2],
    "pelvis_tilt_range_deg": [-11.9, -5.7], "fell": False,
}


def figures(run: Path) -> dict:
    s = json.loads((run / "summary.json").read_text())
    tr = np.load(run / "trajectories.npz")
    plant = load_plant(ROOT / "specs" / "plants" / "gait9dof18musc.yaml")
    bw = plant.mass * abs(plant.gravity[1])
    names = [str(n) for n in tr["coordinates"]]
    q, grf = tr["q"], tr["grf"]
    terms = s["measures"]["terms"]
    r = lambda v, k=4: round(float(v), k)  # noqa: E731
    return {
        "run": str(run), "backend": s["backend"], "objective": r(s["measures"]["objective"]),
        "gait_term": r(terms["Gait"]["result"], 5), "step_velocity_m_s": r(terms["Gait"]["speed"], 5),
        "steps": terms["Gait"]["steps"], "distance_m": r(terms["Effort"]["distance"], 2),
        "effort_total": r(terms["Effort"]["total"], 2), "squared_activation_cot": r(terms["SquaredActivation"]["result"], 5),
        "ankle_limits": r(terms["AnkleLimits"]["result"]), "knee_limits": r(terms["KneeLimits"]["result"]),
        "hip_limits": r(terms["HipLimits"]["result"]), "head_y": r(terms["HeadStabilityY"]["result"]),
        "head_x": r(terms["HeadStabilityX"]["result"]),
        "pelvis_height_m": [r(q[:, names.index("pelvis_ty")].min(), 3), r(q[:, names.index("pelvis_ty")].max(), 3)],
        "stance_fraction_left": r(np.mean(grf[:, 3] > 0.1 * bw), 3), "stance_fraction_right": r(np.mean(grf[:, 1] > 0.1 * bw), 3),
        "peak_vgrf_left_bw": r(grf[:, 3].max() / bw, 2), "peak_vgrf_right_bw": r(grf[:, 1].max() / bw, 2),
        "knee_r_range_deg": [r(np.degrees(q[:, names.index("knee_angle_r")].min()), 1),
                             r(np.degrees(q[:, names.index("knee_angle_r")].max()), 1)],
        "pelvis_tilt_range_deg": [r(np.degrees(q[:, names.index("pelvis_tilt")].min()), 1),
                                  r(np.degrees(q[:, names.index("pelvis_tilt")].max()), 1)],
        "fell": s["fell"],
    }


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", type=Path)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    for run in args.runs:
        if not (run / "summary.json").exists() or not (run / "trajectories.npz").exists():
            print(f"{run}: not a netspec simulate output folder (summary.json and trajectories.npz)", file=sys.stderr)
            return 2
    rows = [figures(run) for run in args.runs]
    if args.json:
        print(json.dumps({"native": NATIVE, "runs": rows}))
        return 0
    print("| quantity | native replay | " + " | ".join(f"{Path(r['run']).name} ({r['backend']})" for r in rows) + " |")
    print("|---" * (2 + len(rows)) + "|")
    for k, v in NATIVE.items():
        print(f"| {k} | {v} | " + " | ".join(str(r[k]) for r in rows) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
