"""Several candidates' blocks of control steps in one call: the compiled backend in vector lanes.

:class:`LaneBlock` is :meth:`~runtime.backends.compiled.CompiledBackend.run_block` for up to
``lanes`` candidates at once (the same scenario, each its own parameters, state, pushes and
noise): the control step's two SX functions (the head: network, sensors, plant step and first
skeleton update; and one later substep, called ``plant_substeps - 1`` times) written as lane
code (:mod:`compiler.lanes`), and the block's loop of :attr:`CompiledBackend.BLOCK` steps with
its records written in C beside them. Each lane's rows and end state are its candidate's
``run_block`` to the bit (``tests/test_lanes.py``), so :meth:`runtime.closed_loop.ClosedLoop.run_many`
gives every candidate the run :meth:`~runtime.closed_loop.ClosedLoop.run` gives it, in about
0.4 of the time per candidate (docs/plant.md).
"""

from __future__ import annotations

import ctypes
from pathlib import Path

import casadi as ca
import numpy as np

from compiler.build import compile_source
from compiler.lanes import lane_function, prelude
from compiler.plant.skeleton import coupled_substep, skeleton_substep, substep_length
from runtime.backends.compiled import BLOCK_RECORDS, HEAD_CARRIED, CompiledBackend, split_head
from runtime.backends.fused import INPUTS, OUTPUTS, closed_loop_function

#: the block's inputs and end state, in the C function's order
_STATE = ("q", "qdot", "x", "muscles", "prev")


def step_parts(asm: object) -> tuple[ca.Function, list[str], ca.Function | None, bool]:
    """``(head, head_out, follow, coupled)``: the split control step's head
    (:func:`~runtime.backends.compiled.split_head`), the names of its first outputs, the SX
    function of each later substep (``None`` at one substep) and whether it steps the muscles."""
    spec, lp = asm.spec, asm.lowered_plant
    fused = closed_loop_function(asm)
    mx_in = [ca.MX.sym(k, fused.step.size_in(i)) for i, k in enumerate(INPUTS)]
    head, head_out = split_head(asm, mx_in, dict(zip(OUTPUTS, fused.step(*mx_in), strict=True)))
    coupled = spec.muscle_forces == "substep"
    follow = None
    if spec.plant_substeps > 1:
        h = substep_length(lp, spec.dt, spec.plant_substeps, coupled)
        follow = coupled_substep(lp) if coupled else skeleton_substep(lp.plant, lp.pins, h)
    return head, head_out, follow, coupled


def block_source(head: ca.Function, head_out: list[str], follow: ca.Function | None, coupled: bool, follows: int,
                 lanes: int, steps: int, neurons: int) -> str:
    """C of ``compiled_block_lanes(in, out)``: ``steps`` control steps of ``lanes`` candidates.

    ``in``: the state (``q, qdot, x, muscles, stance_prev``), ``p``, then the perturbation and
    the noise of every step (``[step][element][lane]``); ``out``: the end state, then the rows of
    :data:`~runtime.backends.compiled.BLOCK_RECORDS` (``[step][element][lane]``); everything
    interleaved as :mod:`compiler.lanes` has it."""
    L = lanes
    n = {k: head.nnz_in(i) for i, k in enumerate(INPUTS)}
    n_out = {k: head.nnz_out(j) for j, k in enumerate(head_out)}
    nq, nx, nms, ns, nf, nn = n["q"], n["x"], n["muscles"], n["stance_prev"], n["perturbation"], n["noise"]
    recs = {"q": nq, "qdot": nq, "muscles": nms, "neurons": neurons, "stance": ns, "next_sum": 1, "x_sum": 1,
            **{k: n_out[k] for k in ("excitation", "probes", "grf", "com", "com_velocity")}}
    carried = {k: head.nnz_out(len(head_out) + 2 + i) for i, k in enumerate(HEAD_CARRIED)}
    c = [prelude(L), lane_function(head, "head_lanes", L)]
    if follow is not None:
        c.append(lane_function(follow, "substep_lanes", L))
    out_index = {k: 5 + i for i, k in enumerate(BLOCK_RECORDS)}
    row = {k: f"out[{out_index[k]}] + (size_t)k * {recs[k] * L}" for k in BLOCK_RECORDS}
    head_res = []
    for k in head_out:
        head_res.append({"x_next": "xn", "stance": "st"}.get(k, row.get(k, "0")))
    head_res += ["qa", "qda"] + [{"plant_excitation": "u", "tau_push": "push", "tau_held": "held",
                                  "muscles_next": "msa"}[k] for k in HEAD_CARRIED]

    def sums(target: str, parts: list[tuple[str, int]]) -> str:
        # each lane's sum in element order, as CasADi's sum1 adds (one vector of lanes at a time)
        loops = " ".join(f"{{ vd s = V_ZERO, e_; for (int e = 0; e < {size}; e++) {{ memcpy(&e_, {arr} + e * {L}, "
                         f"sizeof e_); s += e_; }} t = {'s' if i == 0 else 't + s'}; }}" for i, (arr, size) in enumerate(parts))
        return f"{{ vd t; {loops} memcpy({target}, &t, sizeof t); }}"

    follow_call = ""
    if follow is not None:
        if coupled:
            args, res = "qa, qda, msa, u, push", "qb, qdb, msb"
            swap = "SWAP(qa, qb); SWAP(qda, qdb); SWAP(msa, msb);"
        else:
            args, res = "qa, qda, held", "qb, qdb"
            swap = "SWAP(qa, qb); SWAP(qda, qdb);"
        follow_call = (f"for (int s = 0; s < {follows}; s++) {{ const double* fa[] = {{{args}}}; "
                       f"double* fr[] = {{{res}}}; substep_lanes(fa, fr); {swap} }}")
    c.append(f"""
#include <stddef.h>
#define SWAP(a, b) do {{ double* t_ = a; a = b; b = t_; }} while (0)
void compiled_block_lanes(const double* const* in, double* const* out) {{
  double q[{nq * L}], qd[{nq * L}], x[{nx * L}], ms[{nms * L}], prev[{ns * L}], xn[{nx * L}], st[{ns * L}];
  double qa_[{nq * L}], qda_[{nq * L}], qb_[{nq * L}], qdb_[{nq * L}], msa_[{nms * L}], msb_[{nms * L}];
  double u[{carried['plant_excitation'] * L}], push[{carried['tau_push'] * L}], held[{carried['tau_held'] * L}];
  double *qa = qa_, *qda = qda_, *qb = qb_, *qdb = qdb_, *msa = msa_, *msb = msb_;
  (void)qb; (void)qdb; (void)msb; (void)held; (void)push; (void)u;
  memcpy(q, in[0], sizeof q); memcpy(qd, in[1], sizeof qd); memcpy(x, in[2], sizeof x);
  memcpy(ms, in[3], sizeof ms); memcpy(prev, in[4], sizeof prev);
  for (int k = 0; k < {steps}; k++) {{
    memcpy({row['q']}, q, sizeof q); memcpy({row['qdot']}, qd, sizeof qd); memcpy({row['muscles']}, ms, sizeof ms);
    memcpy({row['neurons']}, x, sizeof(double) * {neurons * L});
    {{ double* xs = {row['x_sum']}; {sums('xs', [('x', nx)])} }}
    const double* ha[] = {{q, qd, x, ms, prev, in[5], in[6] + (size_t)k * {nf * L}, in[7] + (size_t)k * {nn * L}}};
    double* hr[] = {{{', '.join(head_res)}}};
    head_lanes(ha, hr);
    {follow_call}
    memcpy({row['stance']}, st, sizeof st);
    {{ double* ns_ = {row['next_sum']}; {sums('ns_', [('qa', nq), ('qda', nq), ('msa', nms), ('xn', nx)])} }}
    memcpy(q, qa, sizeof q); memcpy(qd, qda, sizeof qd); memcpy(ms, msa, sizeof ms);
    memcpy(x, xn, sizeof x); memcpy(prev, st, sizeof prev);
  }}
  memcpy(out[0], q, sizeof q); memcpy(out[1], qd, sizeof qd); memcpy(out[2], x, sizeof x);
  memcpy(out[3], ms, sizeof ms); memcpy(out[4], prev, sizeof prev);
}}
""")
    return "".join(c)


class LaneBlock:
    """``run_block`` for up to :attr:`lanes` compiled backends of one assembly in one call."""

    def __init__(self, backend: CompiledBackend, lanes: int, cache: Path | None = None) -> None:
        if lanes < 1:
            raise ValueError(f"lanes must be 1 or more, not {lanes}")
        asm = backend.assembly
        self.lanes, K = lanes, backend.BLOCK

        def build() -> Path:
            head, head_out, follow, coupled = step_parts(asm)
            src = block_source(head, head_out, follow, coupled, asm.spec.plant_substeps - 1, lanes, K,
                               len(asm.layout.neurons))
            return compile_source("lanes", src, cache=cache)

        self.library = asm.derived(("lanes", lanes, K, str(cache)), build)
        self._lib = ctypes.CDLL(str(self.library))
        self._fn = self._lib.compiled_block_lanes
        self._fn.restype = None
        L = lanes
        sizes = {"q": backend.q.size, "qdot": backend.qdot.size, "x": backend.a["x"].size,
                 "muscles": backend.a["muscles"].size, "prev": backend.a["prev"].size}
        # interleaved arrays, element-major: [element, lane] (and [step, element, lane])
        self.state_in = {k: np.zeros((v, L)) for k, v in sizes.items()}
        self.p = np.zeros((backend.a["p"].size, L))
        self.force = np.zeros((K, backend.block_force.shape[1], L))
        self.noise = np.zeros((K, backend.block_noise.shape[1], L))
        self.state_out = {k: np.zeros((v, L)) for k, v in sizes.items()}
        self.rows = {k: np.zeros((K, backend.block_rows[k].shape[1], L)) for k in BLOCK_RECORDS}
        dp = ctypes.POINTER(ctypes.c_double)
        ins = [*(self.state_in[k] for k in _STATE), self.p, self.force, self.noise]
        outs = [*(self.state_out[k] for k in _STATE), *(self.rows[k] for k in BLOCK_RECORDS)]
        self._in = (dp * len(ins))(*[a.ctypes.data_as(dp) for a in ins])
        self._out = (dp * len(outs))(*[a.ctypes.data_as(dp) for a in outs])
        self._arrays = (ins, outs)  # the pointers above point into these: keep them alive

    def run(self, backends: list[CompiledBackend]) -> None:
        """One block for each of ``backends`` (at most :attr:`lanes`): afterwards each holds its
        rows in ``block_rows`` and its state at the block's end, as its own ``run_block`` leaves
        them. Unused lanes repeat the first backend's inputs."""
        if not 1 <= len(backends) <= self.lanes:
            raise ValueError(f"{len(backends)} backends for {self.lanes} lanes")
        for lane in range(self.lanes):
            be = backends[lane] if lane < len(backends) else backends[0]
            a = be.a
            for k, src in zip(_STATE, (be.q, be.qdot, a["x"], a["muscles"], a["prev"]), strict=True):
                self.state_in[k][:, lane] = src
            self.p[:, lane] = a["p"]
            self.force[:, :, lane] = be.block_force
            self.noise[:, :, lane] = be.block_noise
        self._fn(self._in, self._out)
        for lane, be in enumerate(backends):
            a = be.a
            for k, dst in zip(_STATE, (be.q, be.qdot, a["x"], a["muscles"], a["prev"]), strict=True):
                dst[:] = self.state_out[k][:, lane]
                be.block_end[k][:] = dst
            for k in BLOCK_RECORDS:
                be.block_rows[k][:] = self.rows[k][:, :, lane]
