"""How robust each speed-modulation condition's ends are: the run repeated under draws of sensor noise.

    python scripts/speed_robustness.py [--table results/speed_modulation_combined/table2.csv]
                                       [--out results/speed_modulation_combined/robustness] [--ends K]
                                       [--seeds N] [--noise SD] [--backend compiled] [--duration S]
                                       [--json]
                                       [--reference results/speed_modulation]

Table 2's `walks` is one deterministic run (the sweeps' replay: the unperturbed scenario, 10 s, no
pushes, no noise). A gait at the edge of falling walks that run and falls after the smallest change:
another plant's integration (the referee, `scripts/speed_referee.py`), another integrator accuracy,
or noise. This runs each condition's K slowest and K fastest walking solutions of the combined table
(`scripts/speed_combined.py`) on the same scenario and duration (or `--duration` s) with
proportional sensor noise of SD (default 0.01, the paper's noise_p) under N seeds (default 8,
seeds 0 to N-1), and prints and writes (`OUT/robustness.csv`) how many of the N runs walk the
whole run, their speeds and the falls' times. A row already in OUT for the same file bytes, scenario, duration, backend, noise and
seeds is reused. A missing table or reference, or a bad option, is an error (exit 2), and nothing
is written.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import statistics
import sys
from collections.abc import Iterable, Iterator
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

COLUMNS = ("condition", "end", "target_speed", "params", "params_sha256", "scenario", "duration", "backend", "noise", "seeds",
           "pybullet_speed", "walks", "speed_min", "speed_median", "speed_max", "fall_times")
SPEEDS = ("speed_min", "speed_median", "speed_max")
#: what must match for a row of an earlier robustness.csv to be reused
KEY = ("params", "params_sha256", "scenario", "duration", "backend", "noise", "seeds")


class Draws:
    """The closed loops of the noise draws (seeds 0 to ``seeds - 1``), the first built at once and
    the others on first iteration, so that a run whose rows are all reused builds one."""

    def __init__(self, scenario: Path, backend: str, noise: float, seeds: int) -> None:
        from runtime.closed_loop import ClosedLoop

        self._make = lambda k: ClosedLoop(scenario, backend=backend, overrides={"sensor_noise": noise, "seed": k})
        self.seeds = seeds
        self.loops = [self._make(0)]

    @property
    def first(self) -> object:
        return self.loops[0]

    def __iter__(self) -> Iterator[object]:
        for k in range(self.seeds):
            if k == len(self.loops):
                self.loops.append(self._make(k))
            yield self.loops[k]

    def close(self) -> None:
        for loop in self.loops:
            loop.close()


def robustness(loops: Iterable, params: Path, duration: float | None = None) -> tuple[list[float], list[float]]:
    """The speeds of the runs that walk and the fall times of those that do not, one run of
    ``duration`` s (default: the scenario's) per loop."""
    from compiler.scone_par import apply, read_params

    speeds, falls = [], []
    pf = read_params(params)
    for loop in loops:
        run = loop.run(apply(loop.table, pf, strict=True, removed=loop.circuit.removed), duration=duration)
        if run.fell or run.failed:
            falls.append(float(run.fall_time) if run.fall_time is not None else float("nan"))
        else:
            speeds.append(float(loop.gait(run).speed))
    return speeds, falls


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--table", type=Path, default=ROOT / "results" / "speed_modulation_combined" / "table2.csv",
                    help="the combined Table 2 (scripts/speed_combined.py)")
    ap.add_argument("--out", type=Path, default=ROOT / "results" / "speed_modulation_combined" / "robustness")
    ap.add_argument("--ends", type=int, default=1, metavar="K", help="solutions at each end of each condition (default 1)")
    ap.add_argument("--seeds", type=int, default=8, metavar="N", help="noise draws per solution (default 8)")
    ap.add_argument("--noise", type=float, default=0.01, metavar="SD",
                    help="proportional sensor noise (default 0.01, the paper's)")
    ap.add_argument("--backend", default="compiled", help="plant backend (default compiled)")
    ap.add_argument("--duration", type=float, default=None, metavar="S",
                    help="seconds per run (default: the reference sweep's replay's), e.g. 30 to ask whether a "
                    "gait that walks 10 s keeps walking")
    ap.add_argument("--json", action="store_true", help="the rows as JSON instead of Markdown")
    ap.add_argument("--reference", type=Path, default=ROOT / "results" / "speed_modulation",
                    help="the sweep whose replay the combined table shares (its first folder)")
    args = ap.parse_args(argv)
    if not args.table.exists():
        print(f"{args.table}: error[io-error]: no such table; allowed: the table2.csv that "
              "`python scripts/speed_combined.py` writes", file=sys.stderr)
        return 2
    for name, value, least in (("--ends", args.ends, 1), ("--seeds", args.seeds, 1)):
        if value < least:
            print(f"{name} {value}: error[value]: allowed: a whole number of {least} or more", file=sys.stderr)
            return 2
    if args.duration is not None and not args.duration > 0:
        print(f"--duration {args.duration}: error[value]: allowed: seconds above 0", file=sys.stderr)
        return 2
    if not args.noise > 0:
        print(f"--noise {args.noise}: error[value]: allowed: a standard deviation above 0", file=sys.stderr)
        return 2
    from speed_referee import csv_text, ends
    from speed_table import _f

    from netspec.errors import SpecError
    from netspec.fileio import atomic_write_text
    from runtime.combined import read_sweep
    from runtime.simulate import file_digest

    try:
        reference = read_sweep(args.reference, ROOT)  # every combined row replays as it does
        scenario = reference.path(reference.spec.replay_scenario or reference.spec.scenario)
        # one loop per noise draw, the first built now (a bad scenario is reported before any run),
        # the others when a row is not reused (building the eight takes seconds)
        loops = Draws(scenario, args.backend, args.noise, args.seeds)
    except SpecError as exc:
        print(exc, file=sys.stderr)  # every diagnostic, one a line
        return 2

    os.chdir(ROOT)  # the table's parameter files are written from the repository root
    with args.table.open() as f:
        rows = list(csv.DictReader(f))
    done = {}
    if (args.out / "robustness.csv").exists():
        with (args.out / "robustness.csv").open() as f:
            done = {tuple(r.get(k) for k in KEY): r for r in csv.DictReader(f)}  # an older file: no match
    scen = os.path.relpath(scenario, ROOT)
    duration = args.duration or reference.spec.replay_duration or loops.first.spec.duration
    got = []
    try:
        for end, r in ends(rows, args.ends):
            params = ROOT / r["params"]
            row = {"condition": r["condition"], "end": end, "target_speed": float(r["target_speed"]), "params": r["params"],
                   "params_sha256": file_digest(params), "scenario": scen, "duration": repr(duration), "backend": args.backend,
                   "noise": repr(args.noise), "seeds": str(args.seeds), "pybullet_speed": float(r["achieved_speed"])}
            old = done.get(tuple(str(row[k]) for k in KEY))
            if old is not None:
                row.update({k: float(old[k]) if old[k] != "" else None for k in SPEEDS},
                           walks=int(old["walks"]), fall_times=[float(v) for v in old["fall_times"].split()])
            else:
                print(f"{r['params']}: {args.seeds} runs on {args.backend}, noise {args.noise}", file=sys.stderr)
                speeds, falls = robustness(loops, params, duration)
                spread = (min(speeds), statistics.median(speeds), max(speeds)) if speeds else (None, None, None)
                row.update(dict(zip(SPEEDS, spread, strict=True)), walks=len(speeds), fall_times=sorted(falls))
            got.append(row)
    except SpecError as exc:
        print(exc, file=sys.stderr)  # every diagnostic, one a line
        return 2
    finally:
        loops.close()
    args.out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(args.out / "robustness.csv", csv_text(got, COLUMNS))
    if args.json:
        print(json.dumps(got, indent=2))
        return 0
    print(f"| condition | end | target | PyBullet (no noise) | walks of {args.seeds} draws | their speeds: min / median / max "
          "| falls at (s) | params |")
    print("|---|---|---|---|---|---|---|---|")
    for g in got:
        speeds = " / ".join(_f(g[k], 3) for k in SPEEDS) if g["walks"] else "-"
        falls = ", ".join(_f(t) for t in g["fall_times"]) or "-"
        print(f"| {g['condition']} | {g['end']} | {g['target_speed']:.2f} | {_f(g['pybullet_speed'], 3)} | {g['walks']} "
              f"| {speeds} | {falls} | `{g['params']}` |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
