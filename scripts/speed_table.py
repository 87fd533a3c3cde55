"""The speed-modulation sweep's tables in Markdown, beside the paper's (docs/speed_modulation.md).

    python scripts/speed_table.py [results/speed_modulation] [--json]

Reads what `netspec sweep` wrote (table2.json, ranges.csv, table3.csv, each best.par) and prints:
Table 2 side by side with the paper's ranges; every solution (target, achieved speed on the
fresh 10 s replay, step length and duration, walks, where it started, evaluations); Table 3 (the
parameters with |r| > 0.8 per condition) and, for every parameter the paper's Table 3 names, our
correlation beside the paper's. The paper's figures are Di Russo et al. 2023, J. Neural Eng. 20
066006, Tables 2 and 3.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# The paper's Table 3: (its name, ours) -> (r speed, r step length, r step duration)
PAPER_TABLE3 = {
    "full_control": [
        ("P0 -> GMAX.MN", "P0.ALL.PF->glut_max.ALL.MN.w", (0.92, 0.86, -0.90)),
        ("P2 -> SOL.MN", "P2.ALL.PF->soleus.ALL.MN.w", (0.80, 0.80, -0.87)),
        ("GAS.IN_Ia -> TA.IN_Ia", "gastroc.L5.IN_Ia->tib_ant.L5.IN_Ia.w", (-0.82, -0.86, 0.81)),
        ("GMAX.SN_II.w0", "glut_max.L5.SN_II.w0", (0.82, 0.81, -0.86)),
        ("ILPSO.IN_II -> GMAX.MN", "iliopsoas.L5.IN_II->glut_max.L5.MN.w", (0.96, 0.89, -0.98)),
        ("RF.IN_RC -> HAMS.IN_RC", "rect_fem.L5.IN_RC->hamstrings.L5.IN_RC.w", (0.83, 0.85, -0.80)),
        ("TA.IN_II -> SOL.MN", "tib_ant.L5.IN_II->soleus.L5.MN.w", (0.90, 0.89, -0.87)),
        ("TA.SN_Ia -> TA.MN", "tib_ant.L5.SN_Ia->tib_ant.L5.MN.w", (-0.92, -0.83, 0.90)),
        ("omega", "phase_oscillator.omega", (0.97, 0.88, -0.98)),
    ],
    "fixed_reflexes": [
        ("P0 -> GAS.MN", "P0.ALL.PF->gastroc.ALL.MN.w", (-0.84, -0.74, 0.83)),
        ("P0 -> GMAX.MN", "P0.ALL.PF->glut_max.ALL.MN.w", (-0.83, -0.80, 0.83)),
        ("P1 -> SOL.MN", "P1.ALL.PF->soleus.ALL.MN.w", (0.85, 0.94, -0.54)),
        ("P4 -> TA.MN", "P4.ALL.PF->tib_ant.ALL.MN.w", (0.79, 0.70, -0.85)),
        ("omega", "phase_oscillator.omega", (0.92, 0.83, -0.99)),
    ],
    "fixed_cpgs": [
        ("GAS.IN_RC -> TA.IN_Ia", "gastroc.L5.IN_RC->tib_ant.L5.IN_Ia.w", (0.81, 0.83, -0.67)),
        ("ILPSO.SN_II.w0", "iliopsoas.L5.SN_II.w0", (0.91, 0.91, -0.83)),
        ("TA.IN_Ib -> SOL.IN_Ib", "tib_ant.L5.IN_Ib->soleus.L5.IN_Ib.w", (0.89, 0.87, -0.94)),
        ("VAS.SN_II -> VAS.IN_II", "vasti.L5.SN_II->vasti.L5.IN_II.w", (-0.85, -0.85, 0.82)),
    ],
}


def _f(v: object, digits: int = 2) -> str:
    return "-" if v in (None, "") or (isinstance(v, float) and math.isnan(v)) else f"{float(v):.{digits}f}"


def _range(lo: object, hi: object, digits: int = 2) -> str:
    return "-" if lo in (None, "") else f"{_f(lo, digits)}-{_f(hi, digits)}"


def compute(out: Path, rows: list[dict]) -> dict[str, dict]:
    """Per condition: the optimizations finished, their evaluations, the optimizer's wall time
    (every evaluation's simulation on the workers, CMA-ES and the checkpoints) and the replays'."""
    spent: dict[str, dict] = {}
    for r in rows:
        if r["base"]:
            continue
        folder = out / r["condition"] / f"{r['target_speed']:.2f}"
        opt = json.loads((folder / "summary.json").read_text())
        replay = folder / "replay" / "summary.json"
        c = spent.setdefault(r["condition"], {"optimizations": 0, "evaluations": 0, "optimizer_s": 0.0, "replay_s": 0.0})
        c["optimizations"] += 1
        c["evaluations"] += int(opt["evaluations"])
        c["optimizer_s"] += float(opt["optimizer_seconds"])
        c["replay_s"] += float(json.loads(replay.read_text())["wall_time"]) if replay.exists() else 0.0
    total = {k: sum(c[k] for c in spent.values()) for k in ("optimizations", "evaluations", "optimizer_s", "replay_s")}
    return {**spent, "total": total}


def paper_parameters(rows: list[dict], params_of: Callable[[dict], Path]) -> dict[str, list[tuple[str, str, tuple, tuple]]]:
    """Our r for every parameter the paper's Table 3 names, over the walking solutions of each
    of its conditions (three at least; ``params_of(row)``: the row's parameter file): per
    condition ``(the paper's name, ours, the paper's r, our r)``."""
    from compiler.scone_par import read_params
    from runtime.sweep import pearson, usable

    ours = {}
    for cond, entries in PAPER_TABLE3.items():
        ok = [r for r in rows if r["condition"] == cond and usable(r)]
        if len(ok) < 3:
            continue
        vals = [read_params(params_of(r)).values() for r in ok]
        figs = [[r["achieved_speed"] for r in ok], [r["step_length"] for r in ok], [r["step_duration"] for r in ok]]
        ours[cond] = [(paper, name, rs, tuple(pearson([v.get(name, math.nan) for v in vals], f) for f in figs))
                      for paper, name, rs in entries]
    return ours


def print_paper_parameters(ours: dict[str, list[tuple[str, str, tuple, tuple]]]) -> None:
    """The paper's Table 3 parameters, its r beside ours, as a Markdown table."""
    print("\nThe paper's Table 3 parameters: the paper's r | ours\n")
    print("| condition | parameter (paper) | r speed | r step length | r step duration |")
    print("|---|---|---|---|---|")
    for cond, entries in ours.items():
        for paper, _name, a, b in entries:
            cells = " | ".join(f"{x:+.2f} \\| {_f(y) if math.isnan(y) else f'{y:+.2f}'}" for x, y in zip(a, b, strict=True))
            print(f"| {cond} | {paper} | {cells} |")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", nargs="?", default=str(ROOT / "results" / "speed_modulation"))
    ap.add_argument("--json", action="store_true", help="the figures as JSON instead of Markdown")
    args = ap.parse_args(argv)

    out = Path(args.folder)
    rows = json.loads((out / "table2.json").read_text())
    ranges = list(csv.DictReader((out / "ranges.csv").open()))
    table3 = list(csv.DictReader((out / "table3.csv").open()))
    # the base's path as the sweep was run: from its working folder (the repository root for the bundled sweep)
    base_params = Path(json.loads((out / "base" / "replay" / "summary.json").read_text())["params"])
    if not base_params.is_absolute() and not base_params.exists():
        base_params = ROOT / base_params
    ours = paper_parameters(rows, lambda r: base_params if r["base"] else
                            out / r["condition"] / f"{r['target_speed']:.2f}" / "best.par")
    spent = compute(out, rows)
    if args.json:
        print(json.dumps({"compute": spent, "rows": rows, "ranges": ranges, "table3": table3,
                          "paper_table3": {c: [{"paper": p, "name": n, "paper_r": list(a), "r": list(b)} for p, n, a, b in e]
                                           for c, e in ours.items()}}, indent=2))
        return 0
    print("Table 2: ranges over the solutions that walk 10 s (fresh replay), ours | the paper's\n")
    print("| condition | solutions (walking) | speed (m/s) | step length (m) | step duration (s) |")
    print("|---|---|---|---|---|")
    for r in ranges:
        ref = r["reference_speed_min"] != ""

        def both(f: str, rr: dict = r, has_ref: bool = ref) -> str:
            mine = _range(rr[f"{f}_min"], rr[f"{f}_max"])
            return f"{mine} \\| {_range(rr[f'reference_{f}_min'], rr[f'reference_{f}_max'])}" if has_ref else mine

        print(f"| {r['condition']} | {r['solutions']} ({r['walking']}) | {both('speed')} | {both('step_length')} | "
              f"{both('step_duration')} |")
    print("\nCompute: the optimizations finished, their evaluations (10 s each, a fall ends one early), the optimizer's wall time "
          "(simulations on the workers, CMA-ES, checkpoints) and the fresh replays'\n")
    print("| condition | optimizations | evaluations | optimizer wall (min) | replays (s) |")
    print("|---|---|---|---|---|")
    for name, c in spent.items():
        print(f"| {name} | {c['optimizations']} | {c['evaluations']} | {c['optimizer_s'] / 60:.1f} | {c['replay_s']:.0f} |")
    print("\nEvery solution (target: the gait window's centre; achieved: the fresh replay, no pushes, no noise; "
          "optimized: the same solution on the scenario it was optimized on, pushes and noise, compiled plant)\n")
    print("| condition | target | achieved | walks | step length | step duration | objective | optimized | from | "
          "evaluations |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        walks = "yes" if r["walks"] else f"falls {r['fall_time']:.2f} s" if r["fall_time"] else "no"
        target = f"{r['target_speed']:.2f}" + (" (base)" if r["base"] else "")
        opt = _f(r.get("optimization_speed"), 3) + (" (falls)" if r.get("optimization_fell") else "")
        print(f"| {r['condition']} | {target} | {_f(r['achieved_speed'], 3)} | {walks} | {_f(r['step_length'])} | "
              f"{_f(r['step_duration'])} | {_f(r['objective'], 3)} | {opt} | {r['start'] or '-'} | {r['evaluations']} |")
    summary = json.loads((out / "table3.json").read_text())["summary"] if (out / "table3.json").exists() else {}
    print("\nTable 3, how many pass: parameters that vary, those with |r| > 0.8, and how many would by chance "
          "(a parameter that only drifts along the continuation)\n")
    print("| condition | solutions | parameters varying | above 0.8 | expected by chance |")
    print("|---|---|---|---|---|")
    for name, v in summary.items():
        chance = "-" if v["expected_by_chance"] is None else f"{v['expected_by_chance']:.0f} ({100 * v['chance_rate']:.0f} %)"
        print(f"| {name} | {v['solutions']} | {v['parameters_varying']} | {v['above_threshold']} | {chance} |")
    print("\nTable 3: parameters with |r| > 0.8 (ours)\n")
    print("| condition | parameter | solutions | r speed | r step length | r step duration |")
    print("|---|---|---|---|---|---|")
    for r in table3:
        print(f"| {r['condition']} | `{r['parameter']}` | {r['solutions']} | {r['r_speed']} | {r['r_step_length']} | "
              f"{r['r_step_duration']} |")
    print_paper_parameters(ours)
    return 0


if __name__ == "__main__":
    sys.exit(main())
