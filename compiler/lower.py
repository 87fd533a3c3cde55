"""Lowering: a circuit becomes two named CasADi functions.

``network_step(x, sensors, events, p) -> (x_next, excitation, probes)`` advances the whole
network by one control step ``dt``; ``network_init(p, sensors) -> x0`` gives the state to start
from. ``p`` is the full parameter vector in parameter-table order, so one build serves every
evaluation of an optimizer. The vectors' layout is :class:`compiler.layout.NetworkLayout`.

Integration scheme (one step, inputs held over the step):

- neurons, ``tau dy/dt = -y + u``: the exact solution for an input held constant over the step,
  ``y' = a y + (1 - a) u`` with ``a = exp(-dt/tau)``. It is exact for a constant input (so the
  tests compare with ``I (1 - exp(-t/tau))`` to rounding), stable for any ``dt``, and costs one
  multiply-add; ``u`` is computed from every neuron's output at the start of the step;
- oscillator phases: one classical Runge-Kutta 4 step of eq. 6, then wrapped to [0, 2 pi); the
  CPG's reset event (a heel strike from the gait machine, or ``load_onset``: the leg load read
  from a delay line rising through its threshold) in the step sets the leg's phase to 0 (eq. 7); with more
  than two sides each oscillator is coupled to every other one;
- delays: shift registers in the state, one slot per control step, so the function is pure;
  an efferent delay (a muscle's ``efferent_delay``) is one more register per muscle, of its
  excitations, which starts at the least excitation (as if its motoneuron had been silent);
- drives: a clock in the state counts control steps (exact in floating point); a drive's value in
  a step is its schedule at the step's middle, ``t = (clock + 1/2) dt``, so that no rounding
  decides a boundary: a change at ``at`` takes effect in the first step that starts at or after
  it, and a pulse of width ``w`` lasts ``w / dt`` steps when both are whole numbers of steps.

Outputs: a motoneuron's output ``m = f(y')`` (after the step); for balance targets
``max(0, u_balance + m)`` (eq. 4) with SCONE's ``u_balance = KP (P0 - q) - KV dq`` on the
delayed pelvis tilt; plus the direct reflexes' outputs (SCONE's MuscleReflex, DofReflex and
feed-forward drives, gated by state and clamped each to its min and max); the excitation is
clamped to [0.01, 1].
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from compiler.expand import Circuit
from compiler.layout import NetworkLayout, make_layout
from netspec.models import SCHEDULE_FIELDS
from netspec.registry import ACTIVATIONS, OSCILLATORS, PATTERN_SHAPES, RECEPTORS

MIN_EXCITATION = 0.01
TWO_PI = 2.0 * math.pi


@dataclass(frozen=True)
class LoweredNetwork:
    """The CasADi functions of a circuit and the layout of their vectors."""

    name: str
    layout: NetworkLayout
    step: ca.Function
    init: ca.Function

    @property
    def dt(self) -> float:
        return self.layout.dt


def _wrap(phi: ca.SX) -> ca.SX:
    return phi - TWO_PI * ca.floor(phi / TWO_PI)


class _Lowering:
    """The symbols of one lowering and the parts of ``network_step`` built from them, one per method."""

    def __init__(self, circuit: Circuit, dt: float) -> None:
        self.lay = lay = make_layout(circuit, dt)
        self.g, self.dt = circuit.graph, dt
        self.x = ca.SX.sym("x", lay.n_x)
        self.s = ca.SX.sym("sensors", len(lay.sensors))
        self.e = ca.SX.sym("events", len(lay.events))
        self.p = ca.SX.sym("p", len(lay.parameters))
        self.pidx = {n: i for i, n in enumerate(lay.parameters)}

    def param(self, name: str) -> ca.SX:
        return self.p[self.pidx[name]]

    def delayed(self, channel: int, line: int) -> ca.SX:
        """Sensor ``channel`` as its delay line (``line``, -1 for none) serves it this step."""
        if line < 0:
            return self.s[channel]
        d = self.lay.delay_lines[line]
        return self.x[d.start + d.length - 1]

    def gate(self, side: str, states: tuple[str, ...] | list[str]) -> ca.SX | float:
        if not states:
            return 1.0  # conducts when the leg is in any of the states (flags are 0 or 1)
        return ca.fmin(1.0, ca.sum1(ca.vertcat(*[self.e[self.lay.event_index(side, st)] for st in states])))

    def schedule(self, d: dict) -> ca.SX:
        """A drive's value over the step: its schedule at the step's middle, ``t = (clock + 1/2) dt``."""
        t = (self.x[self.lay.clock_index] + 0.5) * self.dt
        v = dict(zip(SCHEDULE_FIELDS[d["schedule"]], (self.param(n) for n in d["schedule_parameters"]), strict=True))
        kind = d["schedule"]
        if kind == "constant":
            return v["value"]
        if kind == "step":
            return ca.if_else(t >= v["at"], v["final"], v["initial"])
        if kind == "ramp":
            frac = ca.fmin(1.0, ca.fmax(0.0, (t - v["start"]) / (v["stop"] - v["start"])))
            return v["initial"] + (v["final"] - v["initial"]) * frac
        assert kind == "pulses", kind
        on = ca.logic_and(ca.logic_and(t >= v["start"], t < v["stop"]), ca.fmod(t - v["start"], v["period"]) < v["width"])
        return v["baseline"] + v["amplitude"] * on

    def outputs(self) -> dict[str, ca.SX]:
        """Every neuron's, pattern's and drive's output at the start of the step."""
        lay, g, x = self.lay, self.g, self.x
        out: dict[str, ca.SX] = {n: ACTIVATIONS[g.nodes[n]["activation"]].fn(x[i], ca) for i, n in enumerate(lay.neurons)}
        for n in lay.drives:
            out[n] = self.schedule(g.nodes[n])
        for n, d in g.nodes(data=True):
            if d["kind"] == "pattern":
                (rg,) = [u for u in g.predecessors(n) if g.nodes[u]["kind"] == "rhythm"]
                shape = PATTERN_SHAPES[d["shape"]]
                value = shape.fn(_wrap(x[lay.phase_index(rg)]) / TWO_PI, d["mean"], d["half_width"], d["periodic"], ca)
                out[n] = ACTIVATIONS[d["activation"]].fn(value, ca)
        return out

    def reflex(self, key: str, d: dict) -> ca.SX:
        """A direct reflex's output (SCONE's MuscleReflex, DofReflex or feed-forward), clamped, ungated."""
        total = self.param(d["constant"]) if d["constant"] else ca.SX(0)
        for (ch, line), rt in zip(self.lay.reflex_input[key], d["terms"], strict=True):
            ofs = self.param(rt.offset) if isinstance(rt.offset, str) else rt.offset
            term = self.param(rt.gain) * (self.delayed(ch, line) - ofs) * rt.sign  # MuscleReflex K (s - s0), DofReflex K (s0 - s)
            total = total + (term if rt.allow_negative else ca.fmax(term, 0.0))
        lo, hi = d["clamp"]
        if lo is not None:
            total = ca.fmax(total, lo)
        if hi is not None:
            total = ca.fmin(total, hi)
        return total

    def balance(self, d: dict, src: str) -> ca.SX:
        """The stance-gated pelvis PD on the delayed tilt (SCONE's DofReflex), gain included."""
        assert self.lay.balance_input is not None
        (a_ch, a_line), (r_ch, r_line) = self.lay.balance_input
        p0, kp, kv = (self.param(n) for n in d["parameters"])
        pd = kp * (p0 - self.delayed(a_ch, a_line)) - kv * self.delayed(r_ch, r_line)
        return d["gain"] * self.gate(self.g.nodes[src]["side"], self.g.nodes[src]["gate"].split(",")) * pd

    def inputs(self, out: dict[str, ca.SX]) -> _Inputs:
        """Each neuron's input, and the motoneurons' CPG, reflex, balance and direct parts."""
        lay, g = self.lay, self.g
        u: dict[str, ca.SX] = {n: ca.SX(0) for n in lay.neurons}
        for n, (ch, line) in lay.sensor_input.items():
            d = g.nodes[n]
            u[n] = RECEPTORS[d["receptor"]].fn(self.delayed(ch, line), ca)
            if d["offset_parameter"]:
                u[n] = u[n] + self.param(d["offset_parameter"])
        motors = set(lay.motors)
        res = _Inputs(u, {m: ca.SX(0) for m in lay.motors}, {m: ca.SX(0) for m in lay.motors},
                      {m: ca.SX(0) for m in lay.motors}, set(), {}, {m: ca.SX(0) for m in lay.motors})
        for src, dst, key, d in g.edges(keys=True, data=True):
            action = d["action"]
            if action == "reflex":
                term = d["gain"] * self.gate(g.nodes[dst]["side"], d["states"]) * self.reflex(key, d)
                res.direct[dst] = res.direct.get(dst, ca.SX(0)) + term
                probe = res.cpg if d["reflex_kind"] == "feedforward" else res.bal if d["reflex_kind"] == "dof" else res.ref
                probe[dst] = probe[dst] + term
            elif action in ("excite", "inhibit", "signed", "pattern"):
                term = d["gain"] * self.param(d["parameter"]) * self.gate(g.nodes[dst]["side"], d["states"]) * out[src]
                u[dst] = u[dst] + term
                if dst in motors:
                    part = res.cpg if action == "pattern" else res.drv if g.nodes[src]["kind"] == "drive" else res.ref
                    part[dst] = part[dst] + term
            elif action == "balance":
                res.bal[dst] = res.bal[dst] + self.balance(d, src)
                res.balance_targets.add(dst)
        return res

    def neurons(self, u: dict[str, ca.SX]) -> list[ca.SX]:
        """The neurons' states after the step: the exact step of ``tau dy/dt = -y + u`` for ``u`` held."""
        out = []
        for i, n in enumerate(self.lay.neurons):
            a = math.exp(-self.dt / self.g.nodes[n]["tau"])
            out.append(a * self.x[i] + (1.0 - a) * u[n])
        return out

    def phases(self) -> dict[int, ca.SX]:
        """The oscillators' phases after the step (one RK4 step, wrapped, reset by the CPG's event)."""
        lay, g, dt, x = self.lay, self.g, self.dt, self.x
        phase = {r: x[lay.phase_index(r)] for r in lay.rhythms}
        models = {r: OSCILLATORS.get(g.nodes[r]["oscillator"], None, "cpg.oscillator") for r in lay.rhythms}

        omega = {}
        for r in lay.rhythms:  # omega, plus the frequency drive (held over the step)
            omega[r] = self.param(g.nodes[r]["omega_parameter"])
            for u, _, d in g.in_edges(r, data=True):
                if d["action"] == "frequency":
                    omega[r] = omega[r] + d["gain"] * self.param(d["parameter"]) * self.schedule(g.nodes[u])

        def f(phis: dict[str, ca.SX]) -> dict[str, ca.SX]:
            rates = {}
            for r in lay.rhythms:
                d = g.nodes[r]
                others = [phis[o] for o in g.successors(r) if g.nodes[o]["kind"] == "rhythm"]
                rates[r] = models[r].rate(phis[r], others, omega[r], d["coupling"], ca)
            return rates

        k1 = f(phase)
        k2 = f({r: phase[r] + 0.5 * dt * k1[r] for r in lay.rhythms})
        k3 = f({r: phase[r] + 0.5 * dt * k2[r] for r in lay.rhythms})
        k4 = f({r: phase[r] + dt * k3[r] for r in lay.rhythms})
        nxt = {}
        for r in lay.rhythms:
            advanced = _wrap(phase[r] + dt / 6.0 * (k1[r] + 2 * k2[r] + 2 * k3[r] + k4[r]))
            reset = g.nodes[r]["reset"]
            if reset == "load_onset":
                advanced = ca.if_else(self.load_onset(r), 0.0, advanced)
            elif reset:
                event = self.e[lay.event_index(g.nodes[r]["side"], reset)]
                advanced = ca.if_else(event > 0.5, 0.0, advanced)
            nxt[lay.phase_index(r)] = advanced
        return nxt

    def load_onset(self, rhythm: str) -> ca.SX:
        """1 when the leg load, ``reset_delay`` late, has just risen through ``reset_threshold``."""
        ch, line = self.lay.reset_input[rhythm]
        d = self.lay.delay_lines[line]
        now = self.s[ch] if d.length == 1 else self.x[d.start + d.length - 2]  # load(t - delay)
        before = self.x[d.start + d.length - 1]  # load(t - delay - dt)
        th = self.g.nodes[rhythm]["reset_threshold"]
        return ca.logic_and(now > th, before <= th)

    def excitation(self, y_next: dict[str, ca.SX], inp: _Inputs) -> list[ca.SX]:
        """The motoneurons' outputs after the step, plus balance (eq. 4) and direct reflexes, clamped."""
        excitation = []
        for m in self.lay.motors:
            out_m = ACTIVATIONS[self.g.nodes[m]["activation"]].fn(y_next[m], ca)
            if m in inp.balance_targets:
                out_m = ca.fmax(0.0, inp.bal[m] + out_m)
            if m in inp.direct:  # SCONE adds every controller's output to the actuator's input
                out_m = out_m + inp.direct[m]
            excitation.append(ca.fmin(ca.fmax(out_m, MIN_EXCITATION), 1.0))
        return excitation

    def step(self) -> ca.Function:
        lay = self.lay
        inp = self.inputs(self.outputs())
        x_next: list[ca.SX] = self.neurons(inp.u) + [None] * (lay.n_x - len(lay.neurons))
        y_next = {n: x_next[i] for i, n in enumerate(lay.neurons)}
        for i, v in self.phases().items():
            x_next[i] = v
        for dl in lay.delay_lines:
            x_next[dl.start] = self.s[dl.channel]
            for k in range(1, dl.length):
                x_next[dl.start + k] = self.x[dl.start + k - 1]
        if lay.has_clock:
            x_next[lay.clock_index] = self.x[lay.clock_index] + 1.0
        excitation = self.excitation(y_next, inp)
        for dl in lay.efferent_lines:  # the muscle receives the excitation of dl.length steps ago
            x_next[dl.start] = excitation[dl.channel]
            for k in range(1, dl.length):
                x_next[dl.start + k] = self.x[dl.start + k - 1]
            excitation[dl.channel] = self.x[dl.start + dl.length - 1]
        blocks = {"cpg": inp.cpg, "reflex": inp.ref, "balance": inp.bal, "drive": inp.drv}
        probes = [blocks[k][m] for k in lay.probe_kinds for m in lay.motors]
        return ca.Function(
            "network_step",
            [self.x, self.s, self.e, self.p],
            [ca.vertcat(*x_next), ca.vertcat(*excitation), ca.vertcat(*probes)],
            ["x", "sensors", "events", "p"],
            ["x_next", "excitation", "probes"],
        )

    def init(self) -> ca.Function:
        lay, g, s = self.lay, self.g, self.s
        x0 = [ca.SX(0)] * lay.n_x
        for r in lay.rhythms:
            d = g.nodes[r]
            x0[lay.phase_index(r)] = _wrap(d["initial_phase"] + self.param(d["phase_offset_parameter"]))
        for dl in lay.delay_lines:  # as if each signal had held its initial value
            for k in range(dl.length):
                x0[dl.start + k] = s[dl.channel]
        for dl in lay.efferent_lines:  # as if the motoneurons had been silent: the least excitation
            for k in range(dl.length):
                x0[dl.start + k] = ca.SX(MIN_EXCITATION)
        return ca.Function("network_init", [self.p, s], [ca.vertcat(*x0)], ["p", "sensors"], ["x0"])


@dataclass
class _Inputs:
    """One step's neuron inputs and the parts of the motoneurons' drive (probed and summed)."""

    u: dict[str, ca.SX]
    cpg: dict[str, ca.SX]
    ref: dict[str, ca.SX]
    bal: dict[str, ca.SX]
    balance_targets: set[str]
    direct: dict[str, ca.SX]  # direct reflexes, added to the motoneuron's output
    drv: dict[str, ca.SX]  # the drives' part of the motoneurons' input


def lower(circuit: Circuit, dt: float = 0.001) -> LoweredNetwork:
    """Build ``network_step`` and ``network_init`` for ``circuit`` at control step ``dt`` (s)."""
    b = _Lowering(circuit, dt)
    return LoweredNetwork(circuit.name, b.lay, b.step(), b.init())
