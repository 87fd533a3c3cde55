"""Evaluations per second of `netspec optimize` with 2 workers, against the closed loop alone.

Three measurements in one run, on the same machine:

1. the closed-loop benchmark: one walk of the paper's scenario with spinal.par for
   ``--duration`` s, run and scored in this process, never stopping at a fall; 2 / its wall time
   is what two workers could reach if nothing else cost anything;
2. the optimizer on one worker in this process (``serial``): ``--generations`` generations of
   ``--popsize`` candidates around spinal.par, every evaluation ``--duration`` s long (candidates
   that fall stop early, as in a real run);
3. the same optimization (same seed, so the same candidates) on a pool of 2 worker processes.

Reported: evaluations per second of each, the pool's speed-up over one worker, its efficiency
against the ideal 2x, and the optimizer's own overhead: the share of its wall time spent
outside evaluations (sampling, CMA-ES update, checkpoint and artefact writes). Goal (issue 6):
overhead at most 10 %.

    python benchmarks/optimizer_throughput.py [--json] [--generations 3] [--popsize 20] [--duration 2]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402
from runtime.optimize import Optimization, Settings  # noqa: E402

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
INIT = ROOT / "specs" / "params" / "spinal.par"


def optimize(executor: str, workers: int, args: argparse.Namespace, folder: Path) -> dict:
    s = Settings(scenario=str(SCENARIO), init=str(INIT), generations=args.generations, popsize=args.popsize,
                 duration=args.duration, seed=3)
    opt = Optimization(s, folder / executor)
    try:
        t0 = time.perf_counter()
        summary = opt.run(None, executor=executor, workers=workers)
        wall = time.perf_counter() - t0
    finally:
        opt.close()
    return {"evaluations": summary["evaluations"], "evaluations_per_second": round(summary["evaluations_per_second"], 3),
            "optimizer_overhead": round(summary["optimizer_overhead"], 4),
            "optimizer_seconds": round(summary["optimizer_seconds"], 3),
            "evaluation_seconds": round(summary["evaluation_seconds"], 3),
            "wall_including_setup_and_final_replay_s": round(wall, 2),
            "best": summary["best"]["objective"], "falls": summary["falls"]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--generations", type=int, default=3)
    ap.add_argument("--popsize", type=int, default=20)
    ap.add_argument("--duration", type=float, default=2.0)
    args = ap.parse_args()

    loop = ClosedLoop(SCENARIO)
    table = apply(loop.table, read_params(INIT), removed=loop.circuit.removed)
    loop.run(table, 0.1)  # warm
    t0 = time.perf_counter()
    r = loop.run(table, args.duration, stop_on_fall=False)
    loop.score(r, args.duration)
    closed = time.perf_counter() - t0
    loop.close()

    with tempfile.TemporaryDirectory() as tmp:
        serial = optimize("serial", 1, args, Path(tmp))
        pool = optimize("process", 2, args, Path(tmp))
    ideal = 2.0 / closed
    out = {
        "closed_loop": {"simulated_s": args.duration, "run_and_score_s": round(closed, 4),
                        "evaluations_per_second_one_core": round(1.0 / closed, 3),
                        "ideal_evaluations_per_second_two_workers": round(ideal, 3)},
        "serial": serial, "process_2_workers": pool,
        "speedup_2_workers": round(pool["evaluations_per_second"] / serial["evaluations_per_second"], 3),
        "efficiency_vs_ideal_2x": round(pool["evaluations_per_second"] / (2 * serial["evaluations_per_second"]), 3),
        "same_candidates": serial["best"] == pool["best"],
        "goal_overhead": 0.10,
        "meets_goal": bool(pool["optimizer_overhead"] <= 0.10),
        "note": "runs around spinal.par fall after ~1.4 s, so evaluations of --duration > 1.4 s mostly stop early; "
                "the serial run measures the same candidates' cost on one core",
    }
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
