"""What the runs around a solution do: candidates drawn as CMA-ES draws its first generation.

    python scripts/neighbourhood.py SCENARIO PARAMS [--sigma 0.1] [--draws 16] [--seed 5]
                                    [--backend compiled] [--duration S] [--json]

An optimization started at PARAMS with step `--sigma` samples its first candidates around it: each
free parameter moved by sigma times its prior standard deviation (times a normal draw), clipped to
its bounds. This draws `--draws` such candidates (a normal generator seeded with `--seed`), runs
each on SCENARIO (PARAMS itself first), and prints for each run whether and when it falls, its
gait speed and step length, its mean forward speed in each second, and its forward speed at the
end, so that a fall backwards (a stall: the body no longer gets over the stance leg) is told from
one forwards. A search at a slow end whose candidates mostly fall is read with it
(docs/speed_modulation.md). A bad file or option is an error (exit 2).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))


def draws(table: object, sigma: float, n: int, seed: int) -> list[dict[str, float]]:
    """``n`` sets of values for the table's free parameters, each moved from its value by
    ``sigma`` prior standard deviations times a normal draw, clipped to its bounds (a parameter
    whose prior has no spread moves by 1e-3 or 1 % of its value, as the optimizer's steps do)."""
    from runtime.optimize import initial_stds

    rng = np.random.default_rng(seed)
    free = [p for p in table if not p.fixed]
    x0 = np.array([p.value for p in free])
    stds = initial_stds(x0, np.array([p.prior.std for p in free]))
    out = []
    for _ in range(n):
        values = {}
        for p, x, std in zip(free, x0, stds, strict=True):
            values[p.name] = float(np.clip(x + sigma * std * rng.standard_normal(), p.prior.lower, p.prior.upper))
        out.append(values)
    return out


def describe(loop: object, table: object, duration: float | None) -> dict:
    """One run's fall, gait speed and step length, mean forward speed per second and at the end."""
    run = loop.run(table, duration=duration)
    gait = loop.gait(run)
    t, vx = run.time, run.com_velocity[:, 0]
    per = [float(np.mean(vx[(t >= a) & (t < a + 1)])) for a in range(int(math.ceil(t[-1] + 1e-9)))] if len(t) else []
    return {"falls": bool(run.fell or run.failed), "fall_time": run.fall_time, "failed": run.failed,
            "speed": float(gait.speed), "step_length": gait.step_length,
            "speed_per_second": [round(v, 3) for v in per if not math.isnan(v)],
            "final_forward_speed": float(vx[-1]) if len(vx) else None}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("scenario", type=Path)
    ap.add_argument("params", type=Path)
    ap.add_argument("--sigma", type=float, default=0.1, help="the step, in prior standard deviations (default 0.1)")
    ap.add_argument("--draws", type=int, default=16, help="candidates (default 16)")
    ap.add_argument("--seed", type=int, default=5, help="the draws' generator seed (default 5)")
    ap.add_argument("--backend", default="compiled", help="plant backend (default compiled)")
    ap.add_argument("--duration", type=float, default=None, help="seconds (default: the scenario's)")
    ap.add_argument("--json", action="store_true", help="the runs as JSON instead of Markdown")
    args = ap.parse_args(argv)
    for name, ok, allowed in (("--sigma", args.sigma > 0, "a step above 0"), ("--draws", args.draws >= 1, "1 or more"),
                              ("--duration", args.duration is None or args.duration > 0, "seconds above 0")):
        if not ok:
            print(f"{name} {getattr(args, name[2:])}: error[value]: allowed: {allowed}", file=sys.stderr)
            return 2
    from compiler.scone_par import apply, read_params
    from netspec.errors import SpecError
    from runtime.closed_loop import ClosedLoop

    try:
        loop = ClosedLoop(args.scenario, backend=args.backend)
        base = apply(loop.table, read_params(args.params), strict=True, removed=loop.circuit.removed)
    except SpecError as exc:
        print(exc, file=sys.stderr)  # every diagnostic, one a line
        return 2
    try:
        runs = [{"draw": "start", **describe(loop, base, args.duration)}]
        for i, values in enumerate(draws(base, args.sigma, args.draws, args.seed)):
            runs.append({"draw": i, **describe(loop, base.with_values(values), args.duration)})
    finally:
        loop.close()
    if args.json:
        print(json.dumps(runs, indent=2))
        return 0
    fell = [r for r in runs[1:] if r["falls"]]
    back = [r for r in fell if r["final_forward_speed"] is not None and r["final_forward_speed"] < 0]
    print(f"{len(runs) - 1 - len(fell)} of {len(runs) - 1} draws walk; {len(fell)} fall, {len(back)} of them backwards "
          f"(sigma {args.sigma}, seed {args.seed}, {args.backend})\n")
    print("| draw | falls at (s) | gait speed (m/s) | step length (m) | mean forward speed each second (m/s) | at the end |")
    print("|---|---|---|---|---|---|")
    for r in runs:
        sl = "-" if r["step_length"] is None else f"{r['step_length']:.2f}"
        end = "-" if r["final_forward_speed"] is None else f"{r['final_forward_speed']:+.2f}"
        ft = "-" if not r["falls"] else (f"{r['fall_time']:.2f}" if r["fall_time"] is not None else r["failed"])
        print(f"| {r['draw']} | {ft} | {r['speed']:.3f} | {sl} | {', '.join(f'{v:.2f}' for v in r['speed_per_second'])} "
              f"| {end} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
