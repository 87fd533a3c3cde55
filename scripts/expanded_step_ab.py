"""The compiled backend's control step as one expanded SX function against the MX calls of its parts.

    python scripts/expanded_step_ab.py [--calls 2000] [--repeats 30]

Builds both forms of ``compiled_step`` for ``dirusso2023_native`` (the form the backend uses,
:func:`runtime.backends.compiled.compiled_step_function`: the fused step and the skeleton's
substeps expanded into one SX function, common subexpressions merged; and the earlier form: an
MX function calling the fused step and each substep as its own function), puts both at the state
after 2 s of a walking run (``spinall_good_ankle_perturbations.par``), checks that their outputs
are equal to the bit, and times each call, interleaved, the fastest of ``--repeats`` rounds of
``--calls`` calls. The earlier form is built on first use (about a minute; cached after).
"""

import argparse
import sys
import time
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import runtime.backends.compiled as C  # noqa: E402
from compiler.build import bind, compile_functions  # noqa: E402
from compiler.plant.skeleton import integrate  # noqa: E402
from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.backends.fused import INPUTS, OUTPUTS, closed_loop_function  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--repeats", type=int, default=30)
    args = ap.parse_args()
    loop = ClosedLoop(str(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"), backend="compiled")
    be, asm = loop.backend, loop.assembly
    table = apply(loop.table, read_params(ROOT / "specs" / "params" / "spinall_good_ankle_perturbations.par"),
                  removed=loop.circuit.removed)
    run = loop.run(table, 2.0)  # leaves the backend's state after 2 s of walking
    fused, spec = closed_loop_function(asm), asm.spec
    mx_in = [ca.MX.sym(k, fused.step.size_in(i)) for i, k in enumerate(INPUTS)]
    res = dict(zip(OUTPUTS, fused.step(*mx_in), strict=True))
    res["q_next"], res["qdot_next"], res["muscles_next"] = integrate(
        asm.lowered_plant, spec.dt, spec.plant_substeps, spec.muscle_forces == "substep", mx_in[0], mx_in[1], res["tau"],
        res["muscles_next"], res["plant_excitation"], res["tau_push"], res["tau_held"])
    parts = ca.Function("compiled_step_parts", mx_in, [res[k] for k in C.STEP_OUTPUTS], list(INPUTS), list(C.STEP_OUTPUTS))
    fp = compile_functions([parts])[0]["compiled_step_parts"]
    equal, best = interleaved(be, {"parts": fp, "expanded": be.step_fn}, args.calls, args.repeats)
    print({"walking_at_2s": not run.fell, "outputs_equal": equal, "us_per_call": {k: round(v, 2) for k, v in best.items()},
           "speedup": round(best["parts"] / best["expanded"], 2)})
    loop.close()
    return 0


def interleaved(be: object, functions: dict[str, ca.Function], calls: int, repeats: int) -> tuple[bool, dict[str, float]]:
    """Each of ``functions`` (forms of the compiled backend ``be``'s control step) bound to the
    backend's current state: whether their outputs are equal to the bit, and each one's fastest
    time per call in us over ``repeats`` interleaved rounds of ``calls`` calls."""
    a = be.a
    ins = (be.q, be.qdot, a["x"], a["muscles"], a["prev"], a["p"], be.perturbation.reshape(-1), be.noise)
    outs = {k: [np.zeros(f.nnz_out(i)) for i in range(f.n_out())] for k, f in functions.items()}
    keep = {k: bind(f, ins, outs[k]) for k, f in functions.items()}  # buffers kept alive
    for _, trig in keep.values():
        trig()
    first, *others = outs.values()
    equal = all(np.array_equal(x, y) for o in others for x, y in zip(first, o, strict=True))
    best = dict.fromkeys(keep, float("inf"))
    for _ in range(repeats):
        for name, (_, trig) in keep.items():
            t0 = time.perf_counter()
            for _ in range(calls):
                trig()
            best[name] = min(best[name], (time.perf_counter() - t0) / calls * 1e6)
    return equal, best


if __name__ == "__main__":
    sys.exit(main())
