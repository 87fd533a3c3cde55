"""Cost of the closed loop (network + plant, one compiled step, three PyBullet calls) per step.

Runs the paper's scenario with a solution that walks its 10 s in our plant (the committed
re-optimization ``results/spinal_stability/generation89_best.par``: 1.17 m/s, no fall; the paper's
spinal.par falls at 1.4 s, and a fallen model lying on the floor is cheaper to step, which would
flatter the figure), side by side in the same run:

- ``exact``: the scenario as written, the paper's plant (the exact knee, tied by four constraints
  in PyBullet; 4 trapezoidal muscle steps; plant substeps 2: contact at 0.5 ms);
- ``pinned``: the plant before 2026-12-15 (a pin knee, one Euler muscle step), what exactness costs;
- ``exact_one_substep``: the exact plant at 1 ms skeleton steps (the contact chatters).

A run that falls is still timed to its end but reported with ``"walks": false`` and a warning on
standard error. Goal (issue 5): at least 20x real time on one core (10 s in 0.5 s).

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

from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402


def measure(scenario: str, params: str, duration: float, overrides: dict | None) -> dict:
    t0 = time.perf_counter()
    loop = ClosedLoop(scenario, overrides=overrides or None)
    setup = time.perf_counter() - t0
    table = apply(loop.table, read_params(params), removed=loop.circuit.removed)
    loop.run(table, 0.2)  # warm
    r = loop.run(table, duration, stop_on_fall=False)
    loop.close()
    steps = len(r.time)
    rtf = steps * loop.spec.dt / r.wall_time
    spec = loop.spec
    return {"custom_joints": spec.custom_joints, "muscle": f"{spec.muscle_substeps} {spec.muscle_scheme}",
            "plant_substeps": spec.plant_substeps, "simulated_s": round(steps * loop.spec.dt, 3),
            "wall_s": round(r.wall_time, 3), "step_us": round(r.wall_time / steps * 1e6, 1), "realtime_factor": round(rtf, 1),
            "meets_goal": bool(rtf >= 20.0), "setup_s (build or cache)": round(setup, 2), "walks": not r.fell, "fell": r.fell, "fall_time": r.fall_time}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"))
    ap.add_argument("--params", default=str(ROOT / "results" / "spinal_stability" / "generation89_best.par"))
    ap.add_argument("--repeats", type=int, default=3, help="runs per configuration, alternated; the fastest is reported")
    args = ap.parse_args()
    configs = {"exact": None, "pinned": {"custom_joints": "pinned", "muscle_scheme": "euler", "muscle_substeps": 1},
               "exact_one_substep": {"plant_substeps": 1}}
    runs: dict[str, list[dict]] = {k: [] for k in configs}
    for _ in range(max(1, args.repeats)):
        for name, overrides in configs.items():
            runs[name].append(measure(args.scenario, args.params, args.duration, overrides))
    best = {k: min(v, key=lambda r: r["wall_s"]) for k, v in runs.items()}
    for k, r in best.items():
        if r["fell"]:
            print(f"warning: the {k} run fell at {r['fall_time']:.2f} s: its figure times a fallen model",
                  file=sys.stderr)
    out = {"goal_realtime_factor": 20.0, **best,
           "exact_over_pinned_wall": round(best["exact"]["wall_s"] / best["pinned"]["wall_s"], 3),
           "note": "the paper's scenario uses 2 plant substeps (contact at 0.5 ms) because at 1 ms the ground "
                   "force chatters (docs/fidelity.md)"}
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
