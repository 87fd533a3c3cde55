"""Wall time of our plant against OpenSim 4.6's, on the same walking closed loop, in one run.

Both backends run the paper's scenario as its SCONE fork runs it (``dirusso2023_native``) with a
published solution that walks its 10 s on both: the paper's perturbation-study solution
``specs/params/spinall_good_ankle_perturbations.par`` (1.20 m/s in PyBullet, 1.22 m/s on the
referee; docs/fidelity.md). The network is the same compiled step in both, so the difference is
the plant: ours is the PyBullet skeleton with the exact knee and the compiled muscle, contact and
limit step (the scenario's settings); OpenSim integrates the paper's .osim with the paper's
``SemiExplicitEuler2`` at accuracy 1e-3 in its worker process (the referee backend, IPC included).
Before 2026-12-15 this timed constant excitations on a model that collapsed through the floor,
which flattered both.

A run that falls is still timed to its end but reported with ``"walks": false`` and a warning on
standard error. Goal (issue 4): ours at least 15x faster than OpenSim.

    python benchmarks/plant_speed.py [--json] [--duration S] [--scenario FILE --params FILE.par]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402

GOAL = 15.0


def measure(scenario: str, params: str, duration: float, backend: str) -> dict:
    t0 = time.perf_counter()
    loop = ClosedLoop(scenario, backend=backend)
    setup = time.perf_counter() - t0
    try:
        table = apply(loop.table, read_params(params), removed=loop.circuit.removed)
        r = loop.run(table, duration, stop_on_fall=False)
        speed = loop.gait(r).speed
    finally:
        loop.close()
    steps = len(r.time)
    return {"backend": backend, "simulated_s": round(steps * loop.spec.dt, 3), "wall_s": round(r.wall_time, 3),
            "step_us": round(r.wall_time / max(steps, 1) * 1e6, 1),
            "realtime_factor": round(steps * loop.spec.dt / r.wall_time, 2), "setup_s": round(setup, 2),
            "walks": not r.fell and not r.failed, "fall_time": r.fall_time, "failed": r.failed,
            "speed_m_s": round(float(speed), 4)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"))
    ap.add_argument("--params", default=str(ROOT / "specs" / "params" / "spinall_good_ankle_perturbations.par"))
    args = ap.parse_args()
    if not args.duration > 0:
        print(f"--duration: {args.duration} is not a positive number of seconds", file=sys.stderr)
        return 2
    ours = measure(args.scenario, args.params, args.duration, "pybullet")
    osim = measure(args.scenario, args.params, args.duration, "opensim")
    for r in (ours, osim):
        if not r["walks"]:
            print(f"warning: the {r['backend']} run did not walk (fell at {r['fall_time']}, failed: {r['failed']}): "
                  "its figure times a fallen model", file=sys.stderr)
    speedup = osim["wall_s"] / ours["wall_s"]
    out = {"scenario": Path(args.scenario).name, "params": Path(args.params).name, "pybullet": ours, "opensim": osim,
           "speedup": round(speedup, 1), "goal_speedup_min": GOAL, "meets_goal": bool(speedup >= GOAL),
           "both_walk": bool(ours["walks"] and osim["walks"])}
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
