"""Evaluations per second of `netspec optimize` with 2 workers, against the closed loop alone.

Three measurements in one run, on the same machine:

1. the closed loop alone: one run of the paper's plant with its stability objective
   (``dirusso2023_native_stability``: pelvis pushes, sensor noise) and the re-optimized solution
   ``results/native_stability/best.par``, which walks, for ``--duration`` s, run and scored in this
   process; 2 / its wall time is what two workers could reach if nothing else cost;
2. the optimizer on one worker in this process (``serial``): ``--generations`` generations of
   ``--popsize`` candidates around that solution (CMA-ES at ``--sigma`` prior standard
   deviations), every evaluation ``--duration`` s long (candidates that fall stop early, as in a
   real run);
3. the same optimization (same seed, so the same candidates) on a pool of 2 worker processes.

Each optimization runs one untimed warm-up generation first (workers start and build their
closed loop then). Reported: evaluations per second of each, the pool's speed-up over one worker,
its efficiency against the ideal 2x, the optimizer's own overhead (the share of its wall time
spent outside evaluating a generation: sampling, the CMA-ES update, checkpoint and artefact
writes; goal, issue 6: at most 10 %), and the workers' idle share while a generation is evaluated
(inter-process transfers and waiting for the slowest candidate of a generation).

    python benchmarks/optimizer_throughput.py [--json] [--generations 3] [--popsize 20] [--duration 2]
        [--sigma 0.3] [--backend pybullet|compiled]

``--backend`` is the plant backend of every evaluation (the closed loop alone too); the compiled
backend builds its closed loop in each worker on first use (about 20 s, cached after). On the
compiled backend the optimizer runs four candidates side by side (``ClosedLoop.run_many``), and
the same two searches are run again one candidate at a time, beside them.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as `netspec optimize` (see docs/imitation.md)
ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402
from runtime.optimize import Optimization, Settings  # noqa: E402

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native_stability.yaml"
INIT = ROOT / "results" / "native_stability" / "best.par"  # walks 10 s on every backend


def optimize(executor: str, workers: int, args: argparse.Namespace, folder: Path, lanes: bool = True) -> dict:
    """``--generations`` timed generations after one untimed warm-up generation (the workers
    start, import and build their closed loop during the first); ``lanes`` false: the compiled
    backend's candidates one at a time (as before lanes) instead of side by side."""
    s = Settings(scenario=str(SCENARIO), init=str(INIT), generations=args.generations + 1, popsize=args.popsize,
                 duration=args.duration, seed=3, sigma=args.sigma, backend=args.backend)
    opt = Optimization(s, folder / f"{executor}_{lanes}")
    if not lanes:
        opt.problem = replace(opt.problem, lanes=1)
    try:
        opt.run(None, executor=executor, workers=workers)
        hist = opt.state["history"][1:]
    finally:
        opt.close()
    evals = sum(args.popsize for _ in hist)
    lanes_used = opt.problem.lanes
    wall = sum(h["seconds"] + h["write_seconds"] for h in hist)
    in_map = sum(h["map_seconds"] for h in hist)
    worker_busy = sum(h["eval_wall"] for h in hist)  # summed over the workers
    return {"evaluations": evals, "evaluations_per_second": round(evals / wall, 3), "lanes": lanes_used,
            "optimizer_overhead": round(1 - in_map / wall, 4),
            "seconds": round(wall, 3), "in_evaluations_s": round(in_map, 3),
            "worker_idle_share": round(1 - worker_busy / (workers * in_map), 4) if in_map > 0 else None,
            "best": min(h["best"] for h in hist), "falls": sum(h["falls"] for h in hist),
            "search": [(h["best"], h["median"], h["worst"]) for h in opt.state["history"]]}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--generations", type=int, default=3)
    ap.add_argument("--popsize", type=int, default=20)
    ap.add_argument("--duration", type=float, default=2.0)
    ap.add_argument("--backend", default="pybullet", help="plant backend of the evaluations (default pybullet)")
    ap.add_argument("--sigma", type=float, default=0.3, help="CMA-ES step in prior stds (default 0.3: most candidates walk)")
    args = ap.parse_args()

    loop = ClosedLoop(SCENARIO, backend=args.backend)
    table = apply(loop.table, read_params(INIT), removed=loop.circuit.removed)
    loop.score(loop.run(table, 0.1), 0.1)  # warm: the measures' functions are built on the first score
    t0 = time.perf_counter()
    r = loop.run(table, args.duration)  # stops at a fall, as candidates do
    loop.score(r, args.duration)
    closed = time.perf_counter() - t0
    simulated = float(len(r.time) * loop.spec.dt)
    loop.close()

    with tempfile.TemporaryDirectory() as tmp:
        serial = optimize("serial", 1, args, Path(tmp))
        pool = optimize("process", 2, args, Path(tmp))
        alone = {}
        if serial["lanes"] > 1:  # the compiled backend: the same searches one candidate at a time
            alone = {"serial_one_at_a_time": optimize("serial", 1, args, Path(tmp), lanes=False),
                     "process_2_workers_one_at_a_time": optimize("process", 2, args, Path(tmp), lanes=False)}
    ideal = 2.0 / closed
    out = {
        "backend": args.backend,
        "closed_loop": {"simulated_s": simulated, "run_and_score_s": round(closed, 4),
                        "evaluations_per_second_one_core": round(1.0 / closed, 3),
                        "ideal_evaluations_per_second_two_workers": round(ideal, 3)},
        "serial": serial, "process_2_workers": pool,
        "speedup_2_workers": round(pool["evaluations_per_second"] / serial["evaluations_per_second"], 3),
        "efficiency_vs_ideal_2x": round(pool["evaluations_per_second"] / (2 * serial["evaluations_per_second"]), 3),
        **alone,
        "lanes_over_one_at_a_time_2_workers": (round(pool["evaluations_per_second"]
                                                     / alone["process_2_workers_one_at_a_time"]["evaluations_per_second"], 3)
                                               if alone else None),
        # every generation's best, median, worst: the same in every way of running the search
        "same_candidates": all(r.pop("search") == pool["search"] for r in (serial, *alone.values())) and bool(pool.pop("search")),
        "goal_overhead": 0.10,
        "meets_goal": bool(pool["optimizer_overhead"] <= 0.10),
        "note": "candidates around a walking solution (results/native_stability/best.par, the paper's plant with its "
                "pushes and noise); those that fall stop early, as in a real run (falls counts them); the serial run "
                "measures the same candidates' cost on one core",
    }
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
