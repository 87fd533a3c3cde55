"""Replay every published Di Russo parameter file of the paper's repository, merged with spinal.par.

The paper's studies (speed modulation, fixed reflexes / CPGs / balance / frequency, imitation,
perturbations) each optimized a subset of the parameters from the 1.17 m/s solution; their
``.par`` files in ``../shared/reference/dirusso2023/import/initializations/`` hold that subset.
Each is replayed here as the paper's fixed-parameter studies ran it: spinal.par's values, then the
file's. Prints per file: how many of its names the circuit has, the fall time (None: walked the
whole duration) or why the run failed (the referee refuses some starts: no fiber equilibrium), the
mean forward speed and the objective of the scenario's measures.

    python scripts/replay_published.py [--json] [--backend pybullet|opensim] [--scenario NAME]
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.scone_par import apply, match, read_params  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402

FOLDER = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "initializations"


def merged(base: Path, partial: Path):  # noqa: ANN201 - a ParFile
    """spinal.par's rows with the partial file's values where it has the name, and its other names appended."""
    b, p = read_params(base), read_params(partial)
    values = p.values()
    rows = [dataclasses.replace(r, value=values[r.name]) if r.name in values else r for r in b.rows]
    known = set(b.names())
    rows += [r for r in p.rows if r.name not in known]
    return dataclasses.replace(b, rows=tuple(rows), path=str(partial))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--backend", default="pybullet")
    ap.add_argument("--scenario", default="dirusso2023_native")
    args = ap.parse_args()
    if not FOLDER.exists():
        print(f"the paper's parameter files are not in {FOLDER}", file=sys.stderr)
        return 2
    loop = ClosedLoop(ROOT / "specs" / "scenarios" / f"{args.scenario}.yaml", backend=args.backend)
    base = FOLDER / "spinal.par"
    rows = []
    try:
        for path in sorted(FOLDER.glob("spinal*.par")):
            pf = merged(base, path)
            m = match(read_params(path), loop.table, loop.circuit.removed)
            r = loop.run(apply(loop.table, pf, strict=False, removed=loop.circuit.removed))
            row = {"file": path.name, "names": len(read_params(path).rows), "matched": len(m.matched),
                   "failed": r.failed, "fall_time": r.fall_time, "speed": round(loop.gait(r).speed, 4),
                   "objective": float(loop.score(r).objective)}
            rows.append(row)
            if not args.json:
                end = f"failed: {r.failed}" if r.failed else f"fall {row['fall_time']!s:6s} speed {row['speed']:.3f}"
                print(f"{row['file']:48s} names {row['names']:4d} matched {row['matched']:4d} {end} "
                      f"objective {row['objective']:.2f}", flush=True)
    finally:
        loop.close()
    if args.json:
        print(json.dumps({"scenario": args.scenario, "backend": args.backend, "rows": rows}, indent=1))
    return 0


if __name__ == "__main__":
    sys.exit(main())
