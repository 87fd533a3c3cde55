"""What the assembly's memo saves: building a sweep's closed loops with it and without it, side by
side in one process.

A sweep builds, for each target, the optimized scenario at the target's speed window, scores
each solution, and replays it on the unperturbed scenario: the same network and plant each time,
only the measures' window and the pushes differ. This times that sequence of builds (the
paper's-plant stability scenario on the compiled backend at ``--targets`` windows, each followed
by its unperturbed replay scenario on PyBullet, and each loop's evaluator), first with the memo
emptied before every build (as before it existed: every build lowers and compiles afresh from
the on-disk library cache), then with the memo kept, and prints the seconds of each and their
ratio. The generated C libraries are on disk in both cases (a first build that has to run the C
compiler is excluded by a warm-up build), so the figure is the symbolic CasADi work the memo
skips.

    python benchmarks/loop_builds.py [--json] [--targets 0.5 1.0 1.5] [--repeats N]
        [--scenario FILE] [--replay FILE] [--replay-backend NAME]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_paper_stability.yaml"
REPLAY = ROOT / "specs" / "scenarios" / "dirusso2023_paper_stability_unperturbed.yaml"


def builds(targets: list[float], keep: bool, scenario: Path = SCENARIO, replay: Path = REPLAY,
           replay_backend: str = "pybullet") -> float:
    """Seconds to build (and make the evaluator of) each target's optimized and replay loops."""
    from runtime.assembly import clear_parts, network_override
    from runtime.closed_loop import ClosedLoop

    clear_parts()
    t0 = time.perf_counter()
    for t in targets:
        window = network_override(None, speed=[t - 0.05, t + 0.05])
        for path, backend in ((scenario, "compiled"), (replay, replay_backend)):
            if not keep:
                clear_parts()
            loop = ClosedLoop(path, backend=backend, overrides=window)
            loop.evaluator()
            loop.close()
    return time.perf_counter() - t0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--targets", type=float, nargs="+", default=[0.5, 1.0, 1.5])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--scenario", type=Path, default=SCENARIO, help="the optimized scenario (compiled backend)")
    ap.add_argument("--replay", type=Path, default=REPLAY, help="the replay scenario")
    ap.add_argument("--replay-backend", default="pybullet")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    where = {"scenario": args.scenario, "replay": args.replay, "replay_backend": args.replay_backend}
    builds(args.targets[:1], keep=False, **where)  # warm-up: the C libraries on disk, imports done
    fresh = min(builds(args.targets, keep=False, **where) for _ in range(args.repeats))
    kept = min(builds(args.targets, keep=True, **where) for _ in range(args.repeats))
    n = 2 * len(args.targets)
    out = {"scenario": args.scenario.name, "replay": args.replay.name, "replay_backend": args.replay_backend,
           "loops": n, "targets": args.targets, "repeats": args.repeats, "without_memo_s": round(fresh, 3),
           "with_memo_s": round(kept, 3), "per_loop_without_s": round(fresh / n, 3), "per_loop_with_s": round(kept / n, 3),
           "ratio": round(fresh / kept, 2)}
    if args.json:
        print(json.dumps(out))
    else:
        print(f"{n} loop builds ({len(args.targets)} targets, each optimized and replayed; best of {args.repeats}): "
              f"{fresh:.2f} s without the memo, {kept:.2f} s with it ({out['ratio']}x)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
