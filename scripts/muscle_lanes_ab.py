"""The muscles' step as lane code (one operation sequence, one SIMD lane per muscle) against
CasADi's scalar code, on a scenario's plant: equal to the bit, and how much faster.

    python scripts/muscle_lanes_ab.py [--scenario FILE] [--states 200] [--calls 20000] [--repeats 7] [--json]

What it measures (issue 12, the compiled backend). The muscles are most of the compiled control
step's arithmetic: at ``dirusso2023_native``'s settings each of the four skeleton substeps takes
two trapezoidal steps of all 18 Thelen muscles. CasADi writes that as one straight line of
scalar code per muscle. But the muscles' expression graphs differ only in their constants: each
muscle's step (:func:`compiler.plant.muscle.muscle_step` over one skeleton substep, then the
tendon force at its end, as :func:`compiler.plant.step.lower_plant` builds it) is an SX function,
and the muscles whose instruction lists are the same up to the constants form a group (on the
paper's plant: 12, 4 and 2 muscles). For each group this writes C in which every instruction of
that list is a loop over the group's muscles, the constants a table with one column per muscle,
so that gcc's vectorizer runs the muscles side by side in the processor's vector registers.

Each lane does what CasADi's code does for its muscle: the same operations on the same operands
in the same order, the C expressions CasADi generates (``fmin``, ``fmax``, ``exp``, ``sqrt``
called per lane, the others IEEE operations that are exact per lane whether vectorized or not)
and no reassociation (the build's ``-ffp-contract=off``), so the outputs are CasADi's to the
bit. The script checks that on ``--states`` random muscle states, then times both, each called
in a C loop (the fastest of ``--repeats`` rounds of ``--calls`` calls), built with the project's
flags (:func:`compiler.build.configured_flags`) and ``-O3`` for the vectorizer.

It is a measurement of a step not taken: the compiled backend still uses CasADi's scalar code
(docs/plant.md, "Where the compiled backend's time goes").
"""

from __future__ import annotations

import argparse
import ctypes
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import casadi as ca  # noqa: E402

from compiler.build import configured_flags  # noqa: E402
from compiler.plant.muscle import Thelen, muscle_step  # noqa: E402
from netspec.errors import SpecError  # noqa: E402

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"
INPUTS = ("a", "lce", "lmt", "vmt", "u")
BINARY = {ca.OP_ADD: "+", ca.OP_SUB: "-", ca.OP_MUL: "*", ca.OP_DIV: "/", ca.OP_LT: "<", ca.OP_LE: "<=",
          ca.OP_EQ: "==", ca.OP_NE: "!=", ca.OP_AND: "&&", ca.OP_OR: "||"}
CALLS = {ca.OP_EXP: "exp", ca.OP_LOG: "log", ca.OP_SQRT: "sqrt", ca.OP_FABS: "fabs", ca.OP_FMIN: "fmin",
         ca.OP_FMAX: "fmax", ca.OP_SIN: "sin", ca.OP_COS: "cos", ca.OP_TANH: "tanh"}


def muscle_function(th: Thelen, h: float, steps: int) -> ca.Function:
    """One muscle over one skeleton substep ``h``: ``(a, lce, lmt, vmt, u) -> [a', lce', F]``."""
    s = [ca.SX.sym(k) for k in INPUTS]
    a, lce = muscle_step(th, *s, h, steps)
    return ca.Function("muscle", s, [ca.vertcat(a, lce, th.tendon_force(lce, s[2] + s[3] * h))])


def structure(f: ca.Function) -> tuple:
    """The instruction list without its constants' values."""
    return tuple((f.instruction_id(k), tuple(f.instruction_input(k)), tuple(f.instruction_output(k)))
                 for k in range(f.n_instructions()))


def lane_code(name: str, funcs: list[ca.Function]) -> str:
    """C for ``name(in, out)``: ``in[i][lane]`` the i-th input of each muscle, ``out[j * L + lane]``
    its j-th output; every instruction of the group's shared list one loop over the lanes."""
    n, f0 = len(funcs), funcs[0]
    consts: list[list[float]] = []
    body = []
    loop = f"for (l = 0; l < {n}; l++) "
    for k, (op, ins, outs) in enumerate(structure(f0)):
        if op == ca.OP_INPUT:
            body.append(f"{loop}w[{outs[0]}][l] = in[{ins[0]}][l];")
        elif op == ca.OP_OUTPUT:
            body.append(f"{loop}out[{outs[1]} * {n} + l] = w[{ins[0]}][l];")
        elif op == ca.OP_CONST:
            consts.append([float(f.instruction_constant(k)) for f in funcs])
            body.append(f"{loop}w[{outs[0]}][l] = {name}_c[{len(consts) - 1}][l];")
        elif op in BINARY:
            body.append(f"{loop}w[{outs[0]}][l] = (w[{ins[0]}][l] {BINARY[op]} w[{ins[1]}][l]);")
        elif op in CALLS:
            args = ", ".join(f"w[{i}][l]" for i in ins)
            body.append(f"{loop}w[{outs[0]}][l] = {CALLS[op]}({args});")
        elif op == ca.OP_IF_ELSE_ZERO:
            body.append(f"{loop}w[{outs[0]}][l] = (w[{ins[0]}][l] ? w[{ins[1]}][l] : 0);")
        elif op == ca.OP_NOT:
            body.append(f"{loop}w[{outs[0]}][l] = (!w[{ins[0]}][l]);")
        elif op == ca.OP_NEG:
            body.append(f"{loop}w[{outs[0]}][l] = (-w[{ins[0]}][l]);")
        elif op == ca.OP_SQ:  # casadi_sq
            body.append(f"{loop}w[{outs[0]}][l] = (w[{ins[0]}][l] * w[{ins[0]}][l]);")
        elif op == ca.OP_TWICE:  # casadi_twice
            body.append(f"{loop}w[{outs[0]}][l] = (2. * w[{ins[0]}][l]);")
        else:
            raise NotImplementedError(f"CasADi operation {op} has no lane form here")
    table = ",\n".join("{" + ", ".join(repr(c) for c in row) + "}" for row in consts)
    return (f"static const double {name}_c[{len(consts)}][{n}] = {{\n{table}}};\n"
            f"void {name}(const double* const* in, double* out) {{\n  int l;\n  double w[{f0.sz_w()}][{n}];\n  "
            + "\n  ".join(body) + "\n}\n")


BENCH = r"""
#include <time.h>
typedef long long casadi_int;
int muscles_scalar(const double** arg, double** res, casadi_int* iw, double* w, int mem);
static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
double time_scalar(int n, const double** arg, double** res, double* w) {
  double t0 = now(); for (int i = 0; i < n; i++) muscles_scalar(arg, res, 0, w, 0); return (now() - t0) / n; }
double time_lanes(int n, const double* const* const* in, double* const* out) {
  double t0 = now(); for (int i = 0; i < n; i++) muscles_lanes(in, out); return (now() - t0) / n; }
"""


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", type=Path, default=SCENARIO)
    ap.add_argument("--states", type=int, default=200, help="random muscle states checked to the bit (default 200)")
    ap.add_argument("--calls", type=int, default=20000)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    for flag, value in (("--states", args.states), ("--calls", args.calls), ("--repeats", args.repeats)):
        if value < 1:
            print(f"{flag} {value}: error[value]: allowed: a whole number of 1 or more", file=sys.stderr)
            return 2
    if shutil.which("gcc") is None:
        print("gcc: error[missing-tool]: this measurement builds C; allowed: a machine with gcc", file=sys.stderr)
        return 2
    from netspec.plant import load_plant
    from netspec.scenario import load_scenario, scenario_file

    try:
        spec, base = load_scenario(args.scenario)
        plant = load_plant(scenario_file(spec, base, "plant"))
    except SpecError as exc:
        print(exc, file=sys.stderr)  # every diagnostic, one a line
        return 2
    coupled = spec.muscle_forces == "substep"
    h = spec.dt / spec.plant_substeps if coupled else spec.dt
    steps = spec.muscle_substeps // spec.plant_substeps if coupled else spec.muscle_substeps
    names = list(plant.muscles)
    funcs = {m: muscle_function(Thelen(plant.muscles[m]), h, steps) for m in names}
    groups: dict[tuple, list[str]] = {}
    for m, f in funcs.items():
        groups.setdefault(structure(f), []).append(m)
    members = list(groups.values())

    # the scalar reference: CasADi's code of every muscle, one after another, as the plant step has them
    sym = [ca.SX.sym(k, len(names)) for k in INPUTS]
    scalar = ca.Function("muscles_scalar", sym, [ca.vertcat(*(funcs[m](*(s[i] for s in sym)) for i, m in enumerate(names)))])
    flags = [f for f in configured_flags() if not f.startswith("-O")] + ["-O3"]
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        cg = ca.CodeGenerator("muscles_scalar.c", {"with_header": False})
        cg.add(scalar)
        cg.generate(str(work) + "/")
        lanes = ["#include <math.h>"] + [lane_code(f"group{g}", [funcs[m] for m in ms]) for g, ms in enumerate(members)]
        calls = " ".join(f"group{g}(in[{g}], out[{g}]);" for g in range(len(members)))
        lanes.append(f"void muscles_lanes(const double* const* const* in, double* const* out) {{ {calls} }}")
        (work / "lanes.c").write_text("\n".join(lanes) + "\n" + BENCH)
        lib_path = work / "ab.so"
        subprocess.run(["gcc", *flags, "-shared", "-fPIC", str(work / "muscles_scalar.c"), str(work / "lanes.c"), "-o",
                        str(lib_path), "-lm"], check=True, capture_output=True)
        lib = ctypes.CDLL(str(lib_path))
        lib.time_scalar.restype = lib.time_lanes.restype = ctypes.c_double
        dp = ctypes.POINTER(ctypes.c_double)

        rng = np.random.default_rng(args.seed)
        lopt = np.array([plant.muscles[m].optimal_fiber_length for m in names])
        tsl = np.array([plant.muscles[m].tendon_slack_length for m in names])
        nm = len(names)
        state = [np.zeros(nm) for _ in INPUTS]
        ref = np.zeros(3 * nm)
        w = np.zeros(scalar.sz_w() + 8)
        arg = (dp * 5)(*[x.ctypes.data_as(dp) for x in state])
        res = (dp * 1)(ref.ctypes.data_as(dp))
        idx = [[names.index(m) for m in ms] for ms in members]
        g_in = [[np.zeros(len(ms)) for _ in INPUTS] for ms in members]
        g_out = [np.zeros(3 * len(ms)) for ms in members]
        g_ptr = [(dp * 5)(*[x.ctypes.data_as(dp) for x in gi]) for gi in g_in]
        in_arr = (ctypes.POINTER(dp) * len(members))(*[ctypes.cast(p, ctypes.POINTER(dp)) for p in g_ptr])
        out_arr = (dp * len(members))(*[o.ctypes.data_as(dp) for o in g_out])
        mismatched = 0
        for _ in range(args.states):
            draws = (rng.uniform(0.01, 1.0, nm), lopt * rng.uniform(0.5, 1.5, nm), lopt + tsl * rng.uniform(0.98, 1.06, nm),
                     rng.uniform(-1.0, 1.0, nm), rng.uniform(0.0, 1.0, nm))
            for dst, src in zip(state, draws, strict=True):
                dst[:] = src
            for gi, ix in zip(g_in, idx, strict=True):
                for dst, src in zip(gi, state, strict=True):
                    dst[:] = src[ix]
            lib.time_scalar(1, arg, res, w.ctypes.data_as(dp))
            lib.time_lanes(1, in_arr, out_arr)
            mine = ref.reshape(nm, 3)
            for o, ix in zip(g_out, idx, strict=True):
                lane = o.reshape(3, len(ix)).T
                mismatched += int(not np.array_equal(mine[ix].view(np.int64), lane.view(np.int64)))
        t0 = time.perf_counter()
        us_scalar = min(lib.time_scalar(args.calls, arg, res, w.ctypes.data_as(dp)) for _ in range(args.repeats)) * 1e6
        us_lanes = min(lib.time_lanes(args.calls, in_arr, out_arr) for _ in range(args.repeats)) * 1e6
        timing = time.perf_counter() - t0
    out = {"scenario": str(args.scenario.relative_to(ROOT) if args.scenario.is_relative_to(ROOT) else args.scenario),
           "substep_s": h, "muscle_steps_per_substep": steps, "groups": members,
           "instructions_per_muscle": {m: funcs[m].n_instructions() for m in names},
           "states_checked": args.states, "groups_not_equal_to_the_bit": mismatched, "flags": flags,
           "us_per_call_scalar": round(us_scalar, 3), "us_per_call_lanes": round(us_lanes, 3),
           "scalar_over_lanes": round(us_scalar / us_lanes, 2), "timing_s": round(timing, 1)}
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print(f"{args.scenario.name}: every muscle over one skeleton substep ({h * 1e3:g} ms, {steps} muscle steps)")
        print(f"groups of the same instruction list: {', '.join(str(len(g)) for g in members)} muscles")
        print(f"{args.states} random states: {mismatched} group outputs not equal to the bit")
        print(f"per call, fastest of {args.repeats} x {args.calls}: CasADi's scalar code {us_scalar:.3f} us, "
              f"lanes {us_lanes:.3f} us ({us_scalar / us_lanes:.2f}x)")
    return 1 if mismatched else 0


if __name__ == "__main__":
    sys.exit(main())
