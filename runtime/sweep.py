"""``netspec sweep SWEEP.yaml --out DIR``: a speed-modulation sweep (the paper's Tables 2 and 3).

Every condition (a set of parameters frozen at the base solution: none for full control, the
reflexes, the CPGs, the balance PD, the CPG frequency) is optimized for every target speed, with
the scenario's gait measures' window moved to ``[target - window, target + window]``
(:func:`runtime.assembly.with_speed_window`). The targets are taken ring by ring outward from the
base solution's speed, every condition at one distance before any at the next, and each
optimization starts from the nearest target of its condition already solved on the same side of
the base speed (its replay walks), else from the base solution: the paper's continuation.

The output folder holds, per condition and target, ``CONDITION/TARGET/``: the optimization
(checkpoint, best.par, history.csv, summary.json, convergence.png), ``start.par`` and
``start.json`` (the parameter set it started from, copied at its first generation so that
``--resume`` continues the same problem after the solution it came from is improved, and where
that was) and ``replay/summary.json``, the best replayed afresh on ``replay_scenario`` for its own
duration (or ``replay_duration``): the table's figures. A replay is made again when its
parameters are newer or its scenario, backend, duration or window is not the spec's. ``base/replay`` and ``base/scored`` are the base solution's replay and its score on the
optimized scenario (with ``also_score``, every candidate is also run on those scenarios and the
objective is the mean: ``base/scored_NAME`` are the base's runs on them, and its objective in the
tables is that mean too). After every finished optimization the tables are rewritten:

- ``table2.csv``: ``condition,target_speed,achieved_speed,walks,step_length,step_duration,objective``
  (the base solution is a row of every condition, at ``base_speed``); ``table2.json`` the same
  rows with the start, the fall time, the evaluations and the replay's own objective;
- ``ranges.csv``: each condition's range of speed, step length and step duration over the
  solutions that walk, beside the ``reference`` ranges;
- ``table3.csv``: per condition, the parameters whose Pearson correlation with speed, step length
  or step duration over the walking solutions reaches ``|r| > 0.8`` (the paper's threshold);
  ``table3.json`` the same with, per condition, how many parameters vary and how many would pass
  by chance (:func:`chance_rate`: a parameter that only drifts along the continuation);
- ``speed_modulation.png``: stride length, stride duration and the CPG frequency against speed;
- ``CONDITION/solutions.html``: each condition's replays side by side (``netspec compare``).

A finished optimization is not run again and an unfinished one resumes from its checkpoint, so a
sweep is continued in pieces with ``--resume`` (and given more generations by raising
``search.generations``, more targets or more conditions); a ``--resume`` whose spec would give
the finished runs another meaning (another scenario, base, window, duration, backend, search,
``also_score``, or a condition of the same name freezing other parameters) is refused (:func:`check_same_sweep`),
and without it a folder that holds a sweep already is refused.
"""

from __future__ import annotations

import csv
import hashlib
import io
import json
import math
import os
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np

from netspec.errors import Diagnostic, Location, SpecError
from netspec.fileio import atomic_write_bytes, atomic_write_text
from netspec.scenario import free_coordinates
from netspec.study import SweepCondition, SweepSpec, load_sweep, target_name

MANIFEST = "sweep.json"
TABLE2 = ("condition", "target_speed", "achieved_speed", "walks", "step_length", "step_duration", "objective")
FIGURES = ("speed", "step_length", "step_duration")
THRESHOLD = 0.8  # |r| the paper's Table 3 reports (Di Russo et al. 2023, section 2.6)


def plan(spec: SweepSpec) -> Iterator[tuple[SweepCondition, float]]:
    """(condition, target) in the order they are optimized: ring by ring outward from the base
    speed (nearest targets first, the slower of two at one distance first), every condition at a
    ring before the next ring."""
    order = sorted(spec.targets, key=lambda t: (round(abs(t - spec.base_speed), 9), t))
    for t in order:
        for c in spec.conditions:
            yield c, t


def start_for(spec: SweepSpec, target: float, walked: dict[float, bool]) -> float | None:
    """The target whose solution the optimization for ``target`` starts from: of the targets of
    the same condition already solved on the same side of the base speed and nearer to it, the
    nearest to ``target`` whose replay walks; ``None`` for the base solution."""
    side = math.copysign(1.0, target - spec.base_speed)
    inner = [t for t, ok in walked.items() if ok and math.copysign(1.0, t - spec.base_speed) == side
             and abs(t - spec.base_speed) < abs(target - spec.base_speed)]
    return min(inner, key=lambda t: abs(t - target)) if inner else None


def start_speeds(spec: SweepSpec, target: float) -> dict[str, float] | None:
    """The start's coordinate speeds for a target's optimization and replays (``start_speed:
    target``: ``start_coordinate`` at the target), else ``None`` (the scenario's start)."""
    return {spec.start_coordinate: float(target)} if spec.start_speed == "target" else None


def window(spec: SweepSpec, target: float) -> list[float]:
    return [round(target - spec.window, 9), round(target + spec.window, 9)]


def _frozen_names(spec: SweepSpec, scenario: str, base_par: Path, also_score: tuple[str, ...] = ()
                  ) -> tuple[dict[str, set[str]], dict[str, float], dict[str, tuple[tuple[str, float], ...]]]:
    """Each condition's frozen names (an empty selection is an error at its line), the base
    solution's values, and each condition's ``search.step_scale`` pairs (those that select a
    parameter it leaves free); a ``start_coordinate`` the plant does not move, an ``also_score``
    scenario whose parameters are not the scenario's, or a ``step_scale`` pattern that selects
    nothing free in any condition, a name twice or has a factor not above 0, is an error at its
    line."""
    from compiler.scone_par import apply, read_params
    from runtime.assembly import assemble
    from runtime.optimize import parameter_mismatch, select_frozen, select_scaled

    asm = assemble(scenario)
    table = apply(asm.table, read_params(base_par), strict=True, removed=asm.circuit.removed)
    free = [p.name for p in table if not p.fixed]
    groups = {p.name: p.group for p in table}
    out, diags = {}, []
    for i, other in enumerate(also_score):
        if any(parameter_mismatch(table, assemble(other).table, free)):
            diags.append(Diagnostic("bad-value", f"also_score[{i}] {spec.also_score[i]!r} has other (or other free) "
                                    "parameters than the scenario", spec.where("also_score", i),
                                    "a scenario of the same network and plant (e.g. another seed, or without the pushes)"))
    if spec.start_speed == "target":
        movable = free_coordinates(asm.plant)
        if spec.start_coordinate not in movable:
            diags.append(Diagnostic("unknown-coordinate", f"start_coordinate {spec.start_coordinate!r} is not a free "
                                    "coordinate of the scenario's plant", spec.where("start_coordinate"),
                                    ", ".join(movable)))
    _, _, twice, _ = select_scaled(free, groups, tuple(spec.search.step_scale.items()))
    for pat, f in spec.search.step_scale.items():
        if not (math.isfinite(f) and f > 0):
            diags.append(Diagnostic("bad-value", f"search.step_scale {pat!r}: {f!r} is not a finite number above 0",
                                    spec.where("search", "step_scale", pat), "a factor above 0, e.g. 10"))
    diags += [Diagnostic("bad-value", f"search.step_scale: {n} is selected by two patterns", spec.where("search", "step_scale"),
                         "patterns that select each parameter once") for n in sorted(set(twice))]
    for i, c in enumerate(spec.conditions):
        names, empty = select_frozen(free, groups, c.freeze)
        diags += [Diagnostic("patch-selects-nothing", f"conditions[{i}].freeze {p!r} selects no free parameter",
                             spec.where("conditions", i, "freeze"), "globs over parameter names, or @reflex, @cpg, "
                             "@balance, @gait, @scenario, @drive") for p in empty]
        if len(names) == len(free):
            diags.append(Diagnostic("bad-value", f"conditions[{i}].freeze leaves nothing to optimize",
                                    spec.where("conditions", i, "freeze"), "patterns that leave some parameters free"))
        out[c.name] = names
    scale: dict[str, tuple[tuple[str, float], ...]] = {c.name: () for c in spec.conditions}
    for pat, f in spec.search.step_scale.items():  # a pattern no condition leaves anything free for is unused
        hit, _ = select_frozen(free, groups, [pat])
        takers = [c.name for c in spec.conditions if hit - out[c.name]]
        for name in takers:
            scale[name] += ((pat, f),)
        if not takers:
            diags.append(Diagnostic("patch-selects-nothing", f"search.step_scale {pat!r} selects no parameter free in any "
                                    "condition", spec.where("search", "step_scale", pat), "globs over the free parameters' "
                                    "names, or @reflex, @cpg, @balance, @gait, @scenario, @drive"))
    if diags:
        raise SpecError(diags)
    return out, {p.name: float(p.value) for p in table}, scale


def run_sweep(path: str | Path, out: str | Path, resume: bool = False, executor: str | None = None,
              workers: int | None = None, only: list[str] | None = None,
              display: Callable[[str], None] | None = None, tables_only: bool = False) -> list[dict]:
    """Run (or continue) a sweep; returns the table's rows (also written to ``out``). ``only``
    limits it to these conditions (the others' finished runs still go in the tables);
    ``tables_only`` runs nothing and rewrites the tables from the finished runs (with
    ``resume``, on a folder that holds the sweep).

    Raises
    ------
    SpecError
        For any mistake in the sweep, its scenarios or parameter files (located), an unknown
        condition in ``only``, or an output folder that holds another sweep without ``resume``.
    """
    from compiler.scone_par import read_params
    from runtime.optimize import CHECKPOINT, Optimization, Settings
    from runtime.simulate import fresh_replay, simulate

    spec, base = load_sweep(path)
    names = [c.name for c in spec.conditions]
    unknown = [n for n in only or [] if n not in names]
    if unknown:
        raise SpecError([Diagnostic("unknown-condition", f"--condition {n!r} is not a condition of {path}",
                                    Location("<command line>"), ", ".join(names)) for n in unknown])

    def rel(value: str) -> str:
        return os.path.relpath(base / value)

    out = Path(out)
    manifest = out / MANIFEST
    if manifest.exists() and not resume:
        raise SpecError([Diagnostic("io-error", f"{out} holds a sweep already", Location(str(manifest)),
                                    "--resume to continue it, or another --out")])
    if tables_only and not manifest.exists():
        raise SpecError([Diagnostic("io-error", f"{out} holds no sweep to make tables from", Location(str(manifest)),
                                    "the --out folder of a sweep")])
    check_backends(spec)
    if manifest.exists():
        check_same_sweep(spec, json.loads(manifest.read_text()).get("spec") or {}, out)
    scenario, replay_scenario = rel(spec.scenario), rel(spec.replay_scenario or spec.scenario)
    also_score = tuple(rel(a) for a in spec.also_score)
    base_par = Path(rel(spec.base))
    frozen, base_values, step_scale = _frozen_names(spec, scenario, base_par, also_score)
    say = display or (lambda _line: None)
    replay_backend = spec.replay_backend or spec.backend

    def replay(params: Path, folder: Path, target: float, scen: str, backend: str | None,
               duration: float | None, start: dict[str, float] | None) -> dict:
        """The run of ``params`` on ``scen`` from ``start`` (coordinate speeds; ``None``: the
        scenario's), made afresh unless the one in ``folder`` is of the same parameters, newer
        than them, on the same scenario, backend, duration, window and start."""
        expect: dict = {"scenario": Path(scen), "speed_window": window(spec, target), "start_speeds": start}
        if backend is not None:
            expect["backend"] = backend
        if duration is not None:
            expect["requested_duration"] = duration
        s = fresh_replay(folder, params, **expect)
        if s is not None:
            return s
        say(f"replaying {params} on {scen}")
        return simulate(scen, folder, params, duration, backend, report=False, speed=window(spec, target),
                        start_speeds=start).summary

    out.mkdir(parents=True, exist_ok=True)
    base_replay = replay(base_par, out / "base" / "replay", spec.base_speed, replay_scenario, replay_backend,
                         spec.replay_duration, None)
    base_scored = replay(base_par, out / "base" / "scored", spec.base_speed, scenario, spec.backend, spec.duration, None)
    if also_score:  # the base scored as its optimizations are: the mean over the scenarios, a fall in any
        scored = [base_scored] + [replay(base_par, out / "base" / f"scored_{Path(a).stem}", spec.base_speed, a,
                                         spec.backend, spec.duration, None) for a in also_score]
        objectives = [(s.get("measures") or {}).get("objective") for s in scored]
        base_scored = {**base_scored, "fell": any(s["fell"] for s in scored),
                       "measures": {**(base_scored.get("measures") or {}),
                                    "objective": None if None in objectives else float(np.mean(objectives))}}
    # written once the sweep has started: a mistake found before this leaves no folder to refuse
    atomic_write_text(manifest, json.dumps({"sweep": str(path), "spec": spec.model_dump()}, indent=2) + "\n")
    walked: dict[str, dict[float, bool]] = {n: {} for n in names}
    solved: dict[tuple[str, float], dict] = {}

    def record(c: SweepCondition, t: float, folder: Path) -> None:
        """A finished optimization's row (its replay made if it is missing or stale)."""
        s = json.loads((folder / "summary.json").read_text())
        r = replay(folder / "best.par", folder / "replay", t, replay_scenario, replay_backend, spec.replay_duration,
                   start_speeds(spec, t))
        start = json.loads((folder / "start.json").read_text())
        walked[c.name][t] = not r["fell"] and not r["failed"]
        solved[(c.name, t)] = {"optimization": s, "replay": r, "start": start["from"], "folder": folder}

    # every run already finished goes in the tables from their first writing on: a resumed sweep
    # rewrites them after each optimization, and runs of rings it has not reached yet may be done
    # (a sweep stopped and resumed with --condition). Recording a run of an outer ring early
    # changes no start: a start comes from a target nearer to the base than its own.
    for c, t in plan(spec):
        folder = out / c.name / target_name(t)
        if _finished(folder, spec.search.generations):
            record(c, t, folder)
    for c, t in plan(spec):
        folder = out / c.name / target_name(t)
        if _finished(folder, spec.search.generations) or tables_only or (only and c.name not in only):
            continue  # a finished run is recorded above
        start_file, start_par = folder / "start.json", folder / "start.par"
        if not (start_file.exists() and start_par.exists()):  # else the start chosen at the first generation
            at = start_for(spec, t, walked[c.name])
            src = base_par if at is None else out / c.name / target_name(at) / "best.par"
            _check_frozen(src, frozen[c.name], base_values)
            # a copy: the solution it came from may be improved later (more generations) and
            # the checkpoint's problem must stay the one it was started on
            atomic_write_bytes(start_par, src.read_bytes())
            atomic_write_text(start_file, json.dumps({"from": "base" if at is None else target_name(at),
                                                      "params": os.path.relpath(src, folder)}, indent=2) + "\n")
        start = json.loads(start_file.read_text())
        settings = Settings(scenario=scenario, init=str(start_par), generations=spec.search.generations,
                            popsize=spec.search.popsize, sigma=spec.search.sigma, seed=spec.search.seed,
                            freeze=list(c.freeze), duration=spec.duration, backend=spec.backend,
                            speed=window(spec, t), start_speeds=start_speeds(spec, t), also_score=also_score,
                            step_scale=step_scale[c.name])
        opt = Optimization(settings, folder, resume=(folder / CHECKPOINT).exists())
        try:
            say(f"{c.name} {target_name(t)} m/s (window {window(spec, t)}, from {start['from']}): generation "
                f"{opt.state['generation']} of {spec.search.generations}")
            if opt.state["generation"] < spec.search.generations:
                opt.run(lambda line, c=c, t=t: say(f"{c.name} {target_name(t)}: {line}"), executor=executor,
                        workers=workers)
            else:
                opt.finish()
        finally:
            opt.close()
        record(c, t, folder)
        rows = write_tables(spec, out, solved, base_replay, base_scored, read_params)
    rows = write_tables(spec, out, solved, base_replay, base_scored, read_params)
    solution_pages(spec, out, solved, names, say)
    return rows


def solution_pages(spec: SweepSpec, out: Path, solved: dict, conditions: list[str],
                   say: Callable[[str], None]) -> None:
    """``CONDITION/solutions.html`` for each of ``conditions``: its solutions' replays side by side
    (``netspec compare``: joint angles, pelvis tilt and ground force per % gait cycle on the
    normative bands, activations, the gait figures), the base first, then by target; written when
    the sweep has run, and only where its replays changed (a page's stamp is a hash of its labels
    and its replays' summaries, which each fresh replay rewrites). The replays' trajectories are
    not committed (20 MB each): where one is missing the page is left as it is, and said so."""
    from runtime.compare import compare, page_stamp

    for name in conditions:
        mine = sorted(t for n, t in solved if n == name)
        if not mine:
            continue
        folders = [out / "base" / "replay"] + [solved[(name, t)]["folder"] / "replay" for t in mine]
        missing = [f for f in folders if not (f / "trajectories.npz").exists()]
        if missing:
            say(f"{name}/solutions.html not rewritten: no trajectories in {missing[0]} (replay it afresh to make them)")
            continue
        labels = [f"base {spec.base_speed:g}"] + [f"{target_name(t)} m/s" for t in mine]
        digest = hashlib.sha256(json.dumps(labels).encode())
        for f in folders:
            digest.update((f / "summary.json").read_bytes())
        page = out / name / "solutions.html"
        if page_stamp(page) != digest.hexdigest():
            compare(folders, page, labels, stamp=digest.hexdigest())


def check_backends(spec: SweepSpec) -> None:
    """``backend`` and ``replay_backend`` name registered plant backends (a located error)."""
    from runtime.backends import PLANT_BACKENDS

    for key in ("backend", "replay_backend"):
        name = getattr(spec, key)
        if name is not None and name not in PLANT_BACKENDS:
            PLANT_BACKENDS.get(name, spec.where(key), key)


#: what a sweep's finished runs depend on: a --resume with any of these changed is refused
#: (more targets, more conditions, more generations, descriptions and the reference may change)
SAME_ON_RESUME = ("scenario", "replay_scenario", "backend", "replay_backend", "base", "base_speed", "window",
                  "duration", "replay_duration", "start_speed", "start_coordinate", "also_score")


def check_same_sweep(spec: SweepSpec, before: dict, out: Path) -> None:
    """Refuse to continue the sweep in ``out`` (its manifest's spec ``before``) with a spec whose
    finished runs would mean something else: another scenario, base, window, duration or backend,
    a condition of the same name that freezes other parameters, or another search (its generations
    aside)."""
    now = spec.model_dump()
    diags = []

    def differs(key: str, where: Location, was: object) -> None:
        diags.append(Diagnostic("bad-value", f"{key} differs from the sweep in {out} (it was {was!r}): its finished "
                                "runs would be tabulated as this spec's", where,
                                f"the value the sweep in {out} was started with, or another --out"))

    for key in SAME_ON_RESUME:
        if key in before and before[key] != now[key]:
            differs(key, spec.where(key), before[key])
    # (an empty step_scale is the default a manifest from before the option lacks)
    old_search = {k: v for k, v in (before.get("search") or {}).items() if k != "generations" and (k != "step_scale" or v)}
    new_search = {k: v for k, v in now["search"].items() if k != "generations" and (k != "step_scale" or v)}
    if old_search and old_search != new_search:
        differs("search (its generations aside)", spec.where("search"), old_search)
    old_conditions = {c["name"]: c.get("freeze", []) for c in before.get("conditions", [])}
    for i, c in enumerate(spec.conditions):
        if c.name in old_conditions and old_conditions[c.name] != list(c.freeze):
            differs(f"conditions[{i}].freeze of {c.name!r}", spec.where("conditions", i, "freeze"),
                    old_conditions[c.name])
    if diags:
        raise SpecError(diags)


def _finished(folder: Path, generations: int) -> bool:
    """An optimization that has run its generations and replayed its best."""
    f = folder / "summary.json"
    if not f.exists():
        return False
    s = json.loads(f.read_text())
    return s.get("generation", 0) >= generations and s.get("final") is not None and (folder / "start.json").exists()


def _check_frozen(params: Path, frozen: set[str], base: dict[str, float]) -> None:
    """A start file whose frozen parameters are not the base solution's values would freeze the
    condition somewhere else: an error (a folder edited by hand, or a base changed under a sweep)."""
    from compiler.scone_par import read_params

    values = read_params(params).values()
    off = [n for n in sorted(frozen) if n in values and not math.isclose(values[n], base[n], rel_tol=0, abs_tol=1e-12)]
    if off:
        raise SpecError([Diagnostic("bad-value", f"{params}: {len(off)} frozen parameters differ from the base solution "
                                    f"({', '.join(off[:3])}{' ...' if len(off) > 3 else ''})", Location(str(params)),
                                    "a start whose frozen parameters are the base's: the sweep's own best.par files")])


def _row(condition: str, target: float, replay: dict, objective: float | None) -> dict:
    walks = not replay["fell"] and not replay["failed"]
    return {"condition": condition, "target_speed": target, "achieved_speed": replay.get("speed"), "walks": walks,
            "step_length": replay.get("step_length"), "step_duration": replay.get("step_duration"),
            "objective": objective}


def write_tables(spec: SweepSpec, out: Path, solved: dict, base_replay: dict, base_scored: dict,
                 read_params: Callable) -> list[dict]:
    """table2.csv/json, ranges.csv, table3.csv and speed_modulation.png from the runs finished so
    far; returns table 2's rows (with the extras of table2.json)."""
    base_objective = (base_scored.get("measures") or {}).get("objective")
    rows, values = [], {}
    for c in spec.conditions:
        row = _row(c.name, spec.base_speed, base_replay, base_objective)
        rows.append({**row, "start": None, "base": True, "fall_time": base_replay["fall_time"],
                     "replay_objective": (base_replay.get("measures") or {}).get("objective"), "evaluations": 0,
                     "optimization_speed": base_scored.get("speed"), "optimization_fell": base_scored.get("fell")})
        values[(c.name, None)] = read_params(base_replay["params"]).values()
        for t in sorted(t for n, t in solved if n == c.name):
            s = solved[(c.name, t)]
            o, r = s["optimization"], s["replay"]
            rows.append({**_row(c.name, t, r, (o.get("best") or {}).get("objective")), "start": s["start"], "base": False,
                         "fall_time": r["fall_time"], "replay_objective": (r.get("measures") or {}).get("objective"),
                         "evaluations": o["evaluations"], "generations": o["generation"],
                         "optimization_seconds": o["optimizer_seconds"], "optimization_speed": (o.get("final") or {}).get("speed"),
                         "optimization_fell": (o.get("final") or {}).get("fell")})
            values[(c.name, t)] = read_params(s["folder"] / "best.par").values()
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=list(TABLE2), extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    w.writerows({k: _fmt(v) for k, v in r.items()} for r in rows)
    atomic_write_text(out / "table2.csv", buf.getvalue())
    atomic_write_text(out / "table2.json", json.dumps(rows, indent=2) + "\n")
    write_ranges(spec, rows, out / "ranges.csv")
    corr = correlations(spec, rows, values)
    summary = {}
    for c in spec.conditions:
        mine = [r for r in rows if r["condition"] == c.name]
        ok = [r for r in mine if usable(r)]
        vals = [values[(c.name, None if r["base"] else r["target_speed"])] for r in ok]
        tested = sum(1 for n in (vals[0] if vals else {}) if _varies(np.array([v[n] for v in vals])))
        rate = chance_rate(mine, spec.base_speed)
        summary[c.name] = {"solutions": len(ok), "parameters_varying": tested, "above_threshold": len(corr[c.name]),
                           "expected_by_chance": None if rate is None else rate * tested, "chance_rate": rate,
                           "threshold": THRESHOLD}
    write_table3(out, corr, summary)
    plot(spec, rows, values, out / "speed_modulation.png")
    return rows


def write_ranges(spec: SweepSpec, rows: list[dict], path: Path) -> None:
    """``ranges.csv``: each condition's ranges over its walking solutions (:func:`condition_ranges`)
    beside the spec's ``reference`` ranges."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["condition", "solutions", "walking", *(f"{f}_{e}" for f in FIGURES for e in ("min", "max")),
                *(f"reference_{f}_{e}" for f in FIGURES for e in ("min", "max"))])
    for name, rg in condition_ranges(spec, rows).items():
        ref = spec.reference.get(name)
        w.writerow([name, rg["solutions"], rg["walking"], *(_fmt(v) for f in FIGURES for v in rg[f]),
                    *(_fmt(v) for f in FIGURES for v in (getattr(ref, f, None) or [None, None]))])
    atomic_write_text(path, buf.getvalue())


def write_table3(out: Path, found: dict[str, list[tuple[str, int, list[float]]]], summary: dict) -> None:
    """``table3.csv`` (per condition, the parameters past :data:`THRESHOLD`, :func:`correlated`)
    and ``table3.json`` (the same rows with each condition's counts, ``summary``)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["condition", "parameter", "solutions", *(f"r_{f}" for f in FIGURES)])
    for name, hits in found.items():
        for param, n, rs in hits:
            w.writerow([name, param, n, *(f"{r:.3f}" for r in rs)])
    atomic_write_text(out / "table3.csv", buf.getvalue())
    atomic_write_text(out / "table3.json", json.dumps({"summary": summary, "rows": {
        n: [{"parameter": p, "solutions": k, **{f"r_{f}": r for f, r in zip(FIGURES, rs, strict=True)}} for p, k, rs in hits]
        for n, hits in found.items()}}, indent=2) + "\n")


def _fmt(v: object) -> object:
    return f"{v:.4f}" if isinstance(v, float) else ("" if v is None else v)


def condition_ranges(spec: SweepSpec, rows: list[dict]) -> dict[str, dict]:
    """Per condition: the solutions, those that walk, and each figure's [min, max] over those."""
    out = {}
    for c in spec.conditions:
        mine = [r for r in rows if r["condition"] == c.name]
        ok = [r for r in mine if r["walks"] and r["achieved_speed"] is not None]
        rg = {"solutions": len(mine), "walking": len(ok)}
        for f in FIGURES:
            key = "achieved_speed" if f == "speed" else f
            vals = [r[key] for r in ok if r[key] is not None]
            rg[f] = [min(vals), max(vals)] if vals else [None, None]
        out[c.name] = rg
    return out


def correlations(spec: SweepSpec, rows: list[dict], values: dict) -> dict[str, list[tuple[str, int, list[float]]]]:
    """Per condition, over its walking solutions (at least three), the parameters whose Pearson r
    with speed, step length or step duration exceeds :data:`THRESHOLD` in magnitude, strongest first;
    parameters that do not vary (frozen ones) are left out."""
    out = {}
    for c in spec.conditions:
        ok = [r for r in rows if r["condition"] == c.name and usable(r)]
        out[c.name] = correlated(ok, [values[(c.name, None if r["base"] else r["target_speed"])] for r in ok])
    return out


def correlated(ok: list[dict], vals: list[dict[str, float]]) -> list[tuple[str, int, list[float]]]:
    """Over the solutions ``ok`` (rows that walk, at least three; ``vals`` their parameter
    values), the parameters whose r with one of the figures exceeds :data:`THRESHOLD` in
    magnitude, strongest first; those that do not vary are left out."""
    found: list[tuple[str, int, list[float]]] = []
    if len(ok) < 3:
        return found
    figs = np.array([[r["achieved_speed"], r["step_length"], r["step_duration"]] for r in ok])
    for name in vals[0]:
        x = np.array([v[name] for v in vals])
        if not _varies(x):
            continue
        rs = [pearson(x, figs[:, j]) for j in range(3)]
        if any(abs(r) > THRESHOLD for r in rs if math.isfinite(r)):
            found.append((name, len(ok), rs))
    found.sort(key=lambda e: -max(abs(r) for r in e[2] if math.isfinite(r)))
    return found


def usable(r: dict) -> bool:
    """A solution that enters the correlations: it walks and has its three gait figures."""
    return bool(r["walks"]) and all(r[k] is not None for k in ("achieved_speed", "step_length", "step_duration"))


def pearson(x: np.ndarray | list[float], y: np.ndarray | list[float]) -> float:
    """Pearson's r of ``x`` and ``y``; NaN where either does not vary."""
    return float(np.corrcoef(x, y)[0, 1]) if np.ptp(x) > 0 and np.ptp(y) > 0 else math.nan


def _varies(x: np.ndarray) -> bool:
    """A parameter that takes more than one value over the solutions (a frozen one does not)."""
    return bool(np.ptp(x) > 1e-12 * max(1.0, float(np.abs(x).max())))


def chance_rate(rows: list[dict], base_speed: float, draws: int = 2000, seed: int = 0,
                parents: list[int | None] | None = None) -> float | None:
    """The share of parameters that would pass :data:`THRESHOLD` by chance: each solution starts
    from its neighbour, so a parameter that only drifts (a random walk along the continuation,
    one independent normal step per optimization) still correlates with speed, which grows along
    the same chains. ``rows`` are all of one condition's solutions with their ``start`` (``None``
    for the base, else ``base`` or the target it started from): the walk runs over every one of
    them, those that fell included (a solution that fell still passed its drift on), and the
    correlation over those that walk; ``None`` below three of those. ``parents`` gives each row's
    start as an index into ``rows`` (``None``: a root) where the rows are not one sweep's (several
    sweeps' solutions, :mod:`runtime.combined`). Every root starts the walk at 0: right for one
    root's descendants, but roots of unrelated origins differ in every parameter by an offset
    this model does not know, and the rate over them counts none of it (docs/speed_modulation.md)."""
    use = [i for i, r in enumerate(rows) if usable(r)]
    if len(use) < 3:
        return None
    if parents is None:
        key = {("base" if r["base"] else target_name(r["target_speed"])): i for i, r in enumerate(rows)}
        parent = [None if r["base"] else key.get(r["start"]) for r in rows]
    else:
        parent = list(parents)

    def depth(i: int) -> int:
        d = 0
        while parent[i] is not None and d <= len(rows):
            i, d = parent[i], d + 1
        return d

    order = sorted(range(len(rows)), key=depth)  # parents before children
    figs = np.array([[rows[i]["achieved_speed"], rows[i]["step_length"], rows[i]["step_duration"]] for i in use])
    rng = np.random.default_rng(seed)
    steps = rng.normal(size=(draws, len(rows)))
    walk = np.zeros((draws, len(rows)))
    for i in order:
        walk[:, i] = (0.0 if rows[i]["base"] else steps[:, i]) + (walk[:, parent[i]] if parent[i] is not None else 0.0)
    walk = walk[:, use]
    hits = np.zeros(draws, dtype=bool)
    for j in range(3):
        f = figs[:, j]
        if np.ptp(f) <= 0:
            continue
        a = walk - walk.mean(axis=1, keepdims=True)
        b = f - f.mean()
        r = (a @ b) / (np.linalg.norm(a, axis=1) * np.linalg.norm(b) + 1e-300)
        hits |= np.abs(r) > THRESHOLD
    return float(hits.mean())


def plot(spec: SweepSpec, rows: list[dict], values: dict, path: Path,
         omega: Callable[[dict], float | None] | None = None) -> None:
    """Stride length and stride duration against speed (the reference ranges as boxes) and the CPG
    frequency against speed, one colour per condition; solutions that fall are hollow. A row's
    omega is ``omega(row)``, else its values' (``values[(condition, target or None)]``)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Rectangle

    fig, ax = plt.subplots(1, 3, figsize=(14, 4.2), constrained_layout=True)
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, c in enumerate(spec.conditions):
        col = colours[i % len(colours)]
        mine = sorted((r for r in rows if r["condition"] == c.name and r["achieved_speed"] is not None),
                      key=lambda r: r["achieved_speed"])
        for ok in (True, False):
            sel = [r for r in mine if r["walks"] is ok and r["step_length"] is not None]
            v = [r["achieved_speed"] for r in sel]
            kw = {"color": col, "label": c.name if ok else None} if ok else {"mfc": "none", "color": col}
            ax[0].plot(v, [2 * r["step_length"] for r in sel], "o", **kw)
            ax[1].plot(v, [2 * r["step_duration"] for r in sel], "o", **kw)
            om = [omega(r) if omega is not None else
                  values[(c.name, None if r["base"] else r["target_speed"])].get("phase_oscillator.omega") for r in sel]
            ax[2].plot(v, om, "o", **kw)
        ref = spec.reference.get(c.name)
        if ref is not None and ref.speed is not None:
            for a, f in ((0, ref.step_length), (1, ref.step_duration)):
                if f is not None:
                    ax[a].add_patch(Rectangle((ref.speed[0], 2 * f[0]), ref.speed[1] - ref.speed[0], 2 * (f[1] - f[0]),
                                              fill=False, ls="--", ec=col, lw=1))
    for a, label in zip(ax, ("stride length (m)", "stride duration (s)", "CPG frequency omega (rad/s)"), strict=True):
        a.set_xlabel("speed (m/s), fresh replay")
        a.set_ylabel(label)
        a.grid(alpha=0.3)
    ax[0].legend(fontsize=8, title="filled: walks 10 s; dashed: reference ranges", title_fontsize=7)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=100)
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())
