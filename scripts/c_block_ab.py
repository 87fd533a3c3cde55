"""The compiled backend's block as a C loop over the step (``compiled_block_c``) against CasADi's
MX block (``compiled_block``), on a walking 10 s run, interleaved.

    python scripts/c_block_ab.py [--scenario FILE --params FILE.par] [--repeats 7]

Both are in the same library and give the same rows to the bit
(``tests/test_compiled_backend.py::test_the_c_block_is_the_mx_block_to_the_bit``); the script runs
the scenario's whole walk with each (``run_block`` calling the one or the other), checks that the
two runs' recorded arrays are equal, and prints the fastest of ``--repeats`` runs of each.
"""

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.build import bind  # noqa: E402
from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.backends.compiled import BLOCK_RECORDS  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402

RECORDED = ("q", "qdot", "grf", "com", "com_velocity", "excitation", "probes", "activation", "fiber_length", "neurons")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "dirusso2023_stability.yaml"))
    ap.add_argument("--params", default=str(ROOT / "results" / "spinal_stability" / "generation89_best.par"))
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--duration", type=float, default=10.0)
    args = ap.parse_args()
    loop = ClosedLoop(args.scenario, backend="compiled")
    be = loop.backend
    try:
        table = apply(loop.table, read_params(args.params), removed=loop.circuit.removed)
        a = be.a
        ins = (be.q, be.qdot, a["x"], a["muscles"], a["prev"], a["p"], be.block_force, be.block_noise)
        outs = [be.block_end[k] for k in ("q", "qdot", "x", "muscles", "prev")] + [be.block_rows[k] for k in BLOCK_RECORDS]
        keep, mx = bind(be.block_fn, ins, outs)
        triggers = {"c_loop": be._btrigger, "mx_block": mx}
        best = dict.fromkeys(triggers, float("inf"))
        runs = {}
        loop.run(table, 0.2)
        for _ in range(args.repeats):
            for name, trig in triggers.items():
                be._btrigger = trig
                t0 = time.perf_counter()
                runs[name] = loop.run(table, args.duration)
                best[name] = min(best[name], time.perf_counter() - t0)
        be._btrigger = triggers["c_loop"]
        a_, b_ = runs["c_loop"], runs["mx_block"]
        same = a_.fell == b_.fell and all(np.array_equal(getattr(a_, k), getattr(b_, k)) for k in RECORDED)
        print(json.dumps({"scenario": Path(args.scenario).name, "params": Path(args.params).name, "walks": not a_.fell,
                          "recorded_arrays_equal": same, "wall_s": {k: round(v, 4) for k, v in best.items()},
                          "realtime_factor": {k: round(args.duration / v, 1) for k, v in best.items()},
                          "mx_over_c": round(best["mx_block"] / best["c_loop"], 3)}, indent=1))
        del keep
    finally:
        loop.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())
