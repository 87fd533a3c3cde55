"""A plain numpy implementation of the circuit semantics, for tests only.

Written from the circuit graph directly, not from the CasADi expressions, so that comparing the
two checks the lowering. Same vector layout (:mod:`compiler.layout`) and the same step scheme
as documented in :mod:`compiler.lower`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from compiler.expand import Circuit
from compiler.layout import NetworkLayout, make_layout
from compiler.schedules import schedule_value, step_time
from netspec.registry import ACTIVATIONS, OSCILLATORS, PATTERN_SHAPES, RECEPTORS, Oscillator

MIN_EXCITATION = 0.01
TWO_PI = 2.0 * math.pi


def pattern_value(shape: str, phase: float, mean: float, half_width: float, periodic: bool) -> float:
    """Eq. 8, written out here (not taken from the registry) for the known shapes."""
    if shape != "raised_cosine":
        return float(PATTERN_SHAPES[shape].fn(phase, mean, half_width, periodic, np))
    d = phase - mean
    if periodic:
        d = (d + 0.5) % 1.0 - 0.5
    if abs(d) > half_width:
        return 0.0
    return 0.5 * (1.0 + math.cos(math.pi * d / half_width))



@dataclass(frozen=True)
class _Rhythm:
    """One oscillator as the reference steps it (indices into x, p and the events)."""

    index: int
    omega: int
    coupling: float
    partners: list[int]
    reset: int  # event index, -1: none
    initial_phase: float
    phase_offset: int
    model: Oscillator
    onset: tuple[int, int, float] | None = None  # load_onset: (channel, delay line, threshold)
    frequency: tuple[tuple[int, int, float], ...] = ()  # frequency drives: (drive's index in lay.drives, weight, gain)

class ReferenceNetwork:
    """``init(p, sensors) -> x0`` and ``step(x, sensors, events, p) -> (x_next, excitation, probes)``."""

    def __init__(self, circuit: Circuit, dt: float = 0.001) -> None:
        self.layout: NetworkLayout = make_layout(circuit, dt)
        lay = self.layout
        g = circuit.graph
        self.g = g
        self.dt = dt
        self.n = len(lay.neurons)
        self.index = {n: i for i, n in enumerate(lay.neurons)}
        pidx = {n: i for i, n in enumerate(lay.parameters)}
        self.decay = np.array([math.exp(-dt / g.nodes[n]["tau"]) for n in lay.neurons])
        self.by_activation: dict[str, np.ndarray] = {}
        for i, n in enumerate(lay.neurons):
            self.by_activation.setdefault(g.nodes[n]["activation"], []).append(i)  # type: ignore[union-attr]
        self.by_activation = {k: np.array(v) for k, v in self.by_activation.items()}
        # pattern neurons, then drives, get indices after the neurons in the output vector
        self.patterns = [n for n, d in g.nodes(data=True) if d["kind"] == "pattern"]
        self.drives = [(g.nodes[n]["schedule"], [pidx[q] for q in g.nodes[n]["schedule_parameters"]]) for n in lay.drives]
        out_index = dict(self.index)
        for k, n in enumerate(self.patterns):
            out_index[n] = self.n + k
        for k, n in enumerate(lay.drives):
            out_index[n] = self.n + len(self.patterns) + k
        self.pattern_rg = [next(u for u in g.predecessors(n) if g.nodes[u]["kind"] == "rhythm") for n in self.patterns]
        self.sensory = [
            (self.index[n], RECEPTORS[g.nodes[n]["receptor"]].fn, ch, line,
             pidx[g.nodes[n]["offset_parameter"]] if g.nodes[n]["offset_parameter"] else -1)
            for n, (ch, line) in lay.sensor_input.items()
        ]
        motors = {m: k for k, m in enumerate(lay.motors)}
        self.motor_index = motors
        src, dst, par, gain, gates, kind, mot = [], [], [], [], [], [], []
        self.balance = []
        self.reflexes = []  # direct reflexes: (motor, probe block, gain, gate events, C0, terms, lo, hi)
        for u, v, key, d in g.edges(keys=True, data=True):
            side = g.nodes[v]["side"]
            if d["action"] == "reflex":
                terms = [(ch, line, pidx[t.gain], pidx[t.offset] if isinstance(t.offset, str) else None, t.offset,
                          t.allow_negative, t.sign)
                         for (ch, line), t in zip(lay.reflex_input[key], d["terms"], strict=True)]
                block = {"feedforward": 0, "muscle": 1, "dof": 2}[d["reflex_kind"]]
                self.reflexes.append((motors[v], block, d["gain"], [lay.event_index(side, st) for st in d["states"]],
                                      pidx[d["constant"]] if d["constant"] else None, terms, *d["clamp"]))
                continue
            if d["action"] in ("excite", "inhibit", "signed", "pattern"):
                src.append(out_index[u])
                dst.append(self.index[v])
                par.append(pidx[d["parameter"]])
                gain.append(d["gain"])
                gates.append([lay.event_index(side, st) for st in d["states"]])
                kind.append(0 if d["action"] == "pattern" else 3 if g.nodes[u]["kind"] == "drive" else 1)
                mot.append(motors.get(v, -1))
            elif d["action"] == "balance":
                states = g.nodes[u]["gate"].split(",")
                self.balance.append((motors[v], [pidx[n] for n in d["parameters"]], d["gain"],
                                     [lay.event_index(g.nodes[u]["side"], st) for st in states]))
        self.e_src, self.e_dst, self.e_par = np.array(src, int), np.array(dst, int), np.array(par, int)
        self.e_gain, self.e_gates, self.e_kind, self.e_motor = np.array(gain), gates, np.array(kind), np.array(mot, int)
        self.rhythm = []
        for r in lay.rhythms:
            d = g.nodes[r]
            partners = [lay.phase_index(o) for o in g.successors(r) if g.nodes[o]["kind"] == "rhythm"]
            onset = (*lay.reset_input[r], d["reset_threshold"]) if d["reset"] == "load_onset" else None
            reset = lay.event_index(d["side"], d["reset"]) if d["reset"] and onset is None else -1
            freq = tuple((lay.drives.index(u), pidx[e["parameter"]], e["gain"]) for u, _, e in g.in_edges(r, data=True)
                         if e["action"] == "frequency")
            self.rhythm.append(_Rhythm(lay.phase_index(r), pidx[d["omega_parameter"]], d["coupling"], partners,
                                       reset, d["initial_phase"], pidx[d["phase_offset_parameter"]],
                                       OSCILLATORS.get(d["oscillator"], None, "cpg.oscillator"), onset, freq))
        self.balance_targets = {b[0] for b in self.balance}

    # -------------------------------------------------------------------------
    def delayed(self, x: np.ndarray, s: np.ndarray, channel: int, line: int) -> float:
        if line < 0:
            return float(s[channel])
        d = self.layout.delay_lines[line]
        return float(x[d.start + d.length - 1])

    def outputs(self, y: np.ndarray) -> np.ndarray:
        out = np.empty_like(y)
        for name, idx in self.by_activation.items():
            out[idx] = ACTIVATIONS[name].fn(y[idx], np)
        return out

    def init(self, p: np.ndarray, sensors: np.ndarray) -> np.ndarray:
        x = np.zeros(self.layout.n_x)
        for r in self.rhythm:
            x[r.index] = (r.initial_phase + p[r.phase_offset]) % TWO_PI
        for dl in self.layout.delay_lines:
            x[dl.start:dl.start + dl.length] = sensors[dl.channel]
        for dl in self.layout.efferent_lines:
            x[dl.start:dl.start + dl.length] = MIN_EXCITATION
        return x

    def step(self, x: np.ndarray, s: np.ndarray, e: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        lay, g, n = self.layout, self.g, self.n
        y = x[:n]
        out = np.concatenate([self.outputs(y), np.zeros(len(self.patterns) + len(self.drives))])
        for k, node in enumerate(self.patterns):
            d = g.nodes[node]
            phi = x[lay.phase_index(self.pattern_rg[k])] % TWO_PI / TWO_PI
            value = pattern_value(d["shape"], phi, d["mean"], d["half_width"], d["periodic"])
            out[n + k] = ACTIVATIONS[d["activation"]].fn(value, np)
        for k, (kind, idx) in enumerate(self.drives):
            out[n + len(self.patterns) + k] = schedule_value(kind, [float(p[i]) for i in idx],
                                                                  step_time(x[lay.clock_index], self.dt))
        u = np.zeros(n)
        for i, fn, ch, line, off in self.sensory:
            u[i] = fn(self.delayed(x, s, ch, line), np) + (p[off] if off >= 0 else 0.0)
        gate = np.array([min(1.0, sum(e[j] for j in gs)) if gs else 1.0 for gs in self.e_gates])
        terms = self.e_gain * p[self.e_par] * gate * out[self.e_src]
        np.add.at(u, self.e_dst, terms)
        m = len(lay.motors)
        u_cpg, u_ref, u_bal, u_drv = np.zeros(m), np.zeros(m), np.zeros(m), np.zeros(m)
        to_motor = self.e_motor >= 0
        for block, k in ((u_cpg, 0), (u_ref, 1), (u_drv, 3)):
            np.add.at(block, self.e_motor[to_motor & (self.e_kind == k)], terms[to_motor & (self.e_kind == k)])
        if self.balance:
            (a_ch, a_line), (r_ch, r_line) = lay.balance_input
            angle, rate = self.delayed(x, s, a_ch, a_line), self.delayed(x, s, r_ch, r_line)
            for k, (p0, kp, kv), gain, gates in self.balance:
                u_bal[k] += gain * min(1.0, sum(e[j] for j in gates)) * (p[kp] * (p[p0] - angle) - p[kv] * rate)
        u_dir = np.zeros(m)
        for k, block, gain, gates, c0, rterms, lo, hi in self.reflexes:
            total = p[c0] if c0 is not None else 0.0
            for ch, line, kg, ko, o, neg, sign in rterms:
                signal = self.delayed(x, s, ch, line)
                offset = p[ko] if ko is not None else o
                t = p[kg] * (signal - offset) if sign > 0 else p[kg] * (offset - signal)
                total += t if neg or t > 0 else 0.0
            total = total if lo is None else max(total, lo)
            total = total if hi is None else min(total, hi)
            term = gain * (min(1.0, sum(e[j] for j in gates)) if gates else 1.0) * total
            u_dir[k] += term
            (u_cpg, u_ref, u_bal)[block][k] += term
        x_next = np.empty_like(x)
        x_next[:n] = self.decay * y + (1.0 - self.decay) * u
        # oscillators: RK4 of eq. 6, wrapped, reset on heel strike
        idx = [r.index for r in self.rhythm]

        def rates(ph: dict[int, float]) -> dict[int, float]:
            return {r.index: r.model.rate(ph[r.index], [ph[o] for o in r.partners], omega[r.index], r.coupling, np)
                    for r in self.rhythm}

        first_drive = n + len(self.patterns)
        omega = {r.index: p[r.omega] + sum(gain * p[w] * out[first_drive + k] for k, w, gain in r.frequency)
                 for r in self.rhythm}

        ph0 = {ix: float(x[ix]) for ix in idx}
        k1 = rates(ph0)
        k2 = rates({i: ph0[i] + 0.5 * self.dt * k1[i] for i in idx})
        k3 = rates({i: ph0[i] + 0.5 * self.dt * k2[i] for i in idx})
        k4 = rates({i: ph0[i] + self.dt * k3[i] for i in idx})
        for r in self.rhythm:
            ix, strike = r.index, r.reset
            new = ph0[ix] + self.dt / 6.0 * (k1[ix] + 2 * k2[ix] + 2 * k3[ix] + k4[ix])
            hit = strike >= 0 and e[strike] > 0.5
            if r.onset is not None:  # the delayed leg load rising through the threshold (see lower.py)
                ch, line, th = r.onset
                dl = lay.delay_lines[line]
                now = s[ch] if dl.length == 1 else x[dl.start + dl.length - 2]
                hit = now > th and x[dl.start + dl.length - 1] <= th
            x_next[ix] = 0.0 if hit else new - TWO_PI * math.floor(new / TWO_PI)
        for dl in lay.delay_lines:
            x_next[dl.start] = s[dl.channel]
            x_next[dl.start + 1:dl.start + dl.length] = x[dl.start:dl.start + dl.length - 1]
        if lay.has_clock:
            x_next[lay.clock_index] = x[lay.clock_index] + 1.0
        y_next = x_next[:n]
        exc = np.empty(m)
        for k, mn in enumerate(lay.motors):
            o = ACTIVATIONS[g.nodes[mn]["activation"]].fn(y_next[self.index[mn]], np)
            if k in self.balance_targets:
                o = max(0.0, u_bal[k] + o)
            if any(r[0] == k for r in self.reflexes):
                o = o + u_dir[k]
            exc[k] = min(max(o, MIN_EXCITATION), 1.0)
        for dl in lay.efferent_lines:  # the muscle receives the excitation of dl.length steps ago
            x_next[dl.start] = exc[dl.channel]
            x_next[dl.start + 1:dl.start + dl.length] = x[dl.start:dl.start + dl.length - 1]
            exc[dl.channel] = x[dl.start + dl.length - 1]
        blocks = {"cpg": u_cpg, "reflex": u_ref, "balance": u_bal, "drive": u_drv}
        return x_next, exc, np.concatenate([blocks[k] for k in lay.probe_kinds])
