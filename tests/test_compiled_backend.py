"""The compiled backend (the skeleton's Lagrangian in the closed loop's C function) against the
PyBullet backend and OpenSim; the muscles stepped with each skeleton substep."""

import importlib.util
import re
import sys
from pathlib import Path

import numpy as np
import pytest

from compiler.scone_par import apply, read_params
from runtime.cli import main
from runtime.closed_loop import ClosedLoop

ROOT = Path(__file__).resolve().parent.parent
NATIVE = ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml"
WALKS = ROOT / "specs" / "params" / "spinall_good_ankle_perturbations.par"  # walks 10 s on every backend
MODEL = ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "models" / "gait9dof18musc_Thelen_20170320.osim"


def _run(backend: str, forces: str, duration: float):
    loop = ClosedLoop(NATIVE, backend=backend, overrides={"muscle_forces": forces})
    try:
        table = apply(loop.table, read_params(WALKS), removed=loop.circuit.removed)
        r = loop.run(table, duration, stop_on_fall=False)
        return r, loop.score(r), loop.gait(r)
    finally:
        loop.close()


def _largest(a, b, seconds: float) -> tuple[float, float]:
    """Largest pelvis-height (mm) and joint-angle (deg) difference over the first ``seconds``."""
    k = int(round(seconds / 0.001))
    d = np.abs(a.q[:k] - b.q[:k])
    return float(d[:, 2].max() * 1e3), float(np.degrees(np.delete(d, [1, 2], axis=1).max()))


@pytest.fixture(scope="module")
def runs():
    return {(be, f): _run(be, f, 10.0) for be in ("compiled", "pybullet") for f in ("held", "substep")}


@pytest.mark.parametrize("forces", ["held", "substep"])
def test_the_compiled_backend_walks_as_pybullet_does(runs, forces):
    """The same walking solution, 10 s on both backends: both walk, at speeds within 1 % and
    efforts within 2 % of each other, objectives within 10 % (measured on the Flen 1.8 plant at
    0.5 ms: held 34.96 / 35.09, substep 33.71 / 36.45: the knee-limit term, 13.5 / 15.6, is what
    two trajectories that part after some seconds of walking differ most in; on the paper's plant
    at 0.25 ms, substep: 15.571 / 15.572, at 1.100 m/s)."""
    (rc, sc, _), (rp, sp, _) = runs["compiled", forces], runs["pybullet", forces]
    assert not rc.fell and not rp.fell and rc.failed is None
    vc, vp = sc.terms[0].details["speed"], sp.terms[0].details["speed"]
    assert abs(vc - vp) < 0.01 * vp and 1.05 < vc < 1.25
    ec, ep = (next(t.weighted for t in s.terms if t.name == "Effort") for s in (sc, sp))
    assert abs(ec - ep) < 0.02 * ep
    assert abs(sc.objective - sp.objective) < 0.1 * sp.objective
    assert rc.info["plant_backend"] == "compiled"


@pytest.mark.parametrize("forces, mm, deg", [("held", 0.02, 0.05), ("substep", 0.3, 0.2)])
def test_the_compiled_and_pybullet_backends_agree_over_a_second(runs, forces, mm, deg):
    """The two skeletons integrate the same kinematics by the same scheme (semi-implicit Euler at
    the scenario's skeleton step): they differ by PyBullet's constraint solver on the knee's ties. Measured: held
    0.003 mm / 0.014 deg, substep 0.13 mm / 0.10 deg over the first second."""
    h_mm, h_deg = _largest(runs["compiled", forces][0], runs["pybullet", forces][0], 1.0)
    assert h_mm < mm and h_deg < deg, (h_mm, h_deg)


def test_muscles_with_each_substep_change_the_gait_a_little(runs):
    """The option is not a no-op: the two ways of stepping the muscles part by tenths of a degree
    (measured 0.39 deg in the first 0.1 s)."""
    _, deg = _largest(runs["compiled", "substep"][0], runs["compiled", "held"][0], 0.1)
    assert 0.05 < deg < 2.0


def test_simulate_on_the_compiled_backend_writes_it(tmp_path):
    out = tmp_path / "run"
    assert main(["simulate", str(NATIVE), "--params", str(WALKS), "--out", str(out), "--duration", "0.3",
                 "--backend", "compiled", "--no-report"]) == 0
    import json

    s = json.loads((out / "summary.json").read_text())
    assert s["backend"] == "compiled" and not s["fell"]


def test_unequal_muscle_shares_are_a_located_error(tmp_path, capsys):
    src = re.sub(r"^muscle_substeps: 8.*$", "muscle_substeps: 3", NATIVE.read_text(), count=1, flags=re.M)
    for key in ("plant: ../plants/gait9dof18musc.yaml", "network: ../examples/dirusso2023_native.yaml",
                "file: ../initial_states/f0918_init_walk_20170205.sto"):
        k, rel = key.split(": ")
        src = src.replace(key, f"{k}: {(NATIVE.parent / rel).resolve()}")
    path = tmp_path / "s.yaml"
    path.write_text(src)
    line = next(i for i, t in enumerate(src.splitlines(), 1) if t.startswith("muscle_substeps: 3"))
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:{line}:" in err and "error[bad-value]" in err and "a multiple of 4" in err


@pytest.mark.skipif(importlib.util.find_spec("opensim") is None, reason="OpenSim is not installed (pip install -e .[test])")
@pytest.mark.skipif(not MODEL.exists(), reason=f"the paper's model {MODEL} is not present (../shared/reference)")
@pytest.mark.parametrize("engine", ["compiled", "pybullet"])
@pytest.mark.parametrize("case", ["release", "closed_loop"])
def test_open_loop_parity_with_opensim_with_the_muscles_in_each_substep(engine, case):
    """The exact-plant issue's bounds, 0.5 s against OpenSim 4.6 at accuracy 1e-10, with the
    scenarios' 0.5 ms skeleton steps and the muscles stepped with them: pelvis height within 5 mm
    and every angle within 2 deg, for the release from the paper's initial load and under a walking
    closed loop's excitations. Measured: release 1.1 mm / 1.08 deg, closed loop 0.36-0.46 mm /
    0.89-0.94 deg (the forces held over the 1 ms control step give 2.28 deg there)."""
    sys.path.insert(0, str(ROOT / "scripts"))
    import step_size_table as sst

    from netspec.plant import load_plant
    from runtime.initial_state import read_sto, set_initial_load

    plant = load_plant(sst.PLANT)
    names = list(plant.coordinates)
    if case == "release":
        q0, u0 = read_sto(sst.STO, plant)
        c = {"q0": set_initial_load(plant, q0, u0, 0.5), "u0": u0, "activation": 0.01}
    else:
        c = sst.closed_loop_case(0.5)
    ref, _ = sst.opensim(c, names, plant, 0.5, "RungeKuttaMerson", 1e-10, None)
    q, _ = sst.ours(c, plant, 0.5, ref["fiber_lengths"], 2, 4, "trapezoidal", False, engine, "substep")
    dev = sst.deviations(q, ref["q"], plant, names)
    assert dev["pelvis_ty_mm"] < 5.0 and dev["largest_angle_deg"] < 2.0, dev


WALK = ROOT / "specs" / "scenarios" / "dirusso2023_walk.yaml"
SPINAL = ROOT / "specs" / "params" / "spinal.par"


def _walk_with(tmp_path, extra: str):
    """The walk scenario, extended by a file that sets ``extra``."""
    path = tmp_path / "variant.yaml"
    path.write_text(f"netspec: 1\nkind: scenario\nextends: {WALK}\nname: variant\n{extra}\n")
    return path


def test_a_scenario_names_its_plant_backend(tmp_path):
    import json

    variant = _walk_with(tmp_path, "plant_backend: compiled")
    out = tmp_path / "run"
    assert main(["simulate", str(variant), "--params", str(SPINAL), "--out", str(out), "--duration", "0.2", "--no-report"]) == 0
    assert json.loads((out / "summary.json").read_text())["backend"] == "compiled"
    # the command line still wins
    assert main(["simulate", str(variant), "--params", str(SPINAL), "--out", str(out / "pb"), "--duration", "0.2",
                 "--no-report", "--backend", "pybullet"]) == 0
    assert json.loads((out / "pb" / "summary.json").read_text())["backend"] == "pybullet"


@pytest.mark.parametrize("command", ["check", "simulate"])
def test_an_unknown_plant_backend_is_located_at_its_line(tmp_path, capsys, command):
    variant = _walk_with(tmp_path, "plant_backend: compield")
    line = variant.read_text().splitlines().index("plant_backend: compield") + 1
    args = [command, str(variant)] + (["--out", str(tmp_path / "o")] if command == "simulate" else [])
    assert main(args) == 2
    err = capsys.readouterr().err
    assert f"{variant}:{line}:" in err and "did you mean 'compiled'" in err and "allowed: compiled, opensim, opensim3, pybullet" in err
    assert not (tmp_path / "o").exists()


def test_optimize_on_one_backend_replays_on_another(tmp_path, capsys):
    import json

    out = tmp_path / "opt"
    assert main(["optimize", str(WALK), "--out", str(out), "--init", str(SPINAL), "--generations", "1", "--popsize", "2",
                 "--duration", "0.3", "--executor", "serial", "--backend", "compiled", "--replay-backend", "pybullet"]) == 0
    s = json.loads((out / "summary.json").read_text())
    assert s["backend"] == "compiled" and s["final"]["backend"] == "compiled" and s["replay"]["backend"] == "pybullet"
    assert s["settings"]["backend"] == "compiled"
    # the same candidate, 0.3 s, on two plants that agree to hundredths of a degree: nearly the same objective
    assert s["replay"]["objective"] == pytest.approx(s["final"]["objective"], rel=0.02)
    assert "replay on pybullet" in capsys.readouterr().out
    # resuming on another backend is another problem: refused
    assert main(["optimize", str(WALK), "--out", str(out), "--init", str(SPINAL), "--generations", "2", "--popsize", "2",
                 "--duration", "0.3", "--executor", "serial", "--resume"]) == 2
    assert "backend 'compiled' (now None)" in capsys.readouterr().err


def test_an_unknown_replay_backend_is_refused_before_the_search(tmp_path, capsys):
    out = tmp_path / "opt"
    assert main(["optimize", str(WALK), "--out", str(out), "--generations", "1", "--popsize", "2", "--duration", "0.1",
                 "--executor", "serial", "--replay-backend", "bullet"]) == 2
    assert "--replay-backend 'bullet' is not registered" in capsys.readouterr().err
    assert not (out / "checkpoint.pkl").exists()


def test_imitate_closes_the_loop_on_a_backend(tmp_path, capsys):
    import json

    rec = tmp_path / "rec"
    assert main(["simulate", str(WALK), "--params", str(SPINAL), "--out", str(rec), "--duration", "0.2", "--no-report"]) == 0
    out = tmp_path / "fit"
    assert main(["imitate", str(WALK), "--reference", str(rec), "--init", str(SPINAL), "--out", str(out), "--max-iter", "1",
                 "--no-compile", "--freeze", "@reflex", "--backend", "compiled"]) == 0
    rp = json.loads((out / "summary.json").read_text())["replay"]
    # spinal.par (fitted for one iteration, nearly itself) falls at 1.4 s on this scenario, as in PyBullet
    assert rp["backend"] == "compiled" and rp["fell"] and 1.0 < rp["fall_time"] < 2.0
    assert "closed loop on compiled: fell at" in capsys.readouterr().out


@pytest.mark.parametrize("scenario, params, duration, stop", [
    ("dirusso2023_native_stability.yaml", "results/native_stability/best.par", 1.25, True),  # pushes, noise, a partial block
    ("dirusso2023_walk.yaml", "specs/params/spinal.par", 1.55, True),  # stops at its fall inside a block
    ("dirusso2023_walk.yaml", "specs/params/spinal.par", 1.55, False),  # runs on after it
])
def test_blocks_of_steps_record_what_the_step_by_step_loop_records(scenario, params, duration, stop):
    """The compiled backend runs 100 control steps per call; the run it gives is the
    step-by-step loop's to the bit: every recorded array, the fall and its time."""
    loop = ClosedLoop(ROOT / "specs" / "scenarios" / scenario, backend="compiled")
    try:
        table = apply(loop.table, read_params(ROOT / params), removed=loop.circuit.removed)
        blocks = loop.run(table, duration, stop_on_fall=stop)
        cls = type(loop.backend)  # hide the capability: the loop then steps one at a time
        saved = cls.run_block
        try:
            del cls.run_block
            steps = loop.run(table, duration, stop_on_fall=stop)
        finally:
            cls.run_block = saved
    finally:
        loop.close()
    assert (blocks.fell, blocks.fall_time, blocks.failed) == (steps.fell, steps.fall_time, steps.failed)
    assert blocks.fell == ("spinal.par" in params)  # spinal.par falls at 1.4 s on the Flen 1.8 plant
    fall_rows = int(round(steps.fall_time / loop.spec.dt)) + 1 if blocks.fell else None
    assert len(blocks.time) == len(steps.time) == (fall_rows if stop and blocks.fell else int(round(duration * 1000)))
    for f in ("q", "qdot", "grf", "com", "com_velocity", "excitation", "probes", "activation", "fiber_length", "neurons",
              "gait_state"):
        assert np.array_equal(getattr(blocks, f), getattr(steps, f)), f


def test_the_split_step_is_the_one_function_to_the_bit():
    """At more than two substeps the compiled step is a head and calls of the substep's function
    (1.79x faster at four: the one expanded function outgrows the caches; docs/plant.md); the
    same arithmetic, so the same outputs to the bit, here at a state of the native scenario."""
    from runtime.assembly import assemble
    from runtime.backends.compiled import compiled_step_function

    asm = assemble(NATIVE)
    assert asm.spec.plant_substeps == 4
    one, _, _ = compiled_step_function(asm, split=False)
    split, _, _ = compiled_step_function(asm, split=True)
    assert split.n_instructions() < 0.5 * one.n_instructions()
    rng = np.random.default_rng(3)
    args = {one.name_in(i): rng.uniform(-0.1, 0.1, one.size_in(i)) for i in range(one.n_in())}
    args["muscles"] = rng.uniform(0.05, 0.1, one.size_in("muscles"))  # activations and fiber lengths (m)
    outs = [(np.array(a), np.array(b)) for a, b in zip(one(**args).values(), split(**args).values(), strict=True)]
    assert all(np.isfinite(a).all() for a, _ in outs)
    for a, b in outs:
        assert np.array_equal(a, b)


def _assert_substeps_equal(asm: object, one: object, other: object, seed: int) -> None:
    """Two builds of the native plant's coupled substep give finite outputs equal to the bit at 20
    random states (postures, speeds, activations, fiber lengths, excitations, pushes)."""
    rng = np.random.default_rng(seed)
    q0 = np.array([c.default for c in asm.plant.coordinates.values()])
    nm = len(asm.lowered_plant.muscles)
    for _ in range(20):
        ms = np.empty(2 * nm)
        ms[0::2], ms[1::2] = rng.uniform(0.01, 1.0, nm), rng.uniform(0.05, 0.12, nm)
        args = {"q": q0 + rng.uniform(-0.3, 0.3, q0.size), "qdot": rng.uniform(-2, 2, q0.size), "muscles": ms,
                "excitation": rng.uniform(0, 1, nm), "tau_push": rng.uniform(-5, 5, q0.size)}
        a, b = one(**args), other(**args)
        for k in a:
            assert np.isfinite(np.array(a[k])).all() and np.array_equal(np.array(a[k]), np.array(b[k])), k


def test_the_default_build_flags_give_plain_O2s_results_to_the_bit(tmp_path):
    """DEFAULT_FLAGS build for the machine's own instruction set without fused multiply-adds (1.13-1.16x
    faster, docs/plant.md): no operation is reordered or approximated, so a substep of the native
    scenario's plant (geometry, the muscles, contact, limits and the skeleton's update) gives
    plain -O2's outputs to the bit at random states."""
    from compiler.build import DEFAULT_FLAGS, PORTABLE_FLAGS, compile_functions
    from compiler.plant.skeleton import coupled_substep
    from runtime.assembly import assemble

    asm = assemble(NATIVE)
    f = coupled_substep(asm.lowered_plant)
    built = {fl: compile_functions([f], flags=fl, cache=tmp_path)[0]["coupled_substep"] for fl in (DEFAULT_FLAGS, PORTABLE_FLAGS)}
    assert DEFAULT_FLAGS != PORTABLE_FLAGS and "-ffp-contract=off" in DEFAULT_FLAGS
    _assert_substeps_equal(asm, built[DEFAULT_FLAGS], built[PORTABLE_FLAGS], seed=5)


def test_casadis_helpers_rewritten_give_the_generated_codes_results_to_the_bit(tmp_path, monkeypatch):
    """compiler.build.inline_helpers makes CasADi's helpers static (inlinable, no call through the
    procedure linkage table) and fmin/fmax two comparisons (1.17x on the native control step,
    docs/plant.md): the same double for every pair of numbers, signed zeros and infinities included,
    and a substep of the native plant the same to the bit at random states."""
    import casadi as ca

    import compiler.build as build
    from compiler.plant.skeleton import coupled_substep
    from runtime.assembly import assemble

    x, y = ca.SX.sym("x"), ca.SX.sym("y")
    mm = ca.Function("minmax", [x, y], [ca.fmin(x, y), ca.fmax(x, y), ca.fmin(y, x), ca.fmax(y, x)])
    asm = assemble(NATIVE)
    sub = coupled_substep(asm.lowered_plant)
    built = {}
    for inline in (True, False):
        monkeypatch.setattr(build, "INLINE_HELPERS", inline)
        funcs, info = build.compile_functions([mm, sub], cache=tmp_path)
        built[inline] = funcs
        code = (info.library.parent / "network.c").read_text()
        assert ("return fmin(x, y)" in code) is not inline
        assert (re.search(r"^casadi_real casadi_sq\(", code, flags=re.M) is None) is inline
    special = [0.0, -0.0, 1.0, -1.0, 1e-300, -1e-300, 5e-324, np.inf, -np.inf, 2.5, 2.5]
    for a in special:
        for b in special:
            got, ref = (np.array([float(v) for v in built[k]["minmax"](a, b)]) for k in (True, False))
            assert np.array_equal(got.view(np.int64), ref.view(np.int64)), (a, b)
    _assert_substeps_equal(asm, built[True]["coupled_substep"], built[False]["coupled_substep"], seed=7)


def test_helpers_casadi_no_longer_generates_are_an_error_not_a_silent_skip():
    import compiler.build as build

    with pytest.raises(RuntimeError, match="fmin/fmax helpers .*INLINE_HELPERS = False"):
        build.inline_helpers("casadi_real casadi_fmin(casadi_real x, casadi_real y) {\n  return fmin(x, y);\n}\n")
    # a library whose code takes no minimum has no such helper: nothing to rewrite there
    assert build.inline_helpers("casadi_real casadi_sq(casadi_real x) { return x*x;}\n").startswith("static ")


def test_a_build_for_the_machines_processor_is_keyed_by_it(monkeypatch):
    import casadi as ca

    import compiler.build as build

    x = ca.SX.sym("x")
    f = ca.Function("f", [x], [ca.sqrt(x)])
    keys = {}
    for cpu in ("one", "another"):
        monkeypatch.setattr(build, "processor_id", lambda cpu=cpu: cpu)
        keys[cpu] = (build.build_key([f], "gcc", build.DEFAULT_FLAGS), build.build_key([f], "gcc", build.PORTABLE_FLAGS))
    assert keys["one"][0] != keys["another"][0]  # -march=native: another processor, another library
    assert keys["one"][1] == keys["another"][1]  # plain -O2 runs on any processor of the machine type


def test_a_compiler_that_refuses_the_default_flags_builds_portably_with_a_warning(tmp_path, monkeypatch):
    import shutil

    import casadi as ca

    import compiler.build as build

    gcc = shutil.which("gcc")
    fake = tmp_path / "cc"  # a compiler without -march=native
    fake.write_text(f'#!/bin/sh\nfor a in "$@"; do [ "$a" = -march=native ] && {{ echo "unknown option $a" >&2; exit 1; }}; done\n'
                    f'exec {gcc} "$@"\n')
    fake.chmod(0o755)
    monkeypatch.setattr(build, "_warned_portable", False)
    x = ca.SX.sym("x")
    f = ca.Function("g", [x], [ca.exp(x) * 2])
    with pytest.warns(RuntimeWarning, match="refused .*-march=native.*building with -O2"):
        funcs, info = build.compile_functions([f], compiler=str(fake), cache=tmp_path / "cache")
    assert info.flags == build.PORTABLE_FLAGS and info.backend == "c" and float(funcs["g"](0.5)) == float(f(0.5))
    assert sorted(p.name for p in (tmp_path / "cache").iterdir()) == [info.key]  # nothing left of the refused build


def test_netspec_cflags_sets_the_flags_of_a_build(tmp_path, monkeypatch):
    import casadi as ca

    import compiler.build as build

    monkeypatch.setenv("NETSPEC_CFLAGS", "-O1 -fno-math-errno")
    x = ca.SX.sym("x")
    _, info = build.compile_functions([ca.Function("h", [x], [x * x])], cache=tmp_path)
    assert info.flags == ("-O1", "-fno-math-errno")


def _build_at_once(barrier, cache: str, results) -> None:  # one of two processes that need one library at once
    import casadi as ca

    from compiler.build import compile_functions

    x = ca.SX.sym("x")
    f = ca.Function("k", [x], [ca.sin(x) * 3 + x * x])
    barrier.wait()
    funcs, info = compile_functions([f], cache=Path(cache))
    results.put((info.cached, float(funcs["k"](0.25))))


def test_two_processes_that_need_one_new_library_compile_it_once(tmp_path):
    """The test files on two cores (the README's command) or a pool's workers can need the same
    library at the same moment: one compiles it, the other waits on the key's lock and loads it."""
    import multiprocessing as mp

    ctx = mp.get_context("fork")
    barrier, results = ctx.Barrier(2), ctx.Queue()
    procs = [ctx.Process(target=_build_at_once, args=(barrier, str(tmp_path), results)) for _ in range(2)]
    for p in procs:
        p.start()
    got = [results.get(timeout=120) for _ in procs]
    for p in procs:
        p.join(timeout=30)
        assert p.exitcode == 0
    assert sorted(c for c, _ in got) == [False, True]  # one built, one found it built
    assert got[0][1] == got[1][1]
    (folder,) = tmp_path.iterdir()
    assert sorted(p.name for p in folder.iterdir()) == [".lock", "libnetwork.so", "network.c"]


@pytest.mark.parametrize("scenario, params", [
    ("dirusso2023_native_stability.yaml", "results/native_stability/best.par"),  # two substeps: one SX step
    ("dirusso2023_native.yaml", "specs/params/spinall_good_ankle_perturbations.par"),  # four: the split step
])
def test_the_c_block_is_the_mx_block_to_the_bit(scenario, params):
    """run_block calls compiled_block_c, the block as a C loop over CasADi's step: from the same
    state under random pushes and noise, its end state and every row (the sums of the finiteness
    checks too) are the MX block's (compiled_block, the same library) to the bit."""
    from compiler.build import bind
    from runtime.backends.compiled import BLOCK_RECORDS

    loop = ClosedLoop(ROOT / "specs" / "scenarios" / scenario, backend="compiled")
    try:
        be = loop.backend
        assert be._clib is not None
        table = apply(loop.table, read_params(ROOT / params), removed=loop.circuit.removed)
        q0, u0 = loop.assembly.initial_state(table)
        be.reset(loop.assembly.parameters(table), q0, u0)
        rng = np.random.default_rng(2)
        be.block_force[:] = rng.normal(0, 20, be.block_force.shape)
        be.block_noise[:] = rng.normal(0, 0.01, be.block_noise.shape)
        a = be.a
        state = [x.copy() for x in (be.q, be.qdot, a["x"], a["muscles"], a["prev"])]
        ins = (*state, a["p"], be.block_force, be.block_noise)
        end = [np.zeros_like(x) for x in state]
        rows = {k: np.zeros_like(be.block_rows[k]) for k in BLOCK_RECORDS}
        _, mx = bind(be.block_fn, ins, end + [rows[k] for k in BLOCK_RECORDS])
        mx()
        be.run_block()
        assert all(np.array_equal(x, y) for x, y in zip(end, (be.q, be.qdot, a["x"], a["muscles"], a["prev"]), strict=True))
        for k in BLOCK_RECORDS:
            assert np.isfinite(rows[k]).all() and np.array_equal(rows[k].view(np.int64), be.block_rows[k].view(np.int64)), k
    finally:
        loop.close()
