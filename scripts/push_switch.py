"""Do the pushes switch a sweep solution's gait? Its speed before and after them, pushed and not.

    python scripts/push_switch.py [SWEEP_FOLDER] [--condition full_control] [--json] [--backend compiled]

For every solution of one condition of a finished `netspec sweep` (``SWEEP_FOLDER``, default
``results/speed_modulation``), the solution is replayed for 10 s on the scenario it was optimized
on (the pelvis pushes at 3 and 4 s, the sensor noise) and on the sweep's replay scenario (no
pushes, no noise), and the pelvis's mean forward speed is printed over 1-3 s (before the pushes)
and over 5-10 s (after them), with whether the run falls. A solution whose speed after the pushes
differs from its speed before them, while the unperturbed run keeps its speed, has two gaits and
the pushes carry it from one to the other (docs/speed_modulation.md).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

WINDOWS = ((1.0, 3.0), (5.0, 10.0))


def _speeds(run_dir: Path) -> tuple[list[float | None], bool]:
    """The pelvis's mean forward speed over each of :data:`WINDOWS` (``None`` where the run has
    ended before), and whether it fell."""
    data = np.load(run_dir / "trajectories.npz", allow_pickle=False)
    t, q = data["time"], data["q"][:, list(data["coordinates"]).index("pelvis_tx")]
    out = []
    for a, b in WINDOWS:
        m = (t >= a) & (t <= b)
        out.append(float((q[m][-1] - q[m][0]) / (t[m][-1] - t[m][0])) if m.sum() > 1 and t[-1] >= b - 0.01 else None)
    return out, bool(json.loads((run_dir / "summary.json").read_text())["fell"])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("folder", nargs="?", default=str(ROOT / "results" / "speed_modulation"))
    ap.add_argument("--condition", default="full_control")
    ap.add_argument("--backend", default="compiled")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    from runtime.simulate import simulate

    out = Path(args.folder)
    spec = json.loads((out / "sweep.json").read_text())["spec"]
    sweep_dir = Path(json.loads((out / "sweep.json").read_text())["sweep"]).parent
    scenario = sweep_dir / spec["scenario"]
    replay = sweep_dir / (spec.get("replay_scenario") or spec["scenario"])
    base = sweep_dir / spec["base"]
    solutions = [("base", base)] + sorted((d.name, d / "best.par") for d in (out / args.condition).iterdir()
                                          if (d / "best.par").exists() and (d / "summary.json").exists())
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, params in solutions:
            row = {"target": name}
            for label, scen in (("pushed", scenario), ("unperturbed", replay)):
                folder = Path(tmp) / f"{name}_{label}"
                simulate(scen, folder, params, 10.0, args.backend, report=False)
                (before, after), fell = _speeds(folder)
                row[label] = {"before": before, "after": after, "fell": fell}
            rows.append(row)
    if args.json:
        print(json.dumps({"condition": args.condition, "windows_s": WINDOWS, "backend": args.backend, "rows": rows}, indent=2))
        return 0

    def f(v: float | None) -> str:
        return "-" if v is None else f"{v:.3f}"

    print(f"{args.condition}: pelvis speed (m/s) over 1-3 s and 5-10 s, {args.backend} plant\n")
    print("| target | pushed, 1-3 s | pushed, 5-10 s | unperturbed, 1-3 s | unperturbed, 5-10 s |")
    print("|---|---|---|---|---|")
    for r in rows:
        p, u = r["pushed"], r["unperturbed"]
        print(f"| {r['target']} | {f(p['before'])} | {f(p['after'])}{' (falls)' if p['fell'] else ''} | {f(u['before'])} | "
              f"{f(u['after'])}{' (falls)' if u['fell'] else ''} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
