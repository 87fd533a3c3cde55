"""Foot contact and joint limit forces against OpenSim 4.6 (in a subprocess).

Random postures with the feet near and in the ground (ankles to 52 deg of plantar flexion, past
its limit) and random speeds up to ``--max-speed`` (rad/s, m/s; feet strike and lift off at
several m/s); compares, per contact body, the ground force (x, y) and its moment about the body
origin, and every coordinate limit force. Forces of a body's spheres are summed (OpenSim reports
each body's total once per geometry). Also counts the states where Simbody's visit order matters
(a contact separating fast enough to end its Hunt-Crossley force's visit, switching off the
contacts after it: the plant's ``separation: simbody``), by comparing with ``per_contact``.

    python scripts/contact_parity.py [--json] [--states N] [--max-speed V]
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

from compiler.plant.contact import limit_generalized_forces, sphere_forces  # noqa: E402
from compiler.plant.geometry import Kinematics  # noqa: E402
from netspec.plant import ContactSphere, PlantSpec, load_plant  # noqa: E402
from runtime.opensim_ref import run  # noqa: E402

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
MODEL = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"


def body_wrenches(plant: PlantSpec) -> ca.Function:
    names = list(plant.coordinates)
    q, u = ca.SX.sym("q", len(names)), ca.SX.sym("u", len(names))
    kin = Kinematics(plant, q)
    per_body: dict[str, ca.SX] = {}
    for _, sph, f, point in sphere_forces(plant, kin, u):
        r = point - kin.frames[sph.body].o
        w = ca.vertcat(f[0], f[1], r[0] * f[1] - r[1] * f[0])
        per_body[sph.body] = per_body.get(sph.body, ca.SX.zeros(3)) + w
    return ca.Function("w", [q, u], [ca.horzcat(*per_body.values()).T, limit_generalized_forces(plant, kin, u)]), list(per_body)


def depths(plant: PlantSpec) -> ca.Function:
    q = ca.SX.sym("q", len(plant.coordinates))
    kin = Kinematics(plant, q)
    spheres = [g for g in plant.contact_geometry.values() if isinstance(g, ContactSphere)]
    return ca.Function("d", [q], [ca.vertcat(*[(g.radius - kin.frames[g.body].point(list(g.location))[1]) / g.radius for g in spheres])])


def compare(plant: PlantSpec, model: Path, n: int = 300, seed: int = 0, max_speed: float = 10.0) -> dict:
    """Postures where no sphere sinks deeper than its radius: Simbody drops a contact once the
    sphere's centre is below the ground (we keep pushing it out); walking stays far from that."""
    rng = np.random.default_rng(seed)
    names = list(plant.coordinates)
    relative_depth = depths(plant)
    samples = []
    while len(samples) < n:
        q = np.array([c.default if c.locked else rng.uniform(*c.range) for c in plant.coordinates.values()])
        q[names.index("pelvis_tilt")] = rng.uniform(-0.3, 0.3)
        for side in "rl":  # feet roughly under the body, so that some touch
            q[names.index(f"hip_flexion_{side}")] = rng.uniform(-0.4, 0.6)
            q[names.index(f"knee_angle_{side}")] = rng.uniform(-0.8, 0.0)
            q[names.index(f"ankle_angle_{side}")] = rng.uniform(-0.9, 0.5)
        q[names.index("pelvis_ty")] = rng.uniform(0.85, 0.97)
        if float(np.max(np.array(relative_depth(q)))) >= 1.0:
            continue
        samples.append([q.tolist(), rng.uniform(-max_speed, max_speed, len(names)).tolist()])
    ref = run({"task": "plant_forces", "model": str(model), "coordinates": names, "samples": samples})
    f, bodies = body_wrenches(plant)
    each = plant.model_copy(update={"contact_forces": {k: hc.model_copy(update={"separation": "per_contact"})
                                                       for k, hc in plant.contact_forces.items()}})
    f_each, _ = body_wrenches(each)
    rule_acts = sum(bool(np.abs(np.array(f(q, u)[0]) - np.array(f_each(q, u)[0])).max() > 1e-9) for q, u in samples)
    order = [bodies.index(b) for b in ref["bodies"]]
    limits = [names.index(plant.limit_forces[name].coordinate) for name in ref["limits"]]
    force_err, moment_err, limit_err, peak = [], [], [], 0.0
    for (q, u), bf, lv in zip(samples, ref["body_forces"], ref["limit_values"], strict=True):
        w, tl = (np.array(v) for v in f(q, u))
        w = w[order]
        peak = max(peak, float(np.abs(bf[:, 1]).max()))
        force_err.append(np.abs(w[:, :2] - bf[:, :2]).max() / max(1.0, np.abs(bf[:, :2]).max()))
        moment_err.append(np.abs(w[:, 2] - bf[:, 2]).max())
        limit_err.append(np.abs(tl.ravel()[limits] - lv).max())
    contact_states = int(sum(np.abs(b[:, 1]).max() > 1e-9 for b in ref["body_forces"]))
    return {"states": n, "max_speed": max_speed, "states_in_contact": contact_states, "peak_normal_force_N": peak,
            "states_where_simbodys_visit_order_acts": int(rule_acts),
            "contact_force_max_relative_error": float(np.max(force_err)),
            "contact_force_p99_relative_error": float(np.percentile(force_err, 99)),
            "states_off_by_more_than_1pct": int(np.sum(np.asarray(force_err) > 0.01)),
            "contact_moment_max_error_Nm": float(np.max(moment_err)),
            "limit_force_max_error_Nm": float(np.max(limit_err))}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--states", type=int, default=300)
    ap.add_argument("--max-speed", type=float, default=10.0, help="largest coordinate speed sampled (default 10)")
    args = ap.parse_args()
    if args.states < 1 or not args.max_speed > 0:
        print("--states must be at least 1 and --max-speed positive", file=sys.stderr)
        return 2
    print(json.dumps(compare(load_plant(PLANT), MODEL, args.states, max_speed=args.max_speed), indent=None if args.json else 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
