"""The loader's partial check: reference errors are still reported when a schema error elsewhere
makes the spec invalid.

``_partial_reference_checks`` once listed the spec's sections by hand and lacked ``gait`` and
``reflexes``: an invalid ``gait:`` block made a misspelt muscle elsewhere disappear. The sections
now come from ``NetworkSpec.model_fields``; the tests below fail when a field is not handled.
"""

from __future__ import annotations

import copy
import typing
from pathlib import Path
from typing import Any

import pydantic
import pytest
import yaml

from netspec.errors import Diagnostic, SpecError
from netspec.loader import (
    BLOCK_SECTIONS,
    BLOCK_STAND_INS,
    ENTRY_SECTIONS,
    STAND_IN_SECTIONS,
    _partial_reference_checks,
    _placeholder,
    load_spec,
)
from netspec.models import NetworkSpec
from netspec.yamlpos import load_yaml

INVALID = Path(__file__).resolve().parent / "invalid"
MINI = INVALID / "base" / "mini.yaml"


def found(path: Path) -> set[tuple[str, int, int]]:
    with pytest.raises(SpecError) as info:
        load_spec(path)
    diags = info.value.diagnostics
    assert all(d.location and d.location.file.endswith(path.name) for d in diags), diags
    return {(d.code, d.location.line, d.location.col) for d in diags}


# ---------------------------------------------------------------- the regressions


def test_invalid_gait_block_keeps_other_reference_errors() -> None:
    assert found(INVALID / "gait_invalid_hides_references.yaml") == {
        ("bad-value", 4, 15),  # gait.leg_length: -1
        ("unknown-muscle", 7, 31),  # vasti's antagonist rect_fem
    }


def test_invalid_reflex_entry_keeps_other_reference_errors() -> None:
    assert found(INVALID / "reflex_invalid_hides_references.yaml") == {
        ("bad-value", 8, 12),  # reflexes.soleus_stretch.delay: -0.01
        ("unknown-muscle", 10, 14),  # the valid reflex drive: target solues
        ("unknown-muscle", 14, 31),  # vasti's antagonist rect_fem
    }


# ---------------------------------------------------------------- every field is handled


def _is_named_entries(annotation: Any) -> bool:
    """``dict[name, Model]`` (optionally wrapped), read off the annotation independently."""
    args = typing.get_args(annotation)
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _is_named_entries(args[0])
    return origin is dict and isinstance(args[1], type) and issubclass(args[1], pydantic.BaseModel)


def test_sections_partition_the_model_fields() -> None:
    fields = set(NetworkSpec.model_fields)
    assert set(ENTRY_SECTIONS) | set(BLOCK_SECTIONS) == fields
    assert not set(ENTRY_SECTIONS) & set(BLOCK_SECTIONS)
    assert {"muscles", "populations", "rules", "reflexes"} <= set(ENTRY_SECTIONS)
    assert {"gait", "cpg", "balance", "patches"} <= set(BLOCK_SECTIONS)
    for name, model in ENTRY_SECTIONS.items():
        annotation = NetworkSpec.model_fields[name].annotation
        assert _is_named_entries(annotation), name
        assert typing.get_args(annotation)[1] is model


def test_required_blocks_have_stand_ins() -> None:
    """A required block that is invalid is replaced, else the whole partial check is lost."""
    required = {n for n in BLOCK_SECTIONS if NetworkSpec.model_fields[n].is_required()}
    assert required <= set(BLOCK_STAND_INS), required - set(BLOCK_STAND_INS)
    for name, stand_in in BLOCK_STAND_INS.items():
        pydantic.TypeAdapter(NetworkSpec.model_fields[name].annotation).validate_python(stand_in)


@pytest.mark.parametrize("section", STAND_IN_SECTIONS)
@pytest.mark.parametrize("value", [{}, 12345, {"kind": "sensory"}, {"kind": "bogus"}])
def test_stand_ins_are_valid_entries(section: str, value: Any) -> None:
    assert section in ENTRY_SECTIONS
    ENTRY_SECTIONS[section].model_validate(_placeholder(section, value))


INVALID_VALUES = (12345, "not valid", [12345], {"not_a_key": 12345})


def _break(data: dict[str, Any], field: str) -> None:
    """Make ``field`` invalid: a bad entry in a mapping of named entries, else a bad value."""
    if field in ENTRY_SECTIONS:
        data.setdefault(field, {})["zz_invalid"] = 12345
        return
    adapter = pydantic.TypeAdapter(NetworkSpec.model_fields[field].annotation)
    for value in INVALID_VALUES:
        try:
            adapter.validate_python(value)
        except pydantic.ValidationError:
            data[field] = value
            return
    raise AssertionError(f"no invalid value for NetworkSpec.{field}: extend INVALID_VALUES")


@pytest.mark.parametrize("field", list(NetworkSpec.model_fields))
def test_every_field_invalid_keeps_other_reference_errors(tmp_path: Path, field: str) -> None:
    """An invalid value in any section: a misspelt muscle elsewhere is still reported.

    A field added to ``NetworkSpec`` that the partial check does not handle (the whole check
    given up, or the section kept and its error fatal) fails here.
    """
    data = yaml.safe_load(MINI.read_text())
    data["muscles"]["vasti"]["antagonists"] = ["hamstrings", "rect_fem"]
    if field != "muscles":  # the misspelt antagonist must stay in a valid entry
        _break(data, field)
    else:
        data["muscles"]["zz_invalid"] = 12345
    path = tmp_path / "spec.yaml"
    path.write_text(yaml.safe_dump(data, sort_keys=False))
    with pytest.raises(pydantic.ValidationError):
        NetworkSpec.model_validate(copy.deepcopy(data))
    raw, pos, errs = load_yaml(path, path.name)
    assert not errs
    diags: list[Diagnostic] = _partial_reference_checks(raw, pos, (path.name,))
    at = pos.lookup(("muscles", "vasti", "antagonists", 1))
    assert [(d.code, d.location) for d in diags] == [("unknown-muscle", at)], [d.format() for d in diags]
