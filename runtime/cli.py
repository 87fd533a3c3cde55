"""The ``netspec`` command line: the top of the import graph (it may import every room; nothing
imports it). Each command parses its options and hands the work to the room that does it
(``simulate`` to :mod:`runtime.simulate`, ``optimize`` to :mod:`runtime.optimize`, ...).

Every user mistake (a bad spec, a bad parameter file, a bad option value) is printed as
``FILE:LINE:COL: error[CODE]: what; allowed: ...`` on stderr and exits with code 2; no
traceback, and no half-written output file.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
from collections import Counter
from collections.abc import Callable, Sequence
from dataclasses import replace
from pathlib import Path

from netspec.errors import Diagnostic, Location, SpecError

REPO = Path(__file__).resolve().parent.parent
DEFAULT_SPEC = REPO / "specs" / "networks" / "dirusso2023.yaml"



def _number(kind: type, least: float | None = None, above: float | None = None) -> Callable[[str], float]:
    """An argparse ``type`` for a finite number of ``kind`` (int or float), at least ``least`` or
    above ``above``: a bad value is argparse's usage error (exit 2) naming the option."""
    def parse(text: str) -> float:
        try:
            value = kind(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text!r} is not {'an integer' if kind is int else 'a number'}") from None
        if not math.isfinite(value):
            raise argparse.ArgumentTypeError(f"{text!r} is not a finite number")
        if least is not None and value < least:
            raise argparse.ArgumentTypeError(f"{text} is below {least:g} (at least {least:g})")
        if above is not None and value <= above:
            raise argparse.ArgumentTypeError(f"{text} is not above {above:g}")
        return value

    parse.__name__ = kind.__name__  # argparse names the type in its messages
    return parse

def _coordinate_speed(text: str) -> tuple[str, float]:
    """An argparse ``type`` for ``COORDINATE=SPEED`` (a finite number): a start speed."""
    name, sep, value = text.partition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"{text!r} is not COORDINATE=SPEED (e.g. pelvis_tx=0.5)")
    return name.strip(), _number(float)(value)


_coordinate_speed.__name__ = "COORDINATE=SPEED"


def _step_scale(text: str) -> tuple[str, float]:
    """An argparse ``type`` for ``PATTERN=FACTOR`` (a number above 0): a step factor."""
    name, sep, value = text.rpartition("=")
    if not sep or not name.strip():
        raise argparse.ArgumentTypeError(f"{text!r} is not PATTERN=FACTOR (e.g. phase_oscillator.omega=10)")
    return name.strip(), _number(float, above=0)(value)


_step_scale.__name__ = "PATTERN=FACTOR"


def _start_speeds(pairs: Sequence[tuple[str, float]] | None) -> dict[str, float] | None:
    """``--start-speed`` pairs as a mapping (a coordinate given twice is a located error)."""
    if not pairs:
        return None
    names = [n for n, _ in pairs]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise SpecError([Diagnostic("bad-value", f"--start-speed {n} is given twice", Location("<command line>"),
                                    "each coordinate once") for n in twice])
    return dict(pairs)


def _print_diags(diags: Sequence[Diagnostic], stream: object = None) -> None:
    out = stream or sys.stderr
    for d in diags:
        print(d.format(), file=out)  # type: ignore[arg-type]


def _spec_arg(p: argparse.ArgumentParser, many: bool = False) -> None:
    if many:
        p.add_argument("specs", nargs="+", metavar="SPEC", help="spec files: network, plant or scenario (by their kind:)")
    else:
        p.add_argument("spec", nargs="?", default=str(DEFAULT_SPEC), metavar="SPEC",
                       help="network spec (default: the bundled dirusso2023)")


# ---------------------------------------------------------------- commands


def _kind_of(path: str, depth: int = 0) -> str:
    """The ``kind:`` a spec file declares, or the one of the file it ``extends:`` (network when
    neither says or the file is unreadable)."""
    import re

    try:
        head = Path(path).read_text(encoding="utf-8", errors="replace")[:4000]
    except OSError:
        return "network"
    m = re.search(r"^kind:\s*(\w+)", head, flags=re.M)
    if m:
        return m.group(1)
    base = re.search(r"^extends:\s*['\"]?([^'\"#\n]+?)['\"]?\s*(#.*)?$", head, flags=re.M)
    if base and depth < 20:
        return _kind_of(str(Path(path).parent / base.group(1).strip()), depth + 1)
    return "network"


#: OpenSim 4.6 Manager's integrators
OPENSIM_INTEGRATORS = ["SemiExplicitEuler2", "RungeKuttaMerson", "RungeKuttaFeldberg", "RungeKutta3", "RungeKutta2",
                       "ExplicitEuler", "Verlet", "CPodes"]


def _check_network_option(args: argparse.Namespace) -> None:
    """``--network`` names an existing file (the scenario would report it at its own line)."""
    if getattr(args, "network", None) and not Path(args.network).is_file():
        raise SpecError([Diagnostic("io-error", f"--network: '{args.network}' does not exist", Location("<command line>"),
                                    "a network spec or overlay (e.g. specs/pathologies/hyperreflexia.yaml)")])
    if getattr(args, "plant", None) and not Path(args.plant).is_file():
        raise SpecError([Diagnostic("io-error", f"--plant: '{args.plant}' does not exist", Location("<command line>"),
                                    "a plant spec or plant overlay (e.g. specs/pathologies/plants/plantar_flexor_weakness.yaml)")])


def cmd_check(args: argparse.Namespace) -> int:
    from compiler.expand import compile_spec, expand
    from netspec.loader import load_spec

    failed = False
    for path in args.specs:
        kind = _kind_of(path)
        try:
            if kind == "plant":
                from netspec.plant import load_plant

                plant = load_plant(path)
                print(f"{path}: ok (plant: {len(plant.bodies)} bodies, {len(plant.coordinates)} coordinates, "
                      f"{len(plant.muscles)} muscles)")
                continue
            if kind == "study":
                from netspec.study import load_study

                study, _ = load_study(path)
                print(f"{path}: ok (study: {len(study.variants)} variants x {len(study.params)} parameter sets x "
                      f"{len(study.modes)} modes)")
                continue
            if kind == "sweep":
                from netspec.study import load_sweep

                sweep, _ = load_sweep(path)
                print(f"{path}: ok (sweep: {len(sweep.conditions)} conditions x {len(sweep.targets)} target speeds)")
                continue
            if kind == "scenario":
                from netspec.scenario import load_scenario

                scenario, base = load_scenario(path)
                from netspec.plant import load_plant
                from netspec.scenario import named_by, scenario_file

                with named_by(scenario, "plant"):
                    plant = load_plant(scenario_file(scenario, base, "plant"))
                with named_by(scenario, "network"):
                    network = load_spec(scenario_file(scenario, base, "network"))
                    compile_spec(scenario_file(scenario, base, "network"), scenario.inputs,
                                 lambda *k, sc=scenario: sc.where("inputs", *k))
                from netspec.scenario import check_driven_muscles

                sides = [sd.suffix for sd in network.spec.sides.names.values()]
                driven = [f"{m}{sx}" for sx in sides for m in network.spec.muscles]
                from runtime.initial_state import read_sto

                read_sto(scenario_file(scenario, base, "initial_state", "file"), plant)
                from netspec.scenario import (
                    check_initial_speeds,
                    check_perturbations,
                    check_step_settings,
                )
                from runtime.backends import PLANT_BACKENDS
                from runtime.measures import check_measures

                if scenario.plant_backend not in PLANT_BACKENDS:  # a located error listing the registered ones
                    PLANT_BACKENDS.get(scenario.plant_backend, scenario.where("plant_backend"), "plant_backend")
                bad = (check_driven_muscles(scenario, plant, driven) + check_perturbations(scenario, plant)
                       + check_step_settings(scenario) + check_initial_speeds(scenario, plant)
                       + check_measures(scenario.measures, plant, base, scenario.where))
                if bad:
                    raise SpecError(bad)
                print(f"{path}: ok (scenario: {scenario.duration:g} s at {scenario.dt * 1e3:g} ms, {len(scenario.measures)} measures)")
                continue
            circuit = expand(load_spec(path))
        except SpecError as exc:
            _print_diags(exc.diagnostics)
            failed = True
            continue
        _print_diags(circuit.warnings)
        c = circuit.parameters.counts()
        print(f"{path}: ok ({circuit.graph.number_of_nodes()} neurons, "
              f"{circuit.graph.number_of_edges()} connections, {c['total']} parameters)")
    return 2 if failed else 0


def cmd_compile(args: argparse.Namespace) -> int:
    from compiler.expand import compile_spec
    from netspec.priors import fmt_number

    try:
        circuit = compile_spec(args.spec)
    except SpecError as exc:
        if args.json:  # scripts read stdout: the errors as JSON there too (and on stderr, as always)
            print(json.dumps({"ok": False, "diagnostics": [d.as_dict() for d in exc.diagnostics]}, indent=2))
        raise
    _print_diags(circuit.warnings)
    summary = circuit.summary()
    if args.params:
        summary["parameter_table"] = [
            {"name": p.name, "group": p.group, "kind": p.kind, "prior": p.prior.to_scone(),
             "value": p.value, "fixed": p.fixed, "sides": list(p.sides), "origin": p.origin}
            for p in circuit.parameters
        ]
    if args.json:
        print(json.dumps(summary, indent=2))
        return 0
    c = summary["parameters"]
    e = summary["edges"]
    print(f"{circuit.name}: {summary['neurons']['total']} neurons, {e['total']} connections")
    print(f"parameters: {c['total']} = {c['reflex']} reflex + {c['cpg']} CPG + {c['balance']} balance"
          + (f" + {c['gait']} gait" if c["gait"] else "") + (f" + {c['drive']} drive" if c["drive"] else ""))
    print("connections by action: " + ", ".join(f"{a} {n}" for a, n in e["by_action"].items()))
    changes = [f"{c['fixed']} parameters fixed"] if c["fixed"] else []
    changes += [f"{e['scaled']} connections scaled"] if e["scaled"] else []
    changes += [f"{len(circuit.removed)} parameters removed"] if circuit.removed else []
    changes += [f"{e['gated']} connections gated by gait state"] if e["gated"] else []
    if changes:
        print("changes and gates: " + ", ".join(changes))
    if args.params:
        for p in circuit.parameters:
            print(f"  {p.name:45s} {p.group:8s} {p.prior.to_scone():20s} {fmt_number(p.value):12s} {p.origin}")
    return 0


def cmd_draw(args: argparse.Namespace) -> int:
    from compiler.draw import draw
    from compiler.expand import compile_spec

    circuit = compile_spec(args.spec)
    _print_diags(circuit.warnings)
    muscles = [m for m in (args.muscles or "").split(",") if m]
    g = draw(circuit, args.output, muscles=muscles or None, pair=args.pair, side=args.side,
             cpg=not args.no_cpg, balance=not args.no_balance, per_row=args.per_row)
    from compiler.draw import neuron_count

    print(f"wrote {args.output} ({neuron_count(g)} neurons, {g.number_of_edges()} connections)")
    return 0


def cmd_params_import(args: argparse.Namespace) -> int:
    from compiler.expand import compile_spec
    from compiler.scone_par import complete, match, read_params, write_params

    circuit = compile_spec(args.spec)
    pf = read_params(args.file)
    m = match(pf, circuit.parameters, circuit.removed)
    errors = [d for d in m.diagnostics if d.severity == "error"]
    if errors and not args.allow_unmatched:
        _print_diags(errors)
        print(f"{len(m.unmatched)} unmatched parameter(s); use --allow-unmatched to keep them anyway",
              file=sys.stderr)
        return 2
    _print_diags([d for d in m.diagnostics if d.severity == "warning"])
    here = Path(args.output).resolve().parent  # paths stored relative to the written file
    out = replace(complete(pf, circuit.parameters),
                  source=os.path.relpath(Path(args.file).resolve(), here),
                  spec=os.path.relpath(Path(args.spec).resolve(), here))
    write_params(out, args.output)
    report = {"file": str(args.file), "spec": str(args.spec), "output": str(args.output), **m.summary(),
              "rows_written": len(out.rows), "circuit": circuit.parameters.counts(),
              "scenario_names": list(m.scenario)}
    print(json.dumps(report, indent=2) if args.json else
          f"wrote {args.output} ({len(out.rows)} rows): {len(m.matched)} matched, "
          f"{len(m.scenario)} initial-state offsets (scenario), {len(m.removed)} removed by the spec's patches, "
          f"{len(m.unmatched)} unmatched, {len(m.missing)} missing from the file (added with their priors)")
    return 0


def cmd_params_export(args: argparse.Namespace) -> int:
    from compiler.scone_par import apply, complete, from_table, match, read_params, write_params

    if args.file is None and args.spec is None:
        raise SpecError([Diagnostic("missing-key", "give a parameter file to convert, or --spec to export its priors",
                                    Location("<command line>"), "FILE.yaml|FILE.par and/or --spec SPEC")])
    if args.spec is not None:
        from compiler.expand import compile_spec

        circuit = compile_spec(args.spec)
        if args.file is None:
            pf = from_table(circuit.parameters, source=str(args.spec), spec=str(args.spec))
        else:
            pf = read_params(args.file)
            apply(circuit.parameters, pf, strict=True, removed=circuit.removed)  # every name must exist
            _print_diags([d for d in match(pf, circuit.parameters, circuit.removed).diagnostics if d.severity == "warning"])
            pf = complete(pf, circuit.parameters)
    else:
        pf = read_params(args.file)
    write_params(pf, args.output)
    print(f"wrote {args.output} ({len(pf.rows)} parameters)")
    return 0


def cmd_import_osim(args: argparse.Namespace) -> int:
    from netspec.fileio import atomic_write_text
    from netspec.osim import import_osim, plant_yaml

    spec = import_osim(args.model)
    atomic_write_text(args.output, plant_yaml(spec))
    print(f"wrote {args.output}: {len(spec.bodies)} bodies, {len(spec.joints)} joints, {len(spec.coordinates)} coordinates, "
          f"{len(spec.muscles)} muscles, {len(spec.contact_geometry)} contact geometries, {len(spec.limit_forces)} limit forces")
    return 0


def cmd_compare(args: argparse.Namespace) -> int:
    from runtime.compare import FIGURES, compare

    out = Path(args.output)
    if out.is_dir():
        raise SpecError([Diagnostic("bad-value", f"-o {args.output} is a folder", Location("<command line>"),
                                    "a file name, e.g. report.html")])
    figs = compare(args.runs, out)
    if args.json:
        print(json.dumps({str(r): f for r, f in zip(args.runs, figs, strict=True)}))
        return 0
    width = max(len(label) for label, _ in FIGURES.values())
    print(f"wrote {out}: {len(figs)} runs side by side")
    print(" " * width + "".join(f"  {Path(r).name[:14]:>14s}" for r in args.runs))
    for key, (label, unit) in FIGURES.items():
        vals = "".join(f"  {'-' if f[key] is None else format(f[key], '.4g'):>14s}" for f in figs)
        print(f"{label:{width}s}{vals}{'  ' + unit if unit else ''}")
    return 0


def cmd_study(args: argparse.Namespace) -> int:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as optimize
    from runtime.executors import EXECUTORS, check_executor
    from runtime.optimize import print_line
    from runtime.study import run_study

    try:
        check_executor(args.executor)
    except ValueError as exc:
        raise SpecError([Diagnostic("bad-value", str(exc), Location("<command line>"), EXECUTORS)]) from None
    try:
        rows = run_study(args.study, args.out, resume=args.resume, executor=args.executor, workers=args.workers,
                         display=print_line)
    except KeyboardInterrupt:
        print("interrupted; continue with --resume", file=sys.stderr)
        return 130
    print(f"wrote {args.out}/results.csv, results.json, compare.html: {len(rows)} runs")
    for r in rows:
        state = f"fell at {r['fall_time']:.2f} s" if r["fell"] else "walks"
        speed = f"{r['speed']:.2f} m/s" if r.get("speed") is not None else "-"
        print(f"  {r['variant']}/{r['params']}/{r['mode']}: {state}, {speed}")
    return 0


def cmd_sweep(args: argparse.Namespace) -> int:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # as optimize
    from runtime.executors import EXECUTORS, check_executor
    from runtime.optimize import print_line
    from runtime.sweep import run_sweep

    try:
        check_executor(args.executor)
    except ValueError as exc:
        raise SpecError([Diagnostic("bad-value", str(exc), Location("<command line>"), EXECUTORS)]) from None
    try:
        rows = run_sweep(args.sweep, args.out, resume=args.resume or args.tables, executor=args.executor,
                         workers=args.workers, only=args.condition, display=print_line, tables_only=args.tables)
    except KeyboardInterrupt:
        print("interrupted; continue with --resume", file=sys.stderr)
        return 130
    print(f"wrote {args.out}/table2.csv, table2.json, ranges.csv, table3.csv, speed_modulation.png: {len(rows)} solutions")
    for r in rows:
        state = "walks" if r["walks"] else f"falls at {r['fall_time']:.2f} s" if r["fall_time"] else "fails"
        speed = f"{r['achieved_speed']:.2f} m/s" if r["achieved_speed"] is not None else "-"
        print(f"  {r['condition']} {r['target_speed']:.2f}{' (base)' if r['base'] else ''}: {state}, {speed}")
    return 0


def cmd_simulate(args: argparse.Namespace) -> int:
    from runtime.simulate import simulate

    show = sys.stderr.isatty()

    def progress(t: float, duration: float) -> None:
        done = int(30 * t / duration)
        print(f"\r[{'#' * done}{'.' * (30 - done)}] {t:5.1f}/{duration:g} s", end="", file=sys.stderr, flush=True)

    _check_network_option(args)
    options = {k: v for k, v in (("integrator", args.integrator), ("accuracy", args.accuracy),
                                 ("stepping", args.stepping)) if v is not None}
    rp = simulate(args.scenario, args.out, args.params, args.duration, args.backend, not args.no_report,
                  progress if show else None, strict=args.strict, network=args.network, backend_options=options,
                  plant=args.plant, speed=args.speed, start_speeds=_start_speeds(args.start_speed))
    if show:
        print("\r" + " " * 60 + "\r", end="", file=sys.stderr)
    _print_diags(rp.warnings)
    r, s = rp.run, rp.summary
    state = f"fell at {r.fall_time:.2f} s" if r.fell else (r.failed or "did not fall")
    print(f"wrote {rp.out}/summary.json{', report.html' if rp.report else ''}: {state}, {s['duration']:.2f} s simulated "
          f"on {s['backend']}, speed {s['speed']:.2f} m/s, {s['cycles']} cycles, {s['realtime_factor']:.0f}x real time")
    return 0


def cmd_optimize(args: argparse.Namespace) -> int:
    # one BLAS thread in this process and in the workers (inherited): CMA-ES's eigendecompositions
    # of a 256 x 256 covariance slow down many times with OpenBLAS threads on a busy machine
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    from runtime.executors import EXECUTORS, check_executor, make_executor
    from runtime.optimize import Optimization, Settings, print_line

    try:
        check_executor(args.executor)
    except ValueError as exc:
        raise SpecError([Diagnostic("bad-value", str(exc), Location("<command line>"), EXECUTORS)]) from None

    _check_network_option(args)
    bad = []  # the numeric options are checked as argparse parses them (_number)
    out = Path(args.out)
    parent = next((p for p in (out, *out.parents) if p.exists()), Path("."))
    if not os.access(parent, os.W_OK) or (out.exists() and not out.is_dir()):
        bad.append(f"--out {args.out} cannot be written (nearest existing folder: {parent})")
    if bad:
        raise SpecError([Diagnostic("bad-value", b, Location("<command line>")) for b in bad])
    settings = Settings(scenario=args.scenario, init=args.init, generations=args.generations, popsize=args.popsize,
                        sigma=args.sigma, seed=args.seed, freeze=list(args.freeze or []), duration=args.duration,
                        init_std=args.init_std, network=args.network, plant=args.plant, backend=args.backend,
                        replay_backend=args.replay_backend, speed=args.speed, also_score=tuple(args.also_score or ()),
                        start_speeds=_start_speeds(args.start_speed), step_scale=tuple(args.step_scale or ()))
    from runtime.assembly import overlay_scope

    opt = Optimization(settings, args.out, resume=args.resume)
    scope = overlay_scope(args.scenario, args.network)
    if scope is not None:
        _print_diags([scope])
    st = opt.state
    print(f"{'resuming' if args.resume else 'starting'} {args.out}: {len(opt.free)} of {len(opt.table)} parameters free, "
          f"population {st['es'].popsize}, generation {st['generation']} of {settings.generations}", file=sys.stderr)
    if opt.step_factor:
        scaled = Counter(opt.step_factor.values())
        print("initial step " + ", ".join(f"x{f:g} for {n} parameter{'s' if n > 1 else ''}" for f, n in sorted(scaled.items())),
              file=sys.stderr)
    try:
        try:
            executor = make_executor(args.executor, args.workers)
        except (ValueError, RuntimeError) as exc:  # a Dask cluster that cannot be used
            raise SpecError([Diagnostic("bad-value", str(exc), Location("<command line>"), EXECUTORS)]) from None
        summary = opt.run(print_line, executor=executor)
    except KeyboardInterrupt:
        print(f"interrupted after generation {opt.state['generation']}; continue with --resume", file=sys.stderr)
        return 130
    finally:
        opt.close()
    best, final = summary["best"], summary["final"] or {}
    state = f"fell at {final['fall_time']:.2f} s" if final.get("fell") else "did not fall"
    speed = f"{final['speed']:.2f} m/s" if final.get("speed") is not None else "-"
    print(f"wrote {args.out}/best.par, best.yaml, history.csv, summary.json, convergence.png: best {best['objective']:.5g} "
          f"(generation {best['generation']}), replay on {summary['backend']} {state}, {speed}; {summary['evaluations']} "
          f"evaluations, {summary['failed_evaluations']} failed")
    other = summary.get("replay")
    if other:
        state = f"fell at {other['fall_time']:.2f} s" if other["fell"] else (other["failed"] or "did not fall")
        speed = f"{other['speed']:.2f} m/s" if other.get("speed") is not None else "-"
        print(f"replay on {other['backend']}: {state}, {speed}, objective {other['objective']:.5g}"
              + (" (the solution does not carry over: the two plants differ more than the gait tolerates)"
                 if other["fell"] and not final.get("fell") else ""))
    return 0


def cmd_imitate(args: argparse.Namespace) -> int:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")  # CMA-ES's eigendecompositions: see docs/imitation.md
    from runtime.imitation import imitate

    if args.method == "ipopt":
        options = {"hessian": args.hessian, "max_iter": args.max_iter, "max_wall_time": args.max_time}
    else:
        options = {"max_evals": args.max_evals, "max_wall_time": args.max_time, "sigma0": args.sigma, "seed": args.seed,
                   "popsize": args.popsize}
    s = imitate(args.scenario, args.reference, args.init, args.out, args.method, list(args.freeze or []),
                tuple(args.window) if args.window else None, args.target, compiled=not args.no_compile,
                replay_backend=args.backend, **options)
    print(f"wrote {args.out}/best.par, best.yaml, summary.json: {s['method']} J {s['objective_start']:.6g} -> {s['objective']:.6g} "
          f"(rms {s['rms_start']:.4f} -> {s['rms']:.4f}) over {s['free_parameters']} parameters, {s['iterations']} iterations, "
          f"{s['wall_time']:.1f} s ({s['status']})")
    rp = s.get("replay")
    if rp:
        state = f"fell at {rp['fall_time']:.2f} s" if rp["fell"] else (rp["failed"] or f"walked {rp['duration']:.1f} s")
        speed = f", {rp['speed']:.2f} m/s" if rp.get("speed") is not None else ""
        print(f"closed loop on {rp['backend']}: {state}{speed}")
    return 0


def cmd_schema(args: argparse.Namespace) -> int:
    from netspec.docgen import json_schema

    text = json.dumps(json_schema(args.kind), indent=2) + "\n"
    if args.output:
        from netspec.fileio import atomic_write_text

        atomic_write_text(args.output, text)
        print(f"wrote {args.output}")
    else:
        sys.stdout.write(text)
    return 0


def cmd_reference(args: argparse.Namespace) -> int:
    from netspec.docgen import spec_reference
    from netspec.fileio import atomic_write_text

    atomic_write_text(args.output, spec_reference())
    print(f"wrote {args.output}")
    return 0


# ---------------------------------------------------------------- parser


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="netspec", description="Validate, compile and draw spinal-circuit specs.")
    parser.add_argument("--version", action="version", version="netspec 0.1.0")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("check", help="validate specs (network, plant or scenario); every error, one per line; exit 2 if any")
    _spec_arg(p, many=True)
    p.set_defaults(func=cmd_check)

    p = sub.add_parser("compile", help="expand a spec and summarize the circuit")
    _spec_arg(p)
    p.add_argument("--json", action="store_true", help="JSON on stdout")
    p.add_argument("--params", action="store_true", help="include the parameter table")
    p.set_defaults(func=cmd_compile)

    p = sub.add_parser("draw", help="draw the circuit (.svg .png .pdf .dot .graphml .json)")
    _spec_arg(p)
    p.add_argument("-o", "--output", required=True,
                   help="output file; the format follows the extension (missing directories are created)")
    p.add_argument("--muscles", help="comma-separated muscles to draw (default: all)")
    p.add_argument("--pair", metavar="MUSCLE",
                   help="draw this muscle with its antagonists and synergists (figure 4 view)")
    p.add_argument("--side", default="first", help="side to draw, or 'all' (default: the first side)")
    p.add_argument("--no-cpg", action="store_true", help="leave out the CPG")
    p.add_argument("--no-balance", action="store_true", help="leave out the balance controller")
    p.add_argument("--per-row", type=_number(int, least=1), default=5, metavar="N", help="muscle columns per row (default 5)")
    p.set_defaults(func=cmd_draw)

    p = sub.add_parser("params", help="import and export parameter files (SCONE .par, YAML)")
    psub = p.add_subparsers(dest="params_command", required=True, metavar="ACTION")
    q = psub.add_parser("import", help="match a .par (or YAML) file to a spec and write YAML")
    q.add_argument("file", help="SCONE .par or netspec YAML parameter file")
    q.add_argument("--spec", default=str(DEFAULT_SPEC), help="network spec (default: dirusso2023)")
    q.add_argument("-o", "--output", required=True, help="output .yaml (or .par)")
    q.add_argument("--allow-unmatched", action="store_true", help="keep names the circuit lacks")
    q.add_argument("--json", action="store_true", help="report as JSON")
    q.set_defaults(func=cmd_params_import)
    q = psub.add_parser("export", help="write a parameter file as SCONE .par (or YAML)")
    q.add_argument("file", nargs="?", help="parameter file to convert (omit to export the spec's priors)")
    q.add_argument("--spec", help="check names against this spec, or export its priors")
    q.add_argument("-o", "--output", required=True, help="output .par (or .yaml)")
    q.set_defaults(func=cmd_params_export)

    p = sub.add_parser("simulate", help="run a scenario (closed loop) and write its summary and trajectories")
    p.add_argument("scenario", help="scenario spec (.yaml)")
    p.add_argument("--params", help="parameter file (.par or .yaml; default: the priors' means)")
    p.add_argument("--out", required=True, help="output folder (summary.json, trajectories.npz)")
    p.add_argument("--backend", help="plant backend (registered: " + ", ".join(_backends())
                   + "; default: the scenario's plant_backend, pybullet unless it says)")
    p.add_argument("--duration", type=_number(float, above=0), help="override the scenario's duration (s)")
    p.add_argument("--no-report", action="store_true", help="skip report.html")
    p.add_argument("--strict", action="store_true", help="a parameter the --params file lacks is an error, not its prior mean")
    p.add_argument("--network", help="run the scenario with this network instead of its own (an overlay, e.g. "
                   "specs/pathologies/hyperreflexia.yaml)")
    p.add_argument("--plant", help="run the scenario with this plant instead of its own (a plant overlay, e.g. "
                   "specs/pathologies/plants/plantar_flexor_weakness.yaml)")
    p.add_argument("--speed", type=_number(float, least=0), nargs=2, metavar=("MIN", "MAX"),
                   help="score the run with the gait measures' window set to MIN-MAX m/s (a target speed; the window binds: "
                   "their threshold is set to 0)")
    p.add_argument("--start-speed", type=_coordinate_speed, action="append", metavar="COORDINATE=SPEED",
                   help="start with this coordinate's speed in place of the state file's (initial_state.speeds, e.g. "
                   "pelvis_tx=0.5, as a sweep's start_speed: target starts); repeatable")
    p.add_argument("--integrator", choices=OPENSIM_INTEGRATORS,
                   help="the OpenSim referee's integrator (--backend opensim; default SemiExplicitEuler2, the paper's)")
    p.add_argument("--accuracy", type=_number(float, above=0),
                   help="the OpenSim referee's integrator accuracy (--backend opensim; default 1e-3, the paper's)")
    p.add_argument("--stepping", choices=["scone", "fresh"],
                   help="how the OpenSim 3.3 worker steps (--backend opensim3): scone (default) as SCONE's fixed control "
                   "step, one time stepper for the run; fresh: re-initialized each control step, as --backend opensim")
    p.set_defaults(func=cmd_simulate)

    p = sub.add_parser("study", help="variants (overlays, parameter changes) x parameter sets, replayed and/or "
                       "re-optimized; a results table and a comparison page")
    p.add_argument("study", help="study spec (.yaml, kind: study)")
    p.add_argument("--out", required=True, help="output folder (a run folder per variant, parameter set and mode; "
                   "results.csv, results.json, compare.html)")
    p.add_argument("--resume", action="store_true", help="continue the study in --out (finished runs are kept)")
    p.add_argument("--executor", default="process", help="the adaptations' executor: serial, process (default), dask "
                   "or dask://HOST:PORT")
    p.add_argument("--workers", type=_number(int, least=1), help="worker processes (default: one per core)")
    p.set_defaults(func=cmd_study)

    p = sub.add_parser("sweep", help="target speeds x controller conditions (parameter groups frozen), each optimized "
                       "from the nearest speed solved; the paper's Tables 2 and 3")
    p.add_argument("sweep", help="sweep spec (.yaml, kind: sweep)")
    p.add_argument("--out", required=True, help="output folder (CONDITION/TARGET/ per optimization; table2.csv, "
                   "ranges.csv, table3.csv, speed_modulation.png)")
    p.add_argument("--resume", action="store_true", help="continue the sweep in --out (finished runs are kept)")
    p.add_argument("--condition", action="extend", nargs="+", metavar="NAME",
                   help="run only these conditions (the others' finished runs stay in the tables)")
    p.add_argument("--tables", action="store_true", help="run no optimization: rewrite the tables and plot from the finished runs "
                   "(replaying those whose replay is missing or stale)")
    p.add_argument("--executor", default="process", help="the optimizations' executor: serial, process (default), "
                   "dask or dask://HOST:PORT")
    p.add_argument("--workers", type=_number(int, least=1), help="worker processes (default: one per core)")
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("compare", help="runs of `netspec simulate` side by side in one self-contained page")
    p.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run folders (summary.json, trajectories.npz); the first "
                   "is the one the others are compared with")
    p.add_argument("-o", "--output", required=True, help="the page to write (.html)")
    p.add_argument("--json", action="store_true", help="print each run's gait figures as JSON")
    p.set_defaults(func=cmd_compare)

    p = sub.add_parser("optimize", help="CMA-ES over a scenario's parameters (checkpointed every generation)")
    p.add_argument("scenario", help="scenario spec (.yaml) with its measures")
    p.add_argument("--out", required=True, help="results folder (best.par, best.yaml, history.csv, summary.json, plots)")
    p.add_argument("--init", help="start from this parameter file (.par or .yaml; default: the priors' means)")
    p.add_argument("--network", help="optimize the scenario with this network instead of its own (an overlay)")
    p.add_argument("--plant", help="optimize the scenario with this plant instead of its own (a plant overlay)")
    p.add_argument("--speed", type=_number(float, least=0), nargs=2, metavar=("MIN", "MAX"),
                   help="target speed: the gait measures' window set to MIN-MAX m/s, binding (their threshold set to 0; "
                   "default: the scenario's window and threshold)")
    p.add_argument("--generations", type=_number(int, least=1), default=100, help="stop after this many generations (default 100)")
    p.add_argument("--popsize", type=_number(int, least=2), help="lambda, candidates per generation (default: CMA-ES's 4 + 3 ln n)")
    p.add_argument("--sigma", type=_number(float, above=0), default=1.0, help="initial step, in prior standard deviations (default 1)")
    p.add_argument("--seed", type=_number(int, least=0), default=1, help="random seed (default 1)")
    p.add_argument("--freeze", action="extend", nargs="+", metavar="PATTERN",
                   help="keep these parameters at their start value: globs over names, or @reflex, @cpg, @balance, @gait, @scenario, @drive")
    p.add_argument("--init-std", action="store_true", help="initial stds from the --init file's std column, not the priors")
    p.add_argument("--duration", type=_number(float, above=0), help="simulated seconds per evaluation (default: the scenario's)")
    p.add_argument("--executor", default="process", help="serial, process (default), dask (local cluster) or dask://HOST:PORT")
    p.add_argument("--workers", type=_number(int, least=1), help="worker processes (default: one per core)")
    p.add_argument("--resume", action="store_true", help="continue the run in --out from its checkpoint")
    p.add_argument("--backend", help="plant backend the evaluations run on (registered: " + ", ".join(_backends())
                   + "; default: the scenario's plant_backend)")
    p.add_argument("--replay-backend", metavar="BACKEND",
                   help="at the end, replay the best on this backend too and report both (e.g. pybullet after --backend compiled)")
    p.add_argument("--start-speed", type=_coordinate_speed, action="append", metavar="COORDINATE=SPEED",
                   help="start every evaluation with this coordinate's speed in place of the state file's (e.g. "
                   "pelvis_tx=0.5); repeatable")
    p.add_argument("--also-score", action="append", metavar="SCENARIO",
                   help="run every candidate on this scenario too (same network and plant: another seed, no pushes) "
                   "and minimize the mean objective; repeatable")
    p.add_argument("--step-scale", type=_step_scale, action="append", metavar="PATTERN=FACTOR",
                   help="multiply the initial step of the free parameters PATTERN selects (a glob or @group, as "
                   "--freeze) by FACTOR, e.g. phase_oscillator.omega=10; repeatable")
    p.set_defaults(func=cmd_optimize)

    p = sub.add_parser("imitate", help="fit the network to a recorded run's excitations without the plant (eq. 12)")
    p.add_argument("scenario", help="scenario spec (.yaml): its network and plant")
    p.add_argument("--reference", required=True, metavar="RUN_DIR_OR_NPZ", help="a `netspec simulate` folder or its trajectories.npz")
    p.add_argument("--init", required=True, metavar="FILE.par", help="start from this parameter file (.par or .yaml)")
    p.add_argument("--out", required=True, help="output folder (best.par, best.yaml, summary.json)")
    p.add_argument("--method", choices=("ipopt", "cma"), default="ipopt", help="IPOPT on the exact gradient (default) or CMA-ES")
    p.add_argument("--freeze", action="extend", nargs="+", metavar="PATTERN",
                   help="keep these parameters at their start value: globs over names, or @reflex, @cpg, @balance, @gait")
    p.add_argument("--window", nargs=2, type=_number(float, least=0), metavar=("T0", "T1"), help="score the steps from T0 to T1 s (default: all)")
    p.add_argument("--target", choices=("excitation", "activation"), default="excitation",
                   help="the reference's excitations (eq. 12, default) or its activations")
    p.add_argument("--hessian", choices=("limited-memory", "exact"), default="limited-memory",
                   help="IPOPT's Hessian (default limited-memory; exact is for short windows)")
    p.add_argument("--max-iter", type=_number(int, least=1), default=500, help="IPOPT iterations (default 500)")
    p.add_argument("--max-evals", type=_number(int, least=1), default=4000, help="CMA-ES evaluations (default 4000)")
    p.add_argument("--max-time", type=_number(float, above=0), help="wall-clock limit of the solve, s")
    p.add_argument("--sigma", type=_number(float, above=0), default=1.0, help="CMA-ES initial step, in prior standard deviations (default 1)")
    p.add_argument("--popsize", type=_number(int, least=2), help="CMA-ES population (default 4 + 3 ln n)")
    p.add_argument("--seed", type=_number(int, least=0), default=1, help="CMA-ES seed (default 1)")
    p.add_argument("--no-compile", action="store_true", help="run J in CasADi's virtual machine instead of compiled C")
    p.add_argument("--backend", help="then close the loop with the fitted parameters on this plant backend (registered: "
                   + ", ".join(_backends()) + ") and report it in summary.json (replay)")
    p.set_defaults(func=cmd_imitate)

    p = sub.add_parser("import-osim", help="import an OpenSim 3 model (.osim) into a plant spec")
    p.add_argument("model", help="the .osim file")
    p.add_argument("-o", "--output", required=True, help="plant spec to write (.yaml)")
    p.set_defaults(func=cmd_import_osim)

    p = sub.add_parser("schema", help="JSON Schema of the spec language (for editor completion)")
    p.add_argument("-o", "--output", help="output file (default: stdout)")
    p.add_argument("--kind", choices=["network", "plant", "scenario", "parameters", "study", "sweep"], default="network",
                   help="which spec kind (default network; docs/ holds one schema per kind)")
    p.set_defaults(func=cmd_schema)

    p = sub.add_parser("reference", help="write the spec reference (Markdown) generated from the models")
    p.add_argument("-o", "--output", required=True)
    p.set_defaults(func=cmd_reference)
    return parser


def _backends() -> list[str]:
    from runtime.backends import PLANT_BACKENDS

    return list(PLANT_BACKENDS)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit code (2 for any user mistake)."""
    parser = build_parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse's usage errors (exit 2) and --help (exit 0), as a return code
        return int(exc.code or 0)
    func: Callable[[argparse.Namespace], int] = args.func
    try:
        return func(args)
    except SpecError as exc:
        _print_diags(exc.diagnostics)
        return 2
    except OSError as exc:
        where = getattr(exc, "filename", None) or "<command line>"
        print(Diagnostic("io-error", exc.strerror or str(exc), Location(str(where))).format(), file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
