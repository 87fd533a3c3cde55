"""MTU lengths, moment arms and body origins of the plant against OpenSim 4.6.

Random postures within the joint ranges (``--beyond`` widens the rotational ones: OpenSim clamps
a moving path point's coordinate to its range for the point's position, but not for the
derivative its moment arm and force use); OpenSim runs in a subprocess. Reports the errors of
the exact (spline-knee) geometry and of a pin knee fitted by least squares, which is what a
simulator without spline joints could represent.

    python scripts/geometry_parity.py [--json] [--postures N] [--beyond RAD]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.plant.geometry import fit_pin, geometry_function  # noqa: E402
from netspec.plant import PlantSpec, load_plant  # noqa: E402
from runtime.opensim_ref import run  # noqa: E402

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
MODEL = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"


def postures(plant: PlantSpec, n: int, seed: int = 0, beyond: float = 0.0) -> np.ndarray:
    """Random postures over the coordinates' ranges, widened by ``beyond`` (rad) for rotations."""
    rng = np.random.default_rng(seed)
    q = np.zeros((n, len(plant.coordinates)))
    for j, c in enumerate(plant.coordinates.values()):
        lo, hi = c.range
        if c.motion == "translational":
            lo, hi = max(lo, -1.0), min(hi, 1.5)
        else:
            lo, hi = lo - beyond, hi + beyond
        q[:, j] = c.default if c.locked else rng.uniform(lo, hi, n)
    return q


def compare(plant: PlantSpec, model: Path, n: int, beyond: float = 0.0) -> dict:
    q = postures(plant, n, beyond=beyond)
    ref = run({"task": "geometry", "model": str(model), "coordinates": list(plant.coordinates), "postures": q.tolist()})
    assert list(ref["muscles"]) == list(plant.muscles)
    bodies = [list(plant.bodies).index(b) for b in ref["bodies"]]
    out: dict = {"postures": n, "beyond_range_rad": beyond}
    pins = {c: fit_pin(plant, c) for c, j in plant.joints.items() if j.type == "custom"}
    out["pin_fit_max_origin_error_mm"] = {c: round(e * 1e3, 3) for c, (_, e) in pins.items()}
    for label, f in (("spline_knee", geometry_function(plant)), ("pin_knee", geometry_function(plant, {c: p for c, (p, _) in pins.items()}))):
        res = [f(qq) for qq in q]
        L = np.array([np.array(r[0]).ravel() for r in res])
        MA = np.array([np.array(r[1]) for r in res])
        origins = np.array([np.array(r[2]) for r in res])[:, bodies, :]
        out[label] = {
            "mtu_length_max_error_mm": float(np.abs(L - ref["lengths"]).max() * 1e3),
            "moment_arm_max_error_mm": float(np.abs(MA - ref["moment_arms"]).max() * 1e3),
            "body_origin_max_error_mm": float(np.abs(origins - ref["body_positions"]).max() * 1e3),
            "worst_muscle_length": str(ref["muscles"][np.abs(L - ref["lengths"]).max(axis=0).argmax()]),
        }
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--postures", type=int, default=300)
    ap.add_argument("--beyond", type=float, default=0.0,
                    help="widen every rotational range by this much (rad), to check the model past its ranges")
    args = ap.parse_args()
    if args.postures < 1 or not args.beyond >= 0:
        print("--postures must be at least 1 and --beyond not negative", file=sys.stderr)
        return 2
    out = compare(load_plant(PLANT), MODEL, args.postures, args.beyond)
    print(json.dumps(out, indent=None if args.json else 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
