"""Invalid specs: one fixture per checker rule, each with its diagnostic code and exact position.

Every fixture in ``tests/invalid/`` is a small overlay of ``tests/invalid/base/mini.yaml`` (itself
valid) that breaks one thing. For each one the table below gives the code that must be reported
and the 1-based line and column where it must point (the file is the fixture itself unless the
table names another). Positions were read off the fixture, not off the checker's output, and
each was confirmed by running it.

A row may be marked ``xfail`` (``bug=``) to document a checker bug: it asserts the correct
behaviour, strictly, so a fix makes it fail until the mark is removed.
"""

from __future__ import annotations

import re
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import pytest

from compiler.expand import Circuit, expand
from netspec.errors import CODES, Diagnostic, SpecError
from netspec.loader import load_spec
from runtime.cli import main

ROOT = Path(__file__).resolve().parent.parent
INVALID = Path(__file__).resolve().parent / "invalid"
BASES = sorted((INVALID / "base").glob("*.yaml"))
BASE = "base/mini.yaml"


def load(path: Path) -> Circuit:
    """What every entry point does: load (and check), then expand."""
    return expand(load_spec(path))


def diagnostics_of(path: Path) -> tuple[Diagnostic, ...]:
    """The diagnostics of a spec that must be rejected."""
    with pytest.raises(SpecError) as info:
        load(path)
    return info.value.diagnostics


def listing(diags: Sequence[Diagnostic]) -> str:
    return "\n".join(d.format() for d in diags) or "(no diagnostics)"


def case(
    name: str, code: str, line: int, col: int, where: str | None = None, bug: str | None = None
) -> object:
    """One row: ``name.yaml`` must give ``code`` at ``line:col`` of ``where`` (the fixture)."""
    marks = [pytest.mark.xfail(reason=bug, strict=True)] if bug else []
    return pytest.param(name, code, line, col, where or f"{name}.yaml", marks=marks, id=name)


CASES = [
    # -- YAML level ------------------------------------------------------------------------
    case("yaml_syntax_flow_sequence", "yaml-syntax", 5, 26),
    case("yaml_key_not_string", "yaml-key", 3, 3),
    case("not_a_mapping", "not-a-mapping", 2, 1),
    case("duplicate_muscle", "duplicate-name", 7, 3),
    # -- schema ----------------------------------------------------------------------------
    case("unknown_key_top", "unknown-key", 3, 1),
    case("unknown_key_muscle", "unknown-key", 5, 5),
    case("missing_action", "missing-key", 5, 5),  # the rule mapping that lacks the key
    case("wrong_type_delay", "wrong-type", 5, 12),
    case("sides_wrong_type", "wrong-type", 4, 21),
    case("extends_wrong_type", "wrong-type", 2, 10),
    case("bad_value_action", "bad-value", 5, 13),
    case("bad_value_tau", "bad-value", 5, 10),
    case("bad_value_role", "bad-value", 6, 13),
    case("bad_value_two_selectors", "bad-value", 4, 5),  # the patch as a whole
    # -- priors ----------------------------------------------------------------------------
    case("bad_prior", "bad-prior", 5, 12),
    case("flow_prior_unquoted", "bad-prior", 5, 22),
    case("inverted_bounds", "inverted-bounds", 5, 12),
    case("mean_out_of_bounds", "mean-out-of-bounds", 4, 10),
    case("sign_conflict", "sign-conflict", 5, 12),
    case("sign_conflict_set_patch", "sign-conflict", 6, 12),
    # -- references ------------------------------------------------------------------------
    case("unknown_muscle_antagonist", "unknown-muscle", 5, 31),
    case("unknown_muscle_balance", "unknown-muscle", 5, 5),
    case("unknown_muscle_when", "unknown-muscle", 6, 25),
    case("unknown_population_rule", "unknown-population", 7, 19),
    case("unknown_population_cpg", "unknown-population", 5, 17),
    case("unknown_activation", "unknown-activation", 5, 17),
    case("unknown_receptor", "unknown-receptor", 5, 15),
    case("unknown_state_gate", "unknown-state", 4, 23),
    case("unknown_state_when", "unknown-state", 6, 16),
    case("unknown_side", "unknown-side", 5, 5),
    case("receptor_mismatch_sensory", "receptor-mismatch", 4, 3),
    case("receptor_mismatch_inter", "receptor-mismatch", 5, 15),
    case("sensory_target", "sensory-target", 9, 19),
    case("sensory_target_edge", "sensory-target", 7, 17),
    case("self_antagonist", "self-antagonist", 5, 27),
    case("bad_template", "bad-template", 4, 11),
    case("bad_template_malformed", "bad-template", 5, 16),
    case("duplicate_rule_in_patch", "duplicate-name", 6, 7),
    # -- extends: a cycle is reported at the extends: that closes it -----------------------
    case("extends_cycle_a", "extends-cycle", 2, 10, where="extends_cycle_b.yaml"),
    case("extends_cycle_b", "extends-cycle", 2, 10, where="extends_cycle_a.yaml"),
    case("extends_missing", "extends-missing", 2, 10),
    # -- expansion and patches -------------------------------------------------------------
    case("patch_rules_nothing", "patch-selects-nothing", 5, 22),
    case("patch_edges_nothing", "patch-selects-nothing", 5, 34),
    case("unknown_node", "unknown-node", 7, 17),
    case("duplicate_parameter_edges", "duplicate-parameter", 10, 9),  # the second edge
    case("set_value_out_of_bounds", "bad-value", 6, 12),
    # -- found while writing this suite, fixed since ----------------------------------------
    case("duplicate_parameter", "duplicate-parameter", 6, 16),  # at the overlay's template
    case("bad_key_name", "bad-value", 4, 3),  # at the key itself
    case("patch_missing_op", "missing-key", 4, 5),
    case("patch_op_unknown", "bad-value", 4, 9),
    case("sign_conflict_edge", "sign-conflict", 9, 16),  # at the edge's prior
    case("cpg_weights_sensory", "sensory-target", 5, 17),
    case("balance_sensory", "bad-value", 4, 15),  # the PD needs the motor population
    case("prior_infinite_mean", "bad-prior", 4, 10),
    case("sides_same_suffix", "duplicate-name", 6, 15),
    case("top_typo_hides_references", "unknown-muscle", 6, 31),
    case("gait_invalid_hides_references", "unknown-muscle", 7, 31),  # gait: was left out of the partial check
    case("reflex_invalid_hides_references", "unknown-muscle", 14, 31),  # so were reflexes:
]


@pytest.mark.parametrize(("name", "code", "line", "col", "where"), CASES)
def test_invalid_fixture(name: str, code: str, line: int, col: int, where: str) -> None:
    path = INVALID / f"{name}.yaml"
    assert path.is_file(), path
    diags = diagnostics_of(path)
    text = listing(diags)
    assert "Traceback" not in text
    with_code = [d for d in diags if d.code == code]
    assert with_code, f"no {code} diagnostic for {path.name}:\n{text}"
    at = [d for d in with_code if d.location and (d.location.line, d.location.col) == (line, col)]
    assert at, f"no {code} at {line}:{col} for {path.name}:\n{text}"
    d = at[0]
    assert d.severity == "error"
    assert d.location.file.replace("\\", "/").endswith(where), d.location.file


def _rows(passing_only: bool = False) -> list[tuple]:
    return [tuple(c.values) for c in CASES if not (passing_only and c.marks)]


def test_table_covers_every_fixture() -> None:
    """Every YAML file in tests/invalid/ (bases aside) has a row, or a test of its own below."""
    own_tests = {"rule_no_edge", "multi_error"}
    on_disk = {p.stem for p in INVALID.glob("*.yaml")}
    assert on_disk - own_tests == {r[0] for r in _rows()}
    assert len(on_disk) >= 30


def test_table_codes_are_registered() -> None:
    assert {r[1] for r in _rows()} <= set(CODES)


REQUIRED_CODES = {
    "yaml-syntax", "duplicate-name", "unknown-key", "missing-key", "wrong-type", "bad-value",
    "bad-prior", "inverted-bounds", "mean-out-of-bounds", "sign-conflict", "unknown-muscle",
    "unknown-population", "unknown-activation", "unknown-receptor", "unknown-state",
    "unknown-side", "receptor-mismatch", "sensory-target", "self-antagonist", "bad-template",
    "duplicate-parameter", "extends-cycle", "extends-missing", "patch-selects-nothing",
    "unknown-node",
}


def test_every_required_code_has_a_passing_row() -> None:
    passing = {r[1] for r in _rows(passing_only=True)}
    assert REQUIRED_CODES <= passing, REQUIRED_CODES - passing


# ---------------------------------------------------------------- valid counterparts


@pytest.mark.parametrize("base", BASES, ids=lambda p: p.name)
def test_base_loads_cleanly(base: Path) -> None:
    circuit = load(base)
    assert circuit.graph.number_of_nodes() > 0
    assert len(circuit.parameters) > 0
    assert circuit.warnings == (), listing(circuit.warnings)


def test_rule_no_edge_is_a_warning_and_loading_succeeds() -> None:
    path = INVALID / "rule_no_edge.yaml"
    circuit = load(path)  # no SpecError
    warnings = [w for w in circuit.warnings if w.code == "rule-no-edge"]
    assert len(warnings) == 1, listing(circuit.warnings)
    w = warnings[0]
    assert w.severity == "warning"
    assert (w.location.line, w.location.col) == (10, 3)  # the rule's name
    assert w.location.file.endswith("rule_no_edge.yaml")
    assert "Ib_ext_IN" in w.message
    assert not [d for d in circuit.warnings if d.severity == "error"]


# ---------------------------------------------------------------- more precise bug checks


def test_invalid_sides_add_no_spurious_unknown_side() -> None:
    diags = diagnostics_of(INVALID / "sides_wrong_type.yaml")
    assert [d.code for d in diags] == ["wrong-type"], listing(diags)


def test_duplicate_parameter_reported_once() -> None:
    diags = diagnostics_of(INVALID / "duplicate_parameter.yaml")
    lines = [d.format() for d in diags]
    assert len(lines) == len(set(lines)), "\n".join(lines)


def test_flow_prior_unquoted_is_not_silently_accepted() -> None:
    """The comma in ``{P0: 0~0.1<-0.5,0.5>}`` ends the value: the error says to quote it."""
    diags = diagnostics_of(INVALID / "flow_prior_unquoted.yaml")
    (d,) = [d for d in diags if d.code == "bad-prior"]
    assert "quote" in d.message


def test_missing_file_is_an_io_error() -> None:
    with pytest.raises(SpecError) as info:
        load_spec(INVALID / "does_not_exist.yaml")
    assert [d.code for d in info.value.diagnostics] == ["io-error"]


# ---------------------------------------------------------------- the command line

MULTI = INVALID / "multi_error.yaml"
MULTI_EXPECTED = {
    (5, 5, "unknown-key"),
    (7, 31, "unknown-muscle"),
    (10, 13, "bad-value"),
    (14, 19, "unknown-population"),
    (16, 23, "unknown-state"),
}
LINE = re.compile(r"^(?P<file>.+?):(?P<line>\d+):(?P<col>\d+): error\[(?P<code>[a-z-]+)\]: \S")


def _check_output(out: str, err: str) -> None:
    assert "Traceback" not in out + err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    found = set()
    for ln in lines:
        m = LINE.match(ln)
        assert m, f"not FILE:LINE:COL: error[CODE]: ...: {ln!r}"
        assert m["file"].replace("\\", "/").endswith("tests/invalid/multi_error.yaml"), ln
        found.add((int(m["line"]), int(m["col"]), m["code"]))
    assert found == MULTI_EXPECTED, "\n".join(lines)
    assert len(lines) == len(MULTI_EXPECTED), "\n".join(lines)  # one line per error


def test_cli_check_reports_every_error(capsys: pytest.CaptureFixture[str]) -> None:
    rc = main(["check", str(MULTI)])
    out, err = capsys.readouterr()
    assert rc == 2
    _check_output(out, err)


def test_cli_check_subprocess() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "runtime.cli", "check", str(MULTI.relative_to(ROOT))],
        cwd=ROOT, capture_output=True, text=True, timeout=60,
    )
    assert proc.returncode == 2, proc.stdout + proc.stderr
    _check_output(proc.stdout, proc.stderr)
