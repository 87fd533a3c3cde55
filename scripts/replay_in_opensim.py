"""Diagnosis of a replay: the excitations our closed loop produced, fed open loop to OpenSim 4.6
and to our plant from the same initial state. If both plants move alike, the difference from
the paper lies in the controller's semantics; if they part, in the plant.

    python scripts/replay_in_opensim.py [--scenario FILE] [--params FILE] [--duration S] [--json]

(``--scenario specs/scenarios/ong2019_walk.yaml --params specs/params/ong_best.par``: the Ong 2019
controller's excitations.)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.backends.pybullet import PlantSimulator  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402
from runtime.opensim_ref import run  # noqa: E402

REF = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import"


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"))
    ap.add_argument("--params", default=str(REF / "initializations" / "spinal.par"))
    ap.add_argument("--duration", type=float, default=0.6)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()
    loop = ClosedLoop(args.scenario)
    table = apply(loop.table, read_params(args.params))
    r = loop.run(table, args.duration, stop_on_fall=False)
    q0 = np.array(r.info["q0"])
    _, u0 = loop.initial_state(table)
    loop.close()
    plant, names = loop.plant, loop.names
    every = 5  # excitation samples every 5 ms, linear between
    times = r.time[::every]
    values = {m: r.excitation[::every, k].tolist() for k, m in enumerate(loop.layout.muscles)}
    ref = run({"task": "forward", "model": str(REF / "models" / "gait9dof18musc_Thelen_20170320.osim"), "coordinates": names,
               "q0": q0.tolist(), "u0": u0.tolist(), "excitation": 0.01, "activation": 0.01, "dt": 0.001,
               "duration": float(r.time[-1]), "accuracy": 1e-5, "excitation_table": {"times": times.tolist(), "values": values},
               "overrides": {m: {"Flen": plant.muscles[m].Flen} for m in plant.muscles}})
    sim = PlantSimulator(plant, 0.001)
    sim.reset(q0, u0, 0.01, ref["fiber_lengths"])
    ours = [sim.q.copy()]
    for k in range(len(r.time) - 1):
        sim.excitation[:] = [np.interp(r.time[k], times, values[m]) for m in sim.lowered.muscles]  # plant order
        sim.step()
        ours.append(sim.bullet.read()[0].copy())
    sim.close()
    ours = np.array(ours)
    osim = ref["q"][: len(ours)]
    out = {"duration_s": float(r.time[-1]), "closed_loop_fell_at": r.fall_time, "coordinates": {}}
    for j, n in enumerate(names):
        scale, unit = (180 / np.pi, "deg") if plant.coordinates[n].motion == "rotational" else (1000.0, "mm")
        out["coordinates"][n] = {
            "closed_loop_end": f"{r.q[-1, j] * scale:.1f} {unit}",
            "our_plant_open_loop_end": f"{ours[-1, j] * scale:.1f} {unit}",
            "opensim_open_loop_end": f"{osim[-1, j] * scale:.1f} {unit}",
            "max_ours_vs_opensim": f"{np.abs(ours[:, j] - osim[:, j]).max() * scale:.1f} {unit}",
        }
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
