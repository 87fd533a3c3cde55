"""Cost of the closed loop (network + plant, one compiled step, three PyBullet calls) per step.

Runs the paper's scenario with its published parameters (spinal.par) for 10 s of simulated
time without stopping at a fall (the cost per step is what is measured; whether it walks is
reported alongside), with the scenario's plant substeps (2: contact at 0.5 ms). Goal (issue 5):
at least 20x real time on one core (10 s in 0.5 s).

    python benchmarks/closed_loop.py [--json] [--duration S] [--scenario FILE --params FILE.par]

(``--scenario specs/scenarios/ong2019_walk.yaml --params specs/params/ong_best.par``: the Ong 2019
controller with SCONE's five-state gait machine.)
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.scone_par import apply, read_par  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"))
    ap.add_argument("--params", default=str(ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "initializations" / "spinal.par"))
    args = ap.parse_args()
    t0 = time.perf_counter()
    loop = ClosedLoop(args.scenario)
    setup = time.perf_counter() - t0
    table = apply(loop.table, read_par(args.params))
    r = loop.run(table, args.duration, stop_on_fall=False)
    loop.close()
    steps = len(r.time)
    out = {"simulated_s": round(steps * loop.spec.dt, 3), "wall_s": round(r.wall_time, 3),
           "step_us": round(r.wall_time / steps * 1e6, 1), "realtime_factor": round(steps * loop.spec.dt / r.wall_time, 1),
           "goal_realtime_factor": 20.0, "meets_goal": bool(steps * loop.spec.dt / r.wall_time >= 20.0),
           "setup_s (build or cache)": round(setup, 2), "plant_substeps": loop.spec.plant_substeps,
           "fell": r.fell, "fall_time": r.fall_time}
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
