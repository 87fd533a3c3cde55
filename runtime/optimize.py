"""CMA-ES over a scenario's parameters: parallel, checkpointed every generation, resumable.

The search runs on the free parameters (those neither fixed by the spec nor frozen with
``freeze`` patterns) with the ``cma`` package: the initial mean is the parameter file's values
(``init``) or the priors' means, the initial standard deviation of each parameter its prior's
std times ``sigma`` (times a ``step_scale`` factor where one selects it), within the priors'
bounds.

After every generation the whole state (the CMA-ES object with its own random generator, the
best candidate, the history, the failure counts, and what defines the problem: the free names,
every base value and hashes of the scenario's files) is written to
``OUT/checkpoint.pkl`` with an atomic replace, and the artefacts (best.par, best.yaml,
history.csv, summary.json) are rewritten the same way. A run killed at any moment loses at most
the generation it was evaluating; ``resume`` continues from the checkpoint (refusing one whose settings or problem differ) and,
as evaluations are deterministic, reaches the same result as a run that was never interrupted.
"""

from __future__ import annotations

import csv
import fnmatch
import io
import json
import math
import pickle
import re
import sys
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np

from netspec.errors import Diagnostic, Location, SpecError
from netspec.fileio import atomic_write_bytes, atomic_write_text
from runtime.executors import EvalResult, Problem, lend, make_executor, withdraw

CHECKPOINT = "checkpoint.pkl"
VERSION = 1


@dataclass
class Settings:
    """One optimization's settings; those that shape the search must match on resume."""

    scenario: str
    init: str | None = None
    generations: int = 100
    popsize: int | None = None
    sigma: float = 1.0
    seed: int = 1
    freeze: list[str] = field(default_factory=list)
    duration: float | None = None
    init_std: bool = False
    network: str | None = None  # another network for the scenario (an overlay: a variant without a copied file)
    plant: str | None = None  # another plant for the scenario (a plant overlay: weakness, contracture)
    backend: str | None = None  # the plant backend the evaluations run on (default: the scenario's)
    replay_backend: str | None = None  # the best replayed on this backend too at the end, reported beside
    speed: list[float] | None = None  # the gait measures' window [min, max] m/s (a target speed; default: the scenario's)
    start_speeds: dict[str, float] | None = None  # coordinate speeds of the start (default: the scenario's)
    # more scenarios every candidate runs on (the objective: the mean); a class-level default, so
    # that a checkpoint pickled before the field existed resumes
    also_score: tuple[str, ...] = ()
    # (PATTERN, FACTOR) pairs: the initial step of the free parameters a pattern selects is
    # multiplied by FACTOR (e.g. the CPG frequency, which a small sigma keeps near its start);
    # a class-level default, as also_score
    step_scale: tuple[tuple[str, float], ...] = ()

    def shape(self) -> dict:
        """The settings a resumed run must share. The scenario, --init and --also-score paths are
        not among them (a path may be spelled differently from another folder or clone): what
        they hold is checked instead, through the problem's identity (file hashes, base values),
        and of ``also_score`` its files' names."""
        out = {k: v for k, v in asdict(self).items()
               if k not in ("generations", "scenario", "init", "replay_backend", "also_score")}
        if self.also_score:  # (absent without: a checkpoint from before the option resumes)
            out["also_score"] = [Path(p).name for p in self.also_score]
        return out


def lanes_for(loop: object) -> int:
    """How many candidates a worker runs side by side on ``loop``'s backend:
    :data:`compiler.lanes.DEFAULT_LANES` on the compiled backend built as C (each result the one
    alone, to the bit, in about 0.4 of the time: docs/plant.md), one on the others and in
    CasADi's virtual machine (no C compiler: no lane code either)."""
    from compiler.lanes import DEFAULT_LANES
    from runtime.backends.compiled import CompiledBackend

    return DEFAULT_LANES if isinstance(loop.backend, CompiledBackend) and loop.backend.build_backend == "c" else 1


def reason_of(failed: str) -> str:
    """A failure's category: its text without numbers (``non-finite state at t = 1.2 s`` ->
    ``non-finite state at t = # s``)."""
    return re.sub(r"-?\d+(\.\d+)?(e-?\d+)?", "#", failed)


def select_scaled(free: list[str], groups: dict[str, str],
                  pairs: tuple[tuple[str, float], ...]) -> tuple[dict[str, float], list[str], list[str], list[str]]:
    """Each free name's step factor under ``step_scale`` pairs (globs or ``@group``, as
    ``freeze``), with the patterns that select no free name, the names two patterns select, and
    the factors that are not finite and positive (as text)."""
    factor: dict[str, float] = {}
    empty, twice, bad = [], [], []
    for pat, f in pairs:
        if not (math.isfinite(f) and f > 0):
            bad.append(f"{pat}={f!r}")
        hit, _ = select_frozen(free, groups, [pat])
        if not hit:
            empty.append(pat)
        twice += sorted(n for n in hit if n in factor)
        factor.update({n: f for n in hit if n not in factor})
    return factor, empty, twice, bad


def parameter_mismatch(table: object, theirs: object, free: list[str]) -> tuple[list[str], list[str]]:
    """How another scenario's parameter table ``theirs`` differs from ``table`` for scoring the
    same candidates on both: the names only one of them has, and the names of ``free`` (the
    search's) that ``theirs`` fixes. Both empty: a candidate means the same in each."""
    names, other = set(table.names), set(theirs.names)
    return sorted(names ^ other), [n for n in free if n in other and theirs[n].fixed]


def initial_stds(values: np.ndarray, stds: np.ndarray) -> np.ndarray:
    """The initial step of each free parameter before sigma: its standard deviation, or 1e-3 or
    1 % of its value where that is 0 (a prior without spread)."""
    return np.where(stds > 0, stds, np.maximum(1e-3, 0.01 * np.abs(values)))


def select_frozen(names: list[str], groups: dict[str, str], patterns: list[str]) -> tuple[set[str], list[str]]:
    """The names matched by ``patterns`` (globs; ``@group`` selects a parameter group), and the
    patterns that matched nothing."""
    frozen, empty = set(), []
    for pat in patterns:
        hit = {n for n in names if (groups[n] == pat[1:] if pat.startswith("@") else fnmatch.fnmatchcase(n, pat))}
        if not hit:
            empty.append(pat)
        frozen |= hit
    return frozen, empty


class Optimization:
    """Set up (or resume) an optimization in ``out``; :meth:`run` carries it on."""

    def __init__(self, settings: Settings, out: str | Path, resume: bool = False) -> None:
        from compiler.scone_par import apply, read_params
        from runtime.assembly import network_override
        from runtime.backends import backend_class
        from runtime.closed_loop import ClosedLoop

        self.out = Path(out)
        ck = self.out / CHECKPOINT
        if ck.exists() and not resume:
            raise SpecError([Diagnostic("io-error", f"{self.out} holds an optimization already", Location(str(ck)),
                                        "--resume to continue it, or another --out")])
        if resume and not ck.exists():
            raise SpecError([Diagnostic("io-error", f"no checkpoint to resume in {self.out}", Location(str(ck)),
                                        "the --out folder of an earlier run")])
        self.settings_scenario = settings.scenario
        variant = network_override(settings.network, settings.plant, settings.speed, settings.start_speeds)
        self.loop = ClosedLoop(settings.scenario, overrides=variant, backend=settings.backend)
        if settings.replay_backend is not None:  # an unknown name is refused before any generation runs
            backend_class(settings.replay_backend, Location("<command line>"), "--replay-backend")
        table = self.loop.table
        init_std = {}
        if settings.init:
            pf = read_params(settings.init)
            table = apply(table, pf, strict=True, removed=self.loop.circuit.removed)
            init_std = {r.name: r.std for r in pf.rows}
        self.table = table
        groups = {p.name: p.group for p in table}
        candidates = [p.name for p in table if not p.fixed]
        frozen, empty = select_frozen(candidates, groups, settings.freeze)
        if empty:
            raise SpecError([Diagnostic("patch-selects-nothing", f"--freeze {p!r} selects no free parameter", Location("<command line>"),
                                        "glob patterns over parameter names, or @reflex, @cpg, @balance, @gait, @scenario, @drive")
                             for p in empty])
        self.free = [n for n in candidates if n not in frozen]
        if not self.free:
            raise SpecError([Diagnostic("bad-value", "every parameter is fixed or frozen: nothing to optimize", Location("<command line>"))])
        self.step_factor = self._step_factors(settings, groups)
        self.problem = Problem(str(Path(settings.scenario).resolve()), dict(zip(table.names, map(float, table.values()), strict=True)),
                               tuple(self.free), settings.duration, variant.get("network"), settings.backend,
                               variant.get("plant"), None if settings.speed is None else tuple(settings.speed),
                               tuple(sorted(settings.start_speeds.items())) if settings.start_speeds else None,
                               tuple(str(Path(p).resolve()) for p in settings.also_score),
                               lanes=lanes_for(self.loop))
        self.also = self._also_loops(settings, variant)
        lend(self.problem, self.loop, *self.also)  # a serial search evaluates on these loops (workers build their own)
        if resume:
            try:
                with open(ck, "rb") as fh:
                    self.state = pickle.load(fh)
            except Exception as exc:  # another cma or netspec version, a damaged file
                raise SpecError([Diagnostic("io-error", f"cannot read the checkpoint: {type(exc).__name__}: {exc}",
                                            Location(str(ck)), "a checkpoint.pkl written by this version of netspec")]) from None
            old = self.state["settings"].shape()
            new = settings.shape()
            diff = {k: (old.get(k), new.get(k)) for k in {**old, **new} if old.get(k) != new.get(k)}
            if diff:
                raise SpecError([Diagnostic("bad-value", "the checkpoint was made with other settings: "
                                            + ", ".join(f"{k} {a!r} (now {b!r})" for k, (a, b) in diff.items()),
                                            Location(str(ck)), "the settings of the run being resumed; only --generations may change")])
            saved = self.state.get("problem")
            now = self._identity()
            if saved is not None:
                what = [k for k in ("version", "free", "base") if saved.get(k) != now.get(k)]
                # files an older checkpoint did not record (mimic references) are not held against it
                changed = [n for n, h in saved.get("files", {}).items() if now["files"].get(n) != h]
                if what or changed:
                    raise SpecError([Diagnostic("bad-value", "the problem changed since the checkpoint ("
                                                + ", ".join(what + (["files: " + ", ".join(changed)] if changed else [])) + ")",
                                                Location(str(ck)), "the scenario, network, plant, state, reference and "
                                                "--init files of the run being resumed")])
            self.state["problem"] = now
            self.state["settings"].generations = settings.generations
            self.state["settings"].replay_backend = settings.replay_backend  # a report, not the search
            np.random.set_state(self.state["np_random"])
        else:
            self.state = self._fresh(settings, init_std)
        self.settings: Settings = self.state["settings"]

    # ---------------------------------------------------------------- set-up
    def _step_factors(self, settings: Settings, groups: dict[str, str]) -> dict[str, float]:
        """``settings.step_scale`` as a factor per free name; a pattern that selects no free
        parameter (a frozen or fixed one included), a name two patterns select, or a factor that
        is not finite and positive is an error."""
        factor, empty, twice, bad = select_scaled(self.free, groups, settings.step_scale)
        where = Location("<command line>")
        diags = [Diagnostic("patch-selects-nothing", f"--step-scale {p!r} selects no free parameter", where,
                            "glob patterns over the free parameters' names, or @reflex, @cpg, @balance, @gait, "
                            "@scenario, @drive") for p in empty]
        diags += [Diagnostic("bad-value", f"--step-scale: {n} is selected by two patterns", where,
                             "patterns that select each parameter once") for n in sorted(set(twice))]
        diags += [Diagnostic("bad-value", f"--step-scale {b}: the factor must be finite and above 0", where,
                             "PATTERN=FACTOR with FACTOR > 0, e.g. phase_oscillator.omega=10") for b in bad]
        if diags:
            raise SpecError(diags)
        return factor

    def _also_loops(self, settings: Settings, variant: dict) -> list:
        """The closed loops of ``settings.also_score``, with the scenario's overrides (network,
        plant, window, start). Each must have the scenario's parameters (a candidate sets the
        same names in all); one that does not is refused, as is a scenario listed twice."""
        from runtime.closed_loop import ClosedLoop

        loops, diags = [], []
        seen = {Path(settings.scenario).resolve()}
        try:
            for path in settings.also_score:
                where = Location("<command line>")
                if Path(path).resolve() in seen:
                    diags.append(Diagnostic("bad-value", f"--also-score {path}: this scenario is scored already", where,
                                            "other scenarios than the optimized one, each once"))
                    continue
                seen.add(Path(path).resolve())
                loop = ClosedLoop(path, overrides=dict(variant) or None, backend=settings.backend)
                loops.append(loop)
                odd, fixed = parameter_mismatch(self.loop.table, loop.table, self.free)
                if odd:
                    diags.append(Diagnostic("bad-value", f"--also-score {path} has other parameters than {settings.scenario} "
                                            f"({len(odd)} differ: {', '.join(odd[:5])}{', ...' if len(odd) > 5 else ''})",
                                            where, "scenarios of the same network and plant (e.g. another seed, "
                                            "or without the pushes), so that a candidate means the same in each"))
                elif fixed:
                    diags.append(Diagnostic("bad-value", f"--also-score {path} fixes parameters {settings.scenario} frees",
                                            where, "scenarios of the same network and plant"))
        except Exception:
            for loop in loops:
                loop.close()
            raise
        if diags:
            for loop in loops:
                loop.close()
            raise SpecError(diags)
        return loops

    def _fresh(self, settings: Settings, init_std: dict[str, float]) -> dict:
        import cma

        x0 = np.array([self.table[n].value for n in self.free])
        stds = np.array([init_std.get(n, 0.0) if settings.init_std else self.table[n].prior.std for n in self.free])
        stds = initial_stds(x0, stds)
        stds = stds * np.array([self.step_factor.get(n, 1.0) for n in self.free])
        lo = [self.table[n].prior.lower for n in self.free]
        hi = [self.table[n].prior.upper for n in self.free]
        lo = [None if not math.isfinite(v) else v for v in lo]
        hi = [None if not math.isfinite(v) else v for v in hi]
        x0 = np.clip(x0, [v if v is not None else -np.inf for v in lo], [v if v is not None else np.inf for v in hi])
        # cma samples through opts["randn"]: give it its own generator, seeded here, which is
        # pickled with the strategy (the checkpoint holds its state; nothing shares it). cma's own
        # "seed" option would only seed numpy's global generator, which nothing here samples from
        # (and 0 there means "from the clock"); it is set to a fixed non-zero value for tidiness.
        rng = np.random.RandomState(settings.seed)
        opts = {"seed": settings.seed + 1, "randn": rng.randn, "CMA_stds": list(stds), "bounds": [lo, hi], "verbose": -9,
                "maxiter": 10**9, "tolfun": 0, "tolflatfitness": 10**9, "tolfunhist": 0, "tolstagnation": 10**9}
        if settings.popsize:
            opts["popsize"] = settings.popsize
        es = cma.CMAEvolutionStrategy(list(x0), settings.sigma, opts)
        return {"version": VERSION, "settings": settings, "es": es, "np_random": np.random.get_state(),
                "generation": 0, "evaluations": 0, "best": None, "history": [], "failures": Counter(),
                "x0": [float(v) for v in x0], "start": None,
                "falls": 0, "elapsed": 0.0, "eval_seconds": 0.0, "free": list(self.free),
                "problem": self._identity()}

    def _identity(self) -> dict:
        """What the checkpoint's candidates mean: the free names, every base value, and the
        contents of the files that define the problem."""
        import hashlib

        files = {}
        paths = []
        for loop in (self.loop, *self.also):
            base = loop.base
            paths += [*loop.spec.files, base / loop.spec.plant, base / loop.spec.network, base / loop.spec.initial_state.file]
            paths += [base / m.file for m in loop.spec.measures if getattr(m, "file", None)]  # mimic references
        for rel in paths:
            path = Path(rel)
            files[path.name] = hashlib.sha256(path.read_bytes()).hexdigest()[:16]
        return {"version": VERSION, "free": list(self.free), "base": dict(self.problem.base), "files": files}

    # ---------------------------------------------------------------- running
    def run(self, display: Callable[[str], None] | None = None, executor: str | object | None = None,
            workers: int | None = None) -> dict:
        """Run generations until ``settings.generations``; returns the summary. ``executor`` is a
        name for :func:`~runtime.executors.make_executor` or an executor (closed at the end)."""
        st, es = self.state, self.state["es"]
        ex = executor if hasattr(executor, "map") else make_executor(executor, workers)
        try:
            if st.get("x0") is not None and st.get("start") is None and st["generation"] == 0:
                self._score_start(ex)
            while st["generation"] < self.settings.generations:
                t0 = time.perf_counter()
                xs = es.ask()
                t1 = time.perf_counter()
                results: list[EvalResult] = ex.map(self.problem, xs)
                t2 = time.perf_counter()
                f = [r.objective for r in results]
                es.tell(xs, f)
                self._account(xs, results)
                st["history"][-1]["map_seconds"] = t2 - t1
                st["generation"] += 1
                st["np_random"] = np.random.get_state()
                st["eval_seconds"] += t2 - t1
                st["history"][-1]["seconds"] = time.perf_counter() - t0  # without this generation's writes
                st["elapsed"] += time.perf_counter() - t0
                t3 = time.perf_counter()
                self._checkpoint()
                st["elapsed"] += time.perf_counter() - t3  # the write is overhead too (counted from the next checkpoint)
                st["history"][-1]["write_seconds"] = time.perf_counter() - t3  # (in the file from the next write)
                if display is not None:
                    display(self.progress_line(f, time.perf_counter() - t0))
        finally:
            ex.close()
        self.finish()
        return self.summary()

    def _score_start(self, ex: object) -> None:
        """Score the start (CMA-ES's initial mean, which it never samples itself) once, before the
        first generation, and make it the best so far: a search whose candidates are all worse
        than its start keeps its start as its best, not the best of the worse. Its run is not
        one of the search's ``evaluations`` (summary.json's ``start`` holds it and its time)."""
        st = self.state
        t0 = time.perf_counter()
        r: EvalResult = ex.map(self.problem, [np.array(st["x0"])])[0]
        st["start"] = {"objective": float(r.objective), "seconds": time.perf_counter() - t0, "result": asdict(r)}
        st["best"] = {"objective": float(r.objective), "x": list(st["x0"]), "generation": 0, "result": asdict(r)}
        self._checkpoint()

    def _account(self, xs: list, results: list[EvalResult]) -> None:
        st = self.state
        f = np.array([r.objective for r in results])
        i = int(np.argmin(f))
        if st["best"] is None or f[i] < st["best"]["objective"]:
            st["best"] = {"objective": float(f[i]), "x": [float(v) for v in xs[i]], "generation": st["generation"] + 1,
                          "result": asdict(results[i])}
        for r in results:
            if r.failed:
                st["failures"][reason_of(r.failed)] += 1
            if r.fell:
                st["falls"] += 1
        st["evaluations"] += len(results)
        st["history"].append({
            "generation": st["generation"] + 1, "evaluations": st["evaluations"], "best": float(f.min()),
            "median": float(np.median(f)), "worst": float(f.max()), "best_so_far": st["best"]["objective"],
            "sigma": float(self.state["es"].sigma), "falls": int(sum(r.fell for r in results)),
            "failed": int(sum(bool(r.failed) for r in results)),
            "best_speed": results[i].speed, "eval_wall": float(sum(r.wall_time for r in results)),
            "seconds": 0.0, "map_seconds": 0.0, "write_seconds": 0.0,
        })

    def progress_line(self, f: list[float], gen_seconds: float) -> str:
        st = self.state
        h = st["history"][-1]
        rate = len(f) / gen_seconds if gen_seconds > 0 else 0.0
        left = (self.settings.generations - st["generation"]) * gen_seconds
        # the gait measure's speed: distance over the whole run from its start, the start's
        # transient included (a replay's speed is step length over step duration: docs/optimize.md)
        speed = f", mean speed {h['best_speed']:.2f} m/s" if h["best_speed"] is not None else ""
        return (f"gen {st['generation']}/{self.settings.generations}  best {h['best']:.4g}{speed} (best so far "
                f"{st['best']['objective']:.4g})  median {h['median']:.4g}  falls {h['falls']}/{len(f)}  {rate:.2f} eval/s  "
                f"left {_hms(left)}")

    # ---------------------------------------------------------------- output
    def _checkpoint(self) -> None:
        t0 = time.perf_counter()
        self.out.mkdir(parents=True, exist_ok=True)
        atomic_write_bytes(self.out / CHECKPOINT, pickle.dumps(self.state, protocol=pickle.HIGHEST_PROTOCOL), durable=True)
        self._write_artifacts()
        if self.state["generation"] % 10 == 0:
            self._plot()
        self.state["write_seconds"] = self.state.get("write_seconds", 0.0) + time.perf_counter() - t0

    def best_table(self) -> object:
        best = self.state["best"]
        return self.table.with_values(dict(zip(self.free, best["x"], strict=True)))

    def _write_artifacts(self) -> None:
        from compiler.scone_par import ParRow, format_par, format_yaml_params, from_table

        es = self.state["es"]
        table = self.best_table()
        pf = from_table(table, source=f"netspec optimize {self.settings.scenario}", spec=self.loop.spec.network)
        mean = dict(zip(self.free, map(float, es.result.xfavorite), strict=True))
        std = dict(zip(self.free, map(float, es.result.stds), strict=True))
        rows = tuple(ParRow(r.name, r.value, mean.get(r.name, r.value), std.get(r.name, 0.0), r.group) for r in pf.rows)
        pf = type(pf)(rows, pf.newline, pf.source, pf.spec)
        atomic_write_text(self.out / "best.par", format_par(pf))
        atomic_write_text(self.out / "best.yaml", format_yaml_params(pf))
        buf = io.StringIO()
        hist = self.state["history"]
        if hist:
            # every key of every row (a run resumed from an older checkpoint gains columns), in order
            fields = list(dict.fromkeys(k for h in hist for k in h))
            w = csv.DictWriter(buf, fieldnames=fields, restval="", lineterminator="\n")
            w.writeheader()
            w.writerows(hist)
        atomic_write_text(self.out / "history.csv", buf.getvalue())
        atomic_write_text(self.out / "summary.json", json.dumps(self.summary(), indent=2, default=float) + "\n")

    def summary(self) -> dict:
        st = self.state
        ev = st["evaluations"]
        gen_time = st["elapsed"]
        overhead = (gen_time - st["eval_seconds"]) / gen_time if gen_time > 0 else None
        import cma

        return {
            "scenario": self.settings.scenario, "settings": asdict(self.settings), "free_parameters": len(self.free),
            "parameters": len(self.table), "popsize": int(st["es"].popsize), "generation": st["generation"],
            "evaluations": ev, "best": st["best"], "start": st.get("start"), "falls": st["falls"],
            "failed_evaluations": int(sum(st["failures"].values())), "failures_by_reason": dict(st["failures"]),
            "optimizer_seconds": gen_time, "evaluation_seconds": st["eval_seconds"],
            "checkpoint_seconds": st.get("write_seconds", 0.0),
            "evaluations_per_second": ev / gen_time if gen_time > 0 else None,
            "optimizer_overhead": overhead, "sigma": float(st["es"].sigma), "cma_version": cma.__version__,
            "backend": self.loop.backend.name, "final": st.get("final"), "replay": st.get("replay"),
            **({"final_also": st.get("final_also")} if self.also else {}),
        }

    def finish(self) -> None:
        """Replay the best candidate: its gait summary goes into summary.json (``final``, on the
        backend the search ran on; with ``replay_backend`` also ``replay``, on that one);
        convergence plot."""
        if self.state["best"] is None:
            return
        self.state["final"] = self._replay(self.loop)
        if self.also:  # the best on each --also-score scenario, on the search's backend
            self.state["final_also"] = {loop.spec.name: self._replay(loop) for loop in self.also}
        if self.settings.replay_backend is not None:
            from runtime.assembly import network_override
            from runtime.closed_loop import ClosedLoop

            other = ClosedLoop(self.settings_scenario, backend=self.settings.replay_backend,
                               overrides=network_override(self.settings.network, self.settings.plant, self.settings.speed,
                                                          self.settings.start_speeds))
            try:
                self.state["replay"] = self._replay(other)
            finally:
                other.close()
        self._plot()
        self._write_artifacts()

    def _replay(self, loop: object) -> dict:
        """The best candidate run on ``loop`` (a :class:`~runtime.closed_loop.ClosedLoop`), scored."""
        r = loop.run(self.best_table(), self.settings.duration)
        g = loop.gait(r)
        return {"backend": loop.backend.name, "objective": loop.score(r, self.settings.duration).objective,
                "fell": r.fell, "fall_time": r.fall_time, "failed": r.failed, "speed": g.speed,
                "step_length": g.step_length, "step_duration": g.step_duration,
                "stance_fraction": g.stance_fraction, "cycles": g.cycles}

    def _plot(self) -> None:
        plot_history(self.state["history"], int(self.state["es"].popsize), self.out / "convergence.png")

    def close(self) -> None:
        withdraw(self.loop)
        for loop in (self.loop, *self.also):
            loop.close()


def plot_history(hist: list[dict], popsize: int, path: Path) -> None:
    """``convergence.png``: best and median objective, sigma and the share of falls per generation."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if not hist:
        return
    f = lambda k: [float(h[k]) for h in hist]  # noqa: E731  (history.csv rows are strings)
    gen = f("generation")
    fig, ax = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
    ax[0].plot(gen, f("best_so_far"), label="best so far")
    ax[0].plot(gen, f("best"), ".", ms=3, label="generation best")
    ax[0].plot(gen, f("median"), label="generation median", alpha=0.7)
    ax[0].set_yscale("log")
    ax[0].set_xlabel("generation")
    ax[0].set_ylabel("objective")
    ax[0].legend(fontsize=8)
    ax[1].plot(gen, f("sigma"), label="sigma")
    ax[1].plot(gen, [v / max(1, popsize) for v in f("falls")], label="share of falls")
    ax[1].set_xlabel("generation")
    ax[1].legend(fontsize=8)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110)
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())


def _hms(seconds: float) -> str:
    s = int(round(seconds))
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"


def print_line(line: str) -> None:
    print(line, file=sys.stderr, flush=True)
