"""Every speed-modulation sweep replayed the same way, in one set of tables.

A sweep's tables (:mod:`runtime.sweep`) hold its own solutions. The range a condition reaches,
and the correlations of its Table 3, are a question about all of its solutions on one plant,
whichever sweep found them: the bundled sweep's, and the shorter sweeps that took an end further
from a better start, a wider step or a longer budget. :func:`combine` gathers them:

- the sweeps: output folders of ``netspec sweep`` (each with its ``sweep.json``) whose replay is
  the reference sweep's (the same replay scenario, backend, duration, and the scenario's own
  start); any other is left out, with the reason;
- the solutions: every condition's ``TARGET/best.par`` as it is now, finished or stopped (a
  stopped run's best is a solution too, marked ``finished: false``), and each sweep's base; one
  file is one solution (a sweep's base is often another sweep's solution);
- each one replayed afresh as its sweep replays it (its own replay is reused when it is of the
  same file bytes, else the replay is made under ``OUT/replays/``);
- each solution's parent: the solution its optimization started from (``start.json``), across
  sweeps, so that :func:`runtime.sweep.chance_rate` counts the drift along every chain, and its
  lineage (the root it descends from: a base no included solution precedes), for Table 3 within
  each lineage.

Written to ``OUT``: ``table2.csv`` (the sweep's columns, then the sweep, the parameter file,
whether its run finished, its evaluations), ``table2.json``, ``ranges.csv``, ``table3.csv``,
``table3.json`` and ``speed_modulation.png``, as a sweep writes them.
"""

from __future__ import annotations

import csv
import io
import json
import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from compiler.scone_par import _is_float
from netspec.errors import Diagnostic, Location, SpecError
from netspec.fileio import atomic_write_text
from netspec.study import SweepSpec, target_name
from runtime.sweep import (
    MANIFEST,
    TABLE2,
    THRESHOLD,
    _fmt,
    _row,
    _varies,
    chance_rate,
    correlated,
    plot,
    start_speeds,
    usable,
    window,
    write_ranges,
    write_table3,
)

#: table2.csv's columns after the sweep's own
EXTRA = ("sweep", "params", "finished", "evaluations", "lineage")


@dataclass
class Sweep:
    """One sweep's output folder, its spec and where its paths are read from."""

    folder: Path
    spec: SweepSpec
    spec_folder: Path

    @property
    def name(self) -> str:
        return self.folder.name

    def path(self, value: str) -> Path:
        """A path of the spec (written from the spec's folder), resolved."""
        return (self.spec_folder / value).resolve()

    def replay_key(self) -> tuple:
        s = self.spec
        return (self.path(s.replay_scenario or s.scenario), s.replay_backend or s.backend, s.replay_duration, s.start_speed)


def read_sweep(folder: Path, root: Path) -> Sweep:
    """The sweep in an output folder (its manifest's spec; its paths from the spec's folder, as
    the sweep was run from ``root``)."""
    manifest = folder / MANIFEST
    if not manifest.exists():
        raise SpecError([Diagnostic("io-error", f"{folder} holds no sweep (no {MANIFEST})", Location(str(folder)),
                                    "the --out folder of a `netspec sweep`")])
    m = json.loads(manifest.read_text())
    return Sweep(folder, SweepSpec.model_validate(m["spec"]), (root / m["sweep"]).parent)


def _replay(sw: Sweep, params: Path, own: Path, mine: Path, target: float, start: dict | None,
            say: Callable[[str], None], backend: str | None = None, backend_options: dict | None = None) -> dict:
    """The sweep's replay of ``params`` at ``target`` (on ``backend`` in place of the sweep's
    replay backend, when given, with ``backend_options``, e.g. the OpenSim referee's integrator
    and accuracy): its own (``own``) when fresh, else ``mine`` when fresh, else made in ``mine``."""
    from runtime.simulate import fresh_replay, simulate

    s = sw.spec
    scen, backend = sw.path(s.replay_scenario or s.scenario), backend or s.replay_backend or s.backend
    options = dict(backend_options or {})
    expect: dict = {"scenario": scen, "speed_window": window(s, target), "start_speeds": start, "backend": backend,
                    "backend_options": options}
    if s.replay_duration is not None:
        expect["requested_duration"] = s.replay_duration
    for folder in (own, mine):
        got = fresh_replay(folder, params, **expect)
        if got is not None:
            return got
    say(f"replaying {params}")
    return simulate(scen, mine, params, s.replay_duration, backend, report=False, speed=window(s, target),
                    start_speeds=start, backend_options=options or None).summary


def combine(folders: list[Path], out: Path, root: Path, say: Callable[[str], None] | None = None) -> dict:
    """The combined tables of ``folders`` (the first is the reference: the others must replay as
    it does) written to ``out``; returns ``{"rows": ..., "left_out": {sweep: reason}, "unchanged":
    {best.par: the start it repeats}, "summary": table 3's counts}``.

    Raises
    ------
    SpecError
        A folder that holds no sweep, or ``out`` among the folders.
    """
    from compiler.scone_par import read_params

    say = say or (lambda _line: None)
    out = Path(out)
    if any(Path(f).resolve() == out.resolve() for f in folders):
        raise SpecError([Diagnostic("bad-value", f"--out {out} is one of the sweeps to combine", Location("<command line>"),
                                    "another folder, e.g. results/speed_modulation_combined")])
    sweeps = [read_sweep(Path(f), root) for f in folders]
    ref = sweeps[0]
    left_out: dict[str, str] = {}
    used: list[Sweep] = []
    for sw in sweeps:
        if sw.spec.start_speed != "scenario":
            left_out[sw.name] = f"its runs start at start_speed: {sw.spec.start_speed}, not at the scenario's start"
        elif sw.replay_key() != ref.replay_key():
            left_out[sw.name] = (f"its replay ({Path(sw.replay_key()[0]).name}, {sw.replay_key()[1]}) is not "
                                 f"{ref.name}'s ({Path(ref.replay_key()[0]).name}, {ref.replay_key()[1]})")
        else:
            used.append(sw)
    # every solution, one per (condition, parameter file): (condition, path) -> its row
    nodes: dict[tuple[str, Path], dict] = {}
    starts: dict[tuple[str, Path], Path | None] = {}
    # a best.par whose values are its start's (the search found nothing better, and the optimizer
    # keeps its start as the best: docs/optimize.md) is that start again, not a solution of its own:
    # counted once, and whatever started from it descends from the start
    unchanged: dict[str, str] = {}
    alias: dict[Path, Path] = {}
    solved = {(sw.folder, c.name): sorted(p for p in (sw.folder / c.name).glob("*") if _is_float(p.name)
                                   and (p / "best.par").exists() and (p / "summary.json").exists())
              for sw in used for c in sw.spec.conditions}
    origins: dict[Path, Path | None] = {}
    for folders_ in solved.values():
        for folder in folders_:
            params = (folder / "best.par").resolve()
            start = json.loads((folder / "start.json").read_text()) if (folder / "start.json").exists() else {}
            origin = origins[folder] = (folder / start["params"]).resolve() if start.get("params") else None
            if origin is not None and origin.exists() and read_params(params).values() == read_params(origin).values():
                unchanged[_relative(root, params)] = f"the same parameters as its start, {_relative(root, origin)}"
                alias[params] = origin

    def repeated(path: Path | None) -> Path | None:  # an unchanged best stands for the start it repeats
        for _ in range(len(alias)):  # a chain of starts never loops; the bound is a guard
            if path not in alias:
                break
            path = alias[path]
        return path

    for sw in used:
        s = sw.spec
        base = repeated(sw.path(s.base))
        for c in s.conditions:
            key = (c.name, base)
            if key not in nodes:
                r = _replay(sw, base, sw.folder / "base" / "replay", out / "replays" / sw.name / "base", s.base_speed, None,
                            say)
                nodes[key] = {**_figures(r), "condition": c.name, "target_speed": s.base_speed, "objective": None,
                              "sweep": sw.name, "params": base, "finished": True, "evaluations": 0, "base": True}
                starts[key] = None
            for folder in solved[sw.folder, c.name]:
                t = float(folder.name)
                params = (folder / "best.par").resolve()
                if params in alias:
                    continue
                o = json.loads((folder / "summary.json").read_text())
                r = _replay(sw, params, folder / "replay", out / "replays" / sw.name / c.name / target_name(t), t,
                            start_speeds(s, t), say)
                key = (c.name, params)
                nodes[key] = {**_figures(r), "condition": c.name, "target_speed": t,
                              "objective": (o.get("best") or {}).get("objective"), "sweep": sw.name, "params": params,
                              "finished": int(o["generation"]) >= s.search.generations,
                              "evaluations": int(o["evaluations"]), "base": False}
                starts[key] = repeated(origins[folder])
    keys = list(nodes)
    rows = [nodes[k] for k in keys]
    parents = [keys.index((k[0], starts[k])) if starts[k] is not None and (k[0], starts[k]) in nodes else None
               for k in keys]
    for r, p in zip(rows, parents, strict=True):
        r["start"] = None if p is None else _relative(root, rows[p]["params"])
    values = [read_params(r["params"]).values() for r in rows]

    def first(i: int) -> int:  # the root of a row's lineage (a chain of starts never loops; the bound is a guard)
        for _ in range(len(rows)):
            if parents[i] is None:
                break
            i = parents[i]
        return i

    lineage = [_relative(root, rows[first(i)]["params"]) for i in range(len(rows))]
    for r, v, li in zip(rows, values, lineage, strict=True):
        r["omega"] = v.get("phase_oscillator.omega")
        r["params"] = _relative(root, r["params"])
        r["lineage"] = li
    conditions = list(dict.fromkeys(r["condition"] for r in rows))
    spec = SweepSpec.model_validate({"name": out.name, "scenario": "-", "base": "-", "base_speed": ref.spec.base_speed,
                                     "targets": [ref.spec.base_speed], "conditions": [{"name": n} for n in conditions],
                                     "reference": {k: v.model_dump() for k, v in ref.spec.reference.items()}})
    out.mkdir(parents=True, exist_ok=True)
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=[*TABLE2, *EXTRA], extrasaction="ignore", lineterminator="\n")
    w.writeheader()
    order = sorted(range(len(rows)), key=lambda i: (conditions.index(rows[i]["condition"]), rows[i]["target_speed"],
                                                    rows[i]["sweep"]))
    w.writerows({k: _fmt(v) for k, v in rows[i].items()} for i in order)
    atomic_write_text(out / "table2.csv", buf.getvalue())
    atomic_write_text(out / "table2.json", json.dumps({"sweeps": [sw.name for sw in used], "left_out": left_out,
                                                       "unchanged": unchanged,
                                                       "rows": [rows[i] for i in order]}, indent=2, default=str) + "\n")
    write_ranges(spec, rows, out / "ranges.csv")
    summary, found_all = {}, {}
    for name in conditions:
        mine = [i for i, r in enumerate(rows) if r["condition"] == name]
        found = correlated([rows[i] for i in mine if usable(rows[i])], [values[i] for i in mine if usable(rows[i])])
        found_all[name] = found
        summary[name] = _counts(rows, values, parents, mine, ref.spec.base_speed, len(found))
        # each lineage (the solutions that descend from one root) alone: there the drift model
        # is exact, where across roots of unrelated origins it is not (their offset is unknown)
        lineages = {}
        for li in dict.fromkeys(lineage[i] for i in mine):
            fam = [i for i in mine if lineage[i] == li]
            ok = [i for i in fam if usable(rows[i])]
            hits = correlated([rows[i] for i in ok], [values[i] for i in ok])
            lineages[li] = _counts(rows, values, parents, fam, ref.spec.base_speed, len(hits))
        summary[name]["roots"] = len(lineages)
        summary[name]["lineages"] = lineages
    write_table3(out, found_all, summary)
    plot(spec, rows, {}, out / "speed_modulation.png", omega=lambda r: r["omega"])
    return {"rows": [rows[i] for i in order], "left_out": left_out, "unchanged": unchanged, "summary": summary,
            "sweeps": [sw.name for sw in used]}


def _counts(rows: list[dict], values: list[dict], parents: list[int | None], members: list[int], base_speed: float,
            above: int) -> dict:
    """Table 3's counts over the rows ``members``: the solutions that walk, the parameters that
    vary over them, how many pass (``above``) and how many would by drift alone, each root at 0
    (:func:`runtime.sweep.chance_rate`)."""
    ok = [i for i in members if usable(rows[i])]
    tested = sum(1 for p in (values[ok[0]] if ok else {}) if _varies(np.array([values[i][p] for i in ok])))
    local = {i: j for j, i in enumerate(members)}
    rate = chance_rate([rows[i] for i in members], base_speed,
                       parents=[None if parents[i] is None else local.get(parents[i]) for i in members])
    return {"solutions": len(ok), "parameters_varying": tested, "above_threshold": above,
            "expected_by_chance": None if rate is None else rate * tested, "chance_rate": rate, "threshold": THRESHOLD}


def _figures(r: dict) -> dict:
    """A replay's gait figures, as a sweep's table row has them (:func:`runtime.sweep._row`)."""
    row = _row("", math.nan, r, None)
    return {k: row[k] for k in ("achieved_speed", "walks", "step_length", "step_duration")} | {"fall_time": r.get("fall_time")}


def _relative(root: Path, path: Path) -> str:
    """A parameter file's name in the tables: from ``root``, or as it is outside it."""
    try:
        return str(Path(path).relative_to(root.resolve()))
    except ValueError:
        return str(path)
