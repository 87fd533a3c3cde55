"""Open-loop error of the whole model against step size, ours and OpenSim's own, in one run.

Two cases, 0.5 s each unless ``--duration``, both plants from the same state and OpenSim's
equilibrated fiber lengths (at the initial speeds):

- ``release``: the paper's initial state (`f0918_init_walk_20170205.sto`, no offsets) with the
  pelvis lowered until the feet carry 0.5 BW on the exact kinematics (the paper's initial load),
  every excitation 0.01 (the issue's release);
- ``closed_loop``: the excitations a walking closed loop produced (``dirusso2023_native`` with
  ``specs/params/spinall_good_ankle_perturbations.par`` in PyBullet, which walks 10 s on both
  backends), held over each 1 ms control step, played open loop from that run's start (its state
  offsets, its SCONE initial load and its initial activations).

The reference is OpenSim 4.6 with RungeKuttaMerson at accuracy 1e-10. Rows: our plant with the
skeleton stepped at 1, 0.5 (the scenarios' setting), 0.25 and 0.125 ms (4 trapezoidal muscle
substeps per 1 ms), our plant before 2026-12-15 (pin knee, one Euler muscle step), the compiled
backend's skeleton (its Lagrangian, semi-implicit Euler) at 1, 0.5 and 0.25 ms, both plants with
the muscles stepped with each skeleton substep (``muscle_forces: substep``) at 0.5 and 0.25 ms, and OpenSim's
own integrators: SemiExplicitEuler2 at accuracy 1e-3 with steps of at most 1 ms (the paper's
setting), at 1e-5, and RungeKuttaMerson at 1e-3 and 1e-6. Each row gives the largest pelvis-height
and largest joint-angle difference over the run (and which coordinate), and every coordinate's.

    python scripts/step_size_table.py [--json] [--duration S] [--case release|closed_loop|both]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.plant.step import default_pins  # noqa: E402
from compiler.scone_par import apply, read_params  # noqa: E402
from netspec.plant import load_plant  # noqa: E402
from runtime.backends.compiled import CompiledPlantSimulator  # noqa: E402
from runtime.backends.pybullet import PlantSimulator  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402
from runtime.initial_state import read_sto, set_initial_load  # noqa: E402
from runtime.opensim_ref import run  # noqa: E402

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
REF = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import"
MODEL = REF / "models" / "gait9dof18musc_Thelen_20170320.osim"
STO = ROOT / "specs" / "initial_states" / "f0918_init_walk_20170205.sto"
SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"
PARAMS = ROOT / "specs" / "params" / "spinall_good_ankle_perturbations.par"
DT = 0.001

OURS = {  # name: (plant_substeps, muscle_substeps, scheme, pinned, engine, muscle_forces)
    "ours, skeleton 1 ms": (1, 4, "trapezoidal", False, "pybullet", "held"),
    "ours, skeleton 0.5 ms (the scenarios')": (2, 4, "trapezoidal", False, "pybullet", "held"),
    "ours, skeleton 0.25 ms": (4, 4, "trapezoidal", False, "pybullet", "held"),
    "ours, skeleton 0.125 ms": (8, 4, "trapezoidal", False, "pybullet", "held"),
    "ours before 2026-12-15 (pin, 1 Euler muscle step), 0.5 ms": (2, 1, "euler", True, "pybullet", "held"),
    "ours, muscles with each substep, 0.5 ms": (2, 4, "trapezoidal", False, "pybullet", "substep"),
    "ours, muscles with each substep, 0.25 ms": (4, 4, "trapezoidal", False, "pybullet", "substep"),
    "compiled, skeleton 1 ms": (1, 4, "trapezoidal", False, "compiled", "held"),
    "compiled, skeleton 0.5 ms (the scenarios')": (2, 4, "trapezoidal", False, "compiled", "held"),
    "compiled, skeleton 0.25 ms": (4, 4, "trapezoidal", False, "compiled", "held"),
    "compiled, muscles with each substep, 0.5 ms": (2, 4, "trapezoidal", False, "compiled", "substep"),
    "compiled, muscles with each substep, 0.25 ms": (4, 4, "trapezoidal", False, "compiled", "substep"),
}
#: the open-loop plant of each engine (the PyBullet skeleton, or the compiled one)
SIMULATORS = {"pybullet": PlantSimulator, "compiled": CompiledPlantSimulator}
OPENSIM = {  # name: (integrator, accuracy, max step)
    "OpenSim SemiExplicitEuler2 1e-3, h <= 1 ms (the paper's)": ("SemiExplicitEuler2", 1e-3, DT),
    "OpenSim SemiExplicitEuler2 1e-5, h <= 1 ms": ("SemiExplicitEuler2", 1e-5, DT),
    "OpenSim RungeKuttaMerson 1e-3": ("RungeKuttaMerson", 1e-3, None),
    "OpenSim RungeKuttaMerson 1e-6": ("RungeKuttaMerson", 1e-6, None),
}


def closed_loop_case(duration: float) -> dict:
    """The start and the held excitations (plant order) of a walking closed loop."""
    loop = ClosedLoop(SCENARIO)
    try:
        table = apply(loop.table, read_params(PARAMS), removed=loop.circuit.removed)
        r = loop.run(table, duration, stop_on_fall=False)
        _, u0 = loop.initial_state(table)
    finally:
        loop.close()
    if r.fell or r.failed:
        raise RuntimeError(f"the closed loop that gives the excitations did not walk ({r.fall_time}, {r.failed})")
    plant_muscles = list(loop.plant.muscles)
    order = [loop.layout.muscles.index(m) for m in plant_muscles]
    return {"q0": np.array(r.info["q0"]), "u0": u0, "activation": r.activation[0],
            "excitation": r.excitation[:, order], "fiber_length": r.fiber_length[0]}


def held_table(exc: np.ndarray, muscles: list[str]) -> dict:
    """OpenSim's piecewise-linear controls that hold each control step's excitation (1 us ramps)."""
    t = np.arange(len(exc)) * DT
    times = np.ravel(np.column_stack([t, t + DT - 1e-6]))
    return {"times": times.tolist(), "values": {m: np.repeat(exc[:, k], 2).tolist() for k, m in enumerate(muscles)}}


def opensim(case: dict, names: list[str], plant, duration: float, integrator: str, accuracy: float,  # noqa: ANN001
            max_step: float | None) -> tuple[dict, float]:
    req = {"task": "forward", "model": str(MODEL), "coordinates": names, "q0": case["q0"].tolist(),
           "u0": case["u0"].tolist(), "activation": np.asarray(case["activation"]).tolist(), "dt": DT,
           "duration": duration, "accuracy": accuracy, "integrator": integrator,
           "overrides": {m: {"Flen": plant.muscles[m].Flen} for m in plant.muscles}}
    if max_step is not None:
        req["max_step"] = max_step
    if "excitation" in case:
        req["excitation_table"] = held_table(case["excitation"], list(plant.muscles))
    else:
        req["excitation"] = 0.01
    t0 = time.perf_counter()
    out = run(req, timeout=3600)
    return out, time.perf_counter() - t0


def ours(case: dict, plant, duration: float, fibers: np.ndarray, plant_substeps: int, muscle_substeps: int,  # noqa: ANN001
         scheme: str, pinned: bool, engine: str = "pybullet", muscle_forces: str = "held") -> tuple[np.ndarray, float]:
    pins = default_pins(plant) if pinned else None
    sim = SIMULATORS[engine](plant, DT, muscle_substeps, plant_substeps=plant_substeps, scheme=scheme, pins=pins,
                             muscle_forces=muscle_forces)
    try:
        sim.reset(case["q0"], case["u0"], np.asarray(case["activation"]), fibers)
        traj = [sim.q.copy()]
        t0 = time.perf_counter()
        for k in range(int(round(duration / DT))):
            sim.excitation[:] = case["excitation"][k] if "excitation" in case else 0.01
            sim.step()
            traj.append(sim.read()[0].copy())
        wall = time.perf_counter() - t0
    finally:
        sim.close()
    return np.array(traj), wall


def deviations(q: np.ndarray, ref: np.ndarray, plant, names: list[str]) -> dict:  # noqa: ANN001
    dev = np.abs(q - ref[: len(q)])
    per, worst = {}, (0.0, "")
    for j, n in enumerate(names):
        rot = plant.coordinates[n].motion == "rotational"
        v = float(dev[:, j].max()) * (180 / np.pi if rot else 1000.0)
        per[n] = round(v, 3)
        if rot and v > worst[0]:
            worst = (v, n)
    return {"pelvis_ty_mm": per["pelvis_ty"], "largest_angle_deg": round(worst[0], 3), "at": worst[1], "per_coordinate": per}


def table(name: str, case: dict, duration: float, only: set[str] | None = None, jobs: int = 1) -> dict:
    """Each row's deviation from OpenSim at 1e-10 (``only``: these rows' labels, not all). ``jobs``
    OpenSim processes at a time (more than 1 puts the rows' OpenSim wall times under contention:
    the committed tables are made with 1)."""
    from concurrent.futures import ThreadPoolExecutor

    plant = load_plant(PLANT)
    names = list(plant.coordinates)
    unknown = (only or set()) - set(OURS) - set(OPENSIM)
    if unknown:
        raise ValueError(f"no such rows: {sorted(unknown)}")
    theirs = {label: v for label, v in OPENSIM.items() if only is None or label in only}
    with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
        ref_job = pool.submit(opensim, case, names, plant, duration, "RungeKuttaMerson", 1e-10, None)
        jobs_of = {label: pool.submit(opensim, case, names, plant, duration, integ, acc, h)
                   for label, (integ, acc, h) in theirs.items()}
        ref, ref_wall = ref_job.result()
        rows = {}
        for label, (ps, ms, scheme, pinned, engine, forces) in OURS.items():
            if only is not None and label not in only:
                continue
            q, wall = ours(case, plant, duration, ref["fiber_lengths"], ps, ms, scheme, pinned, engine, forces)
            rows[label] = {**deviations(q, ref["q"], plant, names), "wall_s": round(wall, 3)}
        for label, job in jobs_of.items():
            out, wall = job.result()
            rows[label] = {**deviations(out["q"], ref["q"], plant, names), "wall_s": round(wall, 2)}
    return {"case": name, "duration_s": duration, "reference": "OpenSim 4.6 RungeKuttaMerson 1e-10",
            "reference_wall_s": round(ref_wall, 2), "rows": rows}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--duration", type=float, default=0.5)
    ap.add_argument("--case", choices=["release", "closed_loop", "both"], default="both")
    args = ap.parse_args()
    if not args.duration > 0:
        print(f"--duration: {args.duration} is not a positive number of seconds", file=sys.stderr)
        return 2
    if not MODEL.exists():
        print(f"the paper's model is not in {MODEL}", file=sys.stderr)
        return 2
    out = []
    if args.case in ("release", "both"):
        plant = load_plant(PLANT)
        q0, u0 = read_sto(STO, plant)
        out.append(table("release", {"q0": set_initial_load(plant, q0, u0, 0.5), "u0": u0, "activation": 0.01},
                         args.duration))
    if args.case in ("closed_loop", "both"):
        out.append(table("closed_loop", closed_loop_case(args.duration), args.duration))
    if args.json:
        print(json.dumps(out))
        return 0
    for t in out:
        print(f"{t['case']}, {t['duration_s']} s, against {t['reference']} ({t['reference_wall_s']} s):")
        for label, r in t["rows"].items():
            print(f"  {label:62s} pelvis_ty {r['pelvis_ty_mm']:7.3f} mm  angle {r['largest_angle_deg']:7.3f} deg "
                  f"({r['at']})  wall {r['wall_s']} s")
    return 0


if __name__ == "__main__":
    sys.exit(main())
