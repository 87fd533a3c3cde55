"""The whole model's state derivative against OpenSim 4.6's, at random states (in a subprocess).

Everything acting at once: the skeleton's dynamics (the spline-knee Lagrangian, which the
PyBullet skeleton reproduces: tests/test_plant.py), the 18 muscles' tendon forces through their
paths, Hunt-Crossley contact (Simbody's visit order) and the coordinate limit forces. States:
postures with the feet near and in the ground (ankles past their limits), random speeds up to
``--max-speed``, random activations and fiber lengths around each muscle's equilibrium. Compares
every coordinate's acceleration (relative to the state's largest) and every fiber velocity (in
optimal lengths per second).

    python scripts/derivative_parity.py [--json] [--states N] [--max-speed V]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.plant.contact import contact_generalized_forces, limit_generalized_forces  # noqa: E402
from compiler.plant.dynamics import lagrangian  # noqa: E402
from compiler.plant.geometry import Kinematics, force_jacobian, mtu_length  # noqa: E402
from compiler.plant.muscle import Thelen  # noqa: E402
from netspec.plant import PlantSpec, load_plant  # noqa: E402
from runtime.opensim_ref import run  # noqa: E402

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
MODEL = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"


def derivative_function(plant: PlantSpec) -> ca.Function:
    """``(q, u, activation, fiber_length) -> (udot over the free coordinates' order, fiber velocity)``."""
    names, muscles = list(plant.coordinates), list(plant.muscles)
    q, u = ca.SX.sym("q", len(names)), ca.SX.sym("u", len(names))
    a, lce = ca.SX.sym("a", len(muscles)), ca.SX.sym("lce", len(muscles))
    kin = Kinematics(plant, q)
    lengths = ca.vertcat(*(mtu_length(kin, m) for m in muscles))
    ths = [Thelen(plant.muscles[m]) for m in muscles]
    forces = ca.vertcat(*(th.tendon_force(lce[k], lengths[k]) for k, th in enumerate(ths)))
    vce = ca.vertcat(*(th.fiber_velocity(a[k], lce[k], lengths[k]) for k, th in enumerate(ths)))
    tau = -ca.mtimes(force_jacobian(kin, muscles).T, forces)
    tau = tau + contact_generalized_forces(plant, kin, u)[0] + limit_generalized_forces(plant, kin, u)
    M, rhs = lagrangian(kin, u, tau)
    free = [i for i, c in enumerate(plant.coordinates.values()) if not c.locked]
    udot = ca.solve(M[free, free], rhs[free])
    return ca.Function("derivative", [q, u, a, lce], [udot, vce])


def compare(plant: PlantSpec, model: Path, n: int = 200, seed: int = 0, max_speed: float = 5.0) -> dict:
    rng = np.random.default_rng(seed)
    names, muscles = list(plant.coordinates), list(plant.muscles)
    f = derivative_function(plant)
    kin_q = ca.SX.sym("q", len(names))
    kin = Kinematics(plant, kin_q)
    lmt = ca.Function("lmt", [kin_q], [ca.vertcat(*(mtu_length(kin, m) for m in muscles))])
    samples = []
    for _ in range(n):
        q = np.array([c.default if c.locked else rng.uniform(*c.range) for c in plant.coordinates.values()])
        q[names.index("pelvis_tilt")] = rng.uniform(-0.3, 0.3)
        for side in "rl":
            q[names.index(f"hip_flexion_{side}")] = rng.uniform(-0.4, 0.8)
            q[names.index(f"knee_angle_{side}")] = rng.uniform(-2.4, 0.35)  # past the range, both ends
            q[names.index(f"ankle_angle_{side}")] = rng.uniform(-0.9, 0.5)
        q[names.index("pelvis_ty")] = rng.uniform(0.86, 0.97)
        u = np.where([c.locked for c in plant.coordinates.values()], 0.0, rng.uniform(-max_speed, max_speed, len(names)))
        act = rng.uniform(0.01, 1.0, len(muscles))
        lengths = np.array(lmt(q)).ravel()
        lce = []
        for k, m in enumerate(muscles):  # fiber lengths whose tendons carry 0-1.2 Fmax
            mu = plant.muscles[m]
            strain = rng.uniform(-0.005, 0.045)
            tl = mu.tendon_slack_length * (1.0 + strain)
            along = max(lengths[k] - tl, 0.3 * mu.optimal_fiber_length)
            h = mu.optimal_fiber_length * np.sin(mu.pennation_angle_at_optimal)
            lce.append(float(np.sqrt(along**2 + h**2)))
        samples.append([q.tolist(), u.tolist(), act.tolist(), lce])
    ref = run({"task": "derivatives", "model": str(model), "coordinates": names, "samples": samples,
               "overrides": {m: {"Flen": plant.muscles[m].Flen} for m in plant.muscles}})
    if list(ref["muscles"]) != muscles:
        raise RuntimeError("the model's muscle order differs from the plant spec's")
    free = [i for i, c in enumerate(plant.coordinates.values()) if not c.locked]
    acc_err, vce_err = [], []
    for (q, u, act, lce), udot, vce in zip(samples, ref["udot"], ref["fiber_velocity"], strict=True):
        ours_udot, ours_vce = (np.array(v).ravel() for v in f(q, u, act, lce))
        acc_err.append(np.abs(ours_udot - udot[free]).max() / max(1.0, np.abs(udot[free]).max()))
        lopt = np.array([plant.muscles[m].optimal_fiber_length for m in muscles])
        vce_err.append(np.abs((ours_vce - vce) / lopt).max())
    return {"states": n, "max_speed": max_speed,
            "acceleration_max_relative_error": float(np.max(acc_err)),
            "acceleration_p99_relative_error": float(np.percentile(acc_err, 99)),
            "fiber_velocity_max_error_lopt_per_s": float(np.max(vce_err)),
            "largest_acceleration": float(np.abs(ref["udot"]).max())}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--states", type=int, default=200)
    ap.add_argument("--max-speed", type=float, default=5.0)
    args = ap.parse_args()
    if args.states < 1 or not args.max_speed > 0:
        print("--states must be at least 1 and --max-speed positive", file=sys.stderr)
        return 2
    print(json.dumps(compare(load_plant(PLANT), MODEL, args.states, max_speed=args.max_speed), indent=None if args.json else 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
