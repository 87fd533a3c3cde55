"""`scripts/neighbourhood.py`: candidates drawn around a solution as CMA-ES's first generation
draws them, each run and described (fall, speeds, the direction of the fall)."""

from __future__ import annotations

import json

import numpy as np
from conftest import load_script
from test_sweep import BEST, SCENARIO

from compiler.scone_par import apply, read_params
from runtime.closed_loop import ClosedLoop


def test_the_draws_move_each_free_parameter_by_sigma_prior_deviations_within_its_bounds():
    loop = ClosedLoop(SCENARIO, backend="compiled")
    table = apply(loop.table, read_params(BEST), strict=True, removed=loop.circuit.removed)
    got = load_script("neighbourhood").draws(table, 0.1, 200, seed=3)
    free = [p for p in table if not p.fixed]
    assert all(set(d) == {p.name for p in free} for d in got)
    for p in free:
        v = np.array([d[p.name] for d in got])
        assert (v >= p.prior.lower).all() and (v <= p.prior.upper).all()
        if p.prior.std > 0 and p.prior.lower < p.value - 0.5 * p.prior.std and p.value + 0.5 * p.prior.std < p.prior.upper:
            assert 0.05 * p.prior.std < np.std(v - p.value) < 0.15 * p.prior.std  # sigma 0.1: about 0.1 of the prior's
    assert load_script("neighbourhood").draws(table, 0.1, 3, seed=3) == got[:3]  # the seed decides the draws
    loop.close()


def test_each_run_is_described_start_first(capsys):
    assert load_script("neighbourhood").main([str(SCENARIO), str(BEST), "--draws", "2", "--duration", "0.3", "--json"]) == 0
    runs = json.loads(capsys.readouterr().out)
    assert [r["draw"] for r in runs] == ["start", 0, 1]
    for r in runs:
        assert len(r["speed_per_second"]) == 1 and r["final_forward_speed"] is not None and r["falls"] in (True, False)
    assert runs[1]["speed"] != runs[2]["speed"]  # two draws, two runs
    assert load_script("neighbourhood").main([str(SCENARIO), str(BEST), "--draws", "1", "--duration", "0.3"]) == 0
    assert "| start |" in capsys.readouterr().out


def test_bad_options_and_files_exit_2(tmp_path, capsys):
    for bad in (["--sigma", "0"], ["--draws", "0"], ["--duration", "-1"]):
        assert load_script("neighbourhood").main([str(SCENARIO), str(BEST), *bad]) == 2
        assert "error[value]" in capsys.readouterr().err
    assert load_script("neighbourhood").main([str(SCENARIO), str(tmp_path / "none.par")]) == 2
    assert "none.par" in capsys.readouterr().err
