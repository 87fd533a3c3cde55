"""The compiled backend built with ``compiler.build.DEFAULT_FLAGS`` against plain ``-O2``.

    python scripts/flags_ab.py [--calls 1000] [--repeats 20] [--duration 10]

Builds the ``dirusso2023_native`` control step with each flag set (:data:`compiler.build.DEFAULT_FLAGS`,
the machine's own instruction set without fused multiply-adds, and :data:`compiler.build.PORTABLE_FLAGS`),
puts both at the state after 2 s of a walking run (``spinall_good_ankle_perturbations.par``),
checks that their outputs are equal to the bit and times each call, interleaved, the fastest of
``--repeats`` rounds of ``--calls`` calls; then runs the scenario's whole walk of ``--duration``
seconds on the compiled backend built each way and compares every recorded array to the bit.
"""

import argparse
import json
import os
import shlex
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import compiler.build as build  # noqa: E402
from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.backends.compiled import compiled_step_function  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402

sys.path.insert(0, str(ROOT / "scripts"))
from expanded_step_ab import interleaved  # noqa: E402

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"
PARAMS = ROOT / "specs" / "params" / "spinall_good_ankle_perturbations.par"
RECORDED = ("q", "qdot", "grf", "com", "com_velocity", "excitation", "probes", "activation", "fiber_length", "neurons")


def walk(flags: tuple[str, ...], duration: float, inline: bool = True) -> tuple[ClosedLoop, object]:
    """The scenario's closed loop on the compiled backend built with ``flags`` (``$NETSPEC_CFLAGS``
    while it is built) and CasADi's helpers rewritten or not (:data:`compiler.build.INLINE_HELPERS`),
    and its run."""
    before, before_inline = os.environ.get("NETSPEC_CFLAGS"), build.INLINE_HELPERS
    os.environ["NETSPEC_CFLAGS"] = shlex.join(flags)
    build.INLINE_HELPERS = inline
    try:
        loop = ClosedLoop(str(SCENARIO), backend="compiled")
    finally:
        build.INLINE_HELPERS = before_inline
        if before is None:
            del os.environ["NETSPEC_CFLAGS"]
        else:
            os.environ["NETSPEC_CFLAGS"] = before
    table = apply(loop.table, read_params(PARAMS), removed=loop.circuit.removed)
    return loop, loop.run(table, duration)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--calls", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args()
    loop, short = walk(build.DEFAULT_FLAGS, 2.0)  # leaves the backend's state after 2 s of walking
    step, _, _ = compiled_step_function(loop.assembly)
    portable = build.compile_functions([step], flags=build.PORTABLE_FLAGS)[0][step.name()]
    equal, best = interleaved(loop.backend, {"portable": portable, "default": loop.backend.step_fn}, args.calls,
                              args.repeats)
    runs = {}
    for name, flags in (("default", build.DEFAULT_FLAGS), ("portable", build.PORTABLE_FLAGS)):
        lp, r = walk(flags, args.duration)
        runs[name] = r
        lp.close()
    a, b = runs["default"], runs["portable"]
    same = a.fell == b.fell and all(np.array_equal(getattr(a, k), getattr(b, k)) for k in RECORDED)
    print(json.dumps({"flags": {"default": build.DEFAULT_FLAGS, "portable": build.PORTABLE_FLAGS},
                      "walking_at_2s": not short.fell, "outputs_equal": equal,
                      "us_per_call": {k: round(v, 2) for k, v in best.items()},
                      "speedup": round(best["portable"] / best["default"], 3),
                      "walk": {"duration_s": args.duration, "walks": not a.fell, "recorded_arrays_equal": same,
                               "wall_s": {"default": round(a.wall_time, 3), "portable": round(b.wall_time, 3)}}},
                     indent=1))
    loop.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
