"""The compiled control step with its splines evaluated piece by piece against one picked piece.

    python scripts/spline_ab.py [--calls 2000] [--repeats 30]

The knee's translations and the quadriceps' moving path points are cubic splines of the knee
angle. SX has no branch, so the step used to compute every piece of every spline, each masked by
``if_else``, and again for each derivative the dynamics and the moment arms take through them.
:func:`compiler.plant.geometry.function_value` now picks the piece's origin and coefficients by
0/1 masks and evaluates one cubic. This script builds the ``dirusso2023_native`` control step
both ways (the earlier evaluation is defined here, as it was), prints each one's instruction
counts, puts both at the state after 2 s of a walking run
(``spinall_good_ankle_perturbations.par``), checks that their outputs are equal to the bit, and
times each call, interleaved, the fastest of ``--repeats`` rounds of ``--calls`` calls. The
earlier form is built on first use (about a minute; cached after).
"""

import argparse
import json
import sys
from pathlib import Path

import casadi as ca

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import compiler.plant.geometry as geometry  # noqa: E402
from compiler.build import compile_functions  # noqa: E402
from compiler.scone_par import apply, read_params  # noqa: E402
from netspec.plant import Constant, Linear, Spline  # noqa: E402
from runtime.assembly import assemble  # noqa: E402
from runtime.backends.compiled import compiled_step_function  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402

sys.path.insert(0, str(ROOT / "scripts"))
from expanded_step_ab import interleaved  # noqa: E402

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"
PARAMS = ROOT / "specs" / "params" / "spinall_good_ankle_perturbations.par"


def every_piece(fn: Constant | Linear | Spline, q: ca.SX) -> ca.SX:
    """The earlier evaluation: every piece computed, the one ``q`` falls in chosen by a chain of
    ``if_else`` (linear outside the knots)."""
    if not isinstance(fn, Spline):
        return picked_piece(fn, q)
    b, c, d = geometry.spline_coefficients(fn.x, fn.y)
    x, y = fn.x, fn.y
    value = y[-1] + b[-1] * (q - x[-1])
    for i in range(len(x) - 2, -1, -1):
        h = q - x[i]
        value = ca.if_else(q < x[i + 1], y[i] + h * (b[i] + h * (c[i] + h * d[i])), value)
    return ca.if_else(q < x[0], y[0] + b[0] * (q - x[0]), value)


picked_piece = geometry.function_value


def instructions(step: ca.Function) -> dict[str, dict]:
    """Each distinct SX function the step is made of: its instructions, and how many of them are
    ``if_else_zero``, multiplications, additions and divisions."""
    if step.is_a("SXFunction"):
        parts = [step]
    else:
        parts, seen = [], set()
        for i in range(step.n_instructions()):
            if step.instruction_id(i) == ca.OP_CALL:
                g = step.instruction_MX(i).which_function()
                if g.name() not in seen:
                    seen.add(g.name())
                    parts.append(g)
    kinds = {"if_else_zero": ca.OP_IF_ELSE_ZERO, "mul": ca.OP_MUL, "add": ca.OP_ADD, "div": ca.OP_DIV}
    out = {}
    for g in parts:
        ids = [g.instruction_id(k) for k in range(g.n_instructions())]
        out[g.name()] = {"instructions": len(ids), **{k: ids.count(v) for k, v in kinds.items()}}
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=30)
    args = ap.parse_args()
    geometry.function_value = every_piece
    try:
        earlier, _, _ = compiled_step_function(assemble(str(SCENARIO)))
    finally:
        geometry.function_value = picked_piece
    loop = ClosedLoop(str(SCENARIO), backend="compiled")
    be = loop.backend
    table = apply(loop.table, read_params(PARAMS), removed=loop.circuit.removed)
    run = loop.run(table, 2.0)  # leaves the backend's state after 2 s of walking
    now, _, _ = compiled_step_function(loop.assembly)
    counts = {"every_piece": instructions(earlier), "picked_piece": instructions(now)}
    fe = compile_functions([earlier])[0][earlier.name()]
    equal, best = interleaved(be, {"every_piece": fe, "picked_piece": be.step_fn}, args.calls, args.repeats)
    print(json.dumps({"walking_at_2s": not run.fell, "outputs_equal": equal, "instructions": counts,
                      "us_per_call": {k: round(v, 2) for k, v in best.items()},
                      "speedup": round(best["every_piece"] / best["picked_piece"], 3)}, indent=1))
    loop.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
