"""Batched evaluation on the compiled backend: several candidates per compiled call, against one at a time.

The question (issue 12, item 5): does stepping B candidates together pay, on this project's two
cores, over what `netspec optimize` does now (one candidate at a time per worker process, two
workers)? Measured in one run, side by side, on the same candidates:

- ``one_at_a_time``: each candidate's 10 s as ``CompiledBackend.run_block`` steps it, 100 control
  steps per compiled call (``compiled_block``), one candidate after the other, one process;
- ``map_serial``: ``compiled_block.map(B)``: the B candidates' blocks in one call, one thread;
- ``map_thread``: ``compiled_block.map(B, "thread", 2)``: the same call on two threads;
- ``two_processes``: two processes, each stepping half the candidates one at a time (what the
  optimizer's pool of two workers did before lanes);
- ``lanes``: the candidates four at a time in vector registers (``LaneBlock``, what
  ``ClosedLoop.run_many`` calls per block: the state in and out of each call included), one process;
- ``lanes_two_processes``: two processes, each stepping half the candidates four at a time (what
  the optimizer's pool of two workers does now on the compiled backend).

Only the compiled calls and the state's copies between blocks are timed, not the Python loop's
per-block recording, checks and scoring, which a batched loop would still do per candidate: the
figures are the upper bound of what batching could save. Every batched candidate's end state is
checked equal, to the bit, to its own one-at-a-time run.

The candidates: the paper's perturbation-study solution ``specs/params/spinall_good_ankle_perturbations.par``
(it walks 10 s on every backend) with every free parameter moved by a small random fraction of its
prior standard deviation (``--spread``), on ``dirusso2023_native`` (no pushes, no noise), from the
scenario's start; a candidate that does not walk its 10 s is named on standard error (until
2026-12-22 the candidates came from ``results/native_stability/best.par``, which since the paper's
Flen of 1.4 falls on this scenario: six of eight of them lay on the floor).

    python benchmarks/batched_evaluation.py [--json] [--batch 8] [--duration 10] [--repeats 3] [--spread 0.02]
"""

from __future__ import annotations

import argparse
import json
import multiprocessing as mp
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"
PARAMS = ROOT / "specs" / "params" / "spinall_good_ankle_perturbations.par"  # walks 10 s on every backend
STATE = ("q", "qdot", "x", "muscles", "prev")


def _setup(batch: int, spread: float, seed: int = 0) -> tuple:
    """The closed loop, and each candidate's start: ``(loop, starts, p)`` with ``starts[c][name]``
    the state arrays after ``reset`` and ``p[c]`` its parameter vector."""
    from compiler.scone_par import apply, read_params
    from runtime.closed_loop import ClosedLoop

    loop = ClosedLoop(str(SCENARIO), backend="compiled")
    be = loop.backend
    table = apply(loop.table, read_params(PARAMS), removed=loop.circuit.removed)
    rng = np.random.default_rng(seed)
    starts, ps = [], []
    for c in range(batch):
        t = table
        if c:  # the first candidate is the solution itself; the others moved within their bounds
            t = table.with_values({
                par.name: float(np.clip(par.value + spread * par.prior.std * rng.standard_normal(), par.prior.lower,
                                        par.prior.upper))
                for par in table if not par.fixed and par.prior.std > 0})
        q0, u0 = loop.assembly.initial_state(t)
        com0 = be.reset(loop.assembly.parameters(t), q0, u0)
        starts.append({"com0": com0, "q": be.q.copy(), "qdot": be.qdot.copy(), "x": be.a["x"].copy(), "muscles": be.a["muscles"].copy(),
                       "prev": be.a["prev"].copy()})
        ps.append(be.a["p"].copy())
    return loop, starts, ps


def _one_at_a_time(be, starts: list[dict], ps: list[np.ndarray], blocks: int) -> tuple[float, list[dict]]:
    """Each candidate's ``blocks`` blocks, one after the other (as ``run_block``): wall time, end states."""
    ends = []
    be.block_force[:] = 0.0
    be.block_noise[:] = 0.0
    t0 = time.perf_counter()
    for s, p in zip(starts, ps, strict=True):
        for k, dst in zip(STATE, (be.q, be.qdot, be.a["x"], be.a["muscles"], be.a["prev"]), strict=True):
            np.copyto(dst, s[k])
        np.copyto(be.a["p"], p)
        for _ in range(blocks):
            be.run_block()
        ends.append({"q": be.q.copy(), "x": be.a["x"].copy(), "com": be.block_rows["com"][-1].copy()})
    return time.perf_counter() - t0, ends


class Batched:
    """``compiled_block.map(B, how)`` bound to preallocated arrays, its state fed back after each call."""

    def __init__(self, be, batch: int, how: str) -> None:
        from compiler.build import bind
        from runtime.backends.compiled import BLOCK_RECORDS

        fn = be.block_fn.map(batch, "serial") if how == "serial" else be.block_fn.map(batch, "thread", 2)
        K = be.BLOCK
        self.batch = batch
        # column-major (rows x B) CasADi matrices are C-order (B x rows) numpy arrays
        self.state = {k: np.zeros((batch, n)) for k, n in
                      (("q", be.q.size), ("qdot", be.qdot.size), ("x", be.a["x"].size), ("muscles", be.a["muscles"].size),
                       ("prev", be.a["prev"].size))}
        self.p = np.zeros((batch, be.a["p"].size))
        self.force = np.zeros((batch * K, be.block_force.shape[1]))
        self.noise = np.zeros((batch * K, be.block_noise.shape[1]))
        self.end = {k: np.zeros_like(v) for k, v in self.state.items()}
        self.rows = {k: np.zeros((batch * K, be.block_fn.size1_out(f"{k}_rows"))) for k in BLOCK_RECORDS}
        self._buf, self._trigger = bind(fn, [self.state[k] for k in STATE] + [self.p, self.force, self.noise],
                                        [self.end[k] for k in STATE] + [self.rows[k] for k in BLOCK_RECORDS])
        self.K = K

    def run(self, starts: list[dict], ps: list[np.ndarray], blocks: int) -> tuple[float, list[dict]]:
        for c, (s, p) in enumerate(zip(starts, ps, strict=True)):
            for k in STATE:
                self.state[k][c] = s[k]
            self.p[c] = p
        t0 = time.perf_counter()
        for _ in range(blocks):
            self._trigger()
            for k in STATE:
                np.copyto(self.state[k], self.end[k])
        wall = time.perf_counter() - t0
        return wall, [{"q": self.state["q"][c].copy(), "x": self.state["x"][c].copy(),
                       "com": self.rows["com"][(c + 1) * self.K - 1].copy()} for c in range(self.batch)]


class Lanes:
    """The candidates :data:`compiler.lanes.DEFAULT_LANES` at a time through ``LaneBlock``."""

    def __init__(self, loop: object) -> None:
        from compiler.lanes import DEFAULT_LANES
        from runtime.backends.compiled import CompiledBackend
        from runtime.backends.lanes import LaneBlock

        self.lanes = DEFAULT_LANES
        self.backends = [CompiledBackend(loop.assembly) for _ in range(self.lanes)]
        self.block = LaneBlock(self.backends[0], self.lanes)

    def run(self, starts: list[dict], ps: list[np.ndarray], blocks: int) -> tuple[float, list[dict]]:
        ends: list[dict] = []
        t0 = time.perf_counter()
        for first in range(0, len(starts), self.lanes):
            group = self.backends[:len(starts[first:first + self.lanes])]
            for be, s, p in zip(group, starts[first:first + self.lanes], ps[first:first + self.lanes], strict=True):
                for k, dst in zip(STATE, (be.q, be.qdot, be.a["x"], be.a["muscles"], be.a["prev"]), strict=True):
                    np.copyto(dst, s[k])
                np.copyto(be.a["p"], p)
                be.block_force[:] = 0.0
                be.block_noise[:] = 0.0
            for _ in range(blocks):
                self.block.run(group)
            ends += [{"q": be.q.copy(), "x": be.a["x"].copy(), "com": be.block_rows["com"][-1].copy()} for be in group]
        return time.perf_counter() - t0, ends


def _worker(args: tuple) -> float:
    """One process of ``two_processes`` (or ``lanes_two_processes``): its share of the candidates
    one at a time (or in lanes), wall time."""
    batch, spread, blocks, share, lanes = args
    loop, starts, ps = _setup(batch, spread)
    try:
        way = Lanes(loop).run if lanes else (lambda s, p, b: _one_at_a_time(loop.backend, s, p, b))
        way(starts[:1], ps[:1], 2)  # warm
        return way([starts[i] for i in share], [ps[i] for i in share], blocks)[0]
    finally:
        loop.close()


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--batch", type=int, default=8)
    ap.add_argument("--duration", type=float, default=10.0)
    ap.add_argument("--repeats", type=int, default=3, help="the fastest of this many is reported for each way")
    ap.add_argument("--spread", type=float, default=0.02, help="candidates' distance from the solution (prior SDs)")
    args = ap.parse_args()
    loop, starts, ps = _setup(args.batch, args.spread)
    be = loop.backend
    blocks = int(round(args.duration / loop.spec.dt)) // be.BLOCK
    simulated = args.batch * blocks * be.BLOCK * loop.spec.dt
    try:
        ways = {"map_serial": Batched(be, args.batch, "serial"), "map_thread": Batched(be, args.batch, "thread"),
                "lanes": Lanes(loop)}
        _one_at_a_time(be, starts[:1], ps[:1], 2)  # warm
        walls: dict[str, list[float]] = {k: [] for k in ("one_at_a_time", *ways)}
        ref = None
        same = {}
        for _ in range(args.repeats):  # interleaved, so that the machine's noise falls on each way alike
            w, ref = _one_at_a_time(be, starts, ps, blocks)
            walls["one_at_a_time"].append(w)
            for name, b in ways.items():
                w, ends = b.run(starts, ps, blocks)
                walls[name].append(w)
                same[name] = all(np.array_equal(e["q"], r["q"]) and np.array_equal(e["x"], r["x"])
                                 for e, r in zip(ends, ref, strict=True))
        # standing at the end (a fallen candidate would flatter every way alike, but is not the case timed)
        walked = [bool(r["com"][1] > loop.spec.fall_height * s["com0"]) for r, s in zip(ref, starts, strict=True)]
    finally:
        loop.close()
    half = list(range(0, args.batch, 2)), list(range(1, args.batch, 2))
    ctx = mp.get_context("spawn")
    two: dict[str, list[float]] = {"two_processes": [], "lanes_two_processes": []}
    with ctx.Pool(2) as pool:
        for _ in range(args.repeats):
            for name, lanes in (("two_processes", False), ("lanes_two_processes", True)):
                two[name].append(max(pool.map(_worker, [(args.batch, args.spread, blocks, s, lanes) for s in half])))
    walls.update(two)
    best = {k: min(v) for k, v in walls.items()}
    out = {
        "scenario": SCENARIO.name, "params": str(PARAMS.relative_to(ROOT)), "batch": args.batch,
        "simulated_s_per_candidate": blocks * be.BLOCK * loop.spec.dt,
        "candidates_walking": sum(walked),
        "ways": {k: {"wall_s": round(w, 4), "realtime_factor": round(simulated / w, 1),
                     "us_per_candidate_step": round(w / (args.batch * blocks * be.BLOCK) * 1e6, 2),
                     "speedup_over_one_at_a_time": round(best["one_at_a_time"] / w, 2)} for k, w in best.items()},
        "batched_equal_to_one_at_a_time": same,
        "note": "compiled calls and state copies only (for lanes also the state into and out of each call); "
                "the Python loop's per-block work is not timed",
    }
    if sum(walked) < len(walked):
        print(f"warning: {len(walked) - sum(walked)} of {len(walked)} candidates fell: their figures time fallen models",
              file=sys.stderr)
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
