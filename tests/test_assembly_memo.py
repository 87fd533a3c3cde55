"""`runtime.assembly.assemble` keeps the lowered parts of the scenarios it assembled (the
symbolic network and plant, and what backends compile from them), by content: a scenario that
differs only in its measures (a sweep's speed window) reuses them, anything else is built again,
and a run on reused parts is bit-identical to one on parts built from scratch."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ROOT

import runtime.assembly as assembly
from compiler.scone_par import apply, read_params
from netspec.errors import SpecError
from netspec.scenario import load_scenario
from runtime.assembly import assemble, clear_parts, network_override
from runtime.closed_loop import ClosedLoop

SCENARIO = ROOT / "specs" / "scenarios" / "dirusso2023_native_stability.yaml"
NETWORK = ROOT / "specs" / "examples" / "dirusso2023_native.yaml"
BEST = ROOT / "results" / "native_stability" / "best.par"


def _loop(speed: list[float]) -> ClosedLoop:
    return ClosedLoop(SCENARIO, backend="compiled", overrides=network_override(None, speed=speed))


def _run(loop: ClosedLoop) -> np.ndarray:
    table = apply(loop.table, read_params(BEST), removed=loop.circuit.removed)
    r = loop.run(table, 0.3, stop_on_fall=False)
    return np.hstack([r.q, r.activation, r.neurons])


def test_a_speed_window_reuses_the_parts_and_runs_bit_identically():
    a, b = _loop([1.0, 1.2]), _loop([0.5, 0.6])
    assert a.lowered_plant is b.lowered_plant and a.assembly.network is b.assembly.network
    assert a.backend.step_fn is b.backend.step_fn  # the compiled functions, once
    assert a.backend.a["x"] is not b.backend.a["x"]  # each loop its own arrays
    gait = [m for m in b.spec.measures if m.kind == "gait"]
    assert [(m.min_velocity, m.max_velocity) for m in gait] == [(0.5, 0.6)]  # the measures its own
    ra = _run(a)
    rb = _run(b)  # interleaved: the loops share functions, not state
    assert np.array_equal(ra, rb) and np.array_equal(ra, _run(a))
    clear_parts()
    fresh = _loop([1.0, 1.2])
    assert fresh.lowered_plant is not a.lowered_plant
    assert np.array_equal(_run(fresh), ra)  # reused parts run as parts built from scratch


def test_only_what_a_run_reads_shares_the_key():
    spec, base = load_scenario(SCENARIO)
    from netspec.plant import load_plant

    plant = load_plant(base / spec.plant)
    key = assembly._parts_key(spec, base, plant, NETWORK)
    for same in (assembly.with_speed_window(spec, [0.3, 0.4]), spec.replace({"perturbations": []}),
                 spec.replace({"duration": 2.0, "seed": 3, "sensor_noise": 0.0, "fall_height": 0.7})):
        assert assembly._parts_key(same, base, plant, NETWORK) == key
    for other in (spec.replace({"plant_substeps": 1}), spec.replace({"dt": 0.002}),
                  spec.replace({"stance_threshold": 0.2}), spec.replace({"muscle_forces": "substep"})):
        assert assembly._parts_key(other, base, plant, NETWORK) != key
    heavier = plant.model_copy(update={"gravity": [0.0, -9.7, 0.0]})
    assert assembly._parts_key(spec, base, heavier, NETWORK) != key


def test_the_pushes_bodies_not_their_schedule_key_the_compiled_functions():
    def loop(pushes: list[dict]) -> ClosedLoop:
        return ClosedLoop(SCENARIO, backend="compiled", overrides={"perturbations": pushes, "duration": 0.3})

    pelvis = loop([{"body": "pelvis", "start": 0.1, "duration": 0.1, "force": [100, 0, 0]}])
    later = loop([{"body": "pelvis", "start": 0.2, "duration": 0.05, "force": [-50, 0, 0]}])
    none = loop([])
    assert pelvis.lowered_plant is later.lowered_plant is none.lowered_plant  # one lowering
    assert pelvis.backend.step_fn is later.backend.step_fn  # the same body: one compiled step
    assert none.backend.step_fn is not pelvis.backend.step_fn  # no pushes: a step without them
    table = apply(pelvis.table, read_params(BEST), removed=pelvis.circuit.removed)
    a, b, c = (x.run(table).q for x in (pelvis, later, none))
    assert np.array_equal(a[:100], c[:100]) and not np.array_equal(a, c)  # the push acts from 0.1 s
    assert np.array_equal(b[:200], c[:200]) and not np.array_equal(a, b)  # each its own schedule


def test_an_edited_network_file_is_built_again(tmp_path):
    net = tmp_path / "net.yaml"
    head = f"extends: {NETWORK}\nname: edited\n"
    net.write_text(head)
    first = assemble(SCENARIO, network_override(net))
    net.write_text(head + "cpg: {reset: load_onset, reset_delay: 0.05, reset_threshold: 0.2}\n")
    second = assemble(SCENARIO, network_override(net))
    assert second.network is not first.network
    assert first.circuit.spec.cpg.reset_threshold == 0.1 and second.circuit.spec.cpg.reset_threshold == 0.2
    net.write_text(head + "cpg: {reset: load_onset, reset_delay: 0.05, reset_threshold: 0.2}\n")  # same bytes
    assert assemble(SCENARIO, network_override(net)).network is second.network
    net.write_text(head + "cpg: {reset: sideways}\n")
    with pytest.raises(SpecError):  # a bad edit is an error every time, never a stale build
        assemble(SCENARIO, network_override(net))
    assert len(assembly._PARTS) <= assembly.PARTS_KEPT


def test_an_evaluator_reuses_the_signals_of_the_same_measures_only():
    import runtime.measures as measures

    a, b, c = _loop([1.0, 1.2]), _loop([1.0, 1.2]), _loop([0.5, 0.6])
    ea, eb = a.evaluator(), b.evaluator()
    assert ea._signals is eb._signals and ea._rows == eb._rows
    table = apply(a.table, read_params(BEST), removed=a.circuit.removed)
    run = a.run(table, 0.3, stop_on_fall=False)
    kept = a.score(run)
    measures.clear_signals()
    fresh = _loop([1.0, 1.2])
    assert fresh.evaluator()._signals is not ea._signals
    assert fresh.score(run) == kept  # the kept function scores as a new one
    assert c.score(run).objective != kept.objective  # another window is another score
