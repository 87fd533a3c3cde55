"""Cost of the closed loop on each plant backend, side by side, on a 10 s run that walks.

Every backend runs the same scenario and parameters: by default the paper's plant as its SCONE
fork runs it (``dirusso2023_native``: the exact knee, 4 trapezoidal muscle steps per 1 ms, the
muscles stepped with the skeleton at 0.5 ms) with the paper's perturbation-study solution
``specs/params/spinall_good_ankle_perturbations.par``, which walks its 10 s on all three
(docs/fidelity.md). A fallen model lying on the floor is cheaper to step and would flatter every
figure, so a run that falls is still timed to its end but reported with ``"walks": false`` and a
warning on standard error.

- ``pybullet``: the network, muscles, contact and limits in one compiled step, PyBullet's
  skeleton (three PyBullet calls per substep); goal (issue 10): at least 20x real time;
- ``compiled``: the whole closed loop, skeleton included, in one generated C function per control
  step; goal (issue 12): at least 100x real time on one core; ``lanes``: its throughput with
  four candidates side by side in vector registers (``ClosedLoop.run_many``, what an
  optimization's workers run), per run;
- ``opensim``: the referee (OpenSim 4.6 in its own process; one run, when OpenSim is installed
  and the paper's model is present; ``--no-opensim`` leaves it out).

For the compiled backend the figure is split, in one more walking run (``profile_us_per_step``):
the run goes in blocks of 100 control steps per compiled call (``CompiledBackend.run_block``),
timed as they run, and the rest is the Python loop's work once per block (pushes, noise, checks,
recording); beside them one control step's C function called alone at one state. Until
2026-12-21 the split was the run's step minus that lone call, which put the machine's noise into
"the rest" (19.5 us of 74 that day, where the block calls' own timing gives 3-6).

    python benchmarks/closed_loop.py [--json] [--duration S] [--repeats N] [--no-opensim]
        [--scenario FILE --params FILE.par]
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from compiler.scone_par import apply, read_params  # noqa: E402
from runtime.closed_loop import ClosedLoop  # noqa: E402

GOALS = {"pybullet": 20.0, "compiled": 100.0}
MODEL = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"


def measure(scenario: str, params: str, duration: float, backend: str, repeats: int) -> dict:
    t0 = time.perf_counter()
    loop = ClosedLoop(scenario, backend=backend)
    setup = time.perf_counter() - t0
    try:
        table = apply(loop.table, read_params(params), removed=loop.circuit.removed)
        if backend != "opensim":
            loop.run(table, 0.2)  # warm
        runs = [loop.run(table, duration, stop_on_fall=False) for _ in range(repeats)]
        r = min(runs, key=lambda x: x.wall_time)
        steps = len(r.time)
        rtf = steps * loop.spec.dt / r.wall_time
        out = {"backend": backend, "simulated_s": round(steps * loop.spec.dt, 3), "wall_s": round(r.wall_time, 4),
               "step_us": round(r.wall_time / steps * 1e6, 2), "realtime_factor": round(rtf, 1),
               "goal_realtime_factor": GOALS.get(backend), "meets_goal": bool(rtf >= GOALS[backend]) if backend in GOALS else None,
               "setup_s (build or cache)": round(setup, 2), "walks": not r.fell, "fall_time": r.fall_time,
               "speed_m_s": round(loop.gait(r).speed, 4), "repeats": repeats}
        if backend == "compiled":
            out["profile_us_per_step"] = profile_compiled(loop, table, duration)
            out["lanes"] = measure_lanes(loop, table, duration, repeats, r.wall_time)
        return out
    finally:
        loop.close()


def measure_lanes(loop: ClosedLoop, table: object, duration: float, repeats: int, one_wall: float) -> dict:
    """The compiled backend's throughput with candidates side by side (``ClosedLoop.run_many``,
    :data:`compiler.lanes.DEFAULT_LANES` of them in one call per block): that many copies of the
    walking run (each lane does a whole walking run's arithmetic), the fastest of ``repeats``;
    each lane's run is checked equal to the run alone, to the bit."""
    from compiler.lanes import DEFAULT_LANES

    L = DEFAULT_LANES
    loop.run_many([table] * L, 0.2)  # warm (and build)
    alone = loop.run(table, duration, stop_on_fall=False)
    best, runs = float("inf"), []
    for _ in range(repeats):
        t0 = time.perf_counter()
        runs = loop.run_many([table] * L, duration, stop_on_fall=False)
        best = min(best, time.perf_counter() - t0)
    same = all(np.array_equal(r.q, alone.q) and np.array_equal(r.neurons, alone.neurons) and r.fell == alone.fell
               for r in runs)
    per = best / L
    steps = len(alone.time)
    return {"lanes": L, "wall_s_all": round(best, 4), "wall_s_per_run": round(per, 4),
            "step_us_per_run": round(per / steps * 1e6, 2),
            "realtime_factor_per_run": round(steps * loop.spec.dt / per, 1),
            "meets_goal_per_run": bool(steps * loop.spec.dt / per >= GOALS["compiled"]),
            "over_one_at_a_time": round(one_wall / per, 2), "walks": not alone.fell, "runs_equal_to_the_run_alone": same}


def profile_compiled(loop: ClosedLoop, table: object, duration: float) -> dict:
    """Where the compiled backend's step goes, measured inside one more walking run: the compiled
    block calls (``CompiledBackend.run_block``, 100 control steps each) timed as they run, and the
    rest of the run (the Python loop's pushes, noise, checks and recording, once per block); then
    one control step's C function alone, called repeatedly at the run's last state (hot caches,
    one state: a lower bound, not the run's figure)."""
    be = loop.backend
    inner = be.run_block
    spent = [0.0]

    def timed() -> dict:
        t0 = time.perf_counter()
        rows = inner()
        spent[0] += time.perf_counter() - t0
        return rows

    be.run_block = timed
    try:
        r = loop.run(table, duration, stop_on_fall=False)
    finally:
        del be.run_block  # the class's method again
    steps, n = len(r.time), 20000
    t1 = time.perf_counter()
    for _ in range(n):
        be._trigger()
    call = (time.perf_counter() - t1) / n * 1e6
    return {"run": round(r.wall_time / steps * 1e6, 2), "compiled_blocks": round(spent[0] / steps * 1e6, 2),
            "python_loop": round((r.wall_time - spent[0]) / steps * 1e6, 2), "one_step_call_at_one_state": round(call, 2)}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--scenario", default=str(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"))
    ap.add_argument("--params", default=str(ROOT / "specs" / "params" / "spinall_good_ankle_perturbations.par"))
    ap.add_argument("--repeats", type=int, default=3, help="runs per fast backend; the fastest is reported")
    ap.add_argument("--no-opensim", action="store_true", help="leave the OpenSim referee out")
    args = ap.parse_args()
    backends = ["pybullet", "compiled"]
    if not args.no_opensim and importlib.util.find_spec("opensim") is not None and MODEL.exists():
        backends.append("opensim")
    res = {b: measure(args.scenario, args.params, args.duration, b, 1 if b == "opensim" else max(1, args.repeats))
           for b in backends}
    for b, r in res.items():
        if not r["walks"]:
            print(f"warning: the {b} run fell at {r['fall_time']:.2f} s: its figure times a fallen model", file=sys.stderr)
    out = {"scenario": Path(args.scenario).name, "params": Path(args.params).name, **res,
           "compiled_over_pybullet": round(res["compiled"]["realtime_factor"] / res["pybullet"]["realtime_factor"], 2),
           "compiled_lanes_over_pybullet": round(res["compiled"]["lanes"]["realtime_factor_per_run"]
                                                 / res["pybullet"]["realtime_factor"], 2)}
    if "opensim" in res:
        out["compiled_over_opensim"] = round(res["compiled"]["realtime_factor"] / res["opensim"]["realtime_factor"], 1)
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
