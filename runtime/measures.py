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
"""

from __future__ import annotations

import fnmatch
import math
from dataclasses import dataclass, field
from pathlib import Path

import casadi as ca
import numpy as np

from compiler.build import compile_functions
from compiler.contact import limit_generalized_forces
from compiler.geometry import Kinematics, Pin, mtu_length
from compiler.muscle import Thelen
from netspec.errors import Diagnostic, Location, SpecError, allowed_list, did_you_mean
from netspec.plant import PlantSpec
from netspec.scenario import (
    Band,
    BodyMeasure,
    DofLimitMeasure,
    EffortMeasure,
    GaitMeasure,
    MimicMeasure,
)
from netspec.yamlpos import Positions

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


class Evaluator:
    """The scenario's measures over one plant; :meth:`evaluate` scores a trajectory."""

    def __init__(self, measures: list, plant: PlantSpec, pins: dict[str, Pin], base: Path,
                 positions: Positions | None = None, source: str = "<scenario>") -> None:
        self.measures = list(measures)
        self.plant = plant
        self.coords = list(plant.coordinates)
        self.muscles = list(plant.muscles)
        self.mass, self.weight = plant.mass, plant.weight
        self._pos, self._source, self._base = positions, source, Path(base)
        self._check()
        self._signals = self._signal_function(pins)
        self._mapped: tuple[int, ca.Function] | None = None
        self.references = {i: self._reference(base / m.file, i) for i, m in enumerate(self.measures)
                           if isinstance(m, MimicMeasure)}
        ms = [plant.muscles[m] for m in self.muscles]
        self._lopt = np.array([m.optimal_fiber_length for m in ms])
        self._vmax = np.array([m.max_contraction_velocity for m in ms])

    def _where(self, *path: str | int) -> Location:
        return _where(self._pos, self._source, *path)

    def _check(self) -> None:
        diags = check_measures(self.measures, self.plant, self._base, self._pos, self._source)
        if diags:
            raise SpecError(diags)

    # ---------------------------------------------------------------- signals
    def _signal_function(self, pins: dict[str, Pin]) -> ca.Function:
        n, nm = len(self.coords), len(self.muscles)
        q, qd, qdd = ca.SX.sym("q", n), ca.SX.sym("qdot", n), ca.SX.sym("qddot", n)
        ms = ca.SX.sym("muscles", 2 * nm)
        kin = Kinematics(self.plant, q, pins)
        rows: list[ca.SX] = []
        self._rows: dict[tuple, slice] = {}

        def add(key: tuple, expr: ca.SX) -> None:
            start = sum(int(r.numel()) for r in rows)
            rows.append(ca.vec(expr))
            self._rows[key] = slice(start, start + int(expr.numel()))

        for name in {b for m in self.measures if isinstance(m, GaitMeasure) for b in m.base_bodies}:
            add(("com_x", name), kin.frames[name].point(list(self.plant.bodies[name].com))[0])
        for i, m in enumerate(self.measures):
            if isinstance(m, BodyMeasure):
                p = kin.frames[m.body].point(list(m.point))
                jac = ca.jacobian(p, q)
                v = ca.mtimes(jac, qd)
                acc = ca.mtimes(jac, qdd) + ca.mtimes(ca.jacobian(v, q), qd)
                d = ca.DM(m.direction)
                add(("body", i), ca.vertcat(ca.dot(d, p), ca.dot(d, v), ca.dot(d, acc)))
        if any(isinstance(m, DofLimitMeasure) for m in self.measures):
            add(("limits",), limit_generalized_forces(self.plant, kin, qd))
        if any(isinstance(m, EffortMeasure) and m.measure_type == "uchida2016" for m in self.measures):
            per = []
            for k, name in enumerate(self.muscles):
                th = Thelen(self.plant.muscles[name])
                mm = th.m
                a, lce, lmt = ms[2 * k], ms[2 * k + 1], mtu_length(kin, name)
                lce_c, cos_phi, tl = th.kinematics(lce, lmt)
                lce_n = lce_c / mm.optimal_fiber_length
                f_active = mm.max_isometric_force * (th.fse(tl / mm.tendon_slack_length) / cos_phi - th.fpe(lce_n))
                per.append(ca.vertcat(lce_n, th.fal(lce_n), th.fiber_velocity(a, lce, lmt), f_active))
            add(("muscles",), ca.horzcat(*per))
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
        buf, trigger = f.buffer()
        for i, x in enumerate(args):
            buf.set_arg(i, memoryview(x))
        buf.set_res(0, memoryview(out))
        trigger()
        return out.T

    # ---------------------------------------------------------------- evaluation
    def evaluate(self, tr: Trajectory) -> Evaluation:
        """Score a trajectory: every term and their sum."""
        stop = len(tr.time)
        for i, m in enumerate(self.measures):  # a mimic error over its limit ends the scoring there
            if isinstance(m, MimicMeasure):
                k = self._mimic_errors(i, tr)[1]
                if k is not None:
                    stop = min(stop, k + 1)
        if stop < len(tr.time):
            tr = tr.cut(stop)
        sig = self.signals(tr)
        terms = []
        for i, m in enumerate(self.measures):
            if isinstance(m, GaitMeasure):
                value, details = self._gait(m, tr, sig)
            elif isinstance(m, EffortMeasure):
                value, details = self._effort(m, tr, sig)
            elif isinstance(m, DofLimitMeasure):
                value, details = self._dof_limit(m, tr, sig)
            elif isinstance(m, BodyMeasure):
                value, details = self._body(i, m, tr, sig)
            else:
                value, details = self._mimic(i, m, tr)
            if not math.isfinite(value):
                value = math.inf
            shifted = value + m.offset
            weighted = 0.0 if (m.threshold != 0 and shifted < m.threshold) else m.weight * shifted
            terms.append(MeasureResult(m.name or m.kind, m.kind, float(value), float(weighted), details))
        end = float(tr.time[-1]) if len(tr.time) else 0.0
        return Evaluation(float(sum(t.weighted for t in terms)), terms, end)

    def _gait(self, m: GaitMeasure, tr: Trajectory, sig: np.ndarray) -> tuple[float, dict]:
        """SCONE GaitMeasure: ``1 - sum(dt_i v_i) / (sum dt_i + time left)`` over the scored
        steps, where ``v_i = clamp(1 - |violation| / min_velocity, -1, 1)``."""
        N = len(tr.time)
        if N == 0:
            return 1.0, {"steps": 0}
        b0, b1 = (sig[self._rows[("com_x", b)]][0] for b in m.base_bodies)
        dist = np.sort(np.vstack([tr.com[:, 0], b0, b1]), axis=0)[:2].mean(axis=0)
        load = np.hypot(tr.grf[:, 0::2], tr.grf[:, 1::2]) / self.weight  # (N, 2): right, left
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

    def _effort(self, m: EffortMeasure, tr: Trajectory, sig: np.ndarray) -> tuple[float, dict]:
        """SCONE EffortMeasure: the rate's time average, or its integral per kg and metre."""
        if m.measure_type == "squared_activation":
            rate = np.sum(tr.activation ** 2, axis=1)
        elif m.measure_type == "cubed_activation":
            rate = np.sum(tr.activation ** 3, axis=1)
        else:
            nm = len(self.muscles)
            block = sig[self._rows[("muscles",)]].reshape(4, nm, -1, order="F")  # (quantity, muscle, N)
            lce_n, fal, v, f_active = (block[j].T for j in range(4))
            slow = np.array([self._slow_ratio(m, x) for x in self.muscles])
            mus = [self.plant.muscles[x] for x in self.muscles]
            mass = np.array([x.max_isometric_force / m.specific_tension * m.muscle_density * x.optimal_fiber_length for x in mus])
            e = np.clip(tr.excitation, 0.0, 1.0)
            per = uchida2016(e, tr.activation, lce_n, fal, v, f_active, self._lopt, self._vmax, mass, slow)
            rate = UCHIDA_BASAL * self.mass + per.sum(axis=1)
        total = trapezoid_total(tr.time, rate)
        if m.use_cost_of_transport:
            distance = max(m.min_distance, float(tr.com[-1, 0] - tr.com[0, 0])) if len(tr.time) else m.min_distance
            return total / (self.mass * distance), {"total": total, "distance": distance}
        return time_average(tr.time, rate), {"total": total}

    @staticmethod
    def _slow_ratio(m: EffortMeasure, muscle: str) -> float:
        hits = [r for pat, r in m.slow_twitch_ratios.items() if fnmatch.fnmatchcase(muscle, pat)]
        return hits[0] if hits else m.default_slow_twitch_ratio

    def _dof_limit(self, m: DofLimitMeasure, tr: Trajectory, sig: np.ndarray) -> tuple[float, dict]:
        """SCONE DofLimitMeasure: per coordinate the time average of its penalties, summed."""
        total, per = 0.0, {}
        for d in m.dofs:
            i = self.coords.index(d)
            pen = np.zeros(len(tr.time))
            if m.squared_force_penalty or m.abs_force_penalty:
                tau = sig[self._rows[("limits",)]][i]
                pen = pen + m.squared_force_penalty * tau ** 2 + m.abs_force_penalty * np.abs(tau)
            if m.squared_range_penalty or m.abs_range_penalty:
                scale = 180.0 / math.pi if self.plant.coordinates[d].motion == "rotational" else 1.0
                r = range_violation(tr.q[:, i] * scale, m.min_deg, m.max_deg)
                pen = pen + m.squared_range_penalty * r ** 2 + m.abs_range_penalty * np.abs(r)
            per[d] = time_average(tr.time, pen)
            total += per[d]
        return total, per

    def _body(self, i: int, m: BodyMeasure, tr: Trajectory, sig: np.ndarray) -> tuple[float, dict]:
        """SCONE BodyMeasure: the sum of the position, velocity and acceleration band penalties."""
        rows = sig[self._rows[("body", i)]]
        total, per = 0.0, {}
        for j, (label, band) in enumerate((("position", m.position), ("velocity", m.velocity), ("acceleration", m.acceleration))):
            if band is not None:
                per[label] = band_penalty(tr.time, rows[j], band)
                total += per[label]
        return total, per

    # ---------------------------------------------------------------- mimic
    def _reference(self, path: Path, i: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
        """Channel name -> (time, values) of a reference trajectory."""
        where = self._where(i, "file")
        if not path.exists():
            raise SpecError([Diagnostic("io-error", f"no reference trajectory {path}", where, "a trajectories.npz or .sto file")])
        if path.suffix == ".npz":
            try:
                z = np.load(path)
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
            except (KeyError, ValueError, OSError) as exc:
                raise SpecError([Diagnostic("bad-parameter-file", f"{path} is not a trajectories.npz of netspec simulate: {exc}",
                                            where, "time, q, qdot, activation, excitation and their names")]) from None
        else:
            out = read_sto_table(path, where)
        m: MimicMeasure = self.measures[i]
        chosen = {k: v for k, v in out.items()
                  if any(fnmatch.fnmatchcase(k, p) for p in m.include) and not any(fnmatch.fnmatchcase(k, p) for p in m.exclude)}
        known = set(self.coords) | {f"{c}_u" for c in self.coords} | {
            f"{x}.{s}" for x in self.muscles for s in ("activation", "fiber_length", "excitation")}
        chosen = {k: v for k, v in chosen.items() if k in known}
        if not chosen:
            raise SpecError([Diagnostic("bad-value", f"no channel of {path.name} matches include {m.include} "
                                        f"and the plant's states", self._where(i, "include"),
                                        "<coordinate>, <coordinate>_u, <muscle>.activation|fiber_length|excitation")])
        return chosen

    def _channel(self, name: str, tr: Trajectory) -> np.ndarray:
        if name.endswith("_u") and name[:-2] in self.coords:
            return tr.qdot[:, self.coords.index(name[:-2])]
        if name in self.coords:
            return tr.q[:, self.coords.index(name)]
        muscle, _, what = name.rpartition(".")
        arr = {"activation": tr.activation, "fiber_length": tr.fiber_length, "excitation": tr.excitation}[what]
        return arr[:, self.muscles.index(muscle)]

    def _mimic_errors(self, i: int, tr: Trajectory) -> tuple[np.ndarray, int | None]:
        """Per-sample error (mean over channels of the squared difference), and the sample at
        which the measure ends the scoring (None: it does not)."""
        m: MimicMeasure = self.measures[i]
        ref = self.references[i]
        t_end = min(float(t[-1]) for t, _ in ref.values())
        inside = tr.time <= t_end
        err = np.zeros(int(inside.sum()))
        for name, (t, v) in ref.items():
            err += (self._channel(name, tr)[inside] - np.interp(tr.time[inside], t, v)) ** 2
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

    def _mimic(self, i: int, m: MimicMeasure, tr: Trajectory) -> tuple[float, dict]:
        """SCONE MimicMeasure: average error, plus ``peak_error_limit`` per second not scored."""
        err, _ = self._mimic_errors(i, tr)
        tt = tr.time[: len(err)]
        avg = time_average(tt, err) if len(err) else 0.0
        ref_end = min(float(t[-1]) for t, _ in self.references[i].values())
        end = float(tr.time[-1]) if len(tr.time) else 0.0
        left = 0.0 if tr.complete else max(0.0, min(tr.duration, ref_end) - end)
        return avg + m.peak_error_limit * left, {"error": avg, "time_left": left, "channels": len(self.references[i])}


def _where(positions: Positions | None, source: str, *path: str | int) -> Location:
    loc = positions.lookup(("measures", *path)) if positions is not None else None
    return loc or Location(source)


def check_measures(measures: list, plant: PlantSpec, base: Path, positions: Positions | None = None,
                   source: str = "<scenario>") -> list[Diagnostic]:
    """Names in the measures that the plant lacks (bodies, coordinates, muscle patterns), and
    body measures without a band, each located in the scenario file."""
    diags: list[Diagnostic] = []
    coords, muscles = list(plant.coordinates), list(plant.muscles)

    def need(name: str, known: list[str], code: str, what: str, *path: str | int) -> None:
        if name not in known:
            diags.append(Diagnostic(code, f"unknown {what} {name!r}{did_you_mean(name, known)}",
                                    _where(positions, source, *path), allowed_list(known)))

    bodies = [b for b in plant.bodies if b != "ground"]
    seen: dict[str, int] = {}
    for i, m in enumerate(measures):
        label = m.name or m.kind
        if label in seen:
            diags.append(Diagnostic("duplicate-name", f"two measures are named {label!r} (measures {seen[label]} and {i}): "
                                    "their terms would be reported as one", _where(positions, source, i),
                                    "a unique name per measure (the default is the kind)"))
        seen.setdefault(label, i)
        if isinstance(m, GaitMeasure):
            for j, b in enumerate(m.base_bodies):
                need(b, bodies, "unknown-body", "body", i, "base_bodies", j)
        elif isinstance(m, BodyMeasure):
            need(m.body, bodies, "unknown-body", "body", i, "body")
            if not (m.position or m.velocity or m.acceleration):
                diags.append(Diagnostic("bad-value", "a body measure needs a position, velocity or acceleration band",
                                        _where(positions, source, i), "position, velocity, acceleration"))
        elif isinstance(m, DofLimitMeasure):
            for j, d in enumerate(m.dofs):
                need(d, coords, "unknown-coordinate", "coordinate", i, "dofs", j)
        elif isinstance(m, EffortMeasure):
            for x in muscles:
                hits = [p for p in m.slow_twitch_ratios if fnmatch.fnmatchcase(x, p)]
                if len(hits) > 1:  # SCONE refuses this too
                    diags.append(Diagnostic("bad-value", f"the muscle {x!r} matches several slow-twitch patterns: {hits}",
                                            _where(positions, source, i, "slow_twitch_ratios", hits[1]), "one pattern per muscle"))
            for pattern in m.slow_twitch_ratios:
                if not any(fnmatch.fnmatchcase(x, pattern) for x in muscles):
                    diags.append(Diagnostic("unknown-muscle", f"the pattern {pattern!r} matches no muscle of the plant",
                                            _where(positions, source, i, "slow_twitch_ratios", pattern), allowed_list(muscles)))
        elif isinstance(m, MimicMeasure):
            if not (base / m.file).exists():
                diags.append(Diagnostic("io-error", f"no reference trajectory {m.file}", _where(positions, source, i, "file"),
                                        "a trajectories.npz of netspec simulate or an OpenSim .sto, relative to the scenario"))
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
