"""The imitation stage (Di Russo 2023, eq. 12): fit the network to a recorded gait without the plant.

A reference trajectory (``trajectories.npz`` of ``netspec simulate``) holds the plant's state at
every control step: coordinates, speeds, activations and fiber lengths. From it the network's
inputs follow exactly as the closed loop computes them (:func:`runtime.closed_loop.plant_signals`):
the sensor channels, the heel strikes and gait-state flags, and the values that fill the delay
lines at the start (the sensors at the initial state with the first equilibrium's activation).
With the inputs known, the network's excitations are a function of its parameters alone, and

    J(p) = sum_t sum_m w(t) (e_target[m, t] - e[m, t; p])^2

(eq. 12; ``w`` is 1 inside the scored window, 0 before it) is a least-squares problem whose
exact gradient CasADi gives in one reverse sweep through the folded step (``mapaccum``). The
network always runs from the trajectory's first step, so a window that starts later scores a
network that has been driven by the reference up to then, as in the closed loop.

Both solvers work on the same normalized variables ``z = (p - p_start) / s`` (``s`` the priors'
standard deviations) of the free parameters, with the priors' bounds: IPOPT with the exact
gradient and a limited-memory Hessian (or CasADi's exact one), and CMA-ES (``cma``).
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path

import casadi as ca
import numpy as np

from compiler.batch import rollout_function
from compiler.build import compile_functions
from compiler.lower import LoweredNetwork
from compiler.params import ParameterTable
from compiler.plant.step import sense_function
from compiler.scone_par import ParFile, apply, complete, format_par, format_yaml_params, read_params
from netspec.errors import Diagnostic, Location, SpecError
from netspec.fileio import atomic_write_text
from netspec.scenario import ScenarioSpec
from runtime.assembly import assemble
from runtime.recorder import load_trajectory

#: what a reference trajectory must hold
REQUIRED = ("time", "q", "qdot", "activation", "fiber_length", "excitation", "coordinates", "muscles", "plant_muscles")
TARGETS = ("excitation", "activation")
HESSIANS = ("limited-memory", "exact")


def _bad(msg: str, where: str, allowed: str = "", code: str = "bad-value") -> SpecError:
    return SpecError([Diagnostic(code, msg, Location(where), allowed)])


@dataclass(frozen=True)
class Reference:
    """A recorded trajectory as the network's inputs and its targets (columns are control steps).

    ``sensors0`` fills the delay lines at the start; ``sensors``, ``events`` are what the closed
    loop fed the network at each step; ``target`` is the chosen target in the network's muscle
    order; ``weight`` is 1 on the scored steps of the window and 0 on the steps before it.
    """

    path: str
    kind: str
    time: np.ndarray
    sensors0: np.ndarray
    sensors: np.ndarray
    events: np.ndarray
    target: np.ndarray
    weight: np.ndarray
    excitation: np.ndarray
    window: tuple[float, float]

    @property
    def n_steps(self) -> int:
        return len(self.time)

    @property
    def n_scored(self) -> int:
        return int(self.weight[0].sum())


class Imitation:
    """A scenario's network and plant signals, ready to turn reference trajectories into problems."""

    def __init__(self, scenario: str | Path) -> None:
        self.scenario = str(scenario)
        self.assembly = asm = assemble(scenario)  # as the closed loop assembles it
        self.spec: ScenarioSpec = asm.spec
        self.plant, self.circuit, self.lowered, self.machine = asm.plant, asm.circuit, asm.network, asm.machine
        self.layout = lay = asm.layout
        self.lowered_plant = lp = asm.lowered_plant  # pins, equilibrium
        n, nm = len(self.plant.coordinates), len(self.plant.muscles)
        q, qd = ca.SX.sym("q", n), ca.SX.sym("qdot", n)
        ms, prev = ca.SX.sym("muscles", 2 * nm), ca.SX.sym("stance_prev", len(asm.sides))
        p = ca.SX.sym("p", len(lay.parameters))
        psens, grf, _, _ = sense_function(self.plant, lp.pins)(q, qd, ms)
        sig = asm.inputs(q, qd, psens, grf, prev, p)
        self.signals = ca.Function("plant_signals", [q, qd, ms, prev, p], [sig.sensors, sig.events, sig.stance])
        #: parameters the gait events depend on (a gait machine's thresholds): the events are
        #: computed once, from the start's values, so these are held there
        self.gait_parameters = tuple(n for n, d in zip(lay.parameters, ca.which_depends(sig.events, p, 1, False), strict=True) if d)

    def reference(self, path: str | Path, target: str = "excitation", window: tuple[float, float] | None = None,
                  p: np.ndarray | None = None) -> Reference:
        """The network's inputs along a recorded trajectory, and the target to imitate.

        ``target``: ``excitation`` (eq. 12: the reference's excitations) or ``activation`` (the
        reference's activations, what SCONE's MimicMeasure compares). ``window`` ``(t0, t1)`` in s:
        the steps scored; the network runs from the first step up to ``t1``. ``p``: the network's
        parameters for a gait machine's thresholds (default: the spec's values).
        """
        if target not in TARGETS:
            raise _bad(f"unknown target {target!r}", "<command line>", ", ".join(TARGETS), "bad-value")
        data, where = load_trajectory(path, REQUIRED)
        lay, plant = self.layout, self.plant
        for key, expected, what, code in (("coordinates", list(plant.coordinates), "the plant's coordinates", "unknown-coordinate"),
                                          ("plant_muscles", list(plant.muscles), "the plant's muscles", "unknown-muscle")):
            got = [str(x) for x in data[key]]
            if got != expected:
                raise _bad(f"the reference's {key} {got} differ from {what} in {self.scenario}", where,
                           f"a trajectory of this scenario's plant: {expected}", code)
        # the reference's excitations are in its own network's order (another controller's, e.g. Ong 2019's)
        ref_muscles = [str(x) for x in data["muscles"]]
        lacking = [m for m in lay.muscles if m not in ref_muscles]
        if lacking:
            raise _bad(f"the reference's muscles {ref_muscles} lack the network's {lacking}", where,
                       "excitations of every muscle the network drives", "unknown-muscle")
        t = np.asarray(data["time"], float)
        dt = self.spec.dt
        if len(t) > 1 and not np.allclose(np.diff(t), dt, rtol=1e-6, atol=1e-9):
            raise _bad(f"the reference is not sampled at the scenario's control step {dt:g} s", where,
                       "a trajectory of this scenario")
        t0, t1 = (float(t[0]), float(t[-1])) if window is None else (float(window[0]), float(window[1]))
        if not (t0 < t1 and t0 >= t[0] - 1e-9 and t0 <= t[-1]):
            raise _bad(f"window {t0:g} to {t1:g} s does not lie in the reference ({t[0]:g} to {t[-1]:g} s)",
                       "<command line>", "T0 < T1 inside the recorded time", "bad-value")
        n = int(np.searchsorted(t, t1 + 0.5 * dt))  # rows up to t1
        q, qd = data["q"][:n].T, data["qdot"][:n].T
        nm = len(plant.muscles)
        ms = np.empty((2 * nm, n))
        ms[0::2], ms[1::2] = data["activation"][:n].T, data["fiber_length"][:n].T
        pv = self.circuit.parameters.values() if p is None else np.asarray(p, float)
        # as ClosedLoop.run: the delay lines start filled with the sensors at the initial state and
        # SCONE's first equilibrium (activation ``initial_state.activation``); the first step's
        # previous gait state is the one found at the start (from Unknown for SCONE's machine), so
        # no event fires on it; then each step's state is the next one's previous state
        act0 = self.spec.initial_state.activation
        ms0 = np.empty(2 * nm)
        moving = qd[:, 0] if self.spec.initial_state.fibers == "moving" else None
        ms0[0::2], ms0[1::2] = act0, self.lowered_plant.equilibrium(q[:, 0], act0, moving)
        prev = np.full(len(self.circuit.spec.sides.names), self.machine.start)
        s0, _, state = self.signals(q[:, 0], qd[:, 0], ms0, prev, pv)
        sensors0 = np.array(s0).ravel()
        sensors, events = np.empty((len(lay.sensors), n)), np.empty((len(lay.events), n))
        for k in range(n):  # sequential: a gait machine's state carries over
            sk, ek, state = self.signals(q[:, k], qd[:, k], ms[:, k], state, pv)
            sensors[:, k], events[:, k] = np.array(sk).ravel(), np.array(ek).ravel()
        to_net = [list(plant.muscles).index(m) for m in lay.muscles]
        exc = np.asarray(data["excitation"][:n][:, [ref_muscles.index(m) for m in lay.muscles]].T, float)
        goal = exc if target == "excitation" else np.asarray(data["activation"][:n][:, to_net].T, float)
        weight = np.broadcast_to((t[:n] >= t0 - 0.5 * dt).astype(float), goal.shape).copy()
        return Reference(where, target, t[:n], sensors0, sensors, events, goal, weight, exc, (t0, float(t[n - 1])))

    def problem(self, ref: Reference, table: ParameterTable, freeze: Sequence[str] = (), compiled: bool = True,
                cache: Path | None = None) -> ImitationProblem:
        """The least-squares problem of ``ref`` over the network parameters of ``table`` not frozen
        (nor read by the gait machine: :attr:`gait_parameters`)."""
        return ImitationProblem(self.lowered, ref, table, freeze, compiled, cache, self.gait_parameters)


def free_parameters(table: ParameterTable, names: Sequence[str], freeze: Sequence[str]) -> list[int]:
    """Indices into ``names`` of the parameters to fit: not fixed by the spec, matched by no
    pattern (as ``netspec optimize --freeze``: a glob on the name, or ``@reflex``, ``@cpg``,
    ``@balance``).

    Raises
    ------
    SpecError
        ``patch-selects-nothing`` for a pattern that matches no free parameter.
    """
    from runtime.optimize import select_frozen

    candidates = [n for n in names if not table[n].fixed]
    frozen, empty = select_frozen(candidates, {n: table[n].group for n in names}, list(freeze))
    if empty:
        raise SpecError([Diagnostic("patch-selects-nothing", f"--freeze {p!r} selects no free parameter of the network",
                                    Location("<command line>"), "glob patterns over parameter names, or @reflex, @cpg, @balance")
                         for p in empty])
    return [i for i, n in enumerate(names) if n in candidates and n not in frozen]


@dataclass
class Result:
    """One solve: the full parameter vector reached and how it got there."""

    method: str
    p: np.ndarray
    objective_start: float
    objective: float
    iterations: int
    evaluations: int
    wall_time: float
    status: str
    #: (seconds since the start, best objective so far), one entry per iteration
    history: list[tuple[float, float]] = field(default_factory=list)
    options: dict = field(default_factory=dict)
    #: processor time of the solve (robust to other load on the machine), and of it in J and dJ/dp
    cpu_time: float = 0.0
    evaluation_cpu_time: float = 0.0

    def summary(self) -> dict:
        return {"method": self.method, "objective_start": self.objective_start, "objective": self.objective,
                "iterations": self.iterations, "evaluations": self.evaluations, "wall_time": self.wall_time,
                "cpu_time": self.cpu_time, "evaluation_cpu_time": self.evaluation_cpu_time, "status": self.status,
                **self.options}


class _Monitor(ca.Callback):
    """IPOPT's iteration callback: records (time, objective) of every iteration."""

    def __init__(self, nx: int, record: Callable[[float], None]) -> None:
        ca.Callback.__init__(self)
        self.nx, self.record = nx, record
        self.construct("imitation_monitor", {})

    def get_n_in(self) -> int:
        return ca.nlpsol_n_out()

    def get_n_out(self) -> int:
        return 1

    def get_name_in(self, i: int) -> str:
        return ca.nlpsol_out(i)

    def get_name_out(self, i: int) -> str:
        return "ret"

    def get_sparsity_in(self, i: int) -> ca.Sparsity:
        name = ca.nlpsol_out(i)
        if name == "f":
            return ca.Sparsity.dense(1)
        if name in ("x", "lam_x"):
            return ca.Sparsity.dense(self.nx)
        return ca.Sparsity(0, 0)

    def eval(self, arg: list) -> list:
        self.record(float(arg[1]))
        return [0]


class ImitationProblem:
    """``J(p)`` of eq. 12 over the free parameters, in normalized variables, with its gradient.

    ``z = (p - p_start) / scale`` for the free entries (``scale``: the priors' standard
    deviations), the frozen ones held at the start; bounds are the priors'. A start outside its
    bounds is moved onto them (``clipped`` lists them).
    """

    def __init__(self, lowered: LoweredNetwork, ref: Reference, table: ParameterTable, freeze: Sequence[str] = (),
                 compiled: bool = True, cache: Path | None = None, held: Sequence[str] = ()) -> None:
        lay = lowered.layout
        self.lowered, self.ref, self.names = lowered, ref, lay.parameters
        self.free = [i for i in free_parameters(table, lay.parameters, freeze) if lay.parameters[i] not in set(held)]
        if not self.free:
            raise _bad("every parameter is frozen", "<command line>", "fewer --freeze patterns", "bad-value")
        rows = [table[n] for n in lay.parameters]
        lo, hi = np.array([r.prior.lower for r in rows]), np.array([r.prior.upper for r in rows])
        start = np.array([r.value for r in rows])
        self.clipped = [lay.parameters[i] for i in self.free if not lo[i] <= start[i] <= hi[i]]
        self.start = start.copy()
        self.start[self.free] = np.clip(start[self.free], lo[self.free], hi[self.free])
        std = np.array([r.prior.std for r in rows])
        fallback = np.maximum(0.1 * np.abs(self.start), 0.01)
        self.scale = np.where(np.isfinite(std) & (std > 0), std, fallback)[self.free]
        self.lower = (lo[self.free] - self.start[self.free]) / self.scale
        self.upper = (hi[self.free] - self.start[self.free]) / self.scale
        self.compiled = compiled
        n = ref.n_steps
        p = ca.MX.sym("p", len(lay.parameters))
        s0 = ca.MX.sym("sensors0", len(lay.sensors))
        s, e = ca.MX.sym("sensors", len(lay.sensors), n), ca.MX.sym("events", len(lay.events), n)
        tgt, w = ca.MX.sym("target", len(lay.motors), n), ca.MX.sym("weight", len(lay.motors), n)
        _, exc, _ = rollout_function(lowered, n)(lowered.init(p, s0), s, e, p)
        j = ca.sum1(ca.sum2(w * (tgt - exc) ** 2))
        args, names = [p, s0, s, e, tgt, w], ["p", "sensors0", "sensors", "events", "target", "weight"]
        self._graph = {"J": j, "args": args}
        f_j = ca.Function("imitation_J", args, [j], names, ["J"])
        f_e = ca.Function("imitation_excitation", [p, s0, s, e], [exc], names[:4], ["excitation"])
        self.build_seconds, self.backend = 0.0, "casadi-vm"
        if compiled:  # with its Jacobian (one reverse sweep), which CasADi then finds for J's derivatives
            t0 = time.perf_counter()
            funcs, info = compile_functions([f_j, f_j.jacobian()], cache=cache)
            f_j = funcs["imitation_J"]
            self.build_seconds, self.backend = time.perf_counter() - t0, info.backend
        data = [ca.DM(ref.sensors0), ca.DM(ref.sensors), ca.DM(ref.events), ca.DM(ref.target), ca.DM(ref.weight)]
        self._data = data
        pp = ca.MX.sym("p", len(lay.parameters))
        # functions of the full parameter vector alone, the trajectory bound in as constants
        jp = f_j(pp, *data)
        self.J_of_p = ca.Function("J_of_p", [pp], [jp])
        self.grad_of_p = ca.Function("grad_of_p", [pp], [jp, ca.gradient(jp, pp)])
        self.excitation_of_p = ca.Function("excitation_of_p", [pp], [f_e(pp, *data[:3])])
        self.evaluations = 0

    # ------------------------------------------------------------------ the objective
    @property
    def n_free(self) -> int:
        return len(self.free)

    @property
    def free_names(self) -> list[str]:
        return [self.names[i] for i in self.free]

    def full(self, z: np.ndarray) -> np.ndarray:
        """The whole parameter vector for normalized free values ``z``."""
        p = self.start.copy()
        p[self.free] = self.start[self.free] + self.scale * np.asarray(z, float)
        return p

    def normalized(self, p: np.ndarray) -> np.ndarray:
        return (np.asarray(p, float)[self.free] - self.start[self.free]) / self.scale

    def objective(self, z: np.ndarray) -> float:
        self.evaluations += 1
        return float(self.J_of_p(self.full(z)))

    def gradient(self, z: np.ndarray) -> tuple[float, np.ndarray]:
        """``J`` and ``dJ/dz`` (exact, reverse mode)."""
        self.evaluations += 1
        j, g = self.grad_of_p(self.full(z))
        return float(j), np.array(g).ravel()[self.free] * self.scale

    def excitation(self, p: np.ndarray) -> np.ndarray:
        """The network's excitations along the reference (network muscle order x steps)."""
        return np.array(self.excitation_of_p(p))

    def rms(self, j: float) -> float:
        """The root-mean-square difference per scored muscle sample for objective ``j``."""
        return math.sqrt(j / max(1, self.ref.n_scored * self.ref.target.shape[0]))

    # ------------------------------------------------------------------ solvers
    def _zp(self) -> tuple[ca.MX, ca.MX]:
        z = ca.MX.sym("z", self.n_free)
        p = ca.MX(ca.DM(self.start))
        p[self.free] = ca.DM(self.start[self.free]) + ca.DM(self.scale) * z
        return z, p

    def solve_ipopt(self, hessian: str = "limited-memory", max_iter: int = 500, tol: float = 1e-8,
                    max_wall_time: float | None = None, print_level: int = 0) -> Result:
        """IPOPT on the exact gradient; ``hessian`` ``limited-memory`` (L-BFGS) or ``exact``
        (CasADi's second derivatives in its virtual machine). ``exact`` costs minutes to build and
        seconds per evaluation for a few hundred steps, and on the paper's circuit gives NaN: the
        Ia receptor's ``sqrt(max(0, v))`` has an infinite slope at 0, and forward derivatives
        through the delay lines multiply it by zero (docs/imitation.md)."""
        if hessian not in HESSIANS:
            raise _bad(f"unknown Hessian {hessian!r}", "<command line>", ", ".join(HESSIANS), "bad-value")
        z, p = self._zp()
        opts: dict = {"print_time": False, "ipopt.print_level": print_level, "ipopt.sb": "yes",
                      "ipopt.max_iter": max_iter, "ipopt.tol": tol}
        if max_wall_time is not None:
            opts["ipopt.max_wall_time"] = float(max_wall_time)
        if hessian == "exact":
            args = self._graph["args"]
            j_vm = ca.Function("J_vm", args, [self._graph["J"]])
            f = j_vm(p, *self._data)
            opts["ipopt.hessian_approximation"] = "exact"
        else:
            f = self.J_of_p(p)
            opts["ipopt.hessian_approximation"] = "limited-memory"
        history: list[tuple[float, float]] = []
        t0 = time.perf_counter()
        best = [math.inf]

        def record(fval: float) -> None:
            best[0] = min(best[0], fval)
            history.append((time.perf_counter() - t0, best[0]))

        monitor = _Monitor(self.n_free, record)
        opts["iteration_callback"] = monitor
        solver = ca.nlpsol("imitation", "ipopt", {"x": z, "f": f}, opts)
        j_start = self.objective(np.zeros(self.n_free))
        t0, c0 = time.perf_counter(), time.process_time()
        sol = solver(x0=np.zeros(self.n_free), lbx=self.lower, ubx=self.upper)
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        st = solver.stats()
        zs = np.array(sol["x"]).ravel()
        j_end = self.objective(zs)
        n_f, n_g = int(st.get("n_call_nlp_f", 0)), int(st.get("n_call_nlp_grad_f", 0))
        in_f = float(st.get("t_proc_nlp_f", 0.0)) + float(st.get("t_proc_nlp_grad_f", 0.0)) + float(st.get("t_proc_nlp_hess_l", 0.0))
        return Result("ipopt", self.full(zs), j_start, j_end, int(st.get("iter_count", 0)), n_f + n_g, wall,
                      str(st.get("return_status", "")), history,
                      {"hessian": hessian, "objective_calls": n_f, "gradient_calls": n_g}, cpu, in_f)

    def solve_cma(self, sigma0: float = 1.0, max_evals: int = 4000, max_wall_time: float | None = None,
                  popsize: int | None = None, seed: int = 1, target: float | None = None) -> Result:
        """CMA-ES (``cma``) on the same ``J``, start and bounds; ``sigma0`` in prior standard deviations."""
        import cma

        opts: dict = {"bounds": [list(self.lower), list(self.upper)], "seed": seed, "maxfevals": max_evals,
                      "verbose": -9, "tolfun": 1e-12, "tolx": 1e-12}
        if popsize:
            opts["popsize"] = popsize
        if max_wall_time is not None:
            opts["timeout"] = float(max_wall_time)
        if target is not None:
            opts["ftarget"] = float(target)
        j_start = self.objective(np.zeros(self.n_free))
        history: list[tuple[float, float]] = []
        t0 = time.perf_counter()
        es = cma.CMAEvolutionStrategy(np.zeros(self.n_free), sigma0, opts)
        best_z, best_j = np.zeros(self.n_free), j_start
        c0, in_f = time.process_time(), 0.0
        while not es.stop():
            xs = es.ask()
            c1 = time.process_time()
            fs = [self.objective(x) for x in xs]
            in_f += time.process_time() - c1
            es.tell(xs, fs)
            k = int(np.argmin(fs))
            if fs[k] < best_j:
                best_z, best_j = np.array(xs[k]), fs[k]
            history.append((time.perf_counter() - t0, best_j))
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        stop = ", ".join(f"{k}" for k in es.stop())
        return Result("cma", self.full(best_z), j_start, best_j, int(es.countiter), int(es.countevals), wall, stop,
                      history, {"sigma0": sigma0, "popsize": int(es.popsize), "seed": seed}, cpu, in_f)

    def solve(self, method: str = "ipopt", **options: object) -> Result:
        """:meth:`solve_ipopt` or :meth:`solve_cma`."""
        if method == "ipopt":
            return self.solve_ipopt(**options)  # type: ignore[arg-type]
        if method == "cma":
            return self.solve_cma(**options)  # type: ignore[arg-type]
        raise _bad(f"unknown method {method!r}", "<command line>", "ipopt, cma", "bad-value")


# ---------------------------------------------------------------- the command's work


def best_parameters(pf: ParFile, table: ParameterTable, p: np.ndarray, names: Sequence[str]) -> ParFile:
    """The start file with the network's values replaced by ``p`` (value and mean; the std kept).

    Rows keep the file's order; rows the network lacks (the scenario's initial-state offsets) are
    kept as they are; network parameters the file lacked are appended (:func:`complete`).
    """
    values = dict(zip(names, (float(v) for v in p), strict=True))
    rows = [replace(r, value=values[r.name], mean=values[r.name]) if r.name in values and not table[r.name].fixed else r
            for r in complete(pf, table).rows]
    return replace(pf, rows=tuple(rows))


def imitate(scenario: str | Path, reference: str | Path, init: str | Path, out: str | Path, method: str = "ipopt",
            freeze: Sequence[str] = (), window: tuple[float, float] | None = None, target: str = "excitation",
            compiled: bool = True, replay_backend: str | None = None, **options: object) -> dict:
    """Fit the network of ``scenario`` to ``reference`` from the parameters in ``init``; write
    ``out/best.par``, ``out/best.yaml`` and ``out/summary.json`` (each atomically, after the solve).
    With ``replay_backend`` the fitted parameters then close the loop on that plant backend for the
    scenario's duration (does the imitated controller walk?): ``summary["replay"]``.

    Raises
    ------
    SpecError
        For a missing or unreadable file, a reference without the arrays needed or of another
        plant or network, an unknown parameter, a bad window or freeze pattern.
    """
    import json

    t0 = time.perf_counter()
    if method not in ("ipopt", "cma"):
        raise _bad(f"unknown method {method!r}", "<command line>", "ipopt, cma", "bad-value")
    if replay_backend is not None:  # an unknown name is refused before the solve
        from netspec.errors import Location
        from runtime.backends import backend_class

        backend_class(replay_backend, Location("<command line>"), "--backend")
    im = Imitation(scenario)
    pf = read_params(init)
    table = apply(im.circuit.parameters, pf, strict=True, removed=im.circuit.removed)
    ref = im.reference(reference, target, window, np.array([table[n].value for n in im.layout.parameters]))
    prob = im.problem(ref, table, freeze, compiled)
    res = prob.solve(method, **options)
    best = best_parameters(pf, table, res.p, prob.names)
    here = Path(out).resolve()
    best = replace(best, source=os.path.relpath(Path(init).resolve(), here))
    summary = {
        "scenario": str(scenario), "reference": ref.path, "init": str(init), "target": target,
        "window": list(ref.window), "steps": ref.n_steps, "scored_steps": ref.n_scored, "freeze": list(freeze),
        "free_parameters": prob.n_free, "held_gait_parameters": list(im.gait_parameters), "clipped_to_bounds": prob.clipped,
        **res.summary(), "rms_start": prob.rms(res.objective_start), "rms": prob.rms(res.objective),
        "backend": prob.backend, "build_seconds": prob.build_seconds,
    }
    if replay_backend is not None:
        summary["replay"] = _replay(scenario, best, replay_backend)
    summary["total_seconds"] = time.perf_counter() - t0
    atomic_write_text(Path(out) / "best.par", format_par(best))
    atomic_write_text(Path(out) / "best.yaml", format_yaml_params(best))
    atomic_write_text(Path(out) / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary


def _replay(scenario: str | Path, best: object, backend: str) -> dict:
    """The fitted parameters in the closed loop on ``backend``: fall, speed, objective."""
    from runtime.closed_loop import ClosedLoop

    loop = ClosedLoop(scenario, backend=backend)
    try:
        r = loop.run(apply(loop.table, best, strict=True, removed=loop.circuit.removed))
        g = loop.gait(r)
        objective = loop.score(r).objective if loop.spec.measures else None
        return {"backend": loop.backend.name, "fell": r.fell, "fall_time": r.fall_time, "failed": r.failed,
                "duration": float(r.time[-1] + loop.spec.dt) if len(r.time) else 0.0, "speed": g.speed,
                "objective": objective, "wall_time": r.wall_time}
    finally:
        loop.close()
