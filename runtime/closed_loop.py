"""The closed loop: a scenario's network driving its plant, on any plant backend.

Set-up, step and record are three things (Nengo's ``Simulator``): :func:`runtime.assembly.assemble`
builds the scenario's parts once; a plant backend (:mod:`runtime.backends`, PyBullet by default)
compiles what it needs from them; :meth:`ClosedLoop.run` resets the backend to the scenario's
start, then per control step sets the perturbation and the sensor noise, lets the backend
:meth:`~runtime.backends.base.PlantBackend.observe` (the network reads the plant and gives its
excitations), records the step (:class:`runtime.recorder.Recorder`), checks for a fall, and
:meth:`~runtime.backends.base.PlantBackend.advance` s the plant.

A fall (COM below ``fall_height`` of its start) or a non-finite state ends the run as a failed
evaluation with its reason; it never raises.

Gait states: a network without a ``gait:`` block gets the two-state machine (EarlyStance while
in stance, Swing otherwise; the paper's circuit, which gates only on EarlyStance or LateStance);
one with ``gait: {machine: scone}`` gets SCONE's five-state GaitStateController
(:mod:`compiler.plant.gait`), compiled into the same step, its thresholds read from the
parameter vector.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Generator, Mapping, Sequence
from pathlib import Path

import numpy as np

from compiler.params import ParameterTable
from netspec.errors import Diagnostic, Location, SpecError
from runtime.assembly import Assembly, assemble
from runtime.backends import PLANT_BACKENDS, backend_class
from runtime.backends.base import PlantBackend
from runtime.gait import GaitSummary, analyse
from runtime.measures import Evaluation, Evaluator, trajectory_of
from runtime.recorder import Recorder, RunResult

__all__ = ["ClosedLoop", "RunResult"]


def pushing(pz: object, t: float | np.ndarray) -> bool | np.ndarray:
    """Whether the perturbation ``pz`` is on at time ``t`` (s; or at each of an array of times):
    from its start for its duration, repeated every interval if it has one."""
    phase = t - pz.start
    return (phase >= 0) & ((np.remainder(phase, pz.interval) if pz.interval else phase) < pz.duration)


def check_backend_options(make: type, options: Mapping[str, object] | None) -> None:
    """Options a backend's constructor does not take are an error that names the backends that do."""
    if not options:
        return
    import inspect

    taken = set(inspect.signature(make).parameters) - {"assembly", "cache"}
    unknown = [k for k in options if k not in taken]
    if unknown:
        takers = [e.name for e in PLANT_BACKENDS.entries()
                  if set(unknown) <= set(inspect.signature(backend_class(e.name)).parameters)]
        raise SpecError([Diagnostic("bad-value", f"the {make.name} backend has no {', '.join(unknown)} to set",
                                    Location("<command line>"),
                                    f"--backend {' or '.join(takers)} with them" if takers else "no backend takes them")])


class ClosedLoop:
    """A scenario made runnable: build once, then :meth:`run` with any parameter table."""

    def __init__(self, scenario: str | Path, cache: Path | None = None, overrides: Mapping[str, object] | None = None,
                 backend: str | None = None, backend_options: Mapping[str, object] | None = None) -> None:
        """Build the closed loop of a scenario spec on the plant backend named ``backend`` (default:
        the scenario's ``plant_backend``); ``overrides`` replace top-level fields of the spec (e.g.
        ``{"plant_substeps": 1}`` for a benchmark), validated as the spec is; ``backend_options``
        go to the backend's constructor (the OpenSim referee's ``integrator`` and ``accuracy``).

        Raises
        ------
        SpecError
            An unregistered backend (at ``--backend`` or at the scenario's ``plant_backend`` line),
            or options the backend does not take.
        """
        if backend is not None:
            make = backend_class(backend, Location("<command line>"), "--backend")  # before any build
        self.assembly: Assembly = assemble(scenario, overrides)
        asm = self.assembly
        if backend is None:
            make = backend_class(asm.spec.plant_backend, asm.spec.where("plant_backend"), "plant_backend")
        check_backend_options(make, backend_options)
        self.spec, self.base, self.plant, self.circuit = asm.spec, asm.base, asm.plant, asm.circuit
        self.table, self.layout, self.lowered_plant, self.machine = asm.table, asm.layout, asm.lowered_plant, asm.machine
        self.names = asm.coordinates
        self.backend: PlantBackend = make(asm, cache, **dict(backend_options or {}))
        self._cache = cache
        self.build_seconds = self.backend.build_seconds

    # ------------------------------------------------------------------ running
    def initial_state(self, values: ParameterTable | None = None) -> tuple[np.ndarray, np.ndarray]:
        """The run's start (state file, offsets, initial load) for a parameter table."""
        return self.assembly.initial_state(values)

    def run(self, table: ParameterTable | None = None, duration: float | None = None,
            progress: Callable[[float], None] | None = None, stop_on_fall: bool = True) -> RunResult:
        """Simulate; a fall or a non-finite state ends the run early, with its reason."""
        run = self._run(self.backend, table, duration, progress, stop_on_fall)
        try:
            be = next(run)
            while True:
                be = run.send(be.run_block())
        except StopIteration as done:
            return done.value

    def run_many(self, tables: Sequence[ParameterTable | None], duration: float | None = None,
                 stop_on_fall: bool = True, lanes: int | None = None) -> list[RunResult]:
        """:meth:`run` for each of ``tables``, ``lanes`` (default
        :data:`compiler.lanes.DEFAULT_LANES`) at a time in one compiled call per block
        (:class:`~runtime.backends.lanes.LaneBlock`; the compiled backend only), a lane whose run
        ends (at its end, or at a fall) taking the next table at once: each result is the one
        :meth:`run` gives that table, to the bit, in less time per run (docs/plant.md).

        Raises
        ------
        ValueError
            The loop's backend is not ``compiled``, or ``lanes`` is under 1.
        """
        from compiler.lanes import DEFAULT_LANES
        from runtime.backends.compiled import CompiledBackend
        from runtime.backends.lanes import LaneBlock

        if not isinstance(self.backend, CompiledBackend):
            raise ValueError(f"run_many steps candidates side by side on the compiled backend, not {self.backend.name}")
        L = DEFAULT_LANES if lanes is None else lanes
        if L < 1:
            raise ValueError(f"lanes must be 1 or more, not {L}")
        if getattr(self, "_lanes", None) is None or self._lanes[0].lanes != L:
            extra = [CompiledBackend(self.assembly, self._cache) for _ in range(L - 1)]
            self._lanes = (LaneBlock(self.backend, L, self._cache), [self.backend, *extra])
        block, backends = self._lanes
        out: list[RunResult | None] = [None] * len(tables)
        queue = iter(range(len(tables)))
        lane: dict[int, tuple[int, Generator]] = {}  # lane -> (table index, its run), while one waits there

        def start(j: int) -> None:  # the next table's run in lane j, until it first needs a block
            for i in queue:
                run = self._run(backends[j], tables[i], duration, None, stop_on_fall)
                try:
                    next(run)
                except StopIteration as done:  # shorter than a block: done without one
                    out[i] = done.value
                    continue
                lane[j] = (i, run)
                return
            lane.pop(j, None)

        for j in range(L):
            start(j)
        while lane:  # a lane whose run ends takes the next table: no lane idles while tables wait
            block.run([backends[j] for j in lane])
            for j, (i, run) in list(lane.items()):
                try:
                    run.send(backends[j].block_rows)
                except StopIteration as done:
                    out[i] = done.value
                    start(j)
        return out  # type: ignore[return-value]

    def _run(self, be: PlantBackend, table: ParameterTable | None, duration: float | None,
             progress: Callable[[float], None] | None, stop_on_fall: bool) -> Generator:
        """:meth:`run` on ``be`` as a generator: it yields the backend whenever it needs a block
        of steps run (``be.run_block()``, or several backends' blocks at once), is sent the
        block's rows, and returns the run's result."""
        spec = self.spec
        table = table or self.table
        q0, u0 = self.assembly.initial_state(table)
        com_start = be.reset(self.assembly.parameters(table), q0, u0)
        steps = int(round((duration or spec.duration) / spec.dt))
        rec = Recorder(be.view, steps)
        rng = np.random.default_rng(spec.seed)
        pushes, noise, force, com = spec.perturbations, be.noise, be.perturbation, be.view.com
        rows = self.assembly.push_index()
        fell, fall_time, failed, k = False, None, None, 0
        observe, advance, record = be.observe, be.advance, rec.record
        t0 = time.perf_counter()
        start, network_ok = 0, None
        if hasattr(be, "run_block"):  # whole blocks of steps in one compiled call, then the rest step by step
            start, fell, fall_time, failed, stopped, network_ok = yield from self._blocks(be, steps, rec, rng, com_start,
                                                                                          stop_on_fall, progress)
            if stopped is not None:
                start = k = steps = stopped  # the loop below has nothing left to do
        for k in range(start, steps):
            t = k * spec.dt
            if progress is not None and k % 1000 == 0:
                progress(t)
            if pushes:
                force[:] = 0.0
                for pz, row in zip(pushes, rows, strict=True):
                    if pushing(pz, t):
                        force[row] += pz.force[:2]
            if spec.sensor_noise:
                noise[:] = rng.normal(0.0, spec.sensor_noise, len(noise))
            observe()
            if k % 10 == 0 and not be.finite():  # a check costs a few us: every 10 steps
                failed = f"non-finite state at t = {t:.3f} s"
                break
            record(k)  # every row at time k: states before this step's update
            if not fell and com[1] < spec.fall_height * com_start:
                fell, fall_time = True, t
                if stop_on_fall:
                    break
            advance()
        else:
            k = steps
        wall = time.perf_counter() - t0
        if failed is None and not (be.network_finite() if network_ok is None else network_ok):
            failed = "non-finite network state at the end of the run"
        m = k + 1 if (fell and stop_on_fall and not failed) and k < steps else k  # a failed row is incomplete
        m = min(m, steps)
        return rec.result(m, spec.dt, self.machine.codes, fell=fell, fall_time=fall_time, failed=failed, wall_time=wall,
                          info={"build_seconds": self.build_seconds, "backend": be.build_backend,
                                "plant_backend": be.name, "initial_com_height": float(com_start), "q0": q0.tolist()})

    def _blocks(self, be: PlantBackend, steps: int, rec: Recorder, rng: np.random.Generator, com_start: float,
                stop_on_fall: bool, progress: Callable[[float], None] | None) -> Generator:
        """As many whole blocks of :attr:`~runtime.backends.compiled.CompiledBackend.BLOCK` steps
        as fit, each one compiled call (the pushes and the noise of its steps drawn first, in the
        order the step-by-step loop draws them), with the step-by-step loop's checks applied to its
        rows: the finiteness of the pending update every 10 steps (a non-finite one ends the run
        before its row), then the fall after the row. Returns ``(next step, fell, fall_time,
        failed, the step count when the run ended inside, whether the network's state was finite
        there)``; ``None`` for the last two when it did not end. A generator: it yields ``be``
        for each block to be run and is sent the block's rows (:meth:`_run`)."""
        spec = self.spec
        K, dt = be.BLOCK, spec.dt
        fell, fall_time, failed = False, None, None
        rows_at = self.assembly.push_index()
        k = 0
        while k + K <= steps:
            t = (k + np.arange(K)) * dt
            if progress is not None:
                for j in range(-k % 1000, K, 1000):
                    progress(float(t[j]))
            force = be.block_force
            force[:] = 0.0
            for pz, row in zip(spec.perturbations, rows_at, strict=True):
                force[pushing(pz, t), 2 * row:2 * row + 2] += pz.force[:2]
            if spec.sensor_noise:
                be.block_noise[:] = rng.normal(0.0, spec.sensor_noise, be.block_noise.shape)
            rows = yield be
            checked = (k + np.arange(K)) % 10 == 0
            bad = np.flatnonzero(checked & ~np.isfinite(rows["next_sum"][:, 0]))
            down = np.flatnonzero(rows["com"][:, 1] < spec.fall_height * com_start) if not fell else np.zeros(0, int)
            j_bad = int(bad[0]) if len(bad) else None
            j_fall = int(down[0]) if len(down) else None
            if j_fall is not None and (j_bad is None or j_fall < j_bad):
                fell, fall_time = True, float(t[j_fall])
                if stop_on_fall:
                    self._record_rows(rec, k, rows, j_fall + 1)
                    return k, fell, fall_time, None, k + j_fall + 1, bool(np.isfinite(rows["x_sum"][j_fall, 0]))
            if j_bad is not None:
                self._record_rows(rec, k, rows, j_bad)
                failed = f"non-finite state at t = {t[j_bad]:.3f} s"
                return k, fell, fall_time, failed, k + j_bad, None
            self._record_rows(rec, k, rows, K)
            k += K
        return k, fell, fall_time, failed, None, None

    @staticmethod
    def _record_rows(rec: Recorder, k: int, rows: dict[str, np.ndarray], m: int) -> None:
        """The first ``m`` rows of a block into the run's rows ``k...``, as the step-by-step
        loop records the backend's view."""
        nm = rows["muscles"].shape[1] // 2
        r = rec.rows
        for name, src in (("q", "q"), ("qdot", "qdot"), ("grf", "grf"), ("com", "com"), ("com_velocity", "com_velocity"),
                          ("excitation", "excitation"), ("probes", "probes"), ("neurons", "neurons"),
                          ("gait_state", "stance")):
            r[name][k:k + m] = rows[src][:m]
        r["activation"][k:k + m] = rows["muscles"][:m, 0:2 * nm:2]
        r["fiber_length"][k:k + m] = rows["muscles"][:m, 1:2 * nm:2]

    # ------------------------------------------------------------------ scoring
    def evaluator(self) -> Evaluator:
        """The scenario's measures over this plant (built once, on first use)."""
        if getattr(self, "_evaluator", None) is None:
            self._evaluator = Evaluator(self.spec.measures, self.plant, self.lowered_plant.pins, self.base,
                                        self.spec.where)
        return self._evaluator

    def gait(self, run: RunResult) -> GaitSummary:
        """The gait analysis of a run (events at the scenario's stance threshold)."""
        return analyse(run.time, run.grf, run.com[:, 0], run.com_velocity[:, 0], self.plant.weight, self.spec.stance_threshold)

    def score(self, run: RunResult, duration: float | None = None) -> Evaluation:
        """The objective of a run: the sum of the scenario's weighted measures."""
        tr = trajectory_of(run, self.layout.muscles, self.lowered_plant.muscles, duration or self.spec.duration)
        return self.evaluator().evaluate(tr)

    def close(self) -> None:
        self.backend.close()
