"""``netspec study STUDY.yaml --out DIR``: every variant crossed with every parameter set, each
replayed (the acute lesion) and/or re-optimized from the parameter set (the adapted gait), then
one results table and one comparison page.

The output folder holds, per variant, parameter set and mode, ``VARIANT/PARAMS/MODE/``: a
``netspec simulate`` run folder (``summary.json``, ``trajectories.npz``); an adaptation's
optimization (checkpoint, best.par, history, summary) is in ``VARIANT/PARAMS/adapt/optimization/``
and its replay beside it. ``VARIANT/PARAMS/start.par`` is the parameter set with the variant's
parameter changes. ``results.csv`` and ``results.json`` have a row per run (its gait figures,
:func:`runtime.compare.gait_figures`, fall, objective), ``compare.html`` shows every run beside
the first variant's replay of the first parameter set.

A run whose folder holds a ``summary.json`` newer than its parameter file is not run again, and an
adaptation resumes from its checkpoint, so a study is continued in pieces (or given more
generations) with the same command and ``--resume``; without it, an output folder that holds a
study already is refused.
"""

from __future__ import annotations

import csv
import io
import json
import os
from collections.abc import Callable
from pathlib import Path

from netspec.errors import Diagnostic, Location, SpecError
from netspec.fileio import atomic_write_text
from netspec.study import StudySpec, load_study

MANIFEST = "study.json"


def _start_par(spec: StudySpec, base: Path, variant: object, params: str, dest: Path) -> Path:
    """The parameter file with the variant's parameter changes written into it (the file as it is
    without changes)."""
    from compiler.scone_par import ParRow, format_par, read_params

    src = Path(os.path.relpath(base / params))
    if not variant.parameters:
        return src
    pf = read_params(src)
    names = set(pf.names())
    unknown = [k for k in variant.parameters if k not in names]
    if unknown:
        i = spec.variants.index(variant)
        raise SpecError([Diagnostic("unmatched-parameter", f"variants[{i}].parameters: {', '.join(unknown)} not in "
                                    f"{params}", spec.where("variants", i, "parameters"), "names of the parameter file")])
    rows = tuple(ParRow(r.name, variant.parameters.get(r.name, r.value), r.mean, r.std, r.group) for r in pf.rows)
    atomic_write_text(dest, format_par(type(pf)(rows, pf.newline, pf.source, pf.spec)))
    return dest


def run_study(path: str | Path, out: str | Path, resume: bool = False, executor: str | None = None,
              workers: int | None = None, display: Callable[[str], None] | None = None) -> list[dict]:
    """Run (or continue) a study; returns the results rows (also written to ``out``).

    Raises
    ------
    SpecError
        For any mistake in the study, its scenario, overlays or parameter files (located), or an
        output folder that holds another study without ``resume``.
    """
    from runtime.assembly import overlay_scope
    from runtime.compare import FIGURES, compare_html, gait_figures, load_run
    from runtime.optimize import Optimization, Settings
    from runtime.simulate import fresh_replay, simulate

    spec, base = load_study(path)

    def here_rel(value: str) -> str:
        """A path the study wrote, from the current folder (what the run summaries record)."""
        return os.path.relpath(base / value)

    out = Path(out)
    manifest = out / MANIFEST
    if manifest.exists() and not resume:
        raise SpecError([Diagnostic("io-error", f"{out} holds a study already", Location(str(manifest)),
                                    "--resume to continue it, or another --out")])
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(manifest, json.dumps({"study": str(path), "spec": spec.model_dump()}, indent=2) + "\n")
    say = display or (lambda _line: None)
    rows, folders = [], []
    scenario = here_rel(spec.scenario)
    for variant in spec.variants:
        network = here_rel(variant.network) if variant.network else None
        plant = here_rel(variant.plant) if variant.plant else None
        scope = overlay_scope(scenario, network)
        if scope is not None:
            say(scope.format())
        for pname, pfile in spec.params.items():
            here = out / variant.name / pname
            here.mkdir(parents=True, exist_ok=True)
            start = _start_par(spec, base, variant, pfile, here / "start.par")
            for mode in spec.modes:
                folder = here / mode
                params = start
                if mode == "adapt":
                    a = spec.adapt
                    settings = Settings(scenario=scenario, init=str(start), generations=a.generations, popsize=a.popsize,
                                        sigma=a.sigma, seed=a.seed, freeze=list(a.freeze) + list(variant.parameters),
                                        duration=spec.duration, network=network, plant=plant, backend=spec.backend)
                    opt_dir = folder / "optimization"
                    opt = Optimization(settings, opt_dir, resume=(opt_dir / "checkpoint.pkl").exists())
                    try:
                        if opt.state["generation"] < a.generations:
                            say(f"{variant.name}/{pname}: adapting, generation {opt.state['generation']} of {a.generations}")
                            opt.run(say, executor=executor, workers=workers)
                        elif not (opt_dir / "summary.json").exists() or \
                                json.loads((opt_dir / "summary.json").read_text()).get("final") is None:
                            opt.finish()  # (the checkpoint is written per generation, the final replay after it)
                    finally:
                        opt.close()
                    params = opt_dir / "best.par"
                if fresh_replay(folder, params, scenario=Path(scenario), network=network, plant=plant) is None:
                    say(f"{variant.name}/{pname}/{mode}: replaying {params}")
                    simulate(scenario, folder, params, spec.duration, spec.backend, report=False, network=network,
                             plant=plant)
                run = load_run(folder)
                figs = gait_figures(run)
                s = run.summary
                rows.append({"variant": variant.name, "params": pname, "mode": mode, "fell": s["fell"],
                             "objective": (s.get("measures") or {}).get("objective"), **figs})
                folders.append((f"{variant.name}/{pname}/{mode}", run))
    buf = io.StringIO()
    w = csv.DictWriter(buf, fieldnames=["variant", "params", "mode", "fell", "objective", *FIGURES], lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    atomic_write_text(out / "results.csv", buf.getvalue())
    atomic_write_text(out / "results.json", json.dumps(rows, indent=2) + "\n")
    for name, run in folders:
        run.name = name
    page, _ = compare_html([r for _, r in folders])
    atomic_write_text(out / "compare.html", page)
    return rows
