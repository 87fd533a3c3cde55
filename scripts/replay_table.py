"""Replay the paper's published solutions and the committed re-optimizations, one line each.

Prints, per (scenario, parameter file): the fall time (None: walked the whole duration), the
mean forward speed, the objective of the scenario's measures, the wall time. Use it before and
after a change to the plant, the start or the controller (refactors must leave every objective
bit-identical), and with ``--backend opensim`` for the referee (slow: seconds per run).

    python scripts/replay_table.py [--json] [--backend pybullet|opensim] [--set KEY=VALUE ...]

``--set`` overrides a top-level scenario field in every case (the value read as YAML), e.g.
``--set custom_joints=exact --set muscle_scheme=trapezoidal --set muscle_substeps=4`` replays the
committed results, optimized on the pinned plant, on the paper's.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402

CASES = [
    ("dirusso2023_walk", "specs/params/spinal.par"),
    ("dirusso2023_native", "specs/params/spinal.par"),
    ("dirusso2023_stability", "results/spinal_stability/generation89_best.par"),
    ("dirusso2023_stability", "results/spinal_stability/best.par"),
    ("dirusso2023_stability_scone_gait", "results/spinal_stability_scone_gait/best.par"),
    ("ong2019_walk", "results/ong_reopt/best.par"),
    ("ong2019_walk", "specs/params/ong_best.par"),
    ("dirusso2023_stability", "results/route/3_effort/best.par"),
]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--backend", default="pybullet")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="override a scenario field")
    args = ap.parse_args()
    import yaml

    overrides = {}
    for item in args.set:
        key, sep, value = item.partition("=")
        if not sep:
            print(f"--set {item!r}: expected KEY=VALUE", file=sys.stderr)
            return 2
        overrides[key] = yaml.safe_load(value)
    loops: dict[str, ClosedLoop] = {}
    rows = []
    for name, par in CASES:
        if name not in loops:
            loops[name] = ClosedLoop(ROOT / "specs" / "scenarios" / f"{name}.yaml", backend=args.backend,
                                     overrides=overrides or None)
        loop = loops[name]
        r = loop.run(apply(loop.table, read_params(ROOT / par), strict=True, removed=loop.circuit.removed))
        row = {"scenario": name, "params": par, "backend": args.backend, "fall_time": r.fall_time,
               "speed": round(loop.gait(r).speed, 4), "objective": float(loop.score(r).objective),
               "wall_s": round(r.wall_time, 3)}
        rows.append(row)
        if not args.json:
            print(f"{name:34s} {par:52s} fall {row['fall_time']!s:6s} speed {row['speed']:.4f} "
                  f"objective {row['objective']!r}", flush=True)
    for loop in loops.values():
        loop.close()
    if args.json:
        print(json.dumps(rows, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
