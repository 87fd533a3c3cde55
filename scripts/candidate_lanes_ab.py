"""Several candidates' control steps side by side in vector registers, against one at a time.

    python scripts/candidate_lanes_ab.py [--lanes 4] [--calls 2000] [--repeats 9] [--json]

What it measures (issue 12, item 5: a vectorised step). The compiled backend's control step at
``dirusso2023_native``'s settings is CasADi's scalar code of two SX functions, the head (the
network, sensors, the plant step and the first skeleton update; 30k instructions) and one
later substep (24k) called three times. Branch-free SX code is the same list of operations for
every candidate of an optimization, only the numbers differ. This writes each function's
instruction list as C on gcc's vector types, one lane per candidate (``--lanes`` of them), every
operation the C expression CasADi generates for it applied lane-wise: the IEEE operations
(``+ - * /``, ``sqrt``, comparisons, negation, ``fabs``) give each lane exactly its scalar
result; ``exp``, ``sin``, ``cos``, ``pow`` and ``floor`` are called per lane; ``fmin``/``fmax``
are the comparisons the build uses (:mod:`compiler.lanes`). So each lane's
outputs are its candidate's scalar outputs to the bit, which the script checks on ``--lanes``
different walking states (the state after 2 s of ``spinall_good_ankle_perturbations.par``, each
lane's coordinates, speeds and parameters moved a little), chaining the head and the three
substeps as a control step does.

It then times a whole control step (head and three substeps) both ways in a C loop, the fastest
of ``--repeats`` rounds of ``--calls`` steps, built with the project's flags: CasADi's scalar
code for one candidate, the lanes for ``--lanes`` candidates at once, and prints the cost per
candidate-step of each: the lane code's own cost, without the block's records
(:class:`runtime.backends.lanes.LaneBlock`, which ``ClosedLoop.run_many`` uses; docs/plant.md).
"""

from __future__ import annotations

import argparse
import ctypes
import json
import math
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

import casadi as ca  # noqa: E402

import compiler.build as build  # noqa: E402
from compiler.lanes import lane_function, prelude  # noqa: E402

DRIVER = r"""
#include <time.h>
typedef long long casadi_int;
int compiled_head(const double** arg, double** res, casadi_int* iw, double* w, int mem);
int coupled_substep(const double** arg, double** res, casadi_int* iw, double* w, int mem);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
/* one control step: the head, then FOLLOW substeps; hin: the head's inputs, hout: its outputs
   (the last six: q1, qdot1, excitation, tau_push, tau_held, muscles), q/qd/ms: the end state */
#define STEP(HEAD, SUB, ...) do { \
  HEAD(hin, hout __VA_ARGS__); \
  const double* sa[5] = {hout[NH], hout[NH + 1], hout[NH + 5], hout[NH + 2], hout[NH + 3]}; \
  double* sr[3] = {q, qd, ms}; SUB(sa, sr __VA_ARGS__); \
  for (int s = 1; s < FOLLOW; s++) { const double* sb[5] = {q, qd, ms, hout[NH + 2], hout[NH + 3]}; \
    double* sc[3] = {q2, qd2, ms2}; SUB(sb, sc __VA_ARGS__); \
    memcpy(q, q2, sizeof(double) * NQ * LANES_OF); memcpy(qd, qd2, sizeof(double) * NQ * LANES_OF); \
    memcpy(ms, ms2, sizeof(double) * NMS * LANES_OF); } } while (0)
static double q2[NQ * LANES], qd2[NQ * LANES], ms2[NMS * LANES];
#define SCALAR , 0, w, 0
void scalar_step(const double** hin, double** hout, double* q, double* qd, double* ms, double* w) {
#define LANES_OF 1
  STEP(compiled_head, coupled_substep, SCALAR);
#undef LANES_OF
}
void lanes_step(const double* const* hin, double* const* hout, double* q, double* qd, double* ms) {
#define LANES_OF LANES
  STEP(head_lanes, substep_lanes);
#undef LANES_OF
}
double time_scalar(int n, const double** hin, double** hout, double* q, double* qd, double* ms, double* w) {
  double t0 = now(); for (int i = 0; i < n; i++) scalar_step(hin, hout, q, qd, ms, w); return (now() - t0) / n; }
double time_lanes(int n, const double* const* hin, double* const* hout, double* q, double* qd, double* ms) {
  double t0 = now(); for (int i = 0; i < n; i++) lanes_step(hin, hout, q, qd, ms); return (now() - t0) / n; }
"""


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--lanes", type=int, default=4)
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=9)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    for flag, value in (("--lanes", args.lanes), ("--calls", args.calls), ("--repeats", args.repeats)):
        if value < 1:
            print(f"{flag} {value}: error[value]: allowed: a whole number of 1 or more", file=sys.stderr)
            return 2
    if shutil.which("gcc") is None:
        print("gcc: error[missing-tool]: this measurement builds C; allowed: a machine with gcc", file=sys.stderr)
        return 2
    from flags_ab import walk

    from compiler.plant.skeleton import coupled_substep
    from runtime.backends.compiled import split_head
    from runtime.backends.fused import INPUTS, OUTPUTS, closed_loop_function

    loop, short = walk(build.DEFAULT_FLAGS, 2.0)  # the backend at the state after 2 s of walking
    asm, be = loop.assembly, loop.backend
    if asm.spec.muscle_forces != "substep" or asm.spec.plant_substeps < 2:
        print("scenario: error[value]: this measurement needs muscle_forces: substep and 2 or more plant substeps",
              file=sys.stderr)
        return 2
    fused = closed_loop_function(asm)
    mx_in = [ca.MX.sym(k, fused.step.size_in(i)) for i, k in enumerate(INPUTS)]
    head, head_out = split_head(asm, mx_in, dict(zip(OUTPUTS, fused.step(*mx_in), strict=True)))
    sub = coupled_substep(asm.lowered_plant)
    L, nq, nms = args.lanes, sub.nnz_in(0), sub.nnz_in(2)
    nh = len(head_out)
    a = be.a
    base = [be.q, be.qdot, a["x"], a["muscles"], a["prev"], a["p"], be.perturbation.reshape(-1), be.noise]
    rng = np.random.default_rng(3)
    lanes_in = []
    for lane in range(L):
        x = [np.array(v, dtype=float).copy() for v in base]
        if lane:
            x[0] += rng.normal(0, 2e-3, x[0].size)
            x[1] += rng.normal(0, 2e-2, x[1].size)
            x[5] *= 1 + rng.normal(0, 0.01, x[5].size)
        lanes_in.append(x)
    flags = [*build.configured_flags()]
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        gen = ca.CodeGenerator("scalar.c", {"with_header": False})
        gen.add(head)
        gen.add(sub)
        gen.generate(str(work) + "/")
        (work / "scalar.c").write_text(build.inline_helpers((work / "scalar.c").read_text()))
        defs = f"#define NH {nh}\n#define NQ {nq}\n#define NMS {nms}\n#define LANES {L}\n#define FOLLOW {asm.spec.plant_substeps - 1}\n"
        (work / "lanes.c").write_text(prelude(L) + lane_function(head, "head_lanes", L)
                                      + lane_function(sub, "substep_lanes", L) + defs + DRIVER)
        lib_path = work / "ab.so"
        res = subprocess.run(["gcc", *flags, "-shared", "-fPIC", str(work / "scalar.c"), str(work / "lanes.c"), "-o",
                              str(lib_path), "-lm"], capture_output=True, text=True)
        if res.returncode:
            print(res.stderr[-3000:], file=sys.stderr)
            return 1
        lib = ctypes.CDLL(str(lib_path))
        lib.time_scalar.restype = lib.time_lanes.restype = ctypes.c_double
        dp = ctypes.POINTER(ctypes.c_double)

        def ptrs(arrays: list[np.ndarray]) -> ctypes.Array:
            return (dp * len(arrays))(*[x.ctypes.data_as(dp) for x in arrays])

        # scalar: one lane at a time
        s_out = [np.zeros(head.nnz_out(j)) for j in range(head.n_out())]
        sq, sqd, sms = np.zeros(nq), np.zeros(nq), np.zeros(nms)
        w = np.zeros(max(head.sz_w(), sub.sz_w()) + 16)
        scalar_results = []
        for x in lanes_in:
            xin = [np.ascontiguousarray(v) for v in x]
            lib.scalar_step(ptrs(xin), ptrs(s_out), sq.ctypes.data_as(dp), sqd.ctypes.data_as(dp),
                            sms.ctypes.data_as(dp), w.ctypes.data_as(dp))
            scalar_results.append([o.copy() for o in s_out] + [sq.copy(), sqd.copy(), sms.copy()])
        # lanes: interleaved
        l_in = [np.ascontiguousarray(np.stack([x[i] for x in lanes_in], axis=1).reshape(-1)) for i in range(len(base))]
        l_out = [np.zeros(head.nnz_out(j) * L) for j in range(head.n_out())]
        lq, lqd, lms = np.zeros(nq * L), np.zeros(nq * L), np.zeros(nms * L)
        lib.lanes_step(ptrs(l_in), ptrs(l_out), lq.ctypes.data_as(dp), lqd.ctypes.data_as(dp), lms.ctypes.data_as(dp))
        lane_results = [[o.reshape(-1, L)[:, lane] for o in [*l_out, lq, lqd, lms]] for lane in range(L)]
        mismatched = sum(not np.array_equal(np.asarray(s).view(np.int64), np.asarray(v).view(np.int64))
                         for sr, lr in zip(scalar_results, lane_results, strict=True)
                         for s, v in zip(sr, lr, strict=True))
        finite = all(np.isfinite(s).all() for sr in scalar_results for s in sr)
        hin, hout = ptrs([np.ascontiguousarray(v) for v in lanes_in[0]]), ptrs(s_out)
        lin, lout = ptrs(l_in), ptrs(l_out)
        t_s, t_l = math.inf, math.inf
        for _ in range(args.repeats):  # interleaved rounds
            t_s = min(t_s, lib.time_scalar(args.calls, hin, hout, sq.ctypes.data_as(dp), sqd.ctypes.data_as(dp),
                                           sms.ctypes.data_as(dp), w.ctypes.data_as(dp)))
            t_l = min(t_l, lib.time_lanes(args.calls, lin, lout, lq.ctypes.data_as(dp), lqd.ctypes.data_as(dp),
                                          lms.ctypes.data_as(dp)))
    loop.close()
    us_s, us_l = t_s * 1e6, t_l * 1e6
    out = {"scenario": "dirusso2023_native.yaml", "walking_at_2s": not short.fell, "lanes": L,
           "instructions": {"head": head.n_instructions(), "substep": sub.n_instructions(),
                            "substeps_after_head": asm.spec.plant_substeps - 1},
           "outputs_checked": len(scalar_results) * len(scalar_results[0]), "outputs_not_equal_to_the_bit": mismatched,
           "outputs_finite": finite, "flags": flags,
           "us_per_step_scalar_one_candidate": round(us_s, 2), "us_per_step_lanes_all_candidates": round(us_l, 2),
           "us_per_candidate_step_lanes": round(us_l / L, 2), "throughput_gain": round(us_s * L / us_l, 2)}
    if args.json:
        print(json.dumps(out, indent=1))
    else:
        print(f"{L} lanes, {out['outputs_checked']} outputs checked: {mismatched} not equal to the bit")
        print(f"one control step: scalar {us_s:.2f} us for one candidate, lanes {us_l:.2f} us for {L} "
              f"({us_l / L:.2f} us a candidate; {us_s * L / us_l:.2f}x the throughput)")
    return 1 if mismatched or not finite else 0


if __name__ == "__main__":
    sys.exit(main())
