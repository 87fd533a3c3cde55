"""The parameter table: every free number of a circuit, in one order.

The order is the order of the parameter vector that later stages (the compiled step function,
the optimizer) take, so one build serves every evaluation.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator, Mapping
from dataclasses import dataclass, field, replace
from typing import Literal

import numpy as np

from netspec.errors import Location
from netspec.priors import Prior

Group = Literal["reflex", "cpg", "balance", "gait", "scenario", "drive"]
GROUPS: tuple[Group, ...] = ("reflex", "cpg", "balance", "gait", "scenario", "drive")


@dataclass(frozen=True)
class Parameter:
    """One free parameter.

    Attributes
    ----------
    name
        Unique name (SCONE's naming by default, e.g. ``gastroc.L5.SN_Ia->gastroc.L5.MN.w``).
    group
        ``reflex``, ``cpg``, ``balance``, ``gait`` or ``scenario``.
    kind
        ``weight``, ``offset``, ``pattern_weight``, ``omega``, ``phase_offset``, ``balance_gain``,
        ``reflex_gain``, ``reflex_offset``, ``reflex_constant`` or ``gait_threshold``.
    prior
        Initial mean, std and bounds.
    value
        Current value (the prior mean unless set by a patch or a parameter file).
    fixed
        Frozen: not optimized (a constant prior, or frozen by a patch).
    sides
        The sides that use it (both when shared).
    origin
        The rule or block that made it.
    location
        Where that rule or block was written.
    """

    name: str
    group: Group
    kind: str
    prior: Prior
    value: float
    fixed: bool = False
    sides: tuple[str, ...] = ()
    origin: str = ""
    location: Location | None = field(default=None, compare=False)

    @property
    def shared(self) -> bool:
        return len(self.sides) > 1


class ParameterTable:
    """An ordered, immutable collection of :class:`Parameter` with lookup by name."""

    def __init__(self, params: tuple[Parameter, ...] | list[Parameter]) -> None:
        self._params = tuple(params)
        self._index = {p.name: i for i, p in enumerate(self._params)}
        if len(self._index) != len(self._params):
            dup = [n for n, c in Counter(p.name for p in self._params).items() if c > 1]
            raise ValueError(f"duplicate parameter names: {dup}")

    def __len__(self) -> int:
        return len(self._params)

    def __iter__(self) -> Iterator[Parameter]:
        return iter(self._params)

    def __getitem__(self, name: str) -> Parameter:
        return self._params[self._index[name]]

    def __contains__(self, name: object) -> bool:
        return name in self._index

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self._params)

    def index(self, name: str) -> int:
        """Position of ``name`` in the parameter vector."""
        return self._index[name]

    def counts(self) -> dict[str, int]:
        """Number of parameters per group, and ``total``."""
        c = Counter(p.group for p in self._params)
        out = {g: c.get(g, 0) for g in GROUPS}
        out["total"] = len(self._params)
        return out

    def counts_by_kind(self) -> dict[str, int]:
        return dict(Counter(p.kind for p in self._params))

    def values(self) -> np.ndarray:
        """The parameter vector."""
        return np.array([p.value for p in self._params], dtype=float)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        return (
            np.array([p.prior.lower for p in self._params]),
            np.array([p.prior.upper for p in self._params]),
        )

    def with_values(self, values: Mapping[str, float]) -> ParameterTable:
        """A copy with the given values (names must exist)."""
        unknown = set(values) - set(self._index)
        if unknown:
            raise KeyError(f"unknown parameters: {sorted(unknown)}")
        return ParameterTable(
            [replace(p, value=float(values[p.name])) if p.name in values else p for p in self._params]
        )

    def select(self, group: str) -> list[Parameter]:
        return [p for p in self._params if p.group == group]
