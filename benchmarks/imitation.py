"""The imitation stage (eq. 12) solved by IPOPT (exact gradient, L-BFGS Hessian) and by CMA-ES, side
by side on one problem: same J, same start, same bounds, same normalized variables.

Default: the reference is a replay of the paper's published parameters (specs/params/spinal.par,
which falls at 1.38 s) scored over 0 to 1.3 s; the start is SCONE's initialization of the paper's
imitation stage (spinal_imitate.par from ../shared; the priors' means when it is absent); all 240
network parameters free. The replay is simulated here unless --reference names one. IPOPT runs
--ipopt-iter iterations, CMA-ES --cma-evals evaluations (both stop earlier on convergence or
--max-time); the default run takes about a minute and a half on a 2-core machine.

    python benchmarks/imitation.py [--json] [--window T0 T1] [--ipopt-iter N] [--cma-evals N]
        [--cma-sigma S] [--popsize N] [--freeze PATTERN ...] [--reference RUN] [--init FILE.par]
        [--replay] [--no-compile]

``--replay`` also runs each fit in the closed loop and reports when it falls.
"""

from __future__ import annotations

import argparse
import contextlib
import io
import json
import os
import sys
import tempfile
import time
from pathlib import Path

# CMA-ES decomposes a 240 x 240 covariance every few generations: OpenBLAS's threads make that 6 to
# 60 times slower on a 2-core machine with other work on it (docs/imitation.md). Before numpy loads.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from compiler.scone_par import ParFile, apply, from_table, read_params  # noqa: E402
from runtime.cli import main as netspec  # noqa: E402
from runtime.imitation import Imitation, Result, best_parameters  # noqa: E402

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
IMITATE_INIT = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "initializations" / "spinal_imitate.par"


def best_at(history: list[tuple[float, float]], t: float, start: float) -> float:
    """The best objective a solver had reached ``t`` s into its run."""
    seen = [j for s, j in history if s <= t]
    return seen[-1] if seen else start


def time_to(history: list[tuple[float, float]], j: float) -> float | None:
    """When a solver first reached an objective of ``j`` or less (None: never)."""
    return next((s for s, v in history if v <= j), None)


def replay(scenario: Path, pf: ParFile, duration: float) -> dict:
    from runtime.closed_loop import ClosedLoop

    loop = ClosedLoop(scenario)
    try:
        r = loop.run(apply(loop.table, pf, strict=True, removed=loop.circuit.removed), duration)
    finally:
        loop.close()
    return {"fell": r.fell, "fall_time": r.fall_time, "failed": r.failed}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--json", action="store_true", help="one JSON object on stdout")
    ap.add_argument("--scenario", default=str(SCENARIO))
    ap.add_argument("--reference", help="a `netspec simulate` folder or npz (default: simulate the replay of spinal.par)")
    ap.add_argument("--init", help="start parameters (default: spinal_imitate.par, or the priors' means)")
    ap.add_argument("--window", nargs=2, type=float, default=(0.0, 1.3), metavar=("T0", "T1"))
    ap.add_argument("--target", default="excitation", choices=("excitation", "activation"))
    ap.add_argument("--freeze", action="extend", nargs="+", default=[], metavar="PATTERN")
    ap.add_argument("--ipopt-iter", type=int, default=300)
    ap.add_argument("--cma-evals", type=int, default=3000)
    ap.add_argument("--cma-sigma", type=float, default=1.0, help="initial step in prior stds (default 1)")
    ap.add_argument("--popsize", type=int)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--max-time", type=float, help="wall-clock limit per solver, s")
    ap.add_argument("--replay", action="store_true", help="run each fit in the closed loop")
    ap.add_argument("--no-compile", action="store_true", help="J in CasADi's virtual machine")
    args = ap.parse_args()

    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        reference = args.reference
        if reference is None:
            reference = Path(tmp) / "replay"
            with contextlib.redirect_stdout(io.StringIO()):
                rc = netspec(["simulate", args.scenario, "--params", str(ROOT / "specs" / "params" / "spinal.par"),
                              "--out", str(reference), "--duration", f"{args.window[1] + 0.2:g}", "--no-report"])
            if rc != 0:
                return rc
        simulate_s = time.perf_counter() - t0
        im = Imitation(args.scenario)
        if args.init:
            pf = read_params(args.init)
        elif IMITATE_INIT.exists():
            pf = read_params(IMITATE_INIT)
        else:
            pf = from_table(im.circuit.parameters, source="priors")
        table = apply(im.circuit.parameters, pf, strict=True, removed=im.circuit.removed)
        ref = im.reference(reference, args.target, tuple(args.window), np.array([table[n].value for n in im.layout.parameters]))
        t1 = time.perf_counter()
        prob = im.problem(ref, table, args.freeze, compiled=not args.no_compile)
        setup_s = time.perf_counter() - t1
        z = np.zeros(prob.n_free)
        reps = 20
        t1 = time.perf_counter()
        for _ in range(reps):
            prob.objective(z)
        j_ms = (time.perf_counter() - t1) / reps * 1e3
        t1 = time.perf_counter()
        for _ in range(reps // 4):
            prob.gradient(z)
        g_ms = (time.perf_counter() - t1) / (reps // 4) * 1e3
        ipopt = prob.solve_ipopt(max_iter=args.ipopt_iter, max_wall_time=args.max_time)
        cma = prob.solve_cma(sigma0=args.cma_sigma, max_evals=args.cma_evals, max_wall_time=args.max_time,
                             popsize=args.popsize, seed=args.seed)

        def row(r: Result) -> dict:
            return {**r.summary(), "rms_start": prob.rms(r.objective_start), "rms": prob.rms(r.objective),
                    "seconds_per_iteration": r.wall_time / max(1, r.iterations)}

        out = {
            "scenario": str(args.scenario), "reference": "replay of spinal.par" if args.reference is None else str(reference),
            "init": str(args.init or (IMITATE_INIT if IMITATE_INIT.exists() else "priors")), "target": args.target,
            "window_s": list(ref.window), "steps": ref.n_steps, "free_parameters": prob.n_free, "freeze": args.freeze,
            "backend": prob.backend, "build_s": round(prob.build_seconds, 2), "problem_setup_s": round(setup_s, 2),
            "reference_simulation_s": round(simulate_s, 2) if args.reference is None else None,
            "J_ms": round(j_ms, 2), "gradient_ms": round(g_ms, 2),
            "ipopt": row(ipopt), "cma": row(cma),
            "cma_objective_at_ipopt_wall_time": best_at(cma.history, ipopt.wall_time, cma.objective_start),
            "ipopt_seconds_to_cma_objective": time_to(ipopt.history, cma.objective),
            "cma_seconds_to_ipopt_objective": time_to(cma.history, ipopt.objective),
        }
        if args.replay:
            duration = max(2.0, args.window[1] + 0.5)
            out["replay_s"] = duration
            out["replay_start"] = replay(Path(args.scenario), pf, duration)
            for name, r in (("ipopt", ipopt), ("cma", cma)):
                out[f"replay_{name}"] = replay(Path(args.scenario), best_parameters(pf, table, r.p, prob.names), duration)
    print(json.dumps(out) if args.json else json.dumps(out, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())
