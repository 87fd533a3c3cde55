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
  CPG's reset event (a heel strike) in the step sets the leg's phase to 0 (eq. 7); with more
  than two sides each oscillator is coupled to every other one;
- delays: shift registers in the state, one slot per control step, so the function is pure.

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


def lower(circuit: Circuit, dt: float = 0.001) -> LoweredNetwork:
    """Build ``network_step`` and ``network_init`` for ``circuit`` at control step ``dt`` (s)."""
    lay = make_layout(circuit, dt)
    g = circuit.graph
    x = ca.SX.sym("x", lay.n_x)
    s = ca.SX.sym("sensors", len(lay.sensors))
    e = ca.SX.sym("events", len(lay.events))
    p = ca.SX.sym("p", len(lay.parameters))
    pidx = {n: i for i, n in enumerate(lay.parameters)}

    def delayed(channel: int, line: int) -> ca.SX:
        if line < 0:
            return s[channel]
        d = lay.delay_lines[line]
        return x[d.start + d.length - 1]

    def gate(side: str, states: tuple[str, ...] | list[str]) -> ca.SX | float:
        if not states:
            return 1.0  # conducts when the leg is in any of the states (flags are 0 or 1)
        return ca.fmin(1.0, ca.sum1(ca.vertcat(*[e[lay.event_index(side, st)] for st in states])))

    y = {n: x[i] for i, n in enumerate(lay.neurons)}
    out: dict[str, ca.SX] = {n: ACTIVATIONS[g.nodes[n]["activation"]].fn(y[n], ca) for n in lay.neurons}
    phase = {r: x[lay.phase_index(r)] for r in lay.rhythms}
    for n, d in g.nodes(data=True):
        if d["kind"] == "pattern":
            (rg,) = [u for u in g.predecessors(n) if g.nodes[u]["kind"] == "rhythm"]
            shape = PATTERN_SHAPES[d["shape"]]
            value = shape.fn(_wrap(phase[rg]) / TWO_PI, d["mean"], d["half_width"], d["periodic"], ca)
            out[n] = ACTIVATIONS[d["activation"]].fn(value, ca)

    u: dict[str, ca.SX] = {n: ca.SX(0) for n in lay.neurons}
    for n, (ch, line) in lay.sensor_input.items():
        d = g.nodes[n]
        u[n] = RECEPTORS[d["receptor"]].fn(delayed(ch, line), ca)
        if d["offset_parameter"]:
            u[n] = u[n] + p[pidx[d["offset_parameter"]]]
    motors = set(lay.motors)
    u_cpg = {m: ca.SX(0) for m in lay.motors}
    u_ref = {m: ca.SX(0) for m in lay.motors}
    u_bal = {m: ca.SX(0) for m in lay.motors}
    balance_targets: set[str] = set()
    u_direct: dict[str, ca.SX] = {}  # direct reflexes, added to the motoneuron's output
    for src, dst, key, d in g.edges(keys=True, data=True):
        action = d["action"]
        if action == "reflex":
            total = p[pidx[d["constant"]]] if d["constant"] else ca.SX(0)
            for (ch, line), rt in zip(lay.reflex_input[key], d["terms"], strict=True):
                ofs = p[pidx[rt.offset]] if isinstance(rt.offset, str) else rt.offset
                term = p[pidx[rt.gain]] * (delayed(ch, line) - ofs) * rt.sign  # MuscleReflex K (s - s0), DofReflex K (s0 - s)
                total = total + (term if rt.allow_negative else ca.fmax(term, 0.0))
            lo, hi = d["clamp"]
            if lo is not None:
                total = ca.fmax(total, lo)
            if hi is not None:
                total = ca.fmin(total, hi)
            term = d["gain"] * gate(g.nodes[dst]["side"], d["states"]) * total
            u_direct[dst] = u_direct.get(dst, ca.SX(0)) + term
            probe = u_cpg if d["reflex_kind"] == "feedforward" else u_bal if d["reflex_kind"] == "dof" else u_ref
            probe[dst] = probe[dst] + term
            continue
        if action in ("excite", "inhibit", "pattern"):
            w = d["gain"] * p[pidx[d["parameter"]]] * gate(g.nodes[dst]["side"], d["states"])
            term = w * out[src]
            u[dst] = u[dst] + term
            if dst in motors:
                if action == "pattern":
                    u_cpg[dst] = u_cpg[dst] + term
                else:
                    u_ref[dst] = u_ref[dst] + term
        elif action == "balance":
            assert lay.balance_input is not None
            (a_ch, a_line), (r_ch, r_line) = lay.balance_input
            p0, kp, kv = (p[pidx[n]] for n in d["parameters"])
            pd = kp * (p0 - delayed(a_ch, a_line)) - kv * delayed(r_ch, r_line)  # SCONE's DofReflex
            u_bal[dst] = u_bal[dst] + d["gain"] * gate(g.nodes[src]["side"], g.nodes[src]["gate"].split(",")) * pd
            balance_targets.add(dst)

    x_next = [None] * lay.n_x
    for i, n in enumerate(lay.neurons):
        a = math.exp(-dt / g.nodes[n]["tau"])
        x_next[i] = a * y[n] + (1.0 - a) * u[n]
    y_next = {n: x_next[i] for i, n in enumerate(lay.neurons)}

    models = {r: OSCILLATORS.get(g.nodes[r]["oscillator"], None, "cpg.oscillator") for r in lay.rhythms}

    def f(phis: dict[str, ca.SX]) -> dict[str, ca.SX]:
        rates = {}
        for r in lay.rhythms:
            d = g.nodes[r]
            others = [phis[o] for o in g.successors(r) if g.nodes[o]["kind"] == "rhythm"]
            rates[r] = models[r].rate(phis[r], others, p[pidx[d["omega_parameter"]]], d["coupling"], ca)
        return rates

    k1 = f(phase)
    k2 = f({r: phase[r] + 0.5 * dt * k1[r] for r in lay.rhythms})
    k3 = f({r: phase[r] + 0.5 * dt * k2[r] for r in lay.rhythms})
    k4 = f({r: phase[r] + dt * k3[r] for r in lay.rhythms})
    for r in lay.rhythms:
        advanced = _wrap(phase[r] + dt / 6.0 * (k1[r] + 2 * k2[r] + 2 * k3[r] + k4[r]))
        reset = g.nodes[r]["reset"]
        if reset:
            event = e[lay.event_index(g.nodes[r]["side"], reset)]
            x_next[lay.phase_index(r)] = ca.if_else(event > 0.5, 0.0, advanced)
        else:
            x_next[lay.phase_index(r)] = advanced
    for dl in lay.delay_lines:
        x_next[dl.start] = s[dl.channel]
        for k in range(1, dl.length):
            x_next[dl.start + k] = x[dl.start + k - 1]

    excitation = []
    for m in lay.motors:
        out_m = ACTIVATIONS[g.nodes[m]["activation"]].fn(y_next[m], ca)
        if m in balance_targets:
            out_m = ca.fmax(0.0, u_bal[m] + out_m)
        if m in u_direct:  # SCONE adds every controller's output to the actuator's input
            out_m = out_m + u_direct[m]
        excitation.append(ca.fmin(ca.fmax(out_m, MIN_EXCITATION), 1.0))
    probes = [u_cpg[m] for m in lay.motors] + [u_ref[m] for m in lay.motors] + [u_bal[m] for m in lay.motors]

    step = ca.Function(
        "network_step",
        [x, s, e, p],
        [ca.vertcat(*x_next), ca.vertcat(*excitation), ca.vertcat(*probes)],
        ["x", "sensors", "events", "p"],
        ["x_next", "excitation", "probes"],
    )

    x0 = [ca.SX(0)] * lay.n_x
    for r in lay.rhythms:
        d = g.nodes[r]
        x0[lay.phase_index(r)] = _wrap(d["initial_phase"] + p[pidx[d["phase_offset_parameter"]]])
    for dl in lay.delay_lines:  # as if each signal had held its initial value
        for k in range(dl.length):
            x0[dl.start + k] = s[dl.channel]
    init = ca.Function("network_init", [p, s], [ca.vertcat(*x0)], ["p", "sensors"], ["x0"])
    return LoweredNetwork(circuit.name, lay, step, init)
