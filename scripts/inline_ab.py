"""The compiled backend with CasADi's helpers rewritten (``compiler.build.inline_helpers``) against
CasADi's C as generated.

    python scripts/inline_ab.py [--calls 1000] [--repeats 20] [--duration 10]

Builds the ``dirusso2023_native`` control step both ways (both with
:data:`compiler.build.DEFAULT_FLAGS`), puts them at the state after 2 s of a walking run
(``spinall_good_ankle_perturbations.par``), checks that their outputs are equal to the bit and
times each call, interleaved, the fastest of ``--repeats`` rounds of ``--calls`` calls; then runs
the scenario's whole walk of ``--duration`` seconds on the compiled backend built each way and
compares every recorded array to the bit.
"""

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "scripts"))

from expanded_step_ab import interleaved  # noqa: E402
from flags_ab import RECORDED, walk  # noqa: E402

import compiler.build as build  # noqa: E402
from runtime.backends.compiled import compiled_step_function  # noqa: E402


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--calls", type=int, default=1000)
    ap.add_argument("--repeats", type=int, default=20)
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args()
    loop, short = walk(build.DEFAULT_FLAGS, 2.0)  # leaves the backend's state after 2 s of walking
    step, _, _ = compiled_step_function(loop.assembly)
    build.INLINE_HELPERS = False
    try:
        generated = build.compile_functions([step])[0][step.name()]
    finally:
        build.INLINE_HELPERS = True
    equal, best = interleaved(loop.backend, {"generated": generated, "inlined": loop.backend.step_fn}, args.calls,
                              args.repeats)
    runs = {}
    for name, inline in (("inlined", True), ("generated", False)):
        lp, r = walk(build.DEFAULT_FLAGS, args.duration, inline)
        runs[name] = r
        lp.close()
    a, b = runs["inlined"], runs["generated"]
    same = a.fell == b.fell and all(np.array_equal(getattr(a, k), getattr(b, k)) for k in RECORDED)
    print(json.dumps({"walking_at_2s": not short.fell, "outputs_equal": equal,
                      "us_per_call": {k: round(v, 2) for k, v in best.items()},
                      "speedup": round(best["generated"] / best["inlined"], 3),
                      "walk": {"duration_s": args.duration, "walks": not a.fell, "recorded_arrays_equal": same,
                               "wall_s": {"inlined": round(a.wall_time, 3), "generated": round(b.wall_time, 3)}}},
                     indent=1))
    loop.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
