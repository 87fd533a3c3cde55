"""Cost of one network step of the paper's circuit (both legs), compiled against numpy.

Prints build time (cold, in an empty cache, and cached), the step time through
``Function.buffer()``, the numpy reference's step time, and their ratio, measured side by side
in one run. Goal (issue 3): at most 5 us per step and at least 20x faster than the reference.

    python benchmarks/network_step.py [--json] [--steps N]
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler import compile_spec  # noqa: E402
from compiler.build import build  # noqa: E402
from compiler.lower import lower  # noqa: E402
from compiler.reference import ReferenceNetwork  # noqa: E402


def inputs(lay, rng, n):
    s = rng.uniform(0, 1, (n, len(lay.sensors)))
    e = np.zeros((n, len(lay.events)))
    e[:, lay.event_index("right", "EarlyStance")] = 1
    e[:, lay.event_index("left", "Swing")] = 1
    return s, e


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true", help="print one JSON object")
    ap.add_argument("--steps", type=int, default=20000, help="compiled steps per timing repeat")
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()

    circuit = compile_spec(ROOT / "specs" / "networks" / "dirusso2023.yaml")
    t0 = time.perf_counter()
    lowered = lower(circuit, 0.001)
    lower_s = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as cache:
        cold = build(lowered, cache=Path(cache))
        warm = build(lower(circuit, 0.001), cache=Path(cache))
        lay = warm.layout
        rng = np.random.default_rng(0)
        p = circuit.parameters.values()
        s, e = inputs(lay, rng, args.steps)

        sf = warm.stepper()
        sf.reset(p, s[0])
        per_step = []
        for _ in range(args.repeats):
            t = time.perf_counter()
            for k in range(args.steps):
                sf.sensors[:] = s[k]  # what a runtime writes every step
                sf.events[:] = e[k]
                sf.step()
            per_step.append((time.perf_counter() - t) / args.steps)
        # the bare trigger, without writing the inputs (what the loop above adds)
        bare = []
        for _ in range(args.repeats):
            t = time.perf_counter()
            for _ in range(args.steps):
                sf.step()
            bare.append((time.perf_counter() - t) / args.steps)

        ref = ReferenceNetwork(circuit, 0.001)
        x = ref.init(p, s[0])
        n_ref = max(200, args.steps // 50)
        ref_step = []
        for _ in range(args.repeats):
            t = time.perf_counter()
            for k in range(n_ref):
                x, _, _ = ref.step(x, s[k], e[k], p)
            ref_step.append((time.perf_counter() - t) / n_ref)

        # a plain CasADi call from Python, for scale
        f = warm.step
        t = time.perf_counter()
        for k in range(500):
            f(sf.x, s[k], e[k], p)
        plain = (time.perf_counter() - t) / 500

    step_us = statistics.median(per_step) * 1e6
    ref_us = statistics.median(ref_step) * 1e6
    out = {
        "circuit": circuit.name,
        "neurons": len(lay.neurons),
        "state_size": lay.n_x,
        "parameters": len(lay.parameters),
        "lower_s": round(lower_s, 4),
        "build_cold_s": round(cold.info.seconds, 3),
        "build_cached_s": round(warm.info.seconds, 4),
        "lower_plus_cached_build_s": round(lower_s + warm.info.seconds, 4),
        "backend": warm.info.backend,
        "step_us": round(step_us, 3),
        "step_bare_us": round(statistics.median(bare) * 1e6, 3),
        "plain_call_us": round(plain * 1e6, 1),
        "numpy_reference_step_us": round(ref_us, 1),
        "speedup_vs_numpy": round(ref_us / step_us, 1),
        "note": "the numpy reference is compiler/reference.py, the test oracle (per-node Python loops)",
        "goal": {"step_us_max": 5.0, "speedup_min": 20.0},
        "meets_goal": bool(step_us <= 5.0 and ref_us / step_us >= 20.0),
        "casadi": ca.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
    }
    if args.json:
        print(json.dumps(out))
    else:
        for k, v in out.items():
            print(f"{k:26s} {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
