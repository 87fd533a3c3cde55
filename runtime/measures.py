"""The objective: the scenario's measures, evaluated on a finished run.

Every measure follows SCONE's definition of the measure of the same name (stated per function
below; SCONE's source, ``src/sconelib/scone/measures``, is the reference, see docs/measures.md).
Measures are computed after the run, from the recorded trajectory; quantities the run does not
record (body-point kinematics, joint-limit torques, fibre force-length factors and velocities)
come from one compiled CasADi function of the recorded state, mapped over the samples.

Samples are the rows of the run (one per control step, the state before that step). Time
averages and integrals use the trapezoid rule over the samples, as SCONE's
``Statistic<>::LinearInterpolation`` does.

When a measure ends the scoring early (a fall; a mimic error over its limit), every measure is
scored on the trajectory up to that sample, as SCONE stops the simulation there.

Each measure kind (the ``kind`` of netspec.scenario's measure models) is one entry of
:data:`MEASURES`, a :class:`MeasureKind` that carries all its behaviour: how it is checked against
the plant, the signal rows it needs, data it prepares once, whether it ends the scoring early, and
its evaluation. Adding a kind is one model in netspec/scenario.py and one entry here.
"""

from __future__ import annotations

import fnmatch
import json
import math
import sys
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, TypeVar

import casadi as ca
import numpy as np

from compiler.build import bind, compile_functions
from compiler.plant.contact import limit_generalized_forces
from compiler.plant.geometry import Kinematics, Pin, mtu_length
from compiler.plant.muscle import Thelen
from netspec.errors import Diagnostic, Location, SpecError, allowed_list, did_you_mean
from netspec.plant import PlantSpec
from netspec.registry import Registry
from netspec.scenario import (
    Band,
    BodyMeasure,
    DofLimitMeasure,
    EffortMeasure,
    GaitMeasure,
    Measure,
    MimicMeasure,
)
from runtime.recorder import TRAJECTORY_FILE, load_trajectory

UCHIDA_BASAL = 1.2  # W/kg of body mass (Uchida 2016; SCONE's basal rate)
AEROBIC = 1.5       # Umberger's aerobic scaling factor (SCONE: aerobic conditions)


@dataclass
class Trajectory:
    """What the measures read from a run; muscle arrays in the plant's muscle order."""

    time: np.ndarray          # (N,)
    q: np.ndarray             # (N, n)
    qdot: np.ndarray          # (N, n)
    grf: np.ndarray           # (N, 4): right (x, y), left (x, y), N
    com: np.ndarray           # (N, 2)
    excitation: np.ndarray    # (N, m)
    activation: np.ndarray    # (N, m)
    fiber_length: np.ndarray  # (N, m)
    duration: float           # the requested duration, s
    complete: bool = True     # False after a fall or a failed run: the time left is penalized

    def cut(self, k: int) -> Trajectory:
        """The first ``k`` samples, as a run that stopped there."""
        return Trajectory(self.time[:k], self.q[:k], self.qdot[:k], self.grf[:k], self.com[:k], self.excitation[:k],
                          self.activation[:k], self.fiber_length[:k], self.duration, False)


@dataclass
class MeasureResult:
    name: str
    kind: str
    result: float      # the measure's own value
    weighted: float    # its term of the objective
    details: dict = field(default_factory=dict)


@dataclass
class Evaluation:
    objective: float
    terms: list[MeasureResult]
    scored_until: float

    def as_dict(self) -> dict:
        return {"objective": self.objective, "scored_until": self.scored_until,
                "terms": {t.name: {"kind": t.kind, "result": t.result, "weighted": t.weighted, **t.details}
                          for t in self.terms}}


def trapezoid_total(t: np.ndarray, y: np.ndarray) -> float:
    """Integral of samples ``y`` over times ``t`` (0 for fewer than two samples)."""
    if len(t) < 2:
        return 0.0
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(t)))


def time_average(t: np.ndarray, y: np.ndarray) -> float:
    """SCONE's linearly interpolated average: the integral over the time covered."""
    if len(t) < 2:
        return float(y[0]) if len(y) else 0.0
    return trapezoid_total(t, y) / float(t[-1] - t[0])


def range_violation(v: np.ndarray, lo: float, hi: float) -> np.ndarray:
    """SCONE's Range::GetRangeViolation: ``v - lo`` below ``lo``, else ``v - hi`` above ``hi``
    (the lower bound is tested first, so with ``hi < lo`` every value is a violation)."""
    v = np.asarray(v, float)
    return np.where(v < lo, v - lo, np.where(v > hi, v - hi, 0.0))


def band_penalty(t: np.ndarray, v: np.ndarray, band: Band) -> float:
    r = range_violation(v, band.min, band.max)
    return time_average(t, band.abs_penalty * np.abs(r) + band.squared_penalty * r * r)


def uchida2016(e: np.ndarray, a: np.ndarray, lce_n: np.ndarray, fal: np.ndarray, v: np.ndarray,
               f_active: np.ndarray, lopt: np.ndarray, vmax: np.ndarray, mass: np.ndarray,
               slow: np.ndarray) -> np.ndarray:
    """Metabolic rate per muscle (W), Umberger 2003/2010 with Uchida 2016's updates, as SCONE's
    EffortMeasure computes it. Arrays are (samples, muscles); ``v`` is the fibre velocity (m/s,
    positive lengthening), ``vmax`` in optimal lengths per second, ``mass`` in kg.
    """
    A = np.where(e > a, e, 0.5 * (e + a))
    u_slow = slow * np.sin(0.5 * math.pi * e)
    u_fast = (1.0 - slow) * (1.0 - np.cos(0.5 * math.pi * e))
    with np.errstate(invalid="ignore", divide="ignore"):
        ratio = np.where(e == 0.0, 1.0, u_slow / (u_slow + u_fast))
    unscaled = 128.0 * (1.0 - ratio) + 25.0
    A06 = np.power(np.maximum(A, 0.0), 0.6)
    long = lce_n > 1.0
    am = AEROBIC * A06 * np.where(long, 0.4 * unscaled + 0.6 * unscaled * fal, unscaled)
    v_n = v / lopt
    alpha_fast = 153.0 / vmax
    alpha_slow = 100.0 / (vmax / 2.5)
    slow_short = np.minimum(-alpha_slow * v_n, 100.0)
    fast_short = alpha_fast * v_n * (1.0 - ratio)
    s = np.where(v_n <= 0.0, AEROBIC * A * A * (slow_short * ratio - fast_short), AEROBIC * A * 4.0 * alpha_slow * v_n)
    s = np.where(long, s * fal, s)
    w = -np.maximum(f_active, 0.0) * v / mass
    before = am + s + w
    s = np.where(before < 0.0, s - before, s)
    heat = np.maximum(am + s, 1.0)
    return (heat + w) * mass


Locate = Callable[..., Location]  # a path in the scenario file (``"measures", 0, "file"``) -> its location
Where = Callable[..., Location]  # path below one measure (``"file"``, ``"dofs", 0``) -> its location
M = TypeVar("M", bound=Measure)


@dataclass(frozen=True)
class SignalInputs:
    """The symbols a measure kind builds its signals from (one sample of the recorded state)."""

    plant: PlantSpec
    kin: Kinematics
    q: ca.SX
    qdot: ca.SX
    qddot: ca.SX      # finite differences of the recorded qdot
    muscles: ca.SX    # (2 m,): activation and fibre length of each muscle, interleaved
    names: list[str]  # the plant's muscles, in order


class MeasureKind(Generic[M]):
    """A measure kind's behaviour, one registered entry of :data:`MEASURES`.

    Subclasses override what their kind needs; the defaults check nothing, prepare nothing,
    need no signals and never end the scoring early.
    """

    model: type[Measure] = Measure  # the scenario model it evaluates

    def check(self, m: M, plant: PlantSpec, base: Path, where: Where) -> list[Diagnostic]:
        """Diagnostics for what measure ``m`` names that the plant (or the disk) lacks."""
        return []

    def prepare(self, m: M, ev: Evaluator, where: Where) -> Any:
        """Per-measure data computed once, when the evaluator is built (passed back as ``data``)."""
        return None

    def signals(self, m: M, x: SignalInputs) -> dict[tuple, ca.SX]:
        """Rows of the compiled signal function, by key; measures that give the same key share
        its rows, so a key must name the expression fully."""
        return {}

    def stop(self, m: M, data: Any, ev: Evaluator, tr: Trajectory) -> int | None:
        """The sample at which ``m`` ends the scoring of ``tr`` (None: it does not)."""
        return None

    def evaluate(self, m: M, data: Any, ev: Evaluator, tr: Trajectory,
                 sig: dict[tuple, np.ndarray]) -> tuple[float, dict]:
        """The measure's result on ``tr`` and its details; ``sig`` maps the keys of
        :meth:`signals` to their rows, (rows, N)."""
        raise NotImplementedError


#: Measure kinds, by the ``kind`` of the scenario's measure models (netspec.scenario.AnyMeasure).
MEASURES: Registry[MeasureKind[Any]] = Registry("measure kind")


def _need(name: str, known: list[str], code: str, what: str, where: Location) -> list[Diagnostic]:
    if name in known:
        return []
    return [Diagnostic(code, f"unknown {what} {name!r}{did_you_mean(name, known)}", where, allowed_list(known))]


def _bodies(plant: PlantSpec) -> list[str]:
    return [b for b in plant.bodies if b != "ground"]


class Gait(MeasureKind[GaitMeasure]):
    model = GaitMeasure

    def check(self, m: GaitMeasure, plant: PlantSpec, base: Path, where: Where) -> list[Diagnostic]:
        return [d for j, b in enumerate(m.base_bodies)
                for d in _need(b, _bodies(plant), "unknown-body", "body", where("base_bodies", j))]

    def signals(self, m: GaitMeasure, x: SignalInputs) -> dict[tuple, ca.SX]:
        # the ground x of each base body's centre of mass
        return {("com_x", b): x.kin.frames[b].point(list(x.plant.bodies[b].com))[0] for b in m.base_bodies}

    def evaluate(self, m: GaitMeasure, data: Any, ev: Evaluator, tr: Trajectory,
                 sig: dict[tuple, np.ndarray]) -> tuple[float, dict]:
        """SCONE GaitMeasure: ``1 - sum(dt_i v_i) / (sum dt_i + time left)`` over the scored
        steps, where ``v_i = clamp(1 - |violation| / min_velocity, -1, 1)``."""
        N = len(tr.time)
        if N == 0:
            return 1.0, {"steps": 0}
        b0, b1 = (sig[("com_x", b)][0] for b in m.base_bodies)
        dist = np.sort(np.vstack([tr.com[:, 0], b0, b1]), axis=0)[:2].mean(axis=0)
        load = np.hypot(tr.grf[:, 0::2], tr.grf[:, 1::2]) / ev.weight  # (N, 2): right, left
        contact = load >= m.load_threshold
        steps: list[tuple[float, float]] = []
        prev = dist[0]
        new = np.flatnonzero(np.any(contact[1:] & ~contact[:-1], axis=1)) + 1  # samples with a new contact
        for k in new:
            since = tr.time[k] - (steps[-1][0] if steps else 0.0)
            if since > m.min_step_duration:
                steps.append((float(tr.time[k]), float(dist[k] - prev)))
                prev = dist[k]
        t_end = float(tr.time[-1])
        steps.append((t_end, float(dist[-1] - prev)))  # the final step, as SCONE adds at the end
        count = len(steps)
        start = min(max(count - m.initiation_steps, 0), m.initiation_steps)
        score = step_time = 0.0
        for s in range(count):
            dt = steps[s][0] - (steps[s - 1][0] if s > 0 else 0.0)
            if dt <= 0.0:
                continue
            vel = steps[s][1] / dt
            pen = float(range_violation(vel, m.min_velocity, m.max_velocity))
            if m.min_velocity > 0:
                norm = min(max(1.0 - abs(pen) / m.min_velocity, -1.0), 1.0)
            else:
                norm = 1.0 if pen == 0.0 else -1.0
            if s >= start:
                score += dt * norm
                step_time += dt
        left = 0.0 if tr.complete else max(0.0, tr.duration - t_end)
        step_time += left
        value = 1.0 - score / step_time if step_time > 0 else 1.0
        speed = float(dist[-1] - dist[0]) / t_end if t_end > 0 else 0.0
        return value, {"speed": speed, "steps": count, "time_left": left}


@dataclass(frozen=True)
class _UchidaConstants:
    """Per-muscle constants of one uchida2016 effort measure, in the plant's muscle order."""

    slow: np.ndarray  # slow-twitch ratios
    mass: np.ndarray  # kg
    lopt: np.ndarray  # optimal fibre lengths, m
    vmax: np.ndarray  # optimal lengths per second


class Effort(MeasureKind[EffortMeasure]):
    model = EffortMeasure

    def check(self, m: EffortMeasure, plant: PlantSpec, base: Path, where: Where) -> list[Diagnostic]:
        diags = []
        muscles = list(plant.muscles)
        for x in muscles:
            hits = [p for p in m.slow_twitch_ratios if fnmatch.fnmatchcase(x, p)]
            if len(hits) > 1:  # SCONE refuses this too
                diags.append(Diagnostic("bad-value", f"the muscle {x!r} matches several slow-twitch patterns: {hits}",
                                        where("slow_twitch_ratios", hits[1]), "one pattern per muscle"))
        for pattern in m.slow_twitch_ratios:
            if not any(fnmatch.fnmatchcase(x, pattern) for x in muscles):
                diags.append(Diagnostic("unknown-muscle", f"the pattern {pattern!r} matches no muscle of the plant",
                                        where("slow_twitch_ratios", pattern), allowed_list(muscles)))
        return diags

    def prepare(self, m: EffortMeasure, ev: Evaluator, where: Where) -> _UchidaConstants | None:
        if m.measure_type != "uchida2016":
            return None
        mus = [ev.plant.muscles[x] for x in ev.muscles]
        return _UchidaConstants(
            np.array([self._slow_ratio(m, x) for x in ev.muscles]),
            np.array([x.max_isometric_force / m.specific_tension * m.muscle_density * x.optimal_fiber_length for x in mus]),
            np.array([x.optimal_fiber_length for x in mus]), np.array([x.max_contraction_velocity for x in mus]))

    def signals(self, m: EffortMeasure, x: SignalInputs) -> dict[tuple, ca.SX]:
        if m.measure_type != "uchida2016":
            return {}
        per = []
        for k, name in enumerate(x.names):
            th = Thelen(x.plant.muscles[name])
            mm = th.m
            a, lce, lmt = x.muscles[2 * k], x.muscles[2 * k + 1], mtu_length(x.kin, name)
            lce_c, cos_phi, tl = th.kinematics(lce, lmt)
            lce_n = lce_c / mm.optimal_fiber_length
            f_active = mm.max_isometric_force * (th.fse(tl / mm.tendon_slack_length) / cos_phi - th.fpe(lce_n))
            per.append(ca.vertcat(lce_n, th.fal(lce_n), th.fiber_velocity(a, lce, lmt), f_active))
        return {("muscles",): ca.horzcat(*per)}

    def evaluate(self, m: EffortMeasure, data: _UchidaConstants | None, ev: Evaluator, tr: Trajectory,
                 sig: dict[tuple, np.ndarray]) -> tuple[float, dict]:
        """SCONE EffortMeasure: the rate's time average, or its integral per kg and metre."""
        if m.measure_type == "squared_activation":
            rate = np.sum(tr.activation ** 2, axis=1)
        elif m.measure_type == "cubed_activation":
            rate = np.sum(tr.activation ** 3, axis=1)
        else:
            nm = len(ev.muscles)
            block = sig[("muscles",)].reshape(4, nm, -1, order="F")  # (quantity, muscle, N)
            lce_n, fal, v, f_active = (block[j].T for j in range(4))
            e = np.clip(tr.excitation, 0.0, 1.0)
            per = uchida2016(e, tr.activation, lce_n, fal, v, f_active, data.lopt, data.vmax, data.mass, data.slow)
            rate = UCHIDA_BASAL * ev.mass + per.sum(axis=1)
        total = trapezoid_total(tr.time, rate)
        if m.use_cost_of_transport:
            distance = max(m.min_distance, float(tr.com[-1, 0] - tr.com[0, 0])) if len(tr.time) else m.min_distance
            return total / (ev.mass * distance), {"total": total, "distance": distance}
        return time_average(tr.time, rate), {"total": total}

    @staticmethod
    def _slow_ratio(m: EffortMeasure, muscle: str) -> float:
        hits = [r for pat, r in m.slow_twitch_ratios.items() if fnmatch.fnmatchcase(muscle, pat)]
        return hits[0] if hits else m.default_slow_twitch_ratio


class DofLimit(MeasureKind[DofLimitMeasure]):
    model = DofLimitMeasure

    def check(self, m: DofLimitMeasure, plant: PlantSpec, base: Path, where: Where) -> list[Diagnostic]:
        coords = list(plant.coordinates)
        return [d for j, c in enumerate(m.dofs)
                for d in _need(c, coords, "unknown-coordinate", "coordinate", where("dofs", j))]

    def signals(self, m: DofLimitMeasure, x: SignalInputs) -> dict[tuple, ca.SX]:
        # every coordinate's limit torque: one row set, shared by all dof_limit measures
        return {("limits",): limit_generalized_forces(x.plant, x.kin, x.qdot)}

    def evaluate(self, m: DofLimitMeasure, data: Any, ev: Evaluator, tr: Trajectory,
                 sig: dict[tuple, np.ndarray]) -> tuple[float, dict]:
        """SCONE DofLimitMeasure: per coordinate the time average of its penalties, summed."""
        total, per = 0.0, {}
        for d in m.dofs:
            i = ev.coords.index(d)
            pen = np.zeros(len(tr.time))
            if m.squared_force_penalty or m.abs_force_penalty:
                tau = sig[("limits",)][i]
                pen = pen + m.squared_force_penalty * tau ** 2 + m.abs_force_penalty * np.abs(tau)
            if m.squared_range_penalty or m.abs_range_penalty:
                scale = 180.0 / math.pi if ev.plant.coordinates[d].motion == "rotational" else 1.0
                r = range_violation(tr.q[:, i] * scale, m.min_deg, m.max_deg)
                pen = pen + m.squared_range_penalty * r ** 2 + m.abs_range_penalty * np.abs(r)
            per[d] = time_average(tr.time, pen)
            total += per[d]
        return total, per


class Body(MeasureKind[BodyMeasure]):
    model = BodyMeasure

    def check(self, m: BodyMeasure, plant: PlantSpec, base: Path, where: Where) -> list[Diagnostic]:
        diags = _need(m.body, _bodies(plant), "unknown-body", "body", where("body"))
        if not (m.position or m.velocity or m.acceleration):
            diags.append(Diagnostic("bad-value", "a body measure needs a position, velocity or acceleration band",
                                    where(), "position, velocity, acceleration"))
        return diags

    @staticmethod
    def _key(m: BodyMeasure) -> tuple:
        return ("body", m.body, tuple(m.point), tuple(m.direction))

    def signals(self, m: BodyMeasure, x: SignalInputs) -> dict[tuple, ca.SX]:
        # the point's position, velocity and acceleration along the direction
        p = x.kin.frames[m.body].point(list(m.point))
        jac = ca.jacobian(p, x.q)
        v = ca.mtimes(jac, x.qdot)
        acc = ca.mtimes(jac, x.qddot) + ca.mtimes(ca.jacobian(v, x.q), x.qdot)
        d = ca.DM(m.direction)
        return {self._key(m): ca.vertcat(ca.dot(d, p), ca.dot(d, v), ca.dot(d, acc))}

    def evaluate(self, m: BodyMeasure, data: Any, ev: Evaluator, tr: Trajectory,
                 sig: dict[tuple, np.ndarray]) -> tuple[float, dict]:
        """SCONE BodyMeasure: the sum of the position, velocity and acceleration band penalties."""
        rows = sig[self._key(m)]
        total, per = 0.0, {}
        for j, (label, band) in enumerate((("position", m.position), ("velocity", m.velocity), ("acceleration", m.acceleration))):
            if band is not None:
                per[label] = band_penalty(tr.time, rows[j], band)
                total += per[label]
        return total, per


class Mimic(MeasureKind[MimicMeasure]):
    """The reference channels are read once (:meth:`prepare`); ``data`` is channel -> (time, values)."""

    model = MimicMeasure

    def check(self, m: MimicMeasure, plant: PlantSpec, base: Path, where: Where) -> list[Diagnostic]:
        if m.generate is not None:
            diags = [Diagnostic("io-error", f"generate.{k}: '{getattr(m.generate, k)}' does not exist (relative to the "
                                "scenario's folder)", where("generate", k), "an existing file")
                     for k in ("scenario", "params") if not (base / getattr(m.generate, k)).is_file()]
            if Path(m.file).name != TRAJECTORY_FILE:
                diags.append(Diagnostic("bad-value", f"file: '{m.file}' cannot be generated: a replay writes "
                                        f"{TRAJECTORY_FILE}", where("file"), f"a path ending in {TRAJECTORY_FILE}"))
            return diags
        if (base / m.file).exists():
            return []
        return [Diagnostic("io-error", f"no reference trajectory {m.file}", where("file"),
                           "a trajectories.npz of netspec simulate or an OpenSim .sto, relative to the scenario "
                           "(or generate: {scenario, params} to make it)")]

    def prepare(self, m: MimicMeasure, ev: Evaluator, where: Where) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Channel name -> (time, values) of the reference trajectory, made first by its
        ``generate:`` replay when the file does not exist yet."""
        path = ev.base / m.file
        if not path.exists() and m.generate is not None:
            from runtime.simulate import simulate

            print(f"mimic reference {m.file} not found: making it (netspec simulate {m.generate.scenario} "
                  f"--params {m.generate.params} --out {Path(m.file).parent}, relative to the scenario)", file=sys.stderr,
                  flush=True)
            simulate(ev.base / m.generate.scenario, path.parent, ev.base / m.generate.params, report=False)
        if not path.exists():
            raise SpecError([Diagnostic("io-error", f"no reference trajectory {path}", where("file"),
                                        "a trajectories.npz or .sto file")])
        if path.suffix == ".npz":
            try:
                z, _ = load_trajectory(path, ("time", "coordinates", "q", "qdot", "plant_muscles", "activation",
                                              "muscles", "excitation"))
            except SpecError as exc:  # located at the scenario's reference entry, naming the file
                raise SpecError([Diagnostic(d.code, f"{path}: {d.message}", where("file"), d.allowed)
                                 for d in exc.diagnostics]) from None
            t = z["time"]
            out = {}
            for j, c in enumerate(z["coordinates"]):
                out[str(c)] = (t, z["q"][:, j])
                out[f"{c}_u"] = (t, z["qdot"][:, j])
            for j, x in enumerate(z["plant_muscles"]):
                out[f"{x}.activation"] = (t, z["activation"][:, j])
                if "fiber_length" in z:
                    out[f"{x}.fiber_length"] = (t, z["fiber_length"][:, j])
            for j, x in enumerate(z["muscles"]):
                out[f"{x}.excitation"] = (t, z["excitation"][:, j])
        else:
            out = read_sto_table(path, where("file"))
        chosen = {k: v for k, v in out.items()
                  if any(fnmatch.fnmatchcase(k, p) for p in m.include) and not any(fnmatch.fnmatchcase(k, p) for p in m.exclude)}
        known = set(ev.coords) | {f"{c}_u" for c in ev.coords} | {
            f"{x}.{s}" for x in ev.muscles for s in ("activation", "fiber_length", "excitation")}
        chosen = {k: v for k, v in chosen.items() if k in known}
        if not chosen:
            raise SpecError([Diagnostic("bad-value", f"no channel of {path.name} matches include {m.include} "
                                        f"and the plant's states", where("include"),
                                        "<coordinate>, <coordinate>_u, <muscle>.activation|fiber_length|excitation")])
        return chosen

    @staticmethod
    def _channel(ev: Evaluator, name: str, tr: Trajectory) -> np.ndarray:
        if name.endswith("_u") and name[:-2] in ev.coords:
            return tr.qdot[:, ev.coords.index(name[:-2])]
        if name in ev.coords:
            return tr.q[:, ev.coords.index(name)]
        muscle, _, what = name.rpartition(".")
        arr = {"activation": tr.activation, "fiber_length": tr.fiber_length, "excitation": tr.excitation}[what]
        return arr[:, ev.muscles.index(muscle)]

    def errors(self, m: MimicMeasure, ref: dict[str, tuple[np.ndarray, np.ndarray]], ev: Evaluator,
               tr: Trajectory) -> tuple[np.ndarray, int | None]:
        """Per-sample error (mean over channels of the squared difference), and the sample at
        which the measure ends the scoring (None: it does not)."""
        t_end = min(float(t[-1]) for t, _ in ref.values())
        inside = tr.time <= t_end
        err = np.zeros(int(inside.sum()))
        for name, (t, v) in ref.items():
            err += (self._channel(ev, name, tr)[inside] - np.interp(tr.time[inside], t, v)) ** 2
        err /= len(ref)
        tt = tr.time[inside]
        if len(err) == 0:
            return err, None
        running = np.zeros_like(err)
        if len(err) > 1:
            running[1:] = np.cumsum(0.5 * (err[1:] + err[:-1]) * np.diff(tt)) / (tt[1:] - tt[0])
        running[0] = err[0]
        over = np.flatnonzero((running > m.average_error_limit) | (err > m.peak_error_limit))
        return err, (int(over[0]) if len(over) else None)

    def stop(self, m: MimicMeasure, data: dict, ev: Evaluator, tr: Trajectory) -> int | None:
        return self.errors(m, data, ev, tr)[1]

    def evaluate(self, m: MimicMeasure, data: dict, ev: Evaluator, tr: Trajectory,
                 sig: dict[tuple, np.ndarray]) -> tuple[float, dict]:
        """SCONE MimicMeasure: average error, plus ``peak_error_limit`` per second not scored."""
        err, _ = self.errors(m, data, ev, tr)
        tt = tr.time[: len(err)]
        avg = time_average(tt, err) if len(err) else 0.0
        ref_end = min(float(t[-1]) for t, _ in data.values())
        end = float(tr.time[-1]) if len(tr.time) else 0.0
        left = 0.0 if tr.complete else max(0.0, min(tr.duration, ref_end) - end)
        return avg + m.peak_error_limit * left, {"error": avg, "time_left": left, "channels": len(data)}


MEASURES.register("gait", "SCONE's GaitMeasure: the time-weighted share of steps outside the velocity band", Gait())
MEASURES.register("effort", "muscle effort (uchida2016 metabolics, squared or cubed activation) per time or "
                  "per kg and metre", Effort())
MEASURES.register("dof_limit", "coordinate limit-torque and range penalties (SCONE's DofLimitMeasure)", DofLimit())
MEASURES.register("body", "band penalties on a body point's position, velocity or acceleration (SCONE's "
                  "BodyMeasure)", Body())
MEASURES.register("mimic", "mean squared difference to a reference trajectory (SCONE's MimicMeasure)", Mimic())


#: the signal functions of the last few evaluators built in this process (see ``Evaluator._signal_function``)
_SIGNALS: OrderedDict[tuple, tuple[dict, ca.Function, dict]] = OrderedDict()


def clear_signals() -> None:
    """Forget the kept signal functions (:func:`runtime.assembly.clear_parts` does too, with the
    parts)."""
    _SIGNALS.clear()


class Evaluator:
    """The scenario's measures over one plant; :meth:`evaluate` scores a trajectory.

    Each measure's behaviour is its kind's entry of :data:`MEASURES`.
    """

    def __init__(self, measures: list, plant: PlantSpec, pins: dict[str, Pin], base: Path,
                 where: Locate | None = None) -> None:
        self.measures = list(measures)
        self.plant = plant
        self.coords = list(plant.coordinates)
        self.muscles = list(plant.muscles)
        self.mass, self.weight = plant.mass, plant.weight
        self.base = Path(base)
        self._locate = where
        self._check()
        # (kind, measure, its prepared data) per measure, in the scenario's order
        self._bound: list[tuple[MeasureKind[Any], Measure, Any]] = []
        for i, m in enumerate(self.measures):
            kind = MEASURES.get(m.kind, self.where(i), "measure kind")
            self._bound.append((kind, m, kind.prepare(m, self, lambda *path, i=i: self.where(i, *path))))
        self._signals = self._signal_function(pins)
        self._mapped: tuple[int, ca.Function] | None = None

    def where(self, *path: str | int) -> Location:
        """The location of ``measures/<path>`` in the scenario file."""
        return _where(self._locate, *path)

    def _check(self) -> None:
        diags = check_measures(self.measures, self.plant, self.base, self._locate)
        if diags:
            raise SpecError(diags)

    # ---------------------------------------------------------------- signals
    def _signal_function(self, pins: dict[str, Pin]) -> ca.Function:
        """The compiled function of every measure's signals, and :attr:`_rows` (each signal's
        rows in its output); kept for the last few (measures, plant, pins) of this process
        (:data:`_SIGNALS`), as :func:`runtime.assembly.assemble` keeps the lowered parts."""
        key = (id(pins), json.dumps([m.model_dump(mode="json") for m in self.measures], sort_keys=True, default=str),
               self.plant.model_dump_json())
        kept = _SIGNALS.get(key)
        if kept is not None and kept[0] is pins:  # the same pins object, not a new one at a reused id
            _SIGNALS.move_to_end(key)
            self._rows = dict(kept[2])
            return kept[1]
        fn = self._build_signals(pins)
        _SIGNALS[key] = (pins, fn, dict(self._rows))
        while len(_SIGNALS) > 12:
            _SIGNALS.popitem(last=False)
        return fn

    def _build_signals(self, pins: dict[str, Pin]) -> ca.Function:
        n, nm = len(self.coords), len(self.muscles)
        q, qd, qdd = ca.SX.sym("q", n), ca.SX.sym("qdot", n), ca.SX.sym("qddot", n)
        ms = ca.SX.sym("muscles", 2 * nm)
        x = SignalInputs(self.plant, Kinematics(self.plant, q, pins), q, qd, qdd, ms, self.muscles)
        rows: list[ca.SX] = []
        self._rows: dict[tuple, slice] = {}
        start = 0
        for kind, m, _ in self._bound:
            for key, expr in kind.signals(m, x).items():
                if key in self._rows:  # the same key is the same expression: build it once
                    continue
                rows.append(ca.vec(expr))
                self._rows[key] = slice(start, start + int(expr.numel()))
                start += int(expr.numel())
        out = ca.vertcat(*rows) if rows else ca.SX.zeros(1)
        fn = ca.Function("measure_signals", [q, qd, qdd, ms], [out])
        funcs, _ = compile_functions([fn])  # cached by content; the VM is 10-20x slower here
        return funcs["measure_signals"]

    def signals(self, tr: Trajectory) -> np.ndarray:
        """The signal rows for every sample, (rows, N)."""
        N = len(tr.time)
        if N == 0:
            return np.zeros((self._signals.size1_out(0), 0))
        dt = np.diff(tr.time)
        qdd = np.zeros_like(tr.qdot)
        if N > 1:
            qdd[:-1] = np.diff(tr.qdot, axis=0) / dt[:, None]
            qdd[-1] = qdd[-2]
        ms = np.empty((N, 2 * len(self.muscles)))
        ms[:, 0::2], ms[:, 1::2] = tr.activation, tr.fiber_length
        # rows of C-ordered (N, k) arrays are the columns of a column-major (k, N) matrix, which is
        # what the mapped function reads and writes through its buffer: no copies
        if self._mapped is None or self._mapped[0] != N:
            f = self._signals.map(N)
            self._mapped = (N, f)
        f = self._mapped[1]
        args = [np.ascontiguousarray(x, float) for x in (tr.q, tr.qdot, qdd, ms)]
        out = np.zeros((N, self._signals.size1_out(0)))
        buf, trigger = bind(f, args, (out,))  # buf holds the pointers while trigger runs
        trigger()
        return out.T

    # ---------------------------------------------------------------- evaluation
    def evaluate(self, tr: Trajectory) -> Evaluation:
        """Score a trajectory: every term and their sum.

        Parameters
        ----------
        tr
            The recorded run.

        Returns
        -------
        Evaluation
            The objective, every measure's term, and the time scored until (a measure may end
            the scoring early, as a mimic error over its limit does).
        """
        stop = len(tr.time)
        for kind, m, data in self._bound:
            k = kind.stop(m, data, self, tr)
            if k is not None:
                stop = min(stop, k + 1)
        if stop < len(tr.time):
            tr = tr.cut(stop)
        rows = self.signals(tr)
        sig = {key: rows[s] for key, s in self._rows.items()}  # views, no copies
        terms = []
        for kind, m, data in self._bound:
            value, details = kind.evaluate(m, data, self, tr, sig)
            if not math.isfinite(value):
                value = math.inf
            shifted = value + m.offset
            weighted = 0.0 if (m.threshold != 0 and shifted < m.threshold) else m.weight * shifted
            terms.append(MeasureResult(m.name or m.kind, m.kind, float(value), float(weighted), details))
        end = float(tr.time[-1]) if len(tr.time) else 0.0
        return Evaluation(float(sum(t.weighted for t in terms)), terms, end)


def _where(locate: Locate | None, *path: str | int) -> Location:
    return locate("measures", *path) if locate is not None else Location("<scenario>")


def check_measures(measures: list, plant: PlantSpec, base: Path, where: Locate | None = None) -> list[Diagnostic]:
    """Check the scenario's measures against the plant.

    Parameters
    ----------
    measures
        The scenario's measure models.
    plant
        The plant they are scored on.
    base
        The scenario's folder (mimic references are relative to it).
    where
        Where a path of the scenario was written (:meth:`ScenarioSpec.where`), to locate the
        diagnostics; without it they name ``<scenario>``.

    Returns
    -------
    list[Diagnostic]
        Duplicate measure names, then per measure what its kind checks (names the plant lacks,
        body measures without a band, missing reference files), each located in the scenario file.
    """
    diags: list[Diagnostic] = []
    seen: dict[str, int] = {}
    for i, m in enumerate(measures):
        label = m.name or m.kind
        if label in seen:
            diags.append(Diagnostic("duplicate-name", f"two measures are named {label!r} (measures {seen[label]} and {i}): "
                                    "their terms would be reported as one", _where(where, i),
                                    "a unique name per measure (the default is the kind)"))
        seen.setdefault(label, i)
        kind = MEASURES.get(m.kind, _where(where, i), "measure kind")
        diags += kind.check(m, plant, Path(base), lambda *path, i=i: _where(where, i, *path))
    return diags


def read_sto_table(path: Path, where: Location) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Every column of an OpenSim .sto file (time first) as channel -> (time, values).

    Rotational coordinates in a file marked ``inDegrees=yes`` are not converted: mimic states
    in SCONE's own output are in radians.
    """
    from runtime.initial_state import read_sto_rows

    header, rows, _ = read_sto_rows(path, what="the reference trajectory")
    if not rows:
        raise SpecError([Diagnostic("bad-model", f"{path}: no data rows", where, "an OpenSim .sto table with rows")])
    if not header or header[0].lower() != "time":
        raise SpecError([Diagnostic("bad-model", f"{path}: the first column is not time", where,
                                    "an OpenSim .sto table with time first")])
    data = np.array(rows, float)
    return {h: (data[:, 0], data[:, j]) for j, h in enumerate(header) if j > 0}


def trajectory_of(run: object, network_muscles: list[str] | tuple[str, ...], plant_muscles: list[str] | tuple[str, ...],
                  duration: float) -> Trajectory:
    """A :class:`Trajectory` from a :class:`runtime.closed_loop.RunResult` (excitations put in
    the plant's muscle order)."""
    order = [list(network_muscles).index(m) for m in plant_muscles]
    complete = not (run.fell or run.failed) and len(run.time) > 0
    tr = Trajectory(run.time, run.q, run.qdot, run.grf, run.com, run.excitation[:, order], run.activation,
                    run.fiber_length, duration, complete)
    # a run that failed on a non-finite state may have recorded a few such rows before the check
    # caught it: score it up to its last finite row, as a run that stopped there
    finite = np.ones(len(run.time), bool)
    for arr in (tr.q, tr.qdot, tr.grf, tr.com, tr.excitation, tr.activation, tr.fiber_length):
        finite &= np.isfinite(arr).all(axis=1)
    if not finite.all():
        tr = tr.cut(int(np.argmin(finite)))
    return tr
