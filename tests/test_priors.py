import math

import pytest
from pydantic_core import PydanticCustomError

from netspec.priors import Prior, fmt_number, parse_prior


@pytest.mark.parametrize(
    "text, mean, std, lo, hi",
    [
        ("0.5~0.1<0,2>", 0.5, 0.1, 0.0, 2.0),
        ("-0.8~0.1<-1.5,0>", -0.8, 0.1, -1.5, 0.0),
        ("4.5~0.1<3,7>", 4.5, 0.1, 3.0, 7.0),
        ("~0.3", 0.3, 0.03, -math.inf, math.inf),  # SCONE: std = max(0.1|v|, 0.01)
        ("~0.05", 0.05, 0.01, -math.inf, math.inf),  # ... at least 0.01
        ("~1.2<-3,3>", 1.2, 0.12, -3.0, 3.0),
        ("<-1,1>", 0.0, 0.5, -1.0, 1.0),  # mean at the middle, std a quarter of the range
        ("0.2<0,1>", 0.2, 0.25, 0.0, 1.0),
        ("1~0.5", 1.0, 0.5, -math.inf, math.inf),
        ("0.5~0.1[0,2]", 0.5, 0.1, 0.0, 2.0),
        ("0.5~0.1(0,2)", 0.5, 0.1, 0.0, 2.0),
        (" 1e-3 ~ 1e-4 < 0 , 1 > ", 1e-3, 1e-4, 0.0, 1.0),
        ("3", 3.0, 0.0, -math.inf, math.inf),
    ],
)
def test_scone_forms(text, mean, std, lo, hi):
    p = parse_prior(text)
    assert (p.mean, p.lower, p.upper) == (mean, lo, hi)
    assert p.std == pytest.approx(std)


def test_numbers_are_constants():
    p = parse_prior(0.25)
    assert p.is_constant and p.mean == 0.25
    assert not parse_prior("0.25~0.1").is_constant


def test_mapping_form_has_scone_defaults():
    assert parse_prior({"mean": 1, "std": 0.2, "min": 0, "max": 2}) == Prior(mean=1, std=0.2, lower=0, upper=2)
    assert parse_prior({"min": 0, "max": 4}) == Prior(mean=2, std=1, lower=0, upper=4)


@pytest.mark.parametrize(
    "value, code",
    [
        ("0.5~0.1<2,0>", "inverted-bounds"),
        ("0.5~0.1<1,1>", "inverted-bounds"),
        ("5~0.1<0,2>", "mean-out-of-bounds"),
        ("0.5~~0.1", "bad-prior"),
        ("0.5~0.1<0,2]", "bad-prior"),
        ("abc", "bad-prior"),
        ("", "bad-prior"),
        ("0.5~-0.1", "bad-prior"),
        (True, "bad-prior"),
        ([0.5, 0.1], "bad-prior"),
        ({"mean": 1, "sd": 2}, "bad-prior"),
        ({"mean": 1, "min": 0}, "bad-prior"),
    ],
)
def test_bad_priors(value, code):
    with pytest.raises(PydanticCustomError) as exc:
        parse_prior(value)
    assert exc.value.type == code


def test_unquoted_flow_mapping_hint():
    with pytest.raises(PydanticCustomError) as exc:
        parse_prior("0~0.1<-0.5")  # what YAML leaves of `{P0: 0~0.1<-0.5,0.5>}`
    assert "quote the prior" in str(exc.value)


@pytest.mark.parametrize("text", ["0.5~0.1<0,2>", "-0.8~0.1<-1.5,0>", "~0.3", "<-1,1>", "2", "1e-05~2e-06<0,1>"])
def test_round_trip(text):
    p = parse_prior(text)
    assert parse_prior(p.to_scone()) == p


def test_scaled_mirrors_bounds():
    p = parse_prior("0.5~0.1<0,2>").scaled(-1)
    assert (p.mean, p.std, p.lower, p.upper) == (-0.5, 0.1, -2.0, -0.0)


def test_fmt_number_is_shortest_exact():
    for x in (0.0090804391, -4.9108809e-05, 3.9668673, 1.0, 100.0, 1e-300):
        assert float(fmt_number(x)) == x
    assert fmt_number(1.0) == "1"
