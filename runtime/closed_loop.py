"""The closed loop: network, muscles, geometry, contact and limits in one compiled step, with the
PyBullet skeleton; three PyBullet calls per control step.

Per step: the plant's sensors at the current state (fiber velocities, lengths and tendon forces,
the pelvis tilt, the ground forces) become the network's sensor channels and gait events (a leg
is in stance while its vertical ground force exceeds ``stance_threshold`` body weights; a heel
strike is the step it enters stance); the network gives the excitations; the muscles are
advanced with them; the generalized forces (muscles, contact, limits, perturbations) drive one
PyBullet step. A fall (COM below ``fall_height`` of its start) or a non-finite state ends the run
as a failed evaluation with its reason; it never raises.

Gait states: a network without a ``gait:`` block gets the two-state machine (EarlyStance while
in stance, Swing otherwise; the paper's circuit, which gates only on EarlyStance or LateStance);
one with ``gait: {machine: scone}`` gets SCONE's five-state GaitStateController
(:mod:`compiler.gait_states`), compiled into the same step, its thresholds read from the
parameter vector, its previous states in the ``stance_prev`` input.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from compiler import compile_spec
from compiler.build import compile_functions
from compiler.expand import Circuit
from compiler.gait_states import SconeMachine, scone_events, scone_machine, state_flags
from compiler.layout import NetworkLayout
from compiler.lower import lower
from compiler.params import Parameter, ParameterTable
from compiler.plant_step import (
    lower_plant,
    pinned_forces_function,
    point_force_function,
    sense_function,
)
from netspec.errors import Diagnostic, Location, SpecError
from netspec.models import Side
from netspec.plant import PlantSpec, load_plant
from netspec.priors import Prior
from netspec.registry import GAIT_STATES
from netspec.scenario import ScenarioSpec, load_scenario
from runtime.gait import GaitSummary, analyse
from runtime.initial_state import apply_offsets, read_sto, set_initial_load
from runtime.measures import Evaluation, Evaluator, trajectory_of
from runtime.plant import BulletPlant


@dataclass
class RunResult:
    """What one simulation produced (arrays sampled every control step)."""

    time: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    grf: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    excitation: np.ndarray
    probes: np.ndarray
    activation: np.ndarray
    neurons: np.ndarray
    fiber_length: np.ndarray  # m, in the plant's muscle order (as activation); excitation is in the network's
    fell: bool = False
    fall_time: float | None = None
    failed: str | None = None
    wall_time: float = 0.0
    info: dict = field(default_factory=dict)
    #: per step and side (sides order) the gait state in effect, its index in GAIT_STATES
    gait_state: np.ndarray | None = None


@dataclass(frozen=True)
class PlantSignals:
    """What the network reads at one plant state: expressions of ``(q, qdot, muscles, stance_prev)``.

    ``sensors`` are the network's sensor channels (``layout.sensors`` order, noise-free);
    ``events`` its event and gait-state flags (``layout.events`` order); ``stance`` the gait state
    per side (sides order), which is the next step's ``stance_prev``: a stance flag (1 or 0) for
    the two-state machine, the state's index in ``GAIT_STATES`` (-1: not yet known) for SCONE's; ``grf`` per foot (right, left;
    x, y), ``com`` and ``com_velocity`` as the sense function gives them; ``foot`` maps a side to
    its foot's index in ``grf``.
    """

    sensors: ca.SX
    events: ca.SX
    stance: ca.SX
    grf: ca.SX
    com: ca.SX
    com_velocity: ca.SX
    foot: dict[str, int]


def plant_signals(plant: PlantSpec, sense: ca.Function, lay: NetworkLayout, sides: Mapping[str, Side],
                  stance_threshold: float, q: ca.SX, qd: ca.SX, ms: ca.SX, prev: ca.SX, where: str,
                  machine: SconeMachine | None = None, p: ca.SX | None = None) -> PlantSignals:
    """The network's sensor channels and gait events from the plant state (the closed loop's, and the
    imitation stage's from a recorded trajectory).

    Without ``machine`` a leg is in stance (EarlyStance) while its foot's vertical ground force
    exceeds ``stance_threshold`` body weights, in Swing otherwise; a heel strike is a step in stance
    after one out of it (``prev``), a toe-off the reverse. With ``machine`` (SCONE's five states,
    :mod:`compiler.gait_states`, thresholds from the parameter vector ``p``), ``prev`` and the
    result hold state indices, and heel strike and toe-off are the entries into EarlyStance (from
    Swing or Landing) and into Swing.
    """
    psens, grf, com, com_v = sense(q, qd, ms)
    muscles, names = list(plant.muscles), list(plant.coordinates)
    weight = plant.weight
    foot = {s: (0 if side.suffix.endswith("r") else 1) for s, side in sides.items()}
    stance = {s: ca.if_else(grf[2 * foot[s] + 1] > stance_threshold * weight, 1.0, 0.0) for s in sides}
    chan = []
    kinds = {"fiber_velocity_norm": 0, "fiber_length_norm": 1, "tendon_force_norm": 2}
    for name in lay.sensors:
        head, _, signal = name.rpartition(".")
        if signal in kinds and head in muscles:
            chan.append(psens[3 * muscles.index(head) + kinds[signal]])
        elif name == "pelvis_tilt.angle":
            chan.append(q[names.index("pelvis_tilt")])
        elif name == "pelvis_tilt.rate":
            chan.append(qd[names.index("pelvis_tilt")])
        elif signal == "foot_contact_force_norm":
            chan.append(grf[2 * foot[head] + 1] / weight)
        else:
            raise SpecError([Diagnostic("bad-value", f"the plant has no signal for the network's sensor channel {name}",
                                        Location(where), "muscle signals of the plant's muscles, pelvis_tilt, foot contact")])
    ev = [ca.SX(0)] * len(lay.events)
    if machine is not None:
        new, _ = machine.step(q, grf, [foot[s] for s in sides], weight, prev, p)
        for i, s in enumerate(sides):
            heel, toe = scone_events(prev[i], new[i])
            ev[lay.event_index(s, "heel_strike")], ev[lay.event_index(s, "toe_off")] = heel, toe
            for st, flag in zip(GAIT_STATES, state_flags(new[i]), strict=True):
                ev[lay.event_index(s, st)] = flag
        return PlantSignals(ca.vertcat(*chan), ca.vertcat(*ev), ca.vertcat(*new), grf, com, com_v, foot)
    for i, s in enumerate(sides):
        ev[lay.event_index(s, "heel_strike")] = stance[s] * (1.0 - prev[i])
        ev[lay.event_index(s, "toe_off")] = (1.0 - stance[s]) * prev[i]
        ev[lay.event_index(s, "EarlyStance")] = stance[s]
        ev[lay.event_index(s, "Swing")] = 1.0 - stance[s]
    return PlantSignals(ca.vertcat(*chan), ca.vertcat(*ev), ca.vertcat(*[stance[s] for s in sides]), grf, com, com_v, foot)


class ClosedLoop:
    """A scenario made runnable: build once, then :meth:`run` with any parameter vector."""

    def __init__(self, scenario: str | Path, cache: Path | None = None, overrides: Mapping[str, object] | None = None) -> None:
        """Build the closed loop of a scenario spec; ``overrides`` replace top-level fields of the
        spec (e.g. ``{"plant_substeps": 1}`` for a benchmark), validated as the spec is."""
        self.spec, base = load_scenario(scenario)
        if overrides:
            positions, source = self.spec._positions, self.spec._source
            self.spec = ScenarioSpec.model_validate({**self.spec.model_dump(), **overrides})
            self.spec._positions, self.spec._source = positions, source
        self.base = base
        spec: ScenarioSpec = self.spec
        self.plant = load_plant(base / spec.plant)
        self.circuit: Circuit = compile_spec(base / spec.network)
        self.state_file = base / spec.initial_state.file
        self.names = list(self.plant.coordinates)
        self.table = self._parameter_table()
        net = lower(self.circuit, spec.dt)
        lp = lower_plant(self.plant, spec.dt, spec.muscle_substeps)
        self.lowered_plant, self.layout = lp, net.layout
        sense = sense_function(self.plant, lp.pins)
        push = point_force_function(self.plant, lp.pins, "pelvis")
        lay = net.layout
        n, nm = len(self.names), len(lp.muscles)
        q, qd = ca.SX.sym("q", n), ca.SX.sym("qdot", n)
        xn, ms = ca.SX.sym("x", lay.n_x), ca.SX.sym("muscles", 2 * nm)
        prev = ca.SX.sym("stance_prev", len(self.circuit.spec.sides.names))
        p = ca.SX.sym("p", len(lay.parameters))
        force, noise = ca.SX.sym("perturbation", 2), ca.SX.sym("noise", len(lay.sensors))
        gait = self.circuit.graph.graph.get("gait")
        self.machine = None if gait is None or gait["machine"] == "load" else scone_machine(
            gait, self.plant, lp.pins, [sd.suffix for sd in self.circuit.spec.sides.names.values()], lay.parameters,
            str(base / spec.network))
        sig = plant_signals(self.plant, sense, lay, self.circuit.spec.sides.names, spec.stance_threshold, q, qd, ms, prev,
                            str(scenario), self.machine, p)
        grf, com, com_v = sig.grf, sig.com, sig.com_velocity
        self.foot = sig.foot  # side -> index of its foot in the (right, left) ground-force vector
        # the same channels, noise-free, fill the network's delay lines at the start of a run
        self.channels = ca.Function("sensor_channels", [q, qd, ms], [sig.sensors])
        sensors = sig.sensors * (1.0 + noise)
        xn_next, exc, probes = net.step(xn, sensors, sig.events, p)
        missing = [m for m in lp.muscles if m not in lay.muscles]
        if missing:
            raise SpecError([Diagnostic("unknown-muscle", f"the network drives no motoneuron for the plant's muscles {missing}",
                                        Location(str(scenario)), "a network whose muscles and sides cover the plant's")])
        # the network's excitations are in its own order (side, then muscle); the plant's in the model's
        to_plant = ca.vertcat(*[exc[lay.muscles.index(m)] for m in lp.muscles])
        tau, ms_next, _, _, tau_mus = lp.step(q, qd, ms, to_plant)
        tau = tau + push(q, force)
        step = ca.Function(
            "closed_loop_step", [q, qd, xn, ms, prev, p, force, noise],
            [tau, xn_next, ms_next, sig.stance, exc, probes, grf, com, com_v,
             tau_mus + push(q, force)],
            ["q", "qdot", "x", "muscles", "stance_prev", "p", "perturbation", "noise"],
            ["tau", "x_next", "muscles_next", "stance", "excitation", "probes", "grf", "com", "com_velocity", "tau_held"])
        # for plant substeps: contact and limits again at each substep, muscle forces held
        pf = pinned_forces_function(self.plant, lp.pins)
        t0 = time.perf_counter()
        funcs, self.build_info = compile_functions([step, net.init, pf], cache=cache)
        self.forces_fn = funcs["plant_forces"]
        self.build_seconds = time.perf_counter() - t0
        self.step_fn, self.init_fn = funcs["closed_loop_step"], funcs["network_init"]
        self.sense = sense
        self.bullet = BulletPlant(self.plant, spec.dt / spec.plant_substeps, lp.pins)
        self._arrays()

    # ------------------------------------------------------------------ parameters
    def _parameter_table(self) -> ParameterTable:
        """The network's parameters plus the initial-state offsets (group ``scenario``)."""
        spec = self.spec.initial_state
        rows = list(self.circuit.parameters)
        if spec.offsets is not None:
            prior: Prior = spec.offsets
            for name, c in self.plant.coordinates.items():
                if c.locked:
                    continue
                if name not in spec.exclude:
                    rows.append(Parameter(f"{name}.offset", "scenario", "state_offset", prior, prior.mean, prior.is_constant, (), "initial_state"))
            for name, c in self.plant.coordinates.items():
                if not c.locked:
                    rows.append(Parameter(f"{name}_u.offset", "scenario", "state_offset", prior, prior.mean, prior.is_constant, (), "initial_state"))
        return ParameterTable(rows)

    # ------------------------------------------------------------------ buffers
    def _arrays(self) -> None:
        lay, n, nm = self.layout, len(self.names), len(self.lowered_plant.muscles)
        sides = len(self.circuit.spec.sides.names)
        self.q, self.qdot = self.bullet.q, self.bullet.qdot
        a = self.a = {
            "x": np.zeros(lay.n_x), "muscles": np.zeros(2 * nm), "prev": np.zeros(sides), "p": np.zeros(len(lay.parameters)),
            "force": np.zeros(2), "noise": np.zeros(len(lay.sensors)), "tau": np.zeros(n), "x_next": np.zeros(lay.n_x),
            "muscles_next": np.zeros(2 * nm), "stance": np.zeros(sides), "exc": np.zeros(nm), "probes": np.zeros(3 * len(lay.motors)),
            "grf": np.zeros(4), "com": np.zeros(2), "com_v": np.zeros(2), "sensors0": np.zeros(len(lay.sensors)),
            "tau_held": np.zeros(n), "tau_c": np.zeros(n), "tau_l": np.zeros(n), "spheres": np.zeros((3, 6)),
        }
        self._buf, self._trigger = self.step_fn.buffer()  # raw pointers into self.a: keep them alive
        for i, arr in enumerate((self.q, self.qdot, a["x"], a["muscles"], a["prev"], a["p"], a["force"], a["noise"])):
            self._buf.set_arg(i, memoryview(arr))
        for i, k in enumerate(("tau", "x_next", "muscles_next", "stance", "exc", "probes", "grf", "com", "com_v", "tau_held")):
            self._buf.set_res(i, memoryview(a[k]))
        self._fbuf, self._ftrigger = self.forces_fn.buffer()
        self._fbuf.set_arg(0, memoryview(self.q))
        self._fbuf.set_arg(1, memoryview(self.qdot))
        a["spheres"] = np.zeros(self.forces_fn.size_out(2), order="F")
        for i, k in enumerate(("tau_c", "tau_l", "spheres")):
            self._fbuf.set_res(i, memoryview(a[k].reshape(-1, order="F")) if k == "spheres" else memoryview(a[k]))

    # ------------------------------------------------------------------ running
    def initial_state(self, values: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
        q, u = read_sto(self.state_file, self.plant)
        q, u = apply_offsets(self.plant, q, u, {k: v for k, v in values.items() if k.endswith(".offset") and self.table[k].group == "scenario"})
        init = self.spec.initial_state
        if init.load is not None:
            q = set_initial_load(self.plant, q, u, init.load, self.lowered_plant.pins, tolerance=init.load_tolerance,
                                 magnitude=init.load_force == "magnitude")
        return q, u

    def run(self, table: ParameterTable | None = None, duration: float | None = None,
            progress: Callable[[float], None] | None = None, stop_on_fall: bool = True) -> RunResult:
        """Simulate; a fall or a non-finite state ends the run early, with its reason."""
        spec, lay = self.spec, self.layout
        table = table or self.table
        values = dict(zip(table.names, table.values(), strict=True))
        a = self.a
        a["p"][:] = [values[n] for n in lay.parameters]
        q0, u0 = self.initial_state(values)
        self.bullet.set_state(q0, u0)
        act = spec.initial_state.activation  # SCONE's start: equilibrate at 0.05, ...
        a["muscles"][0::2] = act
        a["muscles"][1::2] = self.lowered_plant.equilibrium(self.q, act)
        _, grf, com, _ = (np.array(v).ravel() for v in self.sense(self.q, self.qdot, a["muscles"]))
        # the network's delay lines start filled with the initial sensor values
        a["sensors0"][:] = np.array(self.channels(self.q, self.qdot, a["muscles"])).ravel()
        a["x"][:] = np.array(self.init_fn(a["p"], a["sensors0"])).ravel()
        # ... then set each activation to the controller's first output and equilibrate again
        a["force"][:] = 0.0
        a["noise"][:] = 0.0  # the first output must not see the previous run's last noise sample
        if self.machine is not None:  # SCONE finds each leg's state from Unknown at its first update
            a["prev"][:] = -1.0
        self._trigger()
        first = np.array([a["exc"][list(lay.muscles).index(m)] for m in self.lowered_plant.muscles])
        a["muscles"][0::2] = first
        a["muscles"][1::2] = self.lowered_plant.equilibrium(self.q, first)
        weight = self.plant.weight
        if self.machine is not None:
            a["prev"][:] = a["stance"]
        else:
            a["prev"][:] = [grf[2 * self.foot[s] + 1] > spec.stance_threshold * weight for s in self.circuit.spec.sides.names]
        com_start = com[1]
        steps = int(round((duration or spec.duration) / spec.dt))
        n = len(self.names)
        rec = {k: np.zeros((steps, w)) for k, w in (("q", n), ("qdot", n), ("grf", 4), ("com", 2), ("com_v", 2),
                                                   ("exc", len(a["exc"])), ("probes", len(a["probes"])),
                                                   ("act", len(a["exc"])), ("lce", len(a["exc"])), ("y", len(lay.neurons)),
                                                   ("state", len(a["stance"])))}
        record = [(rec["q"], self.q), (rec["qdot"], self.qdot), (rec["grf"], a["grf"]), (rec["com"], a["com"]),
                  (rec["com_v"], a["com_v"]), (rec["exc"], a["exc"]), (rec["probes"], a["probes"]),
                  (rec["act"], a["muscles"][0::2]), (rec["lce"], a["muscles"][1::2]), (rec["y"], a["x"][: len(lay.neurons)]),
                  (rec["state"], a["stance"])]
        rng = np.random.default_rng(spec.seed)
        pushes = spec.perturbations
        fell, fall_time, failed, k = False, None, None, 0
        read, apply, trigger, ftrigger = self.bullet.read, self.bullet.apply, self._trigger, self._ftrigger
        tau_held, tau_c, tau_l, tau_sub = a["tau_held"], a["tau_c"], a["tau_l"], np.zeros_like(a["tau"])
        substeps = spec.plant_substeps - 1
        t0 = time.perf_counter()
        for k in range(steps):
            t = k * spec.dt
            if progress is not None and k % 1000 == 0:
                progress(t)
            read()
            if pushes:
                a["force"][:] = 0.0
                for pz in pushes:
                    phase = t - pz.start
                    if phase >= 0 and (phase % pz.interval if pz.interval else phase) < pz.duration:
                        a["force"] += pz.force[:2]
            if spec.sensor_noise:
                a["noise"][:] = rng.normal(0.0, spec.sensor_noise, len(a["noise"]))
            trigger()
            # a NaN can hide in the network (the excitation clamp swallows it): check the sums,
            # every 10 steps (a check costs a few us)
            if k % 10 == 0 and not (np.isfinite(a["tau"].sum()) and np.isfinite(a["muscles_next"].sum())
                                    and np.isfinite(a["x_next"].sum())):
                failed = f"non-finite state at t = {t:.3f} s"
                break
            for dst, src in record:  # every row at time k: states before this step's update
                dst[k] = src
            np.copyto(a["x"], a["x_next"])
            np.copyto(a["muscles"], a["muscles_next"])
            np.copyto(a["prev"], a["stance"])
            if not fell and a["com"][1] < spec.fall_height * com_start:
                fell, fall_time = True, t
                if stop_on_fall:
                    break
            apply(a["tau"])
            for _ in range(substeps):  # contact and limits again, muscle forces held
                read()
                ftrigger()
                np.add(tau_held, tau_c, out=tau_sub)  # (held + contact) + limits, as before: same sums
                tau_sub += tau_l
                apply(tau_sub)
        else:
            k = steps
        wall = time.perf_counter() - t0
        if failed is None and not np.isfinite(a["x"].sum()):
            failed = "non-finite network state at the end of the run"
        m = k + 1 if (fell and stop_on_fall and not failed) and k < steps else k  # a failed row is incomplete
        m = min(m, steps)
        states = rec["state"][:m] if self.machine is not None else np.where(rec["state"][:m] > 0.5, 0.0, 3.0)
        return RunResult(time=np.arange(m) * spec.dt, q=rec["q"][:m], qdot=rec["qdot"][:m], grf=rec["grf"][:m],
                         com=rec["com"][:m], com_velocity=rec["com_v"][:m], excitation=rec["exc"][:m], probes=rec["probes"][:m],
                         activation=rec["act"][:m], neurons=rec["y"][:m], fiber_length=rec["lce"][:m],
                         fell=fell, fall_time=fall_time, failed=failed, wall_time=wall,
                         info={"build_seconds": self.build_seconds, "backend": self.build_info.backend,
                               "initial_com_height": float(com_start), "q0": q0.tolist()},
                         gait_state=states)

    # ------------------------------------------------------------------ scoring
    def evaluator(self) -> Evaluator:
        """The scenario's measures over this plant (built once, on first use)."""
        if getattr(self, "_evaluator", None) is None:
            self._evaluator = Evaluator(self.spec.measures, self.plant, self.lowered_plant.pins, self.base,
                                        self.spec._positions, self.spec._source)
        return self._evaluator

    def gait(self, run: RunResult) -> GaitSummary:
        """The gait analysis of a run (events at the scenario's stance threshold)."""
        return analyse(run.time, run.grf, run.com[:, 0], run.com_velocity[:, 0], self.plant.weight, self.spec.stance_threshold)

    def score(self, run: RunResult, duration: float | None = None) -> Evaluation:
        """The objective of a run: the sum of the scenario's weighted measures."""
        tr = trajectory_of(run, self.layout.muscles, self.lowered_plant.muscles, duration or self.spec.duration)
        return self.evaluator().evaluate(tr)

    def close(self) -> None:
        self.bullet.close()
