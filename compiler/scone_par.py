"""SCONE parameter files (``.par``) and netspec's YAML parameter files.

A ``.par`` file has one parameter a line: the name padded to the longest name, then the best
value, the mean and the standard deviation of the last CMA-ES generation, each followed by a
tab. Numbers are written as the shortest text that reads back exactly, which is what SCONE's
files contain, so importing and exporting a SCONE file gives back the same bytes.

The YAML form keeps the same three numbers per parameter, in the file's order, with the group
of each parameter (``reflex``, ``cpg``, ``balance``, ``gait``, or ``scenario`` for the initial-state
offsets that belong to a scenario rather than to the network).
"""

from __future__ import annotations

import difflib
import json
import math
import re
from dataclasses import dataclass, field, replace
from pathlib import Path

from compiler.params import ParameterTable
from netspec.errors import Diagnostic, Location, SpecError
from netspec.fileio import atomic_write_text
from netspec.loader import load_model
from netspec.paramfile import ParameterFileModel
from netspec.priors import fmt_number

#: Initial-state offsets of a SCONE scenario (``<coordinate>.offset``, ``<coordinate>_u.offset``).
STATE_OFFSET = re.compile(r"^[A-Za-z][A-Za-z0-9_]*\.offset$")


@dataclass(frozen=True)
class ParRow:
    name: str
    value: float
    mean: float
    std: float
    group: str = ""
    line: int = 0


@dataclass(frozen=True)
class ParFile:
    """The rows of a parameter file, in order, and how the file was laid out."""

    rows: tuple[ParRow, ...]
    newline: str = "\n"
    source: str = ""
    spec: str | None = None
    #: the file these rows were read from (diagnostics point here); ``source`` is provenance
    path: str = ""

    @property
    def where(self) -> str:
        return self.path or self.source

    def names(self) -> list[str]:
        return [r.name for r in self.rows]

    def values(self) -> dict[str, float]:
        return {r.name: r.value for r in self.rows}


@dataclass(frozen=True)
class Matching:
    """How a parameter file's names meet a circuit's parameter table."""

    matched: tuple[str, ...]
    scenario: tuple[str, ...]
    removed: tuple[str, ...]
    unmatched: tuple[str, ...]
    missing: tuple[str, ...]
    diagnostics: tuple[Diagnostic, ...] = field(default=())

    def summary(self) -> dict[str, int]:
        return {
            "matched": len(self.matched),
            "scenario": len(self.scenario),
            "removed": len(self.removed),
            "unmatched": len(self.unmatched),
            "missing": len(self.missing),
        }


def _bad(msg: str, file: str, line: int = 0, col: int = 0) -> SpecError:
    return SpecError([Diagnostic("bad-parameter-file", msg, Location(file, line, col), "name value mean std per line")])


def read_par(path: str | Path) -> ParFile:
    """Read a SCONE ``.par`` file.

    Raises
    ------
    SpecError
        ``io-error`` or ``bad-parameter-file`` with the offending line.
    """
    file = str(path)
    try:
        raw = Path(path).read_bytes()
    except OSError as exc:
        raise SpecError([Diagnostic("io-error", f"cannot read: {exc.strerror}", Location(file))]) from None
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise _bad("not a text file", file) from None
    newline = "\r\n" if "\r\n" in text else "\n"
    rows: list[ParRow] = []
    diags: list[Diagnostic] = []
    seen: dict[str, int] = {}
    for lineno, line in enumerate(text.splitlines(), start=1):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        parts = line.split()
        if len(parts) != 4:
            diags.append(_bad(f"expected 4 columns (name best mean std), found {len(parts)}", file, lineno, 1).diagnostics[0])
            continue
        name, *nums = parts
        try:
            value, mean, std = (float(x) for x in nums)
        except ValueError:
            col = line.find(next(x for x in nums if not _is_float(x))) + 1
            diags.append(_bad(f"{name}: not a number", file, lineno, col).diagnostics[0])
            continue
        if name in seen:
            diags.append(Diagnostic("duplicate-name", f"parameter {name} is listed twice (first on line {seen[name]})", Location(file, lineno, 1), "each name once"))
            continue
        seen[name] = lineno
        rows.append(ParRow(name, value, mean, std, line=lineno))
    if diags:
        raise SpecError(diags)
    if not rows:
        raise _bad("no parameters in file", file)
    return ParFile(tuple(rows), newline=newline, source=file, path=file)


def _is_float(x: str) -> bool:
    try:
        float(x)
    except ValueError:
        return False
    return True


def format_par(pf: ParFile) -> str:
    """The text of a ``.par`` file, laid out as SCONE lays it out."""
    width = max(len(r.name) for r in pf.rows)
    lines = [
        f"{r.name.ljust(width)}\t{fmt_number(r.value)}\t{fmt_number(r.mean)}\t{fmt_number(r.std)}\t"
        for r in pf.rows
    ]
    return pf.newline.join(lines) + pf.newline


def write_par(pf: ParFile, path: str | Path) -> None:
    atomic_write_text(path, format_par(pf))


# ---------------------------------------------------------------- YAML parameter files


def read_yaml_params(path: str | Path) -> ParFile:
    """Read a YAML parameter file written by :func:`format_yaml_params` (or by hand)."""
    model, pos = load_model(path, ParameterFileModel)  # the model lives with the language (netspec.paramfile)
    rows = []
    for name, e in model.parameters.items():
        loc = pos.lookup(("parameters", name), prefer_key=True)
        rows.append(ParRow(name, e.value, e.value if e.mean is None else e.mean, e.std or 0.0, e.group, loc.line if loc else 0))
    return ParFile(tuple(rows), "\r\n" if model.newline == "crlf" else "\n", model.source or str(path), model.spec, str(path))


def format_yaml_params(pf: ParFile) -> str:
    head = ["netspec_parameters: 1"]
    if pf.spec:
        head.append(f"spec: {json.dumps(pf.spec)}")
    if pf.source:
        head.append(f"source: {json.dumps(pf.source)}")
    head.append(f"newline: {'crlf' if pf.newline == chr(13) + chr(10) else 'lf'}")
    head.append("parameters:")
    for r in pf.rows:
        group = f", group: {r.group}" if r.group else ""
        head.append(
            f"  {json.dumps(r.name)}: {{value: {_yaml_num(r.value)}, mean: {_yaml_num(r.mean)}, "
            f"std: {_yaml_num(r.std)}{group}}}"
        )
    return "\n".join(head) + "\n"


def _yaml_num(x: float) -> str:
    if math.isinf(x):
        return ".inf" if x > 0 else "-.inf"
    return repr(float(x))


def read_params(path: str | Path) -> ParFile:
    """Read a ``.par`` or a YAML parameter file, by extension."""
    if str(path).lower().endswith((".yaml", ".yml")):
        return read_yaml_params(path)
    return read_par(path)


def write_params(pf: ParFile, path: str | Path) -> None:
    """Write ``.par`` or YAML by extension, atomically."""
    if str(path).lower().endswith((".yaml", ".yml")):
        atomic_write_text(path, format_yaml_params(pf))
    else:
        write_par(pf, path)


# ---------------------------------------------------------------- matching to a circuit


def match(pf: ParFile, table: ParameterTable, removed: tuple[str, ...] = ()) -> Matching:
    """Match a file's names to a parameter table.

    Names the table lacks that look like SCONE initial-state offsets (``pelvis_tilt.offset``,
    ``knee_angle_r_u.offset``) belong to a scenario, not to the network: they are reported as
    ``scenario``, not as unmatched. Names in ``removed`` (parameters an overlay's patches took
    out, see :attr:`compiler.expand.Circuit.removed`) are reported as ``removed``.
    """
    matched, scenario, gone, unmatched = [], [], [], []
    diags: list[Diagnostic] = []
    dropped = set(removed)
    for r in pf.rows:
        if r.name in table:
            matched.append(r.name)
        elif r.name in dropped:
            gone.append(r.name)
        elif STATE_OFFSET.match(r.name):
            scenario.append(r.name)
        else:
            unmatched.append(r.name)
            close = difflib.get_close_matches(r.name, table.names, n=1)
            hint = f" (did you mean {close[0]}?)" if close else ""
            diags.append(Diagnostic("unmatched-parameter", f"{r.name}: the circuit has no such parameter{hint}", Location(pf.where, r.line, 1) if r.line else Location(pf.where), "names from `netspec compile --params`"))
        if r.name in table and table[r.name].fixed and r.value != table[r.name].value:
            diags.append(Diagnostic(
                "fixed-parameter", f"{r.name} is fixed by the spec at {fmt_number(table[r.name].value)}; the file's {fmt_number(r.value)} is ignored",
                Location(pf.where, r.line, 1) if r.line else Location(pf.where), severity="warning",
            ))
    names = {r.name for r in pf.rows}
    # a fixed parameter the file lacks is not filled from a prior: the spec states its value
    missing = [n for n in table.names if n not in names and not table[n].fixed]
    for n in missing:
        diags.append(Diagnostic("missing-parameter", f"{n} is not in the file; it takes its prior mean", Location(pf.where), severity="warning"))
    return Matching(tuple(matched), tuple(scenario), tuple(gone), tuple(unmatched), tuple(missing), tuple(diags))


def complete(pf: ParFile, table: ParameterTable) -> ParFile:
    """The file's rows, tagged with their groups, made to hold the whole table.

    Rows keep the file's order; a parameter the spec fixes keeps the spec's value; parameters the
    file lacks are appended with their prior (value and mean = the table's value, std = the
    prior's). Names the table lacks (scenario offsets, removed ones) are kept as they are.
    """
    rows = []
    for r in pf.rows:
        if r.name in table:
            p = table[r.name]
            rows.append(replace(r, group=p.group, value=p.value if p.fixed else r.value))
        else:
            rows.append(replace(r, group="scenario" if STATE_OFFSET.match(r.name) else ""))
    names = {r.name for r in pf.rows}
    rows += [ParRow(p.name, p.value, p.prior.mean, p.prior.std, p.group) for p in table if p.name not in names]
    return replace(pf, rows=tuple(rows))


def from_table(table: ParameterTable, source: str = "", spec: str | None = None) -> ParFile:
    """A parameter file holding a table's current values, prior means and stds."""
    rows = tuple(ParRow(p.name, p.value, p.prior.mean, p.prior.std, p.group) for p in table)
    return ParFile(rows, "\n", source, spec)


def apply(table: ParameterTable, pf: ParFile, strict: bool = True, removed: tuple[str, ...] = ()) -> ParameterTable:
    """The table with the file's values for every name it has.

    Raises
    ------
    SpecError
        With ``unmatched-parameter`` for names neither in the table nor scenario offsets
        (when ``strict``). Parameters the spec fixes keep their value.
    """
    m = match(pf, table, removed)
    if strict and m.unmatched:
        raise SpecError([d for d in m.diagnostics if d.severity == "error"])
    values = pf.values()
    return table.with_values({n: values[n] for n in m.matched if not table[n].fixed})
