"""Thelen 2003 muscles against OpenSim 4.6's Thelen2003Muscle (OpenSim in a subprocess).

1. Instantaneous: tendon force and fiber velocity at random (activation, fiber length, tendon
   strain) states of every muscle, the MTU length and speed taken from OpenSim itself.
2. Dynamic: each muscle on a prescribed MTU length trajectory (a 1.5 Hz, 1 cm oscillation)
   driven by a pulse train of full excitation steps (1.0 for 80 ms every 200 ms, 0.01 between)
   for 1 s, our 1 ms step (each scheme of ``muscle_step``, 1 to 16 substeps) against OpenSim's
   variable-step integration (accuracy 1e-10); the maximum and RMS tendon-force error of every
   muscle, in % of its Fmax (the left and right muscles are the same: the right ones are run).

OpenSim's own defaults differ from the paper's OpenSim 3.3 ones (Flen): the OpenSim side gets
the plant spec's values, so both sides run the same constants.

    python scripts/muscle_parity.py [--json] [--states N] [--muscle NAME ...] [--substeps N ...]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.plant.geometry import geometry_function  # noqa: E402
from compiler.plant.muscle import MUSCLE_SCHEMES, Thelen, muscle_step  # noqa: E402
from netspec.plant import PlantSpec, load_plant  # noqa: E402
from runtime.opensim_ref import run  # noqa: E402

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
MODEL = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"
PROPS = ("max_isometric_force", "optimal_fiber_length", "tendon_slack_length", "pennation_angle_at_optimal",
         "max_contraction_velocity", "activation_time_constant", "deactivation_time_constant", "FmaxTendonStrain",
         "FmaxMuscleStrain", "KshapeActive", "KshapePassive", "Af", "Flen", "fv_linear_extrap_threshold",
         "maximum_pennation_angle", "minimum_activation")


def state_parity(plant: PlantSpec, model: Path, n: int = 360, seed: int = 0) -> dict:
    rng = np.random.default_rng(seed)
    names, muscles = list(plant.coordinates), list(plant.muscles)
    geo = geometry_function(plant)
    samples = []
    for k in range(n):
        name = muscles[k % len(muscles)]
        m = plant.muscles[name]
        q = np.array([c.default if c.locked else rng.uniform(*c.range) for c in plant.coordinates.values()])
        q[names.index("pelvis_ty")] = rng.uniform(0.5, 1.5)
        lmt = float(geo(q)[0][muscles.index(name)])
        strain = rng.uniform(-0.005, 1.3 * m.FmaxTendonStrain)
        along = lmt - m.tendon_slack_length * (1 + strain)
        if along < 0.3 * m.optimal_fiber_length:  # that strain is out of reach in this posture
            along = rng.uniform(0.5, 1.5) * m.optimal_fiber_length
        lce = math.hypot(along, m.optimal_fiber_length * math.sin(m.pennation_angle_at_optimal))
        samples.append([name, float(rng.uniform(0.01, 1.0)), lce, q.tolist(), rng.uniform(-2, 2, len(names)).tolist()])
    overrides = {mn: {"Flen": plant.muscles[mn].Flen} for mn in muscles}
    ref = run({"task": "muscle_states", "model": str(model), "coordinates": names, "overrides": overrides, "samples": samples})["values"]
    force, velocity = [], []
    for (name, _, lce, _, _), row in zip(samples, ref, strict=True):
        m = plant.muscles[name]
        th = Thelen(m)
        lmt, act = row[0], row[2]
        force.append(abs(float(th.tendon_force(ca.DM(lce), ca.DM(lmt))) - row[4]) / m.max_isometric_force)
        velocity.append(abs(float(th.fiber_velocity(ca.DM(act), ca.DM(lce), ca.DM(lmt))) - row[5])
                        / (m.max_contraction_velocity * m.optimal_fiber_length))
    return {"states": n, "tendon_force_max_error_pct_fmax": float(np.max(force) * 100),
            "fiber_velocity_max_error_pct_vmax": float(np.max(velocity) * 100)}


def pulse_parity(plant: PlantSpec, muscle: str = "soleus_r", substeps: tuple[int, ...] = (1, 2, 4, 8, 16), dt: float = 0.001,
                 accuracy: float = 1e-10, schemes: tuple[str, ...] = MUSCLE_SCHEMES) -> dict:
    m = plant.muscles[muscle]
    t = np.arange(0.0, 1.0 + 1e-9, 0.01)
    nominal = m.tendon_slack_length + m.optimal_fiber_length * math.cos(m.pennation_angle_at_optimal)
    length = nominal + 0.01 * np.sin(2 * np.pi * 1.5 * t)
    excitation = np.where((t % 0.2) < 0.08, 1.0, 0.01)  # full steps: 80 ms pulses every 200 ms
    ref = run({"task": "muscle_pulse", "muscle": {k: getattr(m, k) for k in PROPS}, "times": t.tolist(),
               "length": length.tolist(), "excitation": excitation.tolist(), "dt": dt, "initial_activation": 0.01,
               "accuracy": accuracy})["values"]
    th = Thelen(m)
    a, lce, lmt, vmt, u = (ca.SX.sym(n) for n in ("a", "lce", "lmt", "vmt", "u"))
    out = {"muscle": muscle, "duration_s": 1.0, "dt": dt, "opensim_accuracy": accuracy}
    for scheme, sub in ((s, n) for s in schemes for n in substeps):
        an, ln = muscle_step(th, a, lce, lmt, vmt, u, dt, sub, scheme)
        f = ca.Function("f", [a, lce, lmt, vmt, u], [an, ln, th.tendon_force(ln, lmt + vmt * dt)])
        act, fib, forces = ref[0, 4], ref[0, 3], [ref[0, 2]]
        for k in range(len(ref) - 1):
            e = excitation[np.searchsorted(t, ref[k, 0] + 1e-12, side="right") - 1]
            act, fib, fk = (float(v) for v in f(act, fib, ref[k, 1], (ref[k + 1, 1] - ref[k, 1]) / dt, e))
            forces.append(fk)
        err = np.asarray(forces) - ref[:, 2]
        out[f"{scheme}_{sub}"] = {"rms_error_pct_fmax": float(np.sqrt(np.mean(err**2)) / m.max_isometric_force * 100),
                                  "max_error_pct_fmax": float(np.abs(err).max() / m.max_isometric_force * 100)}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--states", type=int, default=360)
    ap.add_argument("--muscle", nargs="*", help="muscles for the pulse train (default: every right-side muscle)")
    ap.add_argument("--substeps", nargs="*", type=int, default=[1, 2, 4, 8, 16])
    args = ap.parse_args()
    plant = load_plant(PLANT)
    muscles = args.muscle or [m for m in plant.muscles if m.endswith("_r")]
    pulses = [pulse_parity(plant, m, tuple(args.substeps)) for m in muscles]
    worst = {f"{c}_{s}": max(p[f"{c}_{s}"]["max_error_pct_fmax"] for p in pulses) for c in MUSCLE_SCHEMES for s in args.substeps}
    out = {"instantaneous": state_parity(plant, MODEL, args.states), "pulse_train": pulses,
           "pulse_train_worst_max_error_pct_fmax": worst}
    print(json.dumps(out, indent=None if args.json else 2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
