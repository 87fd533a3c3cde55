"""Batch forms for the imitation stage (Di Russo 2023 eq. 12): no plant integration.

Given a recorded sensor and event trajectory (from a replay of a reference gait), the network's
excitations are a function of the parameters alone, so the imitation objective
``J(p) = sum_t sum_m (e_target[m, t] - e[m, t; p])^2`` and its gradient can be computed in one
call: the step function is folded over the trajectory with ``mapaccum`` and differentiated in
reverse mode.
"""

from __future__ import annotations

import casadi as ca

from compiler.lower import LoweredNetwork


def rollout_function(lowered: LoweredNetwork, n_steps: int) -> ca.Function:
    """``network_rollout(x0, sensors[n_s x N], events[n_e x N], p) -> (X, excitation, probes)``.

    Column ``t`` of ``X`` is the state after step ``t``; ``p`` is shared by every step.
    """
    return lowered.step.mapaccum("network_rollout", n_steps, [0], [0])


def imitation_function(lowered: LoweredNetwork, n_steps: int) -> ca.Function:
    """``imitation(p, sensors, events, target) -> (J, dJdp, excitation)`` over ``n_steps`` steps.

    The initial state is ``network_init(p, sensors[:, 0])``.
    """
    lay = lowered.layout
    p = ca.MX.sym("p", len(lay.parameters))
    s = ca.MX.sym("sensors", len(lay.sensors), n_steps)
    e = ca.MX.sym("events", len(lay.events), n_steps)
    target = ca.MX.sym("target", len(lay.motors), n_steps)
    x0 = lowered.init(p, s[:, 0])
    _, exc, _ = rollout_function(lowered, n_steps)(x0, s, e, p)
    j = ca.sumsqr(target - exc)
    return ca.Function(
        "imitation", [p, s, e, target], [j, ca.gradient(j, p), exc],
        ["p", "sensors", "events", "target"], ["J", "dJdp", "excitation"],
    )
