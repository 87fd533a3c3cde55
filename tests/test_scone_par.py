"""SCONE .par files and YAML parameter files."""

from __future__ import annotations

import pytest
from conftest import INIT, reference_file

from compiler.scone_par import (
    ParFile,
    ParRow,
    apply,
    complete,
    format_par,
    format_yaml_params,
    from_table,
    match,
    read_par,
    read_params,
    read_yaml_params,
    write_params,
)
from netspec.errors import SpecError


def all_par_files():
    files = sorted(INIT.glob("*.par"))
    return files or [pytest.param(None, marks=pytest.mark.skip(reason="reference data not available"))]


def test_spinal_par_round_trip_is_byte_identical(tmp_path):
    src = reference_file(INIT / "spinal.par")
    pf = read_par(src)
    assert len(pf.rows) == 256 and pf.newline == "\r\n"
    assert format_par(pf).encode() == src.read_bytes()
    # through the YAML form and back
    y = tmp_path / "spinal.yaml"
    write_params(pf, y)
    back = tmp_path / "spinal.par"
    write_params(read_params(y), back)
    assert back.read_bytes() == src.read_bytes()


@pytest.mark.parametrize("src", all_par_files(), ids=lambda p: getattr(p, "name", "none"))
def test_every_reference_par_round_trips_values_exactly(tmp_path, src):
    pf = read_par(src)
    y = tmp_path / "p.yaml"
    y.write_text(format_yaml_params(pf))
    back = read_yaml_params(y)
    assert [(r.name, r.value, r.mean, r.std) for r in back.rows] == [(r.name, r.value, r.mean, r.std) for r in pf.rows]
    # files SCONE wrote itself come back byte for byte (some were edited by hand: "0.0      ")
    if "0.0 " not in src.read_text():
        assert format_par(back).encode() == src.read_bytes()


def test_match_spinal_par_to_the_paper_circuit(paper_circuit):
    pf = read_par(reference_file(INIT / "spinal.par"))
    m = match(pf, paper_circuit.parameters)
    assert m.summary() == {"matched": 240, "scenario": 16, "removed": 0, "unmatched": 0, "missing": 0}
    assert "pelvis_ty_u.offset" in m.scenario and "phase_left.offset" in m.matched
    table = apply(paper_circuit.parameters, pf)
    assert table["phase_oscillator.omega"].value == 3.9668673
    assert table["S00011.iliopsoas-pelvis_tilt.KP"].value == -2.2375125
    g = complete(pf, paper_circuit.parameters)
    assert {r.group for r in g.rows} == {"reflex", "cpg", "balance", "scenario"}
    assert format_par(g) == format_par(pf)  # nothing added, nothing changed


def test_complete_adds_missing_and_keeps_fixed(tmp_path):
    from conftest import SPECS

    from compiler import compile_spec

    circuit = compile_spec(SPECS / "pathologies" / "hip_cpg_only.yaml")
    p = tmp_path / "x.par"
    p.write_text("P0.ALL.PF->gastroc.ALL.MN.w\t0.7\t0.7\t0.1\t\nP0.ALL.PF->iliopsoas.ALL.MN.w\t0.3\t0.3\t0.1\t\n")
    pf = read_par(p)
    m = match(pf, circuit.parameters)
    (w,) = [d for d in m.diagnostics if d.code == "fixed-parameter"]
    assert w.location.line == 1 and "ignored" in w.message
    full = complete(pf, circuit.parameters)
    assert len(full.rows) == len(circuit.parameters)
    assert full.rows[0].value == 0.0 and full.rows[1].value == 0.3  # fixed at 0 by the overlay
    table = apply(circuit.parameters, pf)
    assert table["P0.ALL.PF->gastroc.ALL.MN.w"].value == 0.0 and table["P0.ALL.PF->iliopsoas.ALL.MN.w"].value == 0.3


def test_unmatched_names_are_errors_with_line(paper_circuit, tmp_path):
    p = tmp_path / "x.par"
    p.write_text("phase_oscillator.omega\t4\t4\t0.1\t\nbogus.L5.SN_Ia->x.L5.MN.w\t1\t1\t0.1\t\npelvis_tilt.offset\t0\t0\t0\t\n")
    pf = read_par(p)
    m = match(pf, paper_circuit.parameters)
    assert m.unmatched == ("bogus.L5.SN_Ia->x.L5.MN.w",) and m.scenario == ("pelvis_tilt.offset",)
    assert len(m.missing) == 239
    with pytest.raises(SpecError) as exc:
        apply(paper_circuit.parameters, pf)
    (d,) = exc.value.diagnostics
    assert d.code == "unmatched-parameter" and d.location.line == 2


@pytest.mark.parametrize(
    "text, line, col",
    [
        ("a\t1\t2\n", 1, 1),  # too few columns
        ("a\t1\t2\t3\nb\t1\tx\t3\n", 2, 5),  # not a number
        ("a\t1\t2\t3\na\t1\t2\t3\n", 2, 1),  # duplicate
    ],
)
def test_bad_par_files(tmp_path, text, line, col):
    p = tmp_path / "bad.par"
    p.write_text(text)
    with pytest.raises(SpecError) as exc:
        read_par(p)
    d = exc.value.diagnostics[0]
    assert (d.location.line, d.location.col) == (line, col)


def test_bad_yaml_parameter_file(tmp_path):
    p = tmp_path / "bad.yaml"
    p.write_text("netspec_parameters: 1\nparameters:\n  a: {value: 1, mena: 2}\n")
    with pytest.raises(SpecError) as exc:
        read_yaml_params(p)
    d = exc.value.diagnostics[0]
    assert d.code == "unknown-key" and (d.location.line, d.location.col) == (3, 17)


def test_export_priors_from_a_table(paper_circuit, tmp_path):
    pf = from_table(paper_circuit.parameters)
    out = tmp_path / "init.par"
    write_params(pf, out)
    back = read_par(out)
    assert back.names() == list(paper_circuit.parameters.names)
    assert back.rows[0] == ParRow("phase_oscillator.omega", 4.5, 4.5, 0.1, line=1)


def test_writes_are_atomic(tmp_path, monkeypatch):
    out = tmp_path / "x.par"
    out.write_text("old")
    pf = ParFile((ParRow("a", 1.0, 1.0, 0.1),))

    def boom(*a, **k):
        raise RuntimeError("disk full")

    import netspec.fileio as fio

    monkeypatch.setattr(fio.os, "replace", boom)
    with pytest.raises(RuntimeError):
        write_params(pf, out)
    assert out.read_text() == "old"
    assert list(tmp_path.iterdir()) == [out]  # no temporary left behind


def test_a_partial_published_file_is_merged_over_spinal_par(tmp_path):
    """scripts/replay_published.py: the partial file's values replace spinal.par's, names it adds
    come after, everything else stays spinal.par's."""
    import sys

    from conftest import ROOT

    sys.path.insert(0, str(ROOT / "scripts"))
    from replay_published import merged

    base = ROOT / "specs" / "params" / "spinal.par"
    partial = tmp_path / "partial.par"
    partial.write_text("phase_oscillator.omega\t4.5\t4.4\t0.01\nnot_in_spinal.w\t0.3\t0.2\t0.1\n")
    pf, original = merged(base, partial), read_params(base)
    values = pf.values()
    assert values["phase_oscillator.omega"] == 4.5 and values["not_in_spinal.w"] == 0.3
    assert pf.names()[: len(original.rows)] == original.names() and pf.names()[-1] == "not_in_spinal.w"
    assert all(values[n] == v for n, v in original.values().items() if n != "phase_oscillator.omega")
