"""The ends of each speed-modulation condition replayed on the referee, OpenSim 4.6.

    python scripts/speed_referee.py [--table results/speed_modulation_combined/table2.csv]
                                    [--out results/speed_modulation_combined/referee] [--ends K] [--json]
                                    [--reference results/speed_modulation]
                                    [--integrator NAME --accuracy A]

Table 2's `walks` and speeds are PyBullet's (the sweeps' replay: the unperturbed scenario, 10 s,
no pushes, no noise). This replays each condition's K slowest and K fastest walking solutions of
the combined table (`scripts/speed_combined.py`) on the same scenario with `--backend opensim`,
the paper's .osim in OpenSim 4.6 (docs/plant.md), and prints and writes (`OUT/referee.csv`) both
runs side by side. The scenario, duration and gait window are the reference sweep's replay's
(every row of the combined table replays as it does). A replay already in OUT of the same file
bytes, scenario, window and integrator is reused. A missing table or reference is an error (exit
2), and nothing is written.

`--integrator` and `--accuracy` run the referee with another of OpenSim's integrators or another
accuracy than the paper's SemiExplicitEuler2 at 1e-3 (`netspec simulate --backend opensim`'s
options), into their own folder (default `OUT/../referee_<integrator>_<accuracy>`): the
paper's settings are looser than our plant's steps (docs/fidelity.md), so a gait that falls there
and walks at a tight accuracy falls by the referee's integration error, not the model's.
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import json
import os
import statistics
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

COLUMNS = ("condition", "end", "target_speed", "params", "pybullet_speed", "pybullet_step_length",
           "pybullet_step_duration", "opensim_walks", "opensim_fall_time", "opensim_speed", "opensim_step_length",
           "opensim_step_duration")


def ends(rows: list[dict], k: int) -> list[tuple[str, dict]]:
    """Each condition's ``k`` slowest and ``k`` fastest walking rows, as (end, row), conditions in
    the table's order; a row that is both (a condition with few solutions) is taken once, as slow."""
    out: list[tuple[str, dict]] = []
    for cond in dict.fromkeys(r["condition"] for r in rows):
        walking = sorted((r for r in rows if r["condition"] == cond and r["walks"] == "True" and r["achieved_speed"]),
                         key=lambda r: float(r["achieved_speed"]))
        slow, fast = walking[:k], walking[-k:]
        out += [("slow", r) for r in slow]
        out += [("fast", r) for r in fast if r not in slow]
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--table", type=Path, default=ROOT / "results" / "speed_modulation_combined" / "table2.csv",
                    help="the combined Table 2 (scripts/speed_combined.py)")
    ap.add_argument("--out", type=Path, default=None,
                    help="where the replays and referee.csv go (default results/speed_modulation_combined/referee, "
                    "or referee_<integrator>_<accuracy> beside it with --integrator or --accuracy)")
    ap.add_argument("--ends", type=int, default=1, metavar="K", help="solutions at each end of each condition (default 1)")
    ap.add_argument("--json", action="store_true", help="the rows as JSON instead of Markdown")
    ap.add_argument("--reference", type=Path, default=ROOT / "results" / "speed_modulation",
                    help="the sweep whose replay the combined table shares (its first folder)")
    from runtime.cli import OPENSIM_INTEGRATORS

    ap.add_argument("--integrator", choices=OPENSIM_INTEGRATORS, default=None,
                    help="OpenSim's integrator (default SemiExplicitEuler2, the paper's)")
    ap.add_argument("--accuracy", type=float, default=None, help="its accuracy (default 1e-3, the paper's)")
    args = ap.parse_args(argv)
    options = {k: v for k, v in (("integrator", args.integrator), ("accuracy", args.accuracy)) if v is not None}
    if args.accuracy is not None and not args.accuracy > 0:
        print(f"--accuracy {args.accuracy}: error[value]: allowed: a number above 0", file=sys.stderr)
        return 2
    if args.out is None:
        base = ROOT / "results" / "speed_modulation_combined"
        args.out = base / ("referee" if not options else
                           "referee_" + "_".join(str(v) for v in (args.integrator or "SemiExplicitEuler2",
                                                                  args.accuracy if args.accuracy is not None else 1e-3)))
    if not args.table.exists():
        print(f"{args.table}: error[io-error]: no such table; allowed: the table2.csv that "
              "`python scripts/speed_combined.py` writes", file=sys.stderr)
        return 2
    if args.ends < 1:
        print(f"--ends {args.ends}: error[value]: allowed: a whole number of 1 or more", file=sys.stderr)
        return 2
    from speed_table import _f

    from netspec.errors import SpecError
    from runtime.combined import _replay, read_sweep

    try:
        reference = read_sweep(args.reference, ROOT)  # every combined row replays as it does
    except SpecError as exc:
        print(exc, file=sys.stderr)  # every diagnostic, one a line
        return 2

    os.chdir(ROOT)  # the table's parameter files are written from the repository root
    with args.table.open() as f:
        rows = list(csv.DictReader(f))
    got = []
    for end, r in ends(rows, args.ends):
        folder = args.out / f"{r['condition']}_{hashlib.sha256(r['params'].encode()).hexdigest()[:10]}"
        target = float(r["target_speed"])
        s = _replay(reference, ROOT / r["params"], folder, folder, target, None,
                    lambda line: print(f"{line} on opensim", file=sys.stderr), backend="opensim",
                    backend_options=options)
        got.append({"condition": r["condition"], "end": end, "target_speed": target, "params": r["params"],
                    "pybullet_speed": float(r["achieved_speed"]), "pybullet_step_length": r["step_length"],
                    "pybullet_step_duration": r["step_duration"], "opensim_walks": not s["fell"],
                    "opensim_fall_time": s["fall_time"], "opensim_speed": s["speed"],
                    "opensim_step_length": s["step_length"], "opensim_step_duration": s["step_duration"]})
    text = csv_text(got, COLUMNS)
    from netspec.fileio import atomic_write_text

    args.out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(args.out / "referee.csv", text)
    if args.json:
        print(json.dumps(got, indent=2))
        return 0
    print("| condition | end | target | PyBullet: speed / step length / duration | OpenSim 4.6 | params |")
    print("|---|---|---|---|---|---|")
    for g in got:
        osim = (f"walks, {_f(g['opensim_speed'], 3)} / {_f(g['opensim_step_length'])} / {_f(g['opensim_step_duration'])}"
                if g["opensim_walks"] else f"falls at {_f(g['opensim_fall_time'])} s ({_f(g['opensim_speed'], 3)} m/s)")
        print(f"| {g['condition']} | {g['end']} | {g['target_speed']:.2f} | {_f(g['pybullet_speed'], 3)} / "
              f"{_f(g['pybullet_step_length'])} / {_f(g['pybullet_step_duration'])} | {osim} | `{g['params']}` |")
    print()
    for end in ("slow", "fast"):
        mine = [g for g in got if g["end"] == end]
        walked = [abs(g["opensim_speed"] - g["pybullet_speed"]) for g in mine if g["opensim_walks"]]
        gap = (f"; OpenSim's speed off PyBullet's by {_f(statistics.median(walked), 3)} m/s (median), "
               f"{_f(max(walked), 3)} at most" if walked else "")
        print(f"{end} ends: {len(walked)} of {len(mine)} walk on OpenSim{gap}")
    return 0


def csv_text(rows: list[dict], columns: tuple[str, ...]) -> str:
    """``rows`` as CSV text with ``columns``: None is an empty cell, a list its items joined by spaces."""
    import io

    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=columns, lineterminator="\n")
    w.writeheader()
    for g in rows:
        w.writerow({k: "" if g[k] is None else " ".join(map(str, g[k])) if isinstance(g[k], list) else g[k]
                    for k in columns})
    return buf.getvalue()


if __name__ == "__main__":
    sys.exit(main())
