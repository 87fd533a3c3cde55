"""Diagnostics: every user mistake becomes one of these, never a traceback.

A diagnostic carries a stable code (the table below; ``docs/spec-reference.md`` lists it), a location
(file:line:col, 1-based), what is wrong and what is allowed.
"""

from __future__ import annotations

import unicodedata
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Literal

Severity = Literal["error", "warning"]

#: Every diagnostic code with a one-line meaning. The docs page is generated from this table.
CODES: dict[str, str] = {
    "yaml-syntax": "the file is not valid YAML",
    "yaml-key": "a mapping key is not a plain string",
    "not-a-mapping": "the document (or an overlay patch) must be a mapping",
    "wrong-kind": "a spec of another kind (network, plant, scenario) where one kind is expected",
    "empty-file": "a spec file with nothing in it but blank lines and comments",
    "unknown-key": "a key that the schema does not define (typos are caught here)",
    "missing-key": "a required key is absent",
    "wrong-type": "a value has the wrong type",
    "bad-value": "a value is outside what the field allows (range, choices, pattern)",
    "duplicate-name": "a name is defined twice in one mapping, or listed twice in one list",
    "contradiction": "two entries that cannot both hold (a muscle both antagonist and synergist of another)",
    "bad-prior": "a prior is not in SCONE syntax (mean~std<lo,hi>, ~v, <lo,hi>) or mapping form",
    "inverted-bounds": "a prior's lower bound is not below its upper bound",
    "mean-out-of-bounds": "a prior's mean lies outside its bounds",
    "sign-conflict": "a prior's bounds contradict the sign of the rule's action",
    "unknown-muscle": "a muscle name that the spec does not define",
    "unknown-population": "a population name that the spec does not define",
    "unknown-activation": "an activation function that is not registered",
    "unknown-receptor": "a receptor that is not registered",
    "unknown-state": "a gait state that is not registered",
    "unknown-side": "a side name that the spec does not define",
    "unknown-drive": "a drive name that the network spec does not define (drives:)",
    "unknown-condition": "a sweep condition name that the sweep does not define",
    "receptor-mismatch": "sensory populations need a receptor, other kinds must not have one",
    "sensory-target": "a rule or edge targets a sensory population (they are driven by receptors)",
    "self-antagonist": "a muscle lists itself as its own antagonist or synergist",
    "bad-template": "a parameter-name template uses a field that does not exist",
    "duplicate-parameter": "two different connections would share one parameter name",
    "unknown-node": "an added edge names a node that does not exist",
    "extends-cycle": "a chain of extends: files refers back to itself",
    "extends-missing": "an extends: file does not exist",
    "patch-selects-nothing": "a patch selector matches no rule, edge, parameter or population",
    "bad-parameter-file": "a parameter file (.par or YAML) cannot be read",
    "unmatched-parameter": "a parameter file names a parameter that the circuit does not have",
    "io-error": "a file cannot be read or written",
    "unknown-body": "a body name that the plant spec does not define",
    "unknown-coordinate": "a coordinate name that the plant spec does not define",
    "unsupported-element": "an OpenSim model element the plant spec cannot represent",
    "bad-model": "an OpenSim model that is not well-formed or lacks a required element",
    "rule-no-edge": "warning: a rule produces no connection",
    "missing-parameter": "warning: the circuit has a parameter that the parameter file lacks",
    "fixed-parameter": "warning: a parameter file sets a parameter the spec fixes; the spec's value is kept",
    "pruned-neuron": "warning: neurons that can never reach a motoneuron were dropped, with their connections",
    "overlay-scope": "warning: a --network overlay differs from the scenario's own network in more than its patches",
}


@dataclass(frozen=True, order=True)
class Location:
    """A 1-based position in a source file."""

    file: str
    line: int = 0
    col: int = 0

    def __str__(self) -> str:
        if self.line <= 0:
            return self.file
        return f"{self.file}:{self.line}:{self.col}"


@dataclass(frozen=True)
class Diagnostic:
    """One finding about a spec: an error (the spec is rejected) or a warning."""

    code: str
    message: str
    location: Location | None = None
    allowed: str | None = None
    severity: Severity = "error"

    def __post_init__(self) -> None:
        if self.code not in CODES:  # a programming error, not a user one
            raise ValueError(f"unregistered diagnostic code {self.code!r}")

    def format(self) -> str:
        """``FILE:LINE:COL: error[CODE]: what; allowed: ...``."""
        where = f"{self.location}: " if self.location else ""
        text = f"{where}{self.severity}[{self.code}]: {self.message}"
        if self.allowed:
            text += f"; allowed: {self.allowed}"
        odd = sorted({c for c in self.message if ord(c) > 127 or (not c.isprintable() and c not in "\n")})
        if odd:  # a look-alike or invisible character prints as its neighbour would: name it
            text += "; note: the text above contains " + ", ".join(
                f"U+{ord(c):04X} {unicodedata.name(c, 'control character')}" for c in odd)
        return text

    def __str__(self) -> str:
        return self.format()

    def as_dict(self) -> dict:
        """The diagnostic as JSON-ready fields (for ``--json`` output)."""
        loc = self.location
        return {"severity": self.severity, "code": self.code, "message": self.message, "allowed": self.allowed,
                "file": loc.file if loc else None, "line": loc.line if loc and loc.line else None,
                "col": loc.col if loc and loc.col else None}


class SpecError(Exception):
    """Raised with every diagnostic that made a spec (or a parameter file) unusable."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics: tuple[Diagnostic, ...] = tuple(diagnostics)
        super().__init__("\n".join(d.format() for d in self.diagnostics))

    @property
    def errors(self) -> tuple[Diagnostic, ...]:
        return tuple(d for d in self.diagnostics if d.severity == "error")


def did_you_mean(name: str, candidates: Iterable[str]) -> str:
    """`` (did you mean 'x'?)`` for the closest candidate, or an empty string."""
    import difflib

    close = difflib.get_close_matches(name, list(candidates), n=1, cutoff=0.6)
    return f" (did you mean '{close[0]}'?)" if close else ""


def allowed_list(names: Iterable[str], limit: int = 30) -> str:
    """A sorted, comma-separated list of allowed names, shortened past ``limit``."""
    items = sorted(set(names))
    if not items:
        return "(none defined)"
    if len(items) > limit:
        return ", ".join(items[:limit]) + f", ... ({len(items) - limit} more)"
    return ", ".join(items)
