"""Generated documentation stays in step with the models."""

import json

from conftest import ROOT

from netspec.docgen import json_schema, spec_reference


def test_spec_reference_is_up_to_date():
    assert (ROOT / "docs" / "spec-reference.md").read_text() == spec_reference(), (
        "run: netspec reference -o docs/spec-reference.md"
    )


def test_schema_is_up_to_date():
    assert json.loads((ROOT / "docs" / "netspec.schema.json").read_text()) == json_schema(), (
        "run: netspec schema -o docs/netspec.schema.json"
    )


def test_reference_lists_every_model_field_and_code():
    text = spec_reference()
    for key in ("`antagonists`", "`share_parameters`", "`phase_offset`", "`factor`", "`spindle_velocity`", "`patch-selects-nothing`"):
        assert key in text
