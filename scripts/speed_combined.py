"""Every speed-modulation sweep on the paper's plant in one set of tables (runtime/combined.py).

    python scripts/speed_combined.py [--out results/speed_modulation_combined] [--json] [FOLDER ...]

FOLDERs are sweeps' output folders; the first is the reference whose replay the others must share
(default: results/speed_modulation, then every other results/speed_modulation*/ with a
sweep.json). Each solution (every condition's best.par as it is now, finished or stopped, and
each sweep's base) is replayed afresh as its sweep replays it (a fresh replay of the same file
bytes is reused), and the tables are written to --out: table2.csv and .json, ranges.csv,
table3.csv and .json, speed_modulation.png. It prints Table 2 beside the paper's ranges, every
solution, and Table 3 beside the paper's (Di Russo et al. 2023, J. Neural Eng. 20 066006, Tables 2
and 3). A folder that holds no sweep is an error (exit 2), and nothing is written.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))


def default_folders() -> list[Path]:
    main_sweep = ROOT / "results" / "speed_modulation"
    others = sorted(p for p in (ROOT / "results").glob("speed_modulation_*") if (p / "sweep.json").exists()
                    and p.name != "speed_modulation_combined")
    return [main_sweep, *others]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folders", nargs="*", type=Path, help="sweep output folders, the reference first")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "speed_modulation_combined")
    ap.add_argument("--json", action="store_true", help="the rows, ranges and Table 3 as JSON instead of Markdown")
    args = ap.parse_args(argv)
    from speed_table import _f, paper_parameters, print_paper_parameters

    from netspec.errors import SpecError
    from runtime.combined import combine
    from runtime.sweep import usable

    os.chdir(ROOT)  # the sweeps' replays record their parameter files from the repository root
    try:
        got = combine(args.folders or default_folders(), args.out, ROOT, lambda line: print(line, file=sys.stderr))
    except SpecError as exc:
        print(exc, file=sys.stderr)  # every diagnostic, one a line
        return 2
    rows = got["rows"]
    ranges = {r["condition"]: r for r in _csv(args.out / "ranges.csv")}
    ours = paper_parameters(rows, lambda r: ROOT / r["params"])
    if args.json:
        print(json.dumps({**got, "ranges": ranges, "paper_table3": {
            c: [{"paper": p, "name": n, "paper_r": list(a), "r": list(b)} for p, n, a, b in e] for c, e in ours.items()}},
            indent=2, default=str))
        return 0
    print(f"Sweeps combined: {', '.join(got['sweeps'])}")
    for name, why in got["left_out"].items():
        print(f"Left out: {name}: {why}")
    for name, why in got["unchanged"].items():
        print(f"Counted once: {name}: {why}")
    print("\nTable 2: ranges over the solutions that walk 10 s (fresh replay), ours | the paper's\n")
    print("| condition | solutions (walking) | speed (m/s) | step length (m) | step duration (s) |")
    print("|---|---|---|---|---|")
    for name, r in ranges.items():
        def both(f: str, rr: dict = r) -> str:
            mine = "-" if rr[f"{f}_min"] == "" else f"{_f(rr[f'{f}_min'])}-{_f(rr[f'{f}_max'])}"
            ref = rr[f"reference_{f}_min"]
            return f"{mine} \\| {_f(ref)}-{_f(rr[f'reference_{f}_max'])}" if ref != "" else mine

        print(f"| {name} | {r['solutions']} ({r['walking']}) | {both('speed')} | {both('step_length')} | "
              f"{both('step_duration')} |")
    print("\nEvery solution that walks, slowest first (achieved: the fresh replay, no pushes, no noise)\n")
    print("| condition | achieved | step length | step duration | omega | target | sweep | finished | evaluations |")
    print("|---|---|---|---|---|---|---|---|---|")
    conditions = list(ranges)
    for r in sorted((r for r in rows if r["walks"]),
                    key=lambda r: (conditions.index(r["condition"]), r["achieved_speed"] or 0)):
        target = f"{r['target_speed']:.2f}" + (" (base)" if r["base"] else "")
        print(f"| {r['condition']} | {_f(r['achieved_speed'], 3)} | {_f(r['step_length'])} | {_f(r['step_duration'])} | "
              f"{_f(r['omega'])} | {target} | {r['sweep']} | {'yes' if r['finished'] else 'no'} | {r['evaluations']} |")
    print("\nTable 3, how many pass: parameters that vary, those with |r| > 0.8, and how many would by chance "
          "(a parameter that only drifts along the chains of starts)\n")
    print("| condition | solutions | parameters varying | above 0.8 | expected by chance |")
    print("|---|---|---|---|---|")
    for name, v in got["summary"].items():
        chance = "-" if v["expected_by_chance"] is None else f"{v['expected_by_chance']:.0f} ({100 * v['chance_rate']:.0f} %)"
        print(f"| {name} | {v['solutions']} | {v['parameters_varying']} | {v['above_threshold']} | {chance} |")
    print("\nThe same counts within each lineage (the solutions descended from one root), where the drift model "
          "holds: across roots of unrelated origins it counts none of their offset\n")
    print("| condition | root | solutions | parameters varying | above 0.8 | expected by chance |")
    print("|---|---|---|---|---|---|")
    for name, v in got["summary"].items():
        for root, c in v["lineages"].items():
            chance = "-" if c["expected_by_chance"] is None else \
                f"{c['expected_by_chance']:.0f} ({100 * c['chance_rate']:.0f} %)"
            print(f"| {name} | `{root}` | {c['solutions']} | {c['parameters_varying']} | {c['above_threshold']} | {chance} |")
    print_paper_parameters(ours)
    print("\nThe same within each lineage of three walking solutions or more")
    for li in dict.fromkeys(r["lineage"] for r in rows):
        mine = [r for r in rows if r["lineage"] == li]
        within = paper_parameters(mine, lambda r: ROOT / r["params"])
        if within:
            counts = {c: sum(1 for r in mine if r["condition"] == c and usable(r)) for c in within}
            print(f"\n`{li}`, walking solutions: " + ", ".join(f"{c} {n}" for c, n in counts.items()))
            print_paper_parameters(within)
    return 0


def _csv(path: Path) -> list[dict]:
    import csv

    with path.open() as f:
        return list(csv.DictReader(f))


if __name__ == "__main__":
    sys.exit(main())
