"""Generated documentation stays in step with the models."""

import json

import pytest
from conftest import ROOT

from netspec.docgen import json_schema, spec_reference


def test_spec_reference_is_up_to_date():
    assert (ROOT / "docs" / "spec-reference.md").read_text() == spec_reference(), (
        "run: netspec reference -o docs/spec-reference.md"
    )


@pytest.mark.parametrize("kind, name", [("network", "netspec"), ("plant", "plant"), ("scenario", "scenario"),
                                        ("parameters", "parameters"), ("study", "study"), ("sweep", "sweep")])
def test_each_kinds_schema_is_up_to_date(kind, name):
    assert json.loads((ROOT / "docs" / f"{name}.schema.json").read_text()) == json_schema(kind), (
        f"run: netspec schema --kind {kind} -o docs/{name}.schema.json"
    )


def test_reference_lists_every_model_field_and_code():
    text = spec_reference()
    for key in ("`antagonists`", "`share_parameters`", "`phase_offset`", "`factor`", "`spindle_velocity`", "`patch-selects-nothing`"):
        assert key in text
    from netspec.docgen import KINDS, TITLES

    for kind, (_, sections, _) in KINDS.items():  # every field of every spec kind
        assert f"# {TITLES[kind]}" in text
        for model in sections:
            assert f"## {model.__name__}" in text
            for field in model.model_fields:
                assert f"`{field}`" in text, (model.__name__, field)
