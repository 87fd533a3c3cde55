"""Candidates side by side in vector lanes (compiler.lanes, runtime.backends.lanes): each lane's
results are its candidate's alone, to the bit."""

import warnings
from pathlib import Path

import casadi as ca
import numpy as np
import pytest

from compiler.build import compile_functions, compile_source
from compiler.lanes import lane_function, prelude
from compiler.scone_par import apply, read_params
from runtime.closed_loop import ClosedLoop

ROOT = Path(__file__).resolve().parent.parent
RECORDED = ("q", "qdot", "grf", "com", "com_velocity", "excitation", "probes", "activation", "fiber_length", "neurons",
            "gait_state")


def test_lane_code_is_casadis_scalar_code_to_the_bit(tmp_path):
    """Every operation the lane writer knows, on four lanes of awkward numbers (signed zeros,
    infinities, ties, tiny and huge values, a NaN), against CasADi's compiled scalar code one
    lane at a time: the same bits, NaNs included."""
    n, L = 5, 4
    x, y = ca.SX.sym("x", n), ca.SX.sym("y", n)
    outs = [x + y, x - y, x * y, x / y, -x, x ** 2, 2 * x, 1 / x, x < y, x <= y, x == y, x != y, ca.logic_not(x),
            ca.logic_and(x, y), ca.logic_or(x, y), ca.if_else(x > 0, y, 0), ca.fmin(x, y), ca.fmax(x, y), ca.fabs(x),
            ca.sqrt(ca.fabs(x)), ca.exp(y), ca.log(ca.fabs(x) + 1), ca.sin(x), ca.cos(y), ca.floor(x), x ** 3, ca.fabs(x) ** 2.5, ca.fabs(y) ** x,
            0.1 * x + 3.0]
    f = ca.Function("ops", [x, y], [ca.vertcat(*outs)])
    ops = {f.instruction_id(k) for k in range(f.n_instructions())}
    assert {ca.OP_IF_ELSE_ZERO, ca.OP_FMIN, ca.OP_CONSTPOW, ca.OP_POW, ca.OP_NOT, ca.OP_TWICE, ca.OP_SQ} <= ops
    src = (prelude(L) + lane_function(f, "ops_lanes", L)
           + "void call(const double* const* a, double* const* r) { ops_lanes(a, r); }\n")
    import ctypes

    lib = ctypes.CDLL(str(compile_source("ops", src, cache=tmp_path)))
    scalar = compile_functions([f], cache=tmp_path)[0]["ops"]
    xs = np.array([[0.0, -0.0, 1.5, -2.0], [np.inf, -np.inf, 1e-300, 5e-324], [3.0, 3.0, -7.25, 1e300],
                   [0.5, -0.5, np.nan, 2.0], [-1e-10, 4.0, 0.0, -3.0]])
    ys = np.array([[-0.0, 0.0, 1.5, 2.0], [1.0, -np.inf, -1e-300, 0.0], [3.0, -3.0, 7.25, 1e-300],
                   [-0.5, 0.5, 1.0, np.nan], [2.0, -4.0, -0.0, 0.25]])
    out = np.zeros((f.nnz_out(0), L))
    dp = ctypes.POINTER(ctypes.c_double)
    xi, yi = np.ascontiguousarray(xs), np.ascontiguousarray(ys)
    lib.call((dp * 2)(xi.ctypes.data_as(dp), yi.ctypes.data_as(dp)), (dp * 1)(out.ctypes.data_as(dp)))
    for lane in range(L):
        ref = np.array(scalar(xs[:, lane], ys[:, lane])).ravel()
        assert np.array_equal(ref.view(np.int64), out[:, lane].view(np.int64)), lane


def test_lane_code_refuses_what_it_cannot_write():
    x = ca.MX.sym("x")
    with pytest.raises(TypeError, match="SX function"):
        lane_function(ca.Function("m", [x], [x * 2]), "m", 4)
    s = ca.SX.sym("s")
    with pytest.raises(NotImplementedError, match="no lane form"):
        lane_function(ca.Function("t", [s], [ca.tanh(s)]), "t", 4)


def _tables(loop: ClosedLoop, params: Path, count: int) -> list:
    base = apply(loop.table, read_params(params), removed=loop.circuit.removed)
    rng = np.random.default_rng(11)
    free = [k for k in base.names if not base[k].fixed]
    v = base.values()
    moved = [base.with_values({k: v[base.index(k)] * (1 + 0.02 * rng.normal()) for k in free}) for _ in range(count - 2)]
    broken = base.with_values({k: v[base.index(k)] * (1 + 0.5 * rng.normal()) for k in free})  # falls early
    return [base, *moved, broken]


@pytest.mark.parametrize("scenario, params, duration, stop", [
    ("dirusso2023_native_stability.yaml", "results/native_stability/best.par", 1.25, True),  # pushes, noise, a partial block
    ("dirusso2023_walk.yaml", "specs/params/spinal.par", 1.55, True),  # spinal.par stops at its fall inside a block
    ("dirusso2023_walk.yaml", "specs/params/spinal.par", 1.55, False),  # runs on after it
])
def test_run_many_gives_every_candidate_its_own_run_to_the_bit(scenario, params, duration, stop):
    """Six candidates through four lanes (a lane whose run ends takes the next candidate): the
    solution, four moved a little, one moved far (it falls first, and hands its lane on), against
    each one's run alone: every recorded array, the fall and its time, the failure."""
    loop = ClosedLoop(ROOT / "specs" / "scenarios" / scenario, backend="compiled")
    try:
        tables = _tables(loop, ROOT / params, 6)
        alone = [loop.run(t, duration, stop_on_fall=stop) for t in tables]
        many = loop.run_many(tables, duration, stop_on_fall=stop, lanes=4)
    finally:
        loop.close()
    assert alone[-1].fell and alone[-1].fall_time < min(r.fall_time or duration for r in alone[:-1])  # the far one
    assert alone[0].fell == ("spinal.par" in params)  # spinal.par falls at 1.4 s on the Flen 1.8 plant
    for a, b in zip(alone, many, strict=True):
        assert (a.fell, a.fall_time, a.failed) == (b.fell, b.fall_time, b.failed)
        for k in RECORDED:
            assert np.array_equal(getattr(a, k), getattr(b, k)), k


def test_run_many_needs_the_compiled_backend_and_a_lane():
    loop = ClosedLoop(ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml", backend="pybullet")
    try:
        with pytest.raises(ValueError, match="compiled backend, not pybullet"):
            loop.run_many([None], 0.1)
    finally:
        loop.close()
    loop = ClosedLoop(ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml", backend="compiled")
    try:
        with pytest.raises(ValueError, match="lanes must be 1 or more"):
            loop.run_many([None], 0.1, lanes=0)
    finally:
        loop.close()


@pytest.mark.parametrize("executor", ["serial", "process"])
def test_a_search_with_lanes_is_the_search_without_to_the_bit(tmp_path, monkeypatch, executor):
    """An optimization on the compiled backend runs its candidates four side by side (serially
    or on two worker processes): every generation's objectives, the best and its parameters
    are those of the same search one candidate at a time."""
    import csv

    import runtime.optimize as optimize
    from runtime.cli import main

    walk, spinal = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml", ROOT / "specs" / "params" / "spinal.par"
    args = ["--init", str(spinal), "--generations", "2", "--popsize", "6", "--duration", "0.4", "--sigma", "0.3",
            "--executor", executor, "--workers", "2", "--backend", "compiled"]
    calls = []
    if executor == "serial":  # in this process: count the calls side by side (a worker's are out of reach)
        run_many = ClosedLoop.run_many
        monkeypatch.setattr(ClosedLoop, "run_many", lambda self, tables, *a, **k: calls.append(len(tables))
                            or run_many(self, tables, *a, **k))
    with warnings.catch_warnings():
        warnings.simplefilter("error", RuntimeWarning)  # no fall back to one at a time
        assert main(["optimize", str(walk), "--out", str(tmp_path / "lanes"), *args]) == 0
    assert executor == "process" or calls == [6, 6]  # each generation in one call of four lanes (the start: alone)
    monkeypatch.setattr(optimize, "lanes_for", lambda loop: 1)
    assert main(["optimize", str(walk), "--out", str(tmp_path / "one"), *args]) == 0
    columns = ("generation", "evaluations", "best", "median", "worst", "best_so_far", "sigma", "falls", "failed", "best_speed")
    rows = {}
    for name in ("lanes", "one"):
        with open(tmp_path / name / "history.csv") as fh:
            rows[name] = [tuple(r[c] for c in columns) for r in csv.DictReader(fh)]
    assert rows["lanes"] == rows["one"] and len(rows["one"]) == 2
    assert (tmp_path / "lanes" / "best.par").read_text() == (tmp_path / "one" / "best.par").read_text()


def test_run_many_runs_shorter_than_a_block_step_by_step_as_run_does(monkeypatch):
    """Under 100 steps a run needs no block: each is stepped one at a time, as run() does, and the
    lanes are never called."""
    from runtime.backends.lanes import LaneBlock

    calls = []
    monkeypatch.setattr(LaneBlock, "run", lambda self, backends: calls.append(len(backends)))
    loop = ClosedLoop(ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml", backend="compiled")
    try:
        tables = _tables(loop, ROOT / "specs" / "params" / "spinal.par", 3)
        alone = [loop.run(t, 0.05) for t in tables]
        many = loop.run_many(tables, 0.05)
    finally:
        loop.close()
    assert calls == []
    for a, b in zip(alone, many, strict=True):
        assert len(a.time) == len(b.time) == 50 and not a.fell
        for k in RECORDED:
            assert np.array_equal(getattr(a, k), getattr(b, k)), k
