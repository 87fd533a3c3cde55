"""The checker table of ``netspec.checks``: one documented checker per rule.

Every checker's docstring names its diagnostic code(s) and shows a spec it rejects ("Not
allowed"). Each example is run here as an overlay of ``tests/invalid/base/mini.yaml``: the
checker alone must reject it with one of the codes it names, and so must the loader.
"""

from __future__ import annotations

import inspect
import re
import textwrap
from pathlib import Path

import pytest
import yaml

from netspec import checks
from netspec.checks import CHECKERS, check_references
from netspec.errors import CODES, SpecError
from netspec.loader import LoadedSpec, _load_chain, load_spec
from netspec.models import NetworkSpec

MINI = Path(__file__).resolve().parent / "invalid" / "base" / "mini.yaml"


def _doc(checker: object) -> str:
    return inspect.getdoc(checker) or ""


def codes_of(checker: object) -> set[str]:
    """The diagnostic codes a checker's docstring names (before its example)."""
    summary = _doc(checker).split("Not allowed")[0]
    return {c for c in re.findall(r"``([a-z-]+)``", summary) if c in CODES}


def example_of(checker: object) -> str:
    """The YAML of a checker's "Not allowed" section."""
    doc = _doc(checker)
    assert "Not allowed" in doc, checker
    block = doc.split("Not allowed", 1)[1].split(".. code-block:: yaml", 1)[1]
    return textwrap.dedent(block).strip("\n") + "\n"


def _ids(checker: object) -> str:
    return checker.__name__  # type: ignore[attr-defined]


def test_table_lists_each_checker_once() -> None:
    names = [c.__name__ for c in CHECKERS]
    assert len(names) == len(set(names))


def test_every_documented_rule_is_in_the_table() -> None:
    """A checker written but left out of CHECKERS would never run."""
    documented = {
        name for name, fn in inspect.getmembers(checks, inspect.isfunction)
        if fn.__module__ == checks.__name__ and "Not allowed" in _doc(fn)
    }
    assert documented == {c.__name__ for c in CHECKERS}


@pytest.mark.parametrize("checker", CHECKERS, ids=_ids)
def test_checker_is_documented(checker: object) -> None:
    doc = _doc(checker)
    assert doc.split("\n")[0].strip(), "a one-line summary naming the rule"
    assert codes_of(checker), "the summary names its diagnostic code(s), e.g. (``bad-value``)"
    assert isinstance(yaml.safe_load(example_of(checker)), dict)


@pytest.mark.parametrize("checker", CHECKERS, ids=_ids)
def test_checker_rejects_its_example(tmp_path: Path, checker: object) -> None:
    path = tmp_path / "example.yaml"
    path.write_text(f"extends: {MINI}\n" + example_of(checker))
    diags: list = []
    data, pos, files = _load_chain(path, (), diags, None)
    assert data is not None and not diags, [d.format() for d in diags]
    loaded = LoadedSpec(NetworkSpec.model_validate(data), pos, files)
    own = check_references(loaded, [checker])  # type: ignore[list-item]
    assert own, f"{_ids(checker)} finds nothing in its own example"
    assert {d.code for d in own} <= codes_of(checker), [d.format() for d in own]
    assert all(d.location is not None for d in own)
    with pytest.raises(SpecError) as info:
        load_spec(path)
    assert {d.code for d in info.value.diagnostics} & codes_of(checker)


def test_base_passes_every_checker() -> None:
    loaded = load_spec(MINI)
    for checker in CHECKERS:
        assert list(checker(checks.Context(loaded))) == [], checker.__name__
