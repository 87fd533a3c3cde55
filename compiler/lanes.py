"""Lane code: an SX function's instruction list as C on gcc's vector types, one lane per candidate.

An SX function is a straight line of operations without branches (a choice is an
``if_else_zero`` mask), so running it for several inputs at once is running the same line on
vectors. :func:`lane_function` writes each instruction as the C expression CasADi's code
generator writes for it, applied lane-wise: the IEEE operations (``+ - * /``, comparisons,
negation, ``fabs``, ``sqrt``) give every lane exactly its scalar result; ``exp``, ``log``,
``sin``, ``cos``, ``pow`` and ``floor`` are called per lane (a vector ``exp`` would round
differently); ``fmin``/``fmax`` are the comparisons the scalar build uses
(:func:`compiler.build.inline_helpers`). So each lane's outputs are the scalar function's to the
bit, for every input (``tests/test_lanes.py``).

Arrays are interleaved: element ``e`` of lane ``l`` of an input or output is at ``e * lanes + l``,
so one instruction's load or store of all lanes is one vector move.
"""

from __future__ import annotations

import math

import casadi as ca

#: how many candidates a lane call steps at once by default: four doubles fill a 256-bit (AVX2)
#: register; eight (two registers) gained 3 % more in ``scripts/candidate_lanes_ab.py``
DEFAULT_LANES = 4

#: CasADi's C for each operation, as a vector expression of the operands ``{0}``, ``{1}``
_VEC = {
    ca.OP_ADD: "{0}+{1}", ca.OP_SUB: "{0}-{1}", ca.OP_MUL: "{0}*{1}", ca.OP_DIV: "{0}/{1}",
    ca.OP_NEG: "-{0}", ca.OP_SQ: "{0}*{0}", ca.OP_TWICE: "V_TWO*{0}", ca.OP_INV: "V_ONE/{0}",
    ca.OP_LT: "TRUTH({0}<{1})", ca.OP_LE: "TRUTH({0}<={1})", ca.OP_EQ: "TRUTH({0}=={1})",
    ca.OP_NE: "TRUTH({0}!={1})", ca.OP_NOT: "TRUTH({0}==V_ZERO)",
    ca.OP_AND: "TRUTH(({0}!=V_ZERO)&({1}!=V_ZERO))", ca.OP_OR: "TRUTH(({0}!=V_ZERO)|({1}!=V_ZERO))",
    ca.OP_IF_ELSE_ZERO: "(vd)(({0}!=V_ZERO)&(vl){1})", ca.OP_FMIN: "v_fmin({0},{1})", ca.OP_FMAX: "v_fmax({0},{1})",
    ca.OP_FABS: "(vd)((vl){0}&V_ABS)", ca.OP_SQRT: "v_sqrt({0})", ca.OP_EXP: "v_exp({0})", ca.OP_LOG: "v_log({0})",
    ca.OP_SIN: "v_sin({0})", ca.OP_COS: "v_cos({0})", ca.OP_FLOOR: "v_floor({0})", ca.OP_CONSTPOW: "v_pow({0},{1})",
    ca.OP_POW: "v_pow({0},{1})",
}

#: the operations :func:`lane_function` writes, besides the inputs, outputs and constants
SUPPORTED = frozenset(_VEC)


def _literal(v: float) -> str:
    """A double as an exact C literal."""
    if math.isnan(v):
        return "NAN"
    if math.isinf(v):
        return "INFINITY" if v > 0 else "-INFINITY"
    return float.hex(v)


def prelude(lanes: int) -> str:
    """The lane types (``vd``: ``lanes`` doubles, ``vl``: as many 64-bit masks) and the lane-wise
    helpers :func:`lane_function`'s code calls."""
    per_lane = "".join(
        f"static inline vd v_{n}(vd x) {{ vd r; for (int l = 0; l < {lanes}; l++) r[l] = {n}(x[l]); return r; }}\n"
        for n in ("exp", "log", "sin", "cos", "floor", "sqrt"))
    return (
        "#include <math.h>\n#include <string.h>\n"
        f"typedef double vd __attribute__((vector_size({8 * lanes})));\n"
        f"typedef long long vl __attribute__((vector_size({8 * lanes})));\n"
        "#define BC(c) ((vd){" + ", ".join(["c"] * lanes) + "})\n"
        "#define V_ZERO BC(0.0)\n#define V_ONE BC(1.0)\n#define V_TWO BC(2.0)\n"
        "#define V_ABS ((vl){" + ", ".join(["0x7fffffffffffffffLL"] * lanes) + "})\n"
        "#define TRUTH(m) ((vd)((vl)(m) & (vl)V_ONE))\n"
        + per_lane
        + f"static inline vd v_pow(vd x, vd y) {{ vd r; for (int l = 0; l < {lanes}; l++) r[l] = pow(x[l], y[l]); "
        "return r; }\n"
        "static inline vd v_fmin(vd x, vd y) { vl m = x < y; return (vd)((m & (vl)x) | (~m & (vl)y)); }\n"
        "static inline vd v_fmax(vd x, vd y) { vl m = x > y; return (vd)((m & (vl)x) | (~m & (vl)y)); }\n")


def lane_function(f: ca.Function, name: str, lanes: int) -> str:
    """C for ``static void name(const double* const* arg, double* const* res)``: ``f`` (an SX
    function with dense inputs and outputs) for ``lanes`` inputs at once, ``arg[i]`` its i-th input
    and ``res[j]`` its j-th output interleaved (a null ``res[j]`` is not written); one vector
    local per CasADi work slot, one statement per instruction."""
    if not isinstance(f, ca.Function) or not f.is_a("SXFunction"):
        raise TypeError(f"lane code is written from an SX function, not {type(f).__name__} {f}")
    body = []
    for k in range(f.n_instructions()):
        op, ins, outs = f.instruction_id(k), f.instruction_input(k), f.instruction_output(k)
        if op == ca.OP_INPUT:
            body.append(f"memcpy(&w{outs[0]}, arg[{ins[0]}] + {ins[1] * lanes}, sizeof(vd));")
        elif op == ca.OP_OUTPUT:
            body.append(f"if (res[{outs[0]}]) memcpy(res[{outs[0]}] + {outs[1] * lanes}, &w{ins[0]}, sizeof(vd));")
        elif op == ca.OP_CONST:
            body.append(f"w{outs[0]} = BC({_literal(float(f.instruction_constant(k)))});")
        elif op in _VEC:
            body.append(f"w{outs[0]} = " + _VEC[op].format(*(f"w{i}" for i in ins)) + ";")
        else:
            raise NotImplementedError(f"CasADi operation {op} of {f.name()} has no lane form (compiler.lanes)")
    for i in range(f.n_in()):
        if not f.sparsity_in(i).is_dense():
            raise ValueError(f"lane code needs dense inputs: {f.name()}'s {f.name_in(i)} is sparse")
    for j in range(f.n_out()):
        if not f.sparsity_out(j).is_dense():
            raise ValueError(f"lane code needs dense outputs: {f.name()}'s {f.name_out(j)} is sparse")
    decl = "vd " + ", ".join(f"w{i}" for i in range(max(1, f.sz_w()))) + ";"
    return (f"static void {name}(const double* const* arg, double* const* res) {{\n  {decl}\n  "
            + "\n  ".join(body) + "\n}\n")
