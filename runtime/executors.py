"""Where candidate evaluations run: in this process, in a local process pool, or on Dask.

Every executor evaluates a batch of parameter vectors of one :class:`Problem` and returns the
results in the batch's order, so an optimization does not depend on which worker ran what:
each run starts from the same initial state and PyBullet is deterministic for a given state, so
the same seed gives the same optimization on any executor and any number of workers.

Each worker process keeps one :class:`~runtime.closed_loop.ClosedLoop` per problem (one
PyBullet client, one loaded compiled library), built on its first task.
"""

from __future__ import annotations

import math
import os
import threading
import time
import traceback
import warnings
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field
from multiprocessing import get_context

import numpy as np

#: the objective given to an evaluation that raised (a finite value keeps CMA-ES well defined)
FAILED_OBJECTIVE = 1.0e4


@dataclass(frozen=True)
class Problem:
    """What a worker needs to evaluate a candidate: the scenario, every parameter's base
    value, and which of them the candidate vector sets (in order)."""

    scenario: str
    base: dict[str, float]
    free: tuple[str, ...]
    duration: float | None = None
    network: str | None = None  # the scenario's network swapped for this one (an absolute path)
    backend: str | None = None  # the plant backend (default: the scenario's plant_backend)
    plant: str | None = None  # the scenario's plant swapped for this one (an absolute path: a plant overlay)
    speed: tuple[float, float] | None = None  # the gait measures' window (a target speed)
    start_speeds: tuple[tuple[str, float], ...] | None = None  # coordinate speeds of the start (name, value)
    also_score: tuple[str, ...] = ()  # more scenarios (absolute paths) every candidate is run on: the objective is the mean
    # candidates a worker runs side by side in one compiled call (ClosedLoop.run_many; the compiled
    # backend only): the same results as one at a time, to the bit, so not part of the key
    lanes: int = 1

    @property
    def key(self) -> tuple:
        return (self.scenario, self.also_score, self.network, self.plant, self.speed, self.start_speeds, self.backend,
                self.duration, self.free, tuple(sorted(self.base.items())))

    @property
    def scenarios(self) -> tuple[str, ...]:
        """Every scenario a candidate is run on: the scenario, then ``also_score``."""
        return (self.scenario, *self.also_score)


@dataclass
class EvalResult:
    objective: float
    fell: bool = False
    fall_time: float | None = None
    failed: str | None = None
    simulated: float = 0.0
    wall_time: float = 0.0
    terms: dict[str, float] = field(default_factory=dict)
    speed: float | None = None


_LOOPS: dict[tuple, list] = {}  # per worker process: problem key -> [(ClosedLoop, table)], one per scenario
_LENT: set[tuple] = set()  # keys of _LOOPS whose loop its owner closes (lent by :func:`lend`)
_LOCK = threading.Lock()  # one evaluation at a time per process (a closed loop is not thread-safe)


def _drop_loops() -> None:
    for key, pairs in _LOOPS.items():
        if key not in _LENT:
            for loop, _ in pairs:
                loop.close()
    _LOOPS.clear()
    _LENT.clear()


def _table_for(loop: object, problem: Problem) -> object:
    return loop.table.with_values({k: v for k, v in problem.base.items() if not loop.table[k].fixed})


def lend(problem: Problem, *loops: object) -> None:
    """Let evaluations of ``problem`` in this process use ``loops``, closed loops its owner built
    for the same problem (an :class:`~runtime.optimize.Optimization`'s: one per scenario of
    :attr:`Problem.scenarios`, in order), instead of building their own: a serial search then
    sets up its plants and networks once, not twice. The owner closes them."""
    if len(loops) != len(problem.scenarios):
        raise ValueError(f"{len(loops)} closed loops lent for {len(problem.scenarios)} scenarios")
    with _LOCK:
        _drop_loops()
        _LOOPS[problem.key] = [(loop, _table_for(loop, problem)) for loop in loops]
        _LENT.add(problem.key)


def withdraw(loop: object) -> None:
    """Stop lending ``loop`` and the loops lent with it (before their owner closes them)."""
    with _LOCK:
        for key in [k for k, pairs in _LOOPS.items() if any(v is loop for v, _ in pairs)]:
            del _LOOPS[key]
            _LENT.discard(key)


def _loops_for(problem: Problem) -> list:
    from runtime.assembly import network_override
    from runtime.closed_loop import ClosedLoop

    key = problem.key
    if key not in _LOOPS:
        _drop_loops()  # one problem per worker at a time
        overrides = network_override(problem.network, problem.plant, problem.speed,
                                     dict(problem.start_speeds) if problem.start_speeds else None)
        pairs = []
        try:
            for scenario in problem.scenarios:
                loop = ClosedLoop(scenario, overrides=dict(overrides) or None, backend=problem.backend)
                pairs.append((loop, _table_for(loop, problem)))
        except Exception:
            for loop, _ in pairs:
                loop.close()
            raise
        _LOOPS[key] = pairs
    return _LOOPS[key]


def evaluate_one(problem: Problem, x: Sequence[float]) -> EvalResult:
    """Simulate and score one candidate; never raises (a failure is a result with a reason)."""
    with _LOCK:
        return _evaluate_one(problem, x)


def _score_on(loop: object, table: object, problem: Problem, x: Sequence[float]) -> EvalResult:
    """One candidate run and scored on one scenario's closed loop (its wall time left at 0)."""
    return _scored(loop, loop.run(table.with_values(dict(zip(problem.free, map(float, x), strict=True))),
                                  problem.duration), problem)


def _scored(loop: object, run: object, problem: Problem) -> EvalResult:
    """A candidate's run on one scenario's closed loop, scored (its wall time left at 0)."""
    ev = loop.score(run, problem.duration)
    objective = ev.objective if math.isfinite(ev.objective) else FAILED_OBJECTIVE
    failed = run.failed if math.isfinite(ev.objective) else (run.failed or "non-finite objective")
    simulated = float(run.time[-1] + loop.spec.dt) if len(run.time) else 0.0
    speed = next((t.details.get("speed") for t in ev.terms if t.kind == "gait"), None)
    return EvalResult(objective, run.fell, run.fall_time, failed, simulated, 0.0, {t.name: t.weighted for t in ev.terms},
                      speed)


def combined(results: list[EvalResult], names: list[str]) -> EvalResult:
    """The result of one candidate run on several scenarios (``names``: theirs, in order): the
    mean objective; a fall if it fell in any (at the earliest fall), the first failure; the
    first scenario's terms and speed, with each scenario's objective as a term ``objective
    (NAME)``; the simulated seconds summed."""
    if len(results) == 1:
        return results[0]
    first = results[0]
    falls = [r.fall_time for r in results if r.fell and r.fall_time is not None]
    terms = {**first.terms, **{f"objective ({n})": r.objective for n, r in zip(names, results, strict=True)}}
    return EvalResult(float(np.mean([r.objective for r in results])), any(r.fell for r in results),
                      min(falls) if falls else None, next((r.failed for r in results if r.failed), None),
                      sum(r.simulated for r in results), 0.0, terms, first.speed)


def _evaluate_one(problem: Problem, x: Sequence[float]) -> EvalResult:
    t0 = time.perf_counter()
    try:
        pairs = _loops_for(problem)
        result = combined([_score_on(loop, table, problem, x) for loop, table in pairs],
                          [loop.spec.name for loop, _ in pairs])
        result.wall_time = time.perf_counter() - t0
        return result
    except Exception as exc:  # an evaluation must not take the optimization down
        last = traceback.extract_tb(exc.__traceback__)[-1]
        return EvalResult(FAILED_OBJECTIVE, failed=f"{type(exc).__name__} at {os.path.basename(last.filename)}:{last.lineno}: {exc}",
                          wall_time=time.perf_counter() - t0)


def evaluate_many(problem: Problem, xs: Sequence[Sequence[float]]) -> list[EvalResult]:
    """Simulate and score candidates side by side, :attr:`Problem.lanes` at a time
    (:meth:`~runtime.closed_loop.ClosedLoop.run_many`): each result is the one
    :func:`evaluate_one` gives, its wall time the call's shared out. Should anything raise, the
    candidates are evaluated again one at a time, so that a failure is its own candidate's."""
    with _LOCK:
        if problem.lanes <= 1 or len(xs) <= 1:
            return [_evaluate_one(problem, x) for x in xs]
        t0 = time.perf_counter()
        try:
            pairs = _loops_for(problem)
            scored = []
            for loop, table in pairs:
                tables = [table.with_values(dict(zip(problem.free, map(float, x), strict=True))) for x in xs]
                runs = loop.run_many(tables, problem.duration, lanes=problem.lanes)
                scored.append([_scored(loop, run, problem) for run in runs])
        except Exception as exc:
            last = traceback.extract_tb(exc.__traceback__)[-1]
            warnings.warn(f"{len(xs)} candidates side by side raised {type(exc).__name__} at "
                          f"{os.path.basename(last.filename)}:{last.lineno} ({exc}): evaluating them one at a time",
                          RuntimeWarning, stacklevel=2)
            return [_evaluate_one(problem, x) for x in xs]
        wall = (time.perf_counter() - t0) / len(xs)
        names = [loop.spec.name for loop, _ in pairs]
        out = []
        for i in range(len(xs)):
            r = combined([s[i] for s in scored], names)
            r.wall_time = wall
            out.append(r)
        return out


def chunks(problem: Problem, xs: Sequence, workers: int = 1) -> list[list]:
    """``xs`` as the tasks of ``workers``: one each without lanes; with :attr:`Problem.lanes`, one
    share a worker (at least a lane's worth each), which its lanes take as they free (a candidate
    that falls early hands its lane to the next)."""
    if problem.lanes <= 1:
        return [[x] for x in xs]
    size = max(problem.lanes, math.ceil(len(xs) / max(1, workers)))
    return [list(xs[i:i + size]) for i in range(0, len(xs), size)]


def evaluate_batch(problem: Problem, xs: Sequence[Sequence[float]]) -> list[EvalResult]:
    return [r for chunk in chunks(problem, xs) for r in evaluate_many(problem, chunk)]


class SerialExecutor:
    """Evaluations in this process, one after another."""

    workers = 1
    name = "serial"

    def map(self, problem: Problem, xs: Sequence[np.ndarray]) -> list[EvalResult]:
        return evaluate_batch(problem, xs)

    def close(self) -> None:
        with _LOCK:
            _drop_loops()


class ProcessExecutor:
    """A local pool of worker processes (spawned: each imports the package and builds its own
    closed loop once)."""

    name = "process"

    def __init__(self, workers: int | None = None) -> None:
        self.workers = workers or usable_cores()
        self.pool = ProcessPoolExecutor(self.workers, mp_context=get_context("spawn"))

    def map(self, problem: Problem, xs: Sequence[np.ndarray], fn: Callable[[Problem, list[float]], EvalResult] | None = None
            ) -> list[EvalResult]:
        """Evaluate ``xs`` in order (with ``fn``, a module-level function; default
        :func:`evaluate_one`, or :func:`evaluate_many` on runs of :attr:`Problem.lanes`). A worker that dies (a crash in native code, the OOM killer) breaks
        the pool and every evaluation in flight: the pool is rebuilt and those candidates are
        evaluated again one at a time; one that takes its worker down again, alone, is a failed
        evaluation (so the outcome does not depend on which candidates ran beside it)."""
        from concurrent.futures.process import BrokenProcessPool

        xs = [list(map(float, x)) for x in xs]
        out: list[EvalResult | None] = [None] * len(xs)
        again = []
        if fn is None and problem.lanes > 1:  # runs of candidates side by side, one run a task
            groups = chunks(problem, list(range(len(xs))), self.workers)
            futures = [self.pool.submit(evaluate_many, problem, [xs[i] for i in g]) for g in groups]
            for g, f in zip(groups, futures, strict=True):
                try:
                    for i, r in zip(g, f.result(), strict=True):
                        out[i] = r
                except BrokenProcessPool:
                    again.extend(g)
            fn = evaluate_one
        else:
            fn = fn or evaluate_one
            futures = [self.pool.submit(fn, problem, x) for x in xs]
            for i, f in enumerate(futures):
                try:
                    out[i] = f.result()
                except BrokenProcessPool:  # this one, or one running beside it, took a worker down
                    again.append(i)
        if again:
            self._restart()
            for i in again:  # one at a time, so that a crash now is this candidate's own
                try:
                    out[i] = self.pool.submit(fn, problem, xs[i]).result()
                except BrokenProcessPool:
                    out[i] = EvalResult(FAILED_OBJECTIVE, failed="the worker process died during the evaluation")
                    self._restart()
        return out  # type: ignore[return-value]

    def _restart(self) -> None:
        self.pool.shutdown(cancel_futures=True)
        self.pool = ProcessPoolExecutor(self.workers, mp_context=get_context("spawn"))

    def close(self) -> None:
        self.pool.shutdown(cancel_futures=True)


class DaskExecutor:
    """Evaluations on a Dask distributed cluster (``dask://HOST:PORT``), or on a local cluster
    of ``workers`` processes when no address is given."""

    name = "dask"

    def __init__(self, address: str | None = None, workers: int | None = None) -> None:
        try:
            from distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the installation
            raise RuntimeError("the dask executor needs the 'distributed' package: pip install 'netspec[dask]'") from None
        self.cluster = None
        if address is None:
            self.cluster = LocalCluster(n_workers=workers or 2, threads_per_worker=1, processes=True,
                                        dashboard_address=None)
            self.client = Client(self.cluster)
        else:
            self.client = Client(address)
        info = self.client.scheduler_info().get("workers", {})
        threaded = [w for w, d in info.items() if d.get("nthreads", 1) > 1]
        if threaded:
            self.close()
            raise ValueError(f"Dask workers with more than one thread ({', '.join(threaded)}): a closed loop is not "
                             "thread-safe; start them with `dask worker ADDRESS --nthreads 1 --nworkers N`")
        self.workers = max(1, len(info))

    def map(self, problem: Problem, xs: Sequence[np.ndarray]) -> list[EvalResult]:
        groups = chunks(problem, [list(map(float, x)) for x in xs], self.workers)
        futures = self.client.map(evaluate_many, [problem] * len(groups), groups, pure=False)
        out = []
        for g, f in zip(groups, futures, strict=True):  # evaluate_many never raises: an error here is
            try:                                         # the cluster's (a worker lost more often than
                out.extend(f.result())                   # distributed's allowed_failures, a lost scheduler)
            except Exception as exc:
                out.extend(EvalResult(FAILED_OBJECTIVE, failed=f"Dask: {type(exc).__name__}") for _ in g)
        return out

    def close(self) -> None:
        self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def usable_cores() -> int:
    """Cores this process may run on (affinity and cgroup-pinned sets, not the machine's count)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not on Linux
        return max(1, os.cpu_count() or 1)


EXECUTORS = "serial, process, dask (a local cluster), dask://HOST:PORT"


def check_executor(spec: str | None) -> None:
    """Raise ``ValueError`` for an executor name :func:`make_executor` does not know."""
    spec = spec or "process"
    if spec not in ("serial", "process", "dask") and not spec.startswith(("dask://", "tcp://")):
        raise ValueError(f"unknown executor {spec!r}: {EXECUTORS}")


def make_executor(spec: str | None, workers: int | None = None) -> SerialExecutor | ProcessExecutor | DaskExecutor:
    """``serial``, ``process`` (default), ``dask`` (a local cluster) or ``dask://HOST:PORT``."""
    check_executor(spec)
    spec = spec or "process"
    if spec == "serial" or (spec == "process" and workers == 1):
        return SerialExecutor()
    if spec == "process":
        return ProcessExecutor(workers)
    if spec == "dask":
        return DaskExecutor(None, workers)
    if spec.startswith("dask://"):
        return DaskExecutor("tcp://" + spec[len("dask://"):], workers)
    return DaskExecutor(spec, workers)  # tcp://
