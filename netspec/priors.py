"""Priors of free parameters, written as SCONE writes them.

``0.5~0.1<0,2>`` is mean 0.5, standard deviation 0.1, bounds [0, 2]. The other SCONE forms mean
the same as in SCONE (spot's ``par_info``):

- ``~v``        mean ``v``, std ``max(0.1*|v|, 0.01)``
- ``<lo,hi>``   mean at the middle of the range, std a quarter of the range
- ``m<lo,hi>``  mean ``m``, std a quarter of the range
- ``m~s``       unbounded
- ``m``         a constant (std 0): the value is fixed, not optimized

``[lo,hi]`` and ``(lo,hi)`` are accepted like ``<lo,hi>``. The mapping form is
``{mean: , std: , min: , max: }`` with the same defaults.
"""

from __future__ import annotations

import math
import re
from typing import Annotated, Any

from pydantic import BaseModel, BeforeValidator, ConfigDict, PlainSerializer, WithJsonSchema
from pydantic_core import PydanticCustomError

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?inf"
_PRIOR_RE = re.compile(
    rf"""^\s*(?P<mean>{_NUM})?\s*
    (?:~\s*(?P<std>{_NUM}))?\s*
    (?:(?P<open>[<\[(])\s*(?P<lo>{_NUM})\s*,\s*(?P<hi>{_NUM})\s*(?P<close>[>\])]))?\s*$""",
    re.X,
)
_PAIRS = {"<": ">", "[": "]", "(": ")"}

#: SCONE's defaults for the ``~v`` form.
DEFAULT_STD_FACTOR = 0.1
DEFAULT_STD_MINIMUM = 0.01


class Prior(BaseModel):
    """A parameter's prior: initial mean, standard deviation and bounds."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    mean: float
    std: float = 0.0
    lower: float = -math.inf
    upper: float = math.inf

    @property
    def is_constant(self) -> bool:
        return self.std == 0.0

    def scaled(self, factor: float) -> Prior:
        """The prior of ``factor * x`` (bounds swap when the factor is negative)."""
        lo, hi = sorted((self.lower * factor + 0.0, self.upper * factor + 0.0))  # + 0.0: no -0
        return Prior(mean=self.mean * factor + 0.0, std=abs(self.std * factor), lower=lo, upper=hi)

    def to_scone(self) -> str:
        """Back to SCONE syntax; ``parse_prior(p.to_scone()) == p``."""
        if self.is_constant and math.isinf(self.lower) and math.isinf(self.upper):
            return fmt_number(self.mean)
        text = f"{fmt_number(self.mean)}~{fmt_number(self.std)}"
        if not (math.isinf(self.lower) and math.isinf(self.upper)):
            text += f"<{fmt_number(self.lower)},{fmt_number(self.upper)}>"
        return text

    def __str__(self) -> str:
        return self.to_scone()


def fmt_number(x: float) -> str:
    """Shortest text that reads back as the same float (``1`` rather than ``1.0``)."""
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    if x == 0:
        return "0"  # also for -0.0
    text = repr(float(x))
    return text[:-2] if text.endswith(".0") else text


def _bad(msg: str) -> PydanticCustomError:
    return PydanticCustomError(
        "bad-prior",
        msg + "; allowed: mean~std<lo,hi>, ~value, <lo,hi>, a number, or {mean, std, min, max}",
    )


def _checked(mean: float, std: float, lo: float, hi: float) -> Prior:
    if any(math.isnan(v) for v in (mean, std, lo, hi)):
        raise _bad("NaN in a prior")
    if math.isinf(mean) or math.isinf(std):
        raise _bad("a prior's mean and std must be finite (only bounds may be infinite)")
    if lo >= hi:
        raise PydanticCustomError(
            "inverted-bounds",
            "bounds <{lo},{hi}> are inverted or empty; allowed: lower < upper",
            {"lo": fmt_number(lo), "hi": fmt_number(hi)},
        )
    if std < 0:
        raise _bad(f"negative standard deviation {fmt_number(std)}")
    if not lo <= mean <= hi:
        raise PydanticCustomError(
            "mean-out-of-bounds",
            "mean {mean} lies outside the bounds <{lo},{hi}>; allowed: lower <= mean <= upper",
            {"mean": fmt_number(mean), "lo": fmt_number(lo), "hi": fmt_number(hi)},
        )
    return Prior(mean=mean, std=std, lower=lo, upper=hi)


def _complete(mean: float | None, std: float | None, lo: float | None, hi: float | None) -> Prior:
    """Fill the parts SCONE derives, then check."""
    bounded = lo is not None and hi is not None
    if mean is None and std is None and not bounded:
        raise _bad("empty prior")
    if mean is None and std is not None:  # "~v": v is the mean
        mean, std = std, max(DEFAULT_STD_FACTOR * abs(std), DEFAULT_STD_MINIMUM)
    lo_f = -math.inf if lo is None else lo
    hi_f = math.inf if hi is None else hi
    if bounded:
        if lo_f >= hi_f:
            return _checked(lo_f, 0.0, lo_f, hi_f)  # raises inverted-bounds
        if mean is None:
            mean = lo_f + (hi_f - lo_f) / 2
        if std is None:
            std = (hi_f - lo_f) / 4
    assert mean is not None
    return _checked(mean, 0.0 if std is None else std, lo_f, hi_f)


def parse_prior(value: Any) -> Prior:
    """Parse a prior from SCONE text, a number or a mapping.

    Raises
    ------
    pydantic_core.PydanticCustomError
        With type ``bad-prior``, ``inverted-bounds`` or ``mean-out-of-bounds``.
    """
    if isinstance(value, Prior):
        return value
    if isinstance(value, bool):
        raise _bad("a boolean is not a prior")
    if isinstance(value, int | float):
        return _checked(float(value), 0.0, -math.inf, math.inf)
    if isinstance(value, dict):
        allowed = {"mean", "std", "min", "max"}
        extra = set(value) - allowed
        if extra:
            raise _bad(f"unknown prior key(s) {', '.join(sorted(map(str, extra)))}")
        try:
            parts = {k: None if value.get(k) is None else float(value[k]) for k in allowed}
        except (TypeError, ValueError) as exc:
            raise _bad("prior mapping values must be numbers") from exc
        if (parts["min"] is None) != (parts["max"] is None):
            raise _bad("give both min and max, or neither")
        return _complete(parts["mean"], parts["std"], parts["min"], parts["max"])
    if not isinstance(value, str):
        raise _bad(f"a {type(value).__name__} is not a prior")
    m = _PRIOR_RE.match(value)
    if not m:
        hint = ""
        if value.count("<") > value.count(">") or value.count("[") > value.count("]"):
            hint = " (in a {...} flow mapping a comma ends the value: quote the prior)"
        raise _bad(f"'{value}' is not a prior{hint}")
    if m["open"] and _PAIRS[m["open"]] != m["close"]:
        raise _bad(f"bracket {m['open']} closed by {m['close']}")

    def num(k: str) -> float | None:
        return None if m[k] is None else float(m[k])

    return _complete(num("mean"), num("std"), num("lo"), num("hi"))


#: The pydantic field type: accepts any written form, serializes back to SCONE text.
PriorField = Annotated[
    Prior,
    BeforeValidator(parse_prior),
    PlainSerializer(lambda p: p.to_scone(), return_type=str),
    WithJsonSchema(
        {
            "anyOf": [
                {
                    "type": "string",
                    "description": "SCONE prior: mean~std<lo,hi>, ~value, <lo,hi> or a constant",
                    "examples": ["0.5~0.1<0,2>", "~0.3", "<-1,1>"],
                },
                {"type": "number", "description": "a constant"},
                {
                    "type": "object",
                    "properties": {k: {"type": "number"} for k in ("mean", "std", "min", "max")},
                    "additionalProperties": False,
                },
            ]
        }
    ),
]
