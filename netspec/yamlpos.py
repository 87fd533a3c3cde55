"""YAML loading that keeps the file, line and column of every node.

Only this module touches YAML. It returns plain Python data (dicts, lists, scalars) and a
:class:`Positions` map from a path inside that data (a tuple of keys and indices) to where the
value, and the key that names it, were written. Duplicate mapping keys, which PyYAML accepts
silently, are reported as ``duplicate-name``.
"""

from __future__ import annotations

import copy
import functools
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from netspec.errors import Diagnostic, Location

PathT = tuple[str | int, ...]


@dataclass
class Positions:
    """Where each value (and each mapping key) of a loaded document was written."""

    values: dict[PathT, Location] = field(default_factory=dict)
    keys: dict[PathT, Location] = field(default_factory=dict)
    #: what an overlay deleted with ``null``: path -> where the ``null`` was written
    deleted: dict[PathT, Location] = field(default_factory=dict)

    def lookup(self, path: PathT, prefer_key: bool = False) -> Location | None:
        """The location of ``path``, or of its nearest ancestor that has one.

        Parts of ``path`` that are not in the document (pydantic adds union tags such as
        ``'str'`` or ``'function-after[...]'``) are skipped.
        """
        parts = list(path)
        # drop loc elements that do not exist, keeping those that do
        clean: list[str | int] = []
        for p in parts:
            trial = (*clean, p)
            if trial in self.values or trial in self.keys:
                clean.append(p)
        while True:
            t = tuple(clean)
            if prefer_key and t in self.keys:
                return self.keys[t]
            if t in self.values:
                return self.values[t]
            if t in self.keys:
                return self.keys[t]
            if not clean:
                return None
            clean.pop()

    def rebased(self, prefix: PathT) -> Positions:
        """Positions of the sub-document at ``prefix``, with paths relative to it."""
        n = len(prefix)
        out = Positions()
        for src, dst in ((self.values, out.values), (self.keys, out.keys)):
            for p, loc in src.items():
                if p[:n] == prefix:
                    dst[p[n:]] = loc
        return out

    def update_under(self, prefix: PathT, other: Positions) -> None:
        """Replace everything at and below ``prefix`` by ``other`` (paths relative to prefix)."""
        n = len(prefix)
        for table in (self.values, self.keys):
            for p in [p for p in table if p[:n] == prefix and (len(p) > n or table is self.values)]:
                del table[p]
        for p, loc in other.values.items():
            self.values[prefix + p] = loc
        for p, loc in other.keys.items():
            if p:
                self.keys[prefix + p] = loc


class _Loader(yaml.SafeLoader):
    """SafeLoader that also reads ``1e-3`` as a float (YAML 1.2 does; PyYAML's 1.1 does not)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(
        r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
        |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
        |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
        |[-+]?\.(?:inf|Inf|INF)
        |\.(?:nan|NaN|NAN))$""",
        re.X,
    ),
    list("-+0123456789."),
)


if getattr(yaml, "__with_libyaml__", False):
    class _CLoader(yaml.CSafeLoader):
        """:class:`_Loader` on libyaml's parser: the same nodes, marks and values, 10x faster (a
        best.yaml of 256 rows: 10 ms against 116); text it refuses is parsed again by
        :class:`_Loader`, so that an error's message and place are PyYAML's own."""

    _CLoader.yaml_implicit_resolvers = {k: list(v) for k, v in _Loader.yaml_implicit_resolvers.items()}
    _FAST: type | None = _CLoader
else:  # pragma: no cover - PyYAML built without libyaml
    _FAST = None


def _compose(text: str) -> yaml.Node | None:
    """The text's node tree: libyaml's parse where it has one and accepts the text, else PyYAML's
    (which raises its own error for text that is not YAML)."""
    if _FAST is not None:
        try:
            return yaml.compose(text, Loader=_FAST)
        except yaml.YAMLError:
            pass
    return yaml.compose(text, Loader=_Loader)


def _loc(file: str, mark: yaml.Mark | None) -> Location:
    if mark is None:
        return Location(file)
    return Location(file, mark.line + 1, mark.column + 1)


class _Builder:
    """Turns a PyYAML node tree into plain data while recording positions."""

    def __init__(self, file: str) -> None:
        self.file = file
        self.positions = Positions()
        self.diagnostics: list[Diagnostic] = []
        self._constructor = _Loader("")  # used only to resolve scalar values

    def build(self, node: yaml.Node, path: PathT) -> Any:
        self.positions.values[path] = _loc(self.file, node.start_mark)
        if isinstance(node, yaml.MappingNode):
            self._constructor.flatten_mapping(node)  # resolve YAML merge keys (<<)
            out: dict[str, Any] = {}
            for knode, vnode in node.value:
                if not isinstance(knode, yaml.ScalarNode):
                    self.diagnostics.append(
                        Diagnostic(
                            "yaml-key",
                            "a mapping key must be a plain string",
                            _loc(self.file, knode.start_mark),
                        )
                    )
                    continue
                key = str(knode.value)
                if key in out:
                    first = self.positions.keys.get((*path, key))
                    self.diagnostics.append(
                        Diagnostic(
                            "duplicate-name",
                            f"'{key}' is defined twice in this mapping"
                            + (f" (first at {first})" if first else ""),
                            _loc(self.file, knode.start_mark),
                            "each name once",
                        )
                    )
                    continue
                self.positions.keys[(*path, key)] = _loc(self.file, knode.start_mark)
                out[key] = self.build(vnode, (*path, key))
            return out
        if isinstance(node, yaml.SequenceNode):
            return [self.build(v, (*path, i)) for i, v in enumerate(node.value)]
        assert isinstance(node, yaml.ScalarNode)
        return self._constructor.construct_object(node, deep=True)


def load_yaml(path: str | Path, display: str | None = None) -> tuple[Any, Positions, list[Diagnostic]]:
    """Load one YAML file.

    Parameters
    ----------
    path
        The file to read.
    display
        How to name the file in diagnostics (defaults to ``path`` as given).

    Returns
    -------
    data, positions, diagnostics
        ``data`` is None when the file cannot be parsed; ``diagnostics`` then says why.
    """
    file = display or str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        return None, Positions(), [Diagnostic("io-error", f"cannot read: {exc.strerror}", Location(file))]
    except UnicodeDecodeError as exc:
        return None, Positions(), [Diagnostic("io-error", f"not UTF-8 text: {exc.reason}", Location(file))]
    return loads_yaml(text, file)


#: characters that look like YAML's own or like a space, and what they are mistaken for
#: (typographic quotes and dashes are left out: prose in descriptions uses them legitimately)
LOOK_ALIKES = {"\u00a0": "a space", "\u2007": "a space", "\u202f": "a space", "\u3000": "a space", "\u200b": "nothing",
               "\ufeff": "nothing", "\uff1a": "':'", "\ufe55": "':'", "\u2236": "':'", "\uff0c": "','",
               "\uff3b": "'['", "\uff3d": "']'", "\uff5b": "'{'", "\uff5d": "'}'"}


def _cause(text: str, line: int, what: str) -> tuple[str, int, int] | None:
    """The real cause of a YAML syntax error reported at 0-based ``line``, where it can be found:
    ``(message, line, col)`` (0-based) or None. Looks, in this order, for a tab in an indentation,
    a look-alike or invisible character on the lines up to the error, and an unclosed quote or
    bracket opened before it."""
    import unicodedata

    lines = text.split("\n")
    upto = lines[: line + 1]
    for i in range(len(upto) - 1, max(-1, line - 3), -1):  # the error's line and the two before it
        ln = upto[i]
        indent = ln[: len(ln) - len(ln.lstrip(" \t"))]
        if "\t" in indent:
            return "a tab in the indentation: YAML indents with spaces only", i, indent.index("\t")
        for j, c in enumerate(ln):
            if c in LOOK_ALIKES or (ord(c) > 127 and unicodedata.category(c) in ("Zs", "Cf", "Cc")):
                name = unicodedata.name(c, "an invisible character")
                like = LOOK_ALIKES.get(c, "a space")
                return f"U+{ord(c):04X} {name}, which looks like {like} but is not one to YAML; type it again", i, j
    if "quoted scalar" in what or "end of stream" in what or "flow" in what:
        stack: list[tuple[str, int, int]] = []
        for i, ln in enumerate(lines[: line + 1]):
            j, quote = 0, None
            while j < len(ln):
                c = ln[j]
                if quote:
                    if c == quote and not (quote == '"' and j and ln[j - 1] == "\\"):
                        if quote == "'" and j + 1 < len(ln) and ln[j + 1] == "'":
                            j += 1  # '' inside single quotes
                        else:
                            stack.pop()
                            quote = None
                elif c == "#" and (j == 0 or ln[j - 1] in " \t"):
                    break
                elif c in "'\"" and (j == 0 or ln[j - 1] in " \t[{,:-"):
                    quote = c
                    stack.append((c, i, j))
                elif c in "[{":
                    stack.append((c, i, j))
                elif c in "]}" and stack and stack[-1][0] == {"]": "[", "}": "{"}[c]:
                    stack.pop()
                elif c in "]}" and stack and stack[-1][0] in "[{":
                    top, ti, tj = stack[-1]
                    return f"'{c}' closes the '{top}' opened at line {ti + 1}, column {tj + 1}", i, j
                j += 1
        if stack:
            c, i, j = stack[-1] if stack[-1][0] in "'\"" else stack[0]
            kind = "quote" if c in "'\"" else "bracket"
            return f"the {kind} {c} opened here is never closed", i, j
    return None


def loads_yaml(text: str, file: str = "<string>") -> tuple[Any, Positions, list[Diagnostic]]:
    """Like :func:`load_yaml`, from a string. The same text of the same file is parsed once per
    process (a sweep or a test session loads the plant's 4,000 lines dozens of times); each call
    gets its own copy."""
    return copy.deepcopy(_parsed(text, file))


@functools.lru_cache(maxsize=64)
def _parsed(text: str, file: str) -> tuple[Any, Positions, list[Diagnostic]]:
    try:
        node = _compose(text)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        what = exc.problem or exc.context or "invalid YAML"
        if exc.context and exc.problem:
            what = f"{exc.problem} ({exc.context})"
        cause = _cause(text, mark.line, what) if mark is not None else None
        if cause is not None:
            message, line, col = cause
            return None, Positions(), [Diagnostic("yaml-syntax", f"{message} (YAML: {what} at line {mark.line + 1})",
                                                  Location(file, line + 1, col + 1))]
        if "block end" in what or "mapping values are not allowed" in what:
            what += "; check the indentation of this line and the one before"
        return None, Positions(), [Diagnostic("yaml-syntax", what, _loc(file, mark))]
    except yaml.YAMLError as exc:  # pragma: no cover - PyYAML raises Marked errors for text input
        return None, Positions(), [Diagnostic("yaml-syntax", str(exc), Location(file))]
    if node is None:
        return {}, Positions(values={(): Location(file, 1, 1)}), []
    builder = _Builder(file)
    try:
        data = builder.build(node, ())
    except yaml.constructor.ConstructorError as exc:
        return None, Positions(), [Diagnostic("yaml-syntax", str(exc.problem), _loc(file, exc.problem_mark))]
    return data, builder.positions, builder.diagnostics
