"""One replay, written: ``netspec simulate``'s work (the command line only parses and prints).

:func:`simulate` builds the closed loop on the chosen plant backend, runs it with a parameter
file, and writes ``summary.json``, ``trajectories.npz`` (:data:`runtime.recorder.TRAJECTORY`) and
the self-contained ``report.html``, each atomically, only once the run and its scoring have
succeeded (a mistake leaves nothing half-written).
"""

from __future__ import annotations

import hashlib
import json
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from compiler.scone_par import apply, match, read_params
from netspec.errors import Diagnostic, Location, SpecError
from netspec.fileio import atomic_write_bytes, atomic_write_text
from runtime.assembly import network_override, overlay_scope
from runtime.closed_loop import ClosedLoop
from runtime.recorder import TRAJECTORY_FILE, RunResult, drive_courses, npz_bytes, trajectory_arrays


@dataclass(frozen=True)
class Replay:
    """What :func:`simulate` wrote, and the run itself."""

    out: Path
    summary: dict
    run: RunResult
    report: bool
    #: what the parameter file left to the priors or could not change (printed by the command line)
    warnings: tuple[Diagnostic, ...] = ()


def file_digest(path: str | Path) -> str:
    """The SHA-256 of a file's bytes (what a replay's ``params_sha256`` records)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def fresh_replay(folder: str | Path, params: str | Path, **expect: object) -> dict | None:
    """The summary of the replay in ``folder`` if it is a replay of ``params`` as they are now, and
    its other ``expect``-ed keys (``scenario``, ``backend``, ...) hold those values; else ``None``.

    A summary that records its parameters' ``params_sha256`` is fresh when the file's bytes still
    give that digest (so a fresh clone, whose files all have the checkout's times, reuses its
    committed replays); an older summary without the digest is fresh when it is newer than the file.
    A path in ``expect`` (``scenario``) is compared resolved."""
    done = Path(folder) / "summary.json"
    if not done.exists():
        return None
    s = json.loads(done.read_text())
    params = Path(params)
    if s.get("params") is None or Path(s["params"]).resolve() != params.resolve():
        return None
    for key, want in expect.items():
        have = s.get(key)
        if isinstance(want, Path):
            if have is None or Path(have).resolve() != want.resolve():
                return None
        elif have != want:
            return None
    digest = s.get("params_sha256")
    if digest is not None:
        return s if digest == file_digest(params) else None
    return s if done.stat().st_mtime_ns >= params.stat().st_mtime_ns else None


def simulate(scenario: str | Path, out: str | Path, params: str | Path | None = None, duration: float | None = None,
             backend: str | None = None, report: bool = True, progress: Callable[[float, float], None] | None = None,
             strict: bool = False, network: str | Path | None = None,
             backend_options: dict | None = None, plant: str | Path | None = None,
             values: dict[str, float] | None = None, speed: tuple[float, float] | None = None,
             start_speeds: dict[str, float] | None = None) -> Replay:
    """Replay ``scenario`` with ``params`` (default: the priors' means) for ``duration`` s (default:
    the scenario's) on ``backend`` (default: the scenario's ``plant_backend``); write the run folder ``out``.
    ``speed`` (min, max m/s) sets the gait measures' window the run is scored with, and
    ``start_speeds`` coordinate speeds of the start in place of the state file's (``{"pelvis_tx": 1.9}``).

    Parameters the file lacks take their prior means: each is a warning (:attr:`Replay.warnings`)
    and ``summary.json`` lists them (``filled_from_priors``); with ``strict`` they are an error.

    Raises
    ------
    SpecError
        For any mistake in the scenario, its specs or the parameter file (nothing is written).
    """
    loop = ClosedLoop(scenario, backend=backend, overrides=network_override(network, plant, speed, start_speeds),
                      backend_options=backend_options)
    scope = overlay_scope(scenario, network)
    warnings: list[Diagnostic] = []
    filled: list[str] = []
    try:
        table = loop.table
        if params:
            pf = read_params(params)
            m = match(pf, table, loop.circuit.removed)
            filled = list(m.missing)
            warnings = [d for d in m.diagnostics if d.severity == "warning" and d.code != "missing-parameter"]
            if filled:
                shown = ", ".join(filled[:5]) + (f" and {len(filled) - 5} more" if len(filled) > 5 else "")
                if strict:
                    raise SpecError([Diagnostic("missing-parameter", f"{len(filled)} of the circuit's {len(table)} "
                                                f"parameters are not in the file (--strict): {shown}", Location(pf.where),
                                                "a file with every name of `netspec compile NETWORK --params`")])
                warnings.append(Diagnostic("missing-parameter", f"{len(filled)} of the circuit's {len(table)} parameters "
                                           f"are not in the file and take their prior means: {shown} (all listed in "
                                           "summary.json, filled_from_priors; --strict makes this an error)",
                                           Location(pf.where), severity="warning"))
            table = apply(table, pf, strict=True, removed=loop.circuit.removed)
        if scope is not None:
            warnings.append(scope)
        if values:  # a variant's parameter changes, after the file
            unknown = [k for k in values if k not in table.names]
            if unknown:
                raise SpecError([Diagnostic("unmatched-parameter", f"no parameter {', '.join(unknown)} in the circuit",
                                            Location("<command line>"), "names of `netspec compile NETWORK --params`")])
            table = table.with_values(values)
        duration = duration or loop.spec.duration
        r = loop.run(table, duration, (lambda t: progress(t, duration)) if progress else None)
        g = loop.gait(r)
        simulated = float(r.time[-1] + loop.spec.dt) if len(r.time) else 0.0
        summary = {
            "scenario": str(scenario), "network": str(network) if network else None,
            "plant": str(plant) if plant else None, "parameter_changes": dict(values or {}),
            "speed_window": None if speed is None else [float(v) for v in speed],
            **({"start_speeds": {k: float(v) for k, v in start_speeds.items()}} if start_speeds else {}),
            "params": None if params is None else str(params),
            "params_sha256": None if params is None else file_digest(params), "backend": loop.backend.name,
            "backend_options": dict(backend_options or {}), "backend_facts": loop.backend.facts(),
            "fell": r.fell, "fall_time": r.fall_time,
            "failed": r.failed, "duration": simulated, "requested_duration": duration, "speed": g.speed,
            "step_length": g.step_length, "step_duration": g.step_duration, "stride_length": g.stride_length,
            "stride_duration": g.stride_duration, "stance_fraction": g.stance_fraction, "cycles": g.cycles,
            "heel_strikes": g.heel_strikes, "wall_time": r.wall_time,
            "realtime_factor": simulated / r.wall_time if r.wall_time else None,
            "build_seconds": r.info["build_seconds"], "compiler_backend": r.info["backend"],
            "filled_from_priors": filled, "warnings": [d.format() for d in warnings],
        }
        if loop.spec.measures:
            summary["measures"] = loop.score(r, duration).as_dict()
        lay = loop.layout
        data = trajectory_arrays(r, loop.names, lay.muscles, loop.lowered_plant.muscles, lay.neurons, lay.probes,
                                 loop.assembly.sides, drive_courses(loop.circuit.graph, table, len(r.time), loop.spec.dt))
        html = None
        if report:
            from runtime.report import make_report

            html = make_report(summary, data, loop.plant)
        out = Path(out)
        atomic_write_bytes(out / TRAJECTORY_FILE, npz_bytes(data))
        atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
        if html is not None:
            atomic_write_text(out / "report.html", html)
    finally:
        loop.close()
    return Replay(out, summary, r, report, tuple(warnings))
