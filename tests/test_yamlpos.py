import pytest

from netspec.errors import Location
from netspec.yamlpos import loads_yaml


def test_positions_of_values_and_keys():
    data, pos, diags = loads_yaml("a: 1\nb:\n  c: [10, 20]\n", "f.yaml")
    assert not diags
    assert data == {"a": 1, "b": {"c": [10, 20]}}
    assert pos.values[("a",)] == Location("f.yaml", 1, 4)
    assert pos.keys[("b", "c")] == Location("f.yaml", 3, 3)
    assert pos.values[("b", "c", 1)] == Location("f.yaml", 3, 11)


def test_lookup_falls_back_to_nearest_ancestor_and_skips_foreign_parts():
    _, pos, _ = loads_yaml("m:\n  x: {d: 1}\n", "f.yaml")
    assert pos.lookup(("m", "x", "missing")) == Location("f.yaml", 2, 6)
    # pydantic inserts union tags into locs: they are skipped
    assert pos.lookup(("m", "function-after[x]", "x", "d")) == Location("f.yaml", 2, 10)
    assert pos.lookup(("m", "x"), prefer_key=True) == Location("f.yaml", 2, 3)


def test_duplicate_keys_are_reported_not_overwritten():
    data, _, diags = loads_yaml("m:\n  a: 1\n  a: 2\n", "f.yaml")
    assert data == {"m": {"a": 1}}
    assert [d.code for d in diags] == ["duplicate-name"]
    assert diags[0].location == Location("f.yaml", 3, 3)
    assert "first at f.yaml:2:3" in diags[0].message


def test_syntax_error_location():
    data, _, diags = loads_yaml("a: [1, 2\nb: 3\n", "f.yaml")
    assert data is None
    assert diags[0].code == "yaml-syntax"
    # at the bracket left open, not where the parser gave up (line 2)
    assert (diags[0].location.line, diags[0].location.col) == (1, 4) and "never closed" in diags[0].message


@pytest.mark.parametrize("text, line, col, words", [
    ("a:\n\tb: 1\n", 2, 1, "a tab in the indentation"),
    ("a:\n  b: 1\n \u00a0c: 2\n", 3, 2, "U+00A0 NO-BREAK SPACE"),
    ("a:\n  b\uff1a 1\n  c: 2\n", 2, 4, "U+FF1A FULLWIDTH COLON"),
    ("a: 'open\nb: 1\nc: 2\nd: 3\n", 1, 4, "the quote ' opened here is never closed"),
    ("a: {b: 1,\nc: 2\n", 1, 4, "the bracket { opened here is never closed"),
    ("a: [b, c}\n", 1, 9, "'}' closes the '[' opened at line 1, column 4"),
])
def test_syntax_errors_point_at_their_cause(text, line, col, words):
    _, _, diags = loads_yaml(text, "f.yaml")
    d = diags[0]
    assert d.code == "yaml-syntax" and (d.location.line, d.location.col) == (line, col) and words in d.message, d


def test_exponent_floats_and_empty_document():
    data, _, _ = loads_yaml("x: 1e-3\ny: -2E+2\nz: 0.5~0.1<0,2>\n")
    assert data == {"x": 0.001, "y": -200.0, "z": "0.5~0.1<0,2>"}
    assert loads_yaml("")[0] == {}


def test_libyamls_parse_gives_pythons_values_and_places_for_every_bundled_file():
    """The fast path (libyaml's parser) must not change a value or a place: every YAML file the
    project ships, and some text with non-ASCII characters and 1e-3 floats, read both ways."""
    import yaml
    from conftest import ROOT

    from netspec import yamlpos

    if yamlpos._FAST is None:
        pytest.skip("PyYAML without libyaml: the fast path is off")
    texts = {str(f): f.read_text() for f in sorted((ROOT / "specs").rglob("*.yaml"))}
    texts.update({str(f): f.read_text() for f in sorted((ROOT / "results").rglob("best.yaml"))[:5]})
    texts["odd"] = "# µ ° é\nname: 'Ö ü'   # ß\nx: 1e-3\ny: [.5, -2E+4, .inf]\nz: {a: ~, b: yes}\n"
    assert len(texts) > 50
    for name, text in texts.items():
        built = []
        for loader in (yamlpos._FAST, yamlpos._Loader):
            b = yamlpos._Builder(name)
            built.append((b.build(yaml.compose(text, Loader=loader), ()), b.positions, b.diagnostics))
        assert built[0] == built[1], name
    assert yamlpos.loads_yaml(texts["odd"])[0]["x"] == 0.001


def test_text_libyaml_refuses_gets_pythons_own_error():
    _, _, diags = loads_yaml("a: 1\n b: 2\n", "f.yaml")
    assert [d.code for d in diags] == ["yaml-syntax"]
    assert "mapping values are not allowed" in diags[0].message and diags[0].location.line == 2
