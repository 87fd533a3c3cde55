"""Load a spec: YAML, ``extends:`` chains, validation, reference checks.

``load_spec(path)`` is the language's one entry function. It returns a :class:`LoadedSpec`
(the validated model, where each of its values was written, and the warnings), or raises
:class:`~netspec.errors.SpecError` with every error it found.

Overlays: a spec with ``extends: base.yaml`` starts from the base and changes it. Mappings merge
key by key (so a rule, muscle or population is added or replaced by name), a ``null`` value
deletes the key, lists replace, and ``patches`` accumulate (the base's first).
"""

from __future__ import annotations

import copy
import re
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pydantic
from pydantic import BaseModel

from netspec.errors import Diagnostic, Location, SpecError, allowed_list, did_you_mean
from netspec.models import NetworkSpec
from netspec.yamlpos import PathT, Positions, load_yaml


@dataclass(frozen=True)
class LoadedSpec:
    """A validated spec and where each of its parts was written."""

    spec: NetworkSpec
    positions: Positions
    files: tuple[str, ...]
    warnings: tuple[Diagnostic, ...] = field(default=())

    @property
    def file(self) -> str:
        return self.files[0]

    def where(self, *path: str | int, key: bool = False) -> Location | None:
        """Where the value at ``path`` (a tuple of keys and indices) was written."""
        return self.positions.lookup(tuple(path), prefer_key=key)


# ---------------------------------------------------------------- extends


def _display(path: Path) -> str:
    try:
        return str(path.resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _merge(
    base: dict[str, Any], bpos: Positions, child: dict[str, Any], cpos: Positions, path: PathT = ()
) -> None:
    """Merge ``child`` into ``base`` in place (positions too). Mappings merge key by key, unless
    the child's says another ``kind`` than the base's: then it replaces it."""
    for key, value in child.items():
        here = (*path, key)
        if path == () and key == "extends":
            continue
        if path == () and key == "patches" and isinstance(value, list):
            old = base.get("patches")
            offset = len(old) if isinstance(old, list) else 0
            base["patches"] = (old if isinstance(old, list) else []) + copy.deepcopy(value)
            sub = cpos.rebased(here)
            for p, loc in sub.values.items():
                if p:
                    bpos.values[(*here, p[0] + offset, *p[1:])] = loc
            for p, loc in sub.keys.items():
                if p:
                    bpos.keys[(*here, p[0] + offset, *p[1:])] = loc
            bpos.keys.setdefault(here, cpos.keys.get(here) or Location(""))
            continue
        if value is None:
            if key in base:
                bpos.deleted[here] = cpos.keys.get(here) or cpos.values.get(here) or Location("")
            base.pop(key, None)
            bpos.update_under(here, Positions())
            bpos.values.pop(here, None)
            bpos.keys.pop(here, None)
            continue
        if isinstance(value, dict) and isinstance(base.get(key), dict) and \
                ("kind" not in value or value["kind"] == base[key].get("kind")):
            _merge(base[key], bpos, value, cpos, here)
            continue
        # otherwise replaced whole: a value, a list, or a mapping of another kind (a step schedule
        # in place of a constant one keeps none of its keys)
        base[key] = copy.deepcopy(value)
        bpos.update_under(here, cpos.rebased(here))
        if here in cpos.keys:
            bpos.keys[here] = cpos.keys[here]


def _load_chain(
    path: Path, stack: tuple[Path, ...], diags: list[Diagnostic], via: Location | None
) -> tuple[dict[str, Any] | None, Positions, tuple[str, ...]]:
    display = _display(path)
    resolved = path.resolve()
    if not path.is_file():
        if via is None:
            diags.append(Diagnostic("io-error", "no such file", Location(display)))
        else:
            diags.append(
                Diagnostic("extends-missing", f"extends: '{display}' does not exist", via, "an existing spec file")
            )
        return None, Positions(), ()
    if resolved in stack:
        cycle = " -> ".join(_display(p) for p in (*stack, resolved))
        diags.append(Diagnostic("extends-cycle", f"extends cycle: {cycle}", via, "a chain without repeats"))
        return None, Positions(), ()
    data, pos, errs = load_yaml(path, display)
    diags.extend(errs)
    if data is None or errs:
        return None, pos, (display,)
    if data == {}:
        diags.append(_empty(display))
        return None, pos, (display,)
    if not isinstance(data, dict):
        diags.append(Diagnostic("not-a-mapping", "a spec must be a YAML mapping", pos.lookup(()), "key: value pairs"))
        return None, pos, (display,)
    base_ref = data.get("extends")
    if base_ref is None:
        return data, pos, (display,)
    if not isinstance(base_ref, str):
        diags.append(Diagnostic("wrong-type", "extends must be a file path", pos.lookup(("extends",)), "a string"))
        return None, pos, (display,)
    base, bpos, bfiles = _load_chain(
        path.parent / base_ref, (*stack, resolved), diags, pos.lookup(("extends",))
    )
    if base is None:
        return None, pos, (display, *bfiles)
    _merge(base, bpos, data, pos)
    base.pop("extends", None)
    bpos.values[()] = pos.values.get((), Location(display, 1, 1))
    return base, bpos, (display, *bfiles)


# ---------------------------------------------------------------- pydantic errors

_WRONG_TYPE = {
    "float_parsing", "float_type", "int_parsing", "int_type", "int_from_float", "bool_parsing",
    "bool_type", "string_type", "dict_type", "list_type", "model_type", "model_attributes_type",
    "mapping_type", "is_instance_of", "none_required", "tuple_type",
}
_CUSTOM = {"bad-prior", "inverted-bounds", "mean-out-of-bounds"}


def _unwrap(tp: Any) -> list[Any]:
    """The concrete types a (possibly Optional/Annotated/Union) annotation can hold."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(tp)[0])
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        out: list[Any] = []
        for a in typing.get_args(tp):
            if a is not type(None):
                out.extend(_unwrap(a))
        return out
    return [tp]


def _model_at(root: type[BaseModel], loc: tuple[Any, ...]) -> type[BaseModel] | None:
    """The model class that owns the key at ``loc`` (for listing the allowed keys)."""
    current: list[Any] = [root]
    for part in loc[:-1]:
        nxt: list[Any] = []
        for tp in current:
            if isinstance(tp, type) and issubclass(tp, BaseModel):
                if isinstance(part, str) and part in tp.model_fields:
                    nxt.extend(_unwrap(tp.model_fields[part].annotation))
                elif "op" in tp.model_fields and part == _literal(tp, "op"):
                    nxt.append(tp)  # pydantic puts the discriminator's tag in the loc
                continue
            origin, args = typing.get_origin(tp), typing.get_args(tp)
            if origin is dict and isinstance(part, str):
                nxt.extend(_unwrap(args[1]))
            elif origin is list and isinstance(part, int):
                nxt.extend(_unwrap(args[0]))
        current = nxt
    for tp in current:
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            return tp
    return None


def _literal(model: type[BaseModel], field_name: str) -> Any:
    args = typing.get_args(model.model_fields[field_name].annotation)
    return args[0] if args else None


def _dotted(loc: tuple[Any, ...]) -> str:
    out = ""
    for p in loc:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out


def _doc_loc(loc: tuple[Any, ...], pos: Positions) -> tuple[Any, ...]:
    """Drop pydantic's own loc parts (union tags, validator names) that are not in the data."""
    clean: list[Any] = []
    for p in loc:
        trial = (*clean, p)
        if trial in pos.values or trial in pos.keys:
            clean.append(p)
    return tuple(clean)


def pydantic_diagnostics(
    exc: pydantic.ValidationError, pos: Positions, root: type[BaseModel], file: str
) -> list[Diagnostic]:
    """Translate pydantic's errors into diagnostics with locations and allowed values."""
    out: list[Diagnostic] = []
    for err in exc.errors(include_url=False):
        etype = err["type"]
        loc = tuple(err["loc"])
        where = _dotted(_doc_loc(loc, pos)) or "(top level)"
        msg = err["msg"]
        if "[key]" in loc:  # a mapping key failed its own validation: point at the key
            at = loc[: loc.index("[key]")]
            location = pos.lookup(at, prefer_key=True) or Location(file)
        else:
            location = pos.lookup(loc) or Location(file)
        if etype == "extra_forbidden":
            model = _model_at(root, loc)
            allowed = allowed_list(model.model_fields) if model else None
            out.append(
                Diagnostic(
                    "unknown-key", f"{where}: unknown key '{loc[-1]}'{did_you_mean(str(loc[-1]), model.model_fields if model else ())}",
                    pos.lookup(loc, prefer_key=True) or location, allowed,
                )
            )
        elif etype in ("missing", "union_tag_not_found"):
            # for a missing key the loc ends with the key; for a missing union tag it is the mapping
            owner = loc[:-1] if etype == "missing" else loc
            name = loc[-1] if etype == "missing" else str(err.get("ctx", {}).get("discriminator", "op")).strip("'")
            parent = _dotted(_doc_loc(owner, pos)) or "(top level)"
            out.append(
                Diagnostic("missing-key", f"{parent}: required key {name} is missing", pos.lookup(owner) or location)
            )
        elif etype == "union_tag_invalid":
            tag = err.get("ctx", {}).get("discriminator", "op").strip("'")
            out.append(Diagnostic(
                "bad-value", f"{where}: {tag} {err.get('ctx', {}).get('tag')!r} is not allowed",
                pos.lookup((*loc, tag)) or location, str(err.get("ctx", {}).get("expected_tags", "")).replace("'", ""),
            ))
        elif etype in _CUSTOM:
            text, _, allowed = msg.partition("; allowed: ")
            out.append(Diagnostic(etype, f"{where}: {text}", location, allowed or None))
        elif etype in _WRONG_TYPE:
            got = type(err.get("input")).__name__
            out.append(Diagnostic("wrong-type", f"{where}: {msg} (got {got} {err.get('input')!r})", location))
        elif etype == "literal_error":
            choices = re.findall(r"'([^']*)'|(\d+)", str(err.get("ctx", {}).get("expected", "")))
            names = [a or b for a, b in choices]
            got = err.get("input")
            out.append(Diagnostic(
                "bad-value", f"{where}: {got!r} is not allowed{did_you_mean(str(got), names)}", location, ", ".join(names),
            ))
        else:
            text = msg.removeprefix("Value error, ")
            out.append(Diagnostic("bad-value", f"{where}: {text} (got {err.get('input')!r})", location))
    return out


# ---------------------------------------------------------------- entry point


def load_spec(path: str | Path) -> LoadedSpec:
    """Load, merge, validate and check a network spec.

    Parameters
    ----------
    path
        A network spec, possibly an overlay (``extends:``) of another.

    Returns
    -------
    LoadedSpec
        The validated model with positions and warnings.

    Raises
    ------
    SpecError
        With every error found (syntax, schema, references), each with its location.
    """
    from netspec.checks import check_references  # second pass

    diags: list[Diagnostic] = []
    data, pos, files = _load_chain(Path(path), (), diags, None)
    if data is None:
        raise SpecError(diags or [Diagnostic("io-error", "cannot load", Location(str(path)))])
    display = files[0]
    if (bad := wrong_kind(data, pos, "network", display)) is not None:
        raise SpecError([bad])
    try:
        spec = NetworkSpec.model_validate(data)
    except pydantic.ValidationError as exc:
        diags.extend(pydantic_diagnostics(exc, pos, NetworkSpec, display))
        diags.extend(_partial_reference_checks(data, pos, files))
        raise SpecError(_sorted(diags)) from None
    loaded = LoadedSpec(spec, pos, files)
    found = _at_deletions(check_references(loaded), pos)
    diags.extend(found)
    if any(d.severity == "error" for d in diags):
        raise SpecError(_sorted(diags))
    return LoadedSpec(spec, pos, files, tuple(_sorted(diags)))


#: diagnostic codes of a name that refers to nothing, and what the name is
_DANGLING = {"unknown-muscle": "muscles", "unknown-population": "populations", "unknown-rule": "rules"}


def _at_deletions(diags: list[Diagnostic], pos: Positions) -> list[Diagnostic]:
    """References to something an overlay deleted (``muscles: {bifemsh: null}``), reported once
    at the overlay's line that deleted it, saying what still refers to it, instead of one error
    per reference inside the base file (with a did-you-mean pointing elsewhere)."""
    gone = {(path[0], path[1]): loc for path, loc in pos.deleted.items() if len(path) == 2}
    if not gone:
        return diags
    refs: dict[tuple[str, str], list[Diagnostic]] = {}
    out = []
    for d in diags:
        section = _DANGLING.get(d.code)
        name = next((n for (sec, n) in gone if sec == section and f"'{n}'" in d.message), None)
        if d.severity == "error" and name is not None:
            refs.setdefault((section, name), []).append(d)
        else:
            out.append(d)
    for (section, name), found in refs.items():
        what = "; ".join(f"{d.message.split(':')[0]} ({d.location})" for d in found[:4])
        more = f" and {len(found) - 4} more" if len(found) > 4 else ""
        out.append(Diagnostic(found[0].code, f"{section}.{name} is deleted here, but {len(found)} reference(s) to it "
                              f"remain: {what}{more}", gone[(section, name)],
                              "delete or change those references in this overlay too (null or a new value)"))
    return out


# ---------------------------------------------------------------- partial check of an invalid spec


def _entry_model(annotation: Any) -> type[BaseModel] | None:
    """The entry model of a mapping of named entries (``dict[Name, Model]``), else None."""
    for tp in _unwrap(annotation):
        if typing.get_origin(tp) is dict:
            values = _unwrap(typing.get_args(tp)[1])
            if len(values) == 1 and isinstance(values[0], type) and issubclass(values[0], BaseModel):
                return values[0]
    return None


def _field_type(section: str) -> Any:
    """A field's type with its constraints (``Field(min_length=...)``), for a TypeAdapter."""
    info = NetworkSpec.model_fields[section]
    return typing.Annotated[(info.annotation, *info.metadata)] if info.metadata else info.annotation


#: The sections of a spec that map names to entries (muscles, populations, rules, reflexes), with
#: their entry model: the partial check keeps their valid entries one by one. Derived from
#: ``NetworkSpec``, so a new section cannot be forgotten.
ENTRY_SECTIONS: dict[str, type[BaseModel]] = {
    name: model for name, info in NetworkSpec.model_fields.items()
    if (model := _entry_model(info.annotation)) is not None
}

#: Every other section (single blocks, scalars, lists): the partial check keeps each whole or
#: leaves it out. A list stays whole: locations name its entries by index.
BLOCK_SECTIONS: tuple[str, ...] = tuple(n for n in NetworkSpec.model_fields if n not in ENTRY_SECTIONS)

#: Entry sections whose names other parts of a spec refer to: an invalid entry is replaced by a
#: stand-in (:func:`_placeholder`), so that references to it are not reported as unknown.
STAND_IN_SECTIONS: tuple[str, ...] = ("muscles", "populations")

#: Stand-ins for the required blocks, used when one is missing or invalid.
BLOCK_STAND_INS: dict[str, Any] = {"name": "partial", "sides": {"names": {"only": {"suffix": ""}}}}

#: Codes the partial check may report: plain name references that a schema error elsewhere
#: cannot have caused.
_PARTIAL_CODES = {
    "unknown-muscle", "unknown-population", "unknown-activation", "unknown-receptor",
    "unknown-state", "unknown-side", "self-antagonist", "sign-conflict", "bad-template",
}


def _placeholder(section: str, value: Any) -> dict[str, Any]:
    """A valid stand-in for an invalid entry of a :data:`STAND_IN_SECTIONS` section (a muscle or
    population), so that its name still exists."""
    if section == "muscles":
        return {"role": "flexor", "delay": 0.0}
    kind = value.get("kind") if isinstance(value, dict) else None
    if kind not in ("sensory", "inter", "motor", "pattern"):
        kind = "inter"
    out: dict[str, Any] = {"kind": kind}
    if kind == "sensory":
        from netspec.registry import RECEPTORS

        receptor = value.get("receptor") if isinstance(value, dict) else None
        out["receptor"] = receptor if isinstance(receptor, str) else next(iter(RECEPTORS))
    return out


def _empty(file: str) -> Diagnostic:
    return Diagnostic("empty-file", "the file is empty: nothing but blank lines and comments", Location(file, 1, 1),
                      "a spec (docs/spec-reference.md; `netspec reference` lists every key)")


#: keys only one kind of spec has at its top level, to tell a spec's kind when it does not say
KIND_KEYS = {"network": ("populations", "rules", "sides"), "plant": ("bodies", "joints", "coordinates"),
             "scenario": ("initial_state", "measures", "network")}


def wrong_kind(data: Any, pos: Positions, expected: str, display: str) -> Diagnostic | None:
    """One ``wrong-kind`` error when ``data`` is a spec of another kind than ``expected`` (by its
    ``kind:``, or when it has none by the top-level keys only that kind has), else ``None``."""
    if not isinstance(data, dict):
        return None
    kind = data.get("kind")
    if not isinstance(kind, str) or kind not in KIND_KEYS:
        votes = {k: sum(key in data for key in keys) for k, keys in KIND_KEYS.items()}
        best = max(votes, key=votes.get)
        if votes[best] < 2 or kind is not None or any(v == votes[best] for k, v in votes.items() if k != best):
            return None  # no kind said and none clear: the schema's own errors say what is wrong
        kind, where = best, pos.lookup(()) or Location(display)
        said = "its keys " + ", ".join(k for k in KIND_KEYS[best] if k in data)
    else:
        where, said = pos.lookup(("kind",)) or Location(display), f"kind: {kind}"
    if kind == expected:
        return None
    return Diagnostic("wrong-kind", f"this is a {kind} spec ({said}); a {expected} spec is expected here",
                      where, f"a {expected} spec (kind: {expected})")


def load_model(path: str | Path, model: type[BaseModel]) -> tuple[Any, Positions]:
    """Load one YAML file into ``model`` (a file that ``extends:`` another is merged onto it, as
    network overlays are), with the usual diagnostics.

    Raises
    ------
    SpecError
        YAML, schema and type errors with their locations.
    """
    diags = []
    data, pos, files = _load_chain(Path(path), (), diags, None)  # an extends: chain merges as overlays do
    if diags or data is None:
        raise SpecError(diags or [Diagnostic("io-error", "cannot load", Location(str(path)))])
    expected = model.model_fields["kind"].default if "kind" in model.model_fields else None
    if expected is not None and (bad := wrong_kind(data, pos, expected, str(path))) is not None:
        raise SpecError([bad])
    try:
        return model.model_validate(data), pos
    except pydantic.ValidationError as exc:
        raise SpecError(pydantic_diagnostics(exc, pos, model, files[0])) from None


def _partial_reference_checks(data: dict[str, Any], pos: Positions, files: tuple[str, ...]) -> list[Diagnostic]:
    """Reference checks over the parts of an invalid spec that are valid on their own.

    So that one run reports a typo in a key and a misspelt muscle name together. The sections
    come from ``NetworkSpec``: in a mapping of named entries (:data:`ENTRY_SECTIONS`) each entry
    is validated on its own; an invalid muscle or population is replaced by a stand-in (its name
    still exists; nothing about it is checked), other invalid entries are left out. Any other
    section (:data:`BLOCK_SECTIONS`) is kept whole or left out; a required one left out is
    replaced by a stand-in (:data:`BLOCK_STAND_INS`).
    """
    from netspec.checks import check_references

    if not isinstance(data, dict):
        return []
    # unknown top-level keys are reported by the schema pass; leave them out here
    salvaged = {k: v for k, v in data.items() if k in NetworkSpec.model_fields}
    stand_ins: set[tuple[str, str]] = set()
    for section, model in ENTRY_SECTIONS.items():
        entries = data.get(section)
        if not isinstance(entries, dict):
            salvaged.pop(section, None)
            continue
        adapter = pydantic.TypeAdapter(model)
        good = {}
        for name, value in entries.items():
            try:
                adapter.validate_python(value)
                good[name] = value
            except pydantic.ValidationError as exc:
                # an entry whose only fault is unknown keys is checked without them
                extra = {e["loc"][0] for e in exc.errors() if e["type"] == "extra_forbidden" and len(e["loc"]) == 1}
                trimmed = {k: v for k, v in value.items() if k not in extra} if isinstance(value, dict) else value
                try:
                    adapter.validate_python(trimmed)
                    good[name] = trimmed
                except pydantic.ValidationError:
                    if section in STAND_IN_SECTIONS:
                        good[name] = _placeholder(section, value)
                        stand_ins.add((section, name))
        salvaged[section] = good
    for section in BLOCK_SECTIONS:
        if section in salvaged:
            try:
                pydantic.TypeAdapter(_field_type(section)).validate_python(salvaged[section])
            except pydantic.ValidationError:
                salvaged.pop(section)
    for section, stand_in in BLOCK_STAND_INS.items():
        if section not in salvaged:
            salvaged[section] = copy.deepcopy(stand_in)
            if section == "sides":  # without valid sides, side names cannot be checked
                salvaged.pop("cpg", None)
    try:
        spec = NetworkSpec.model_validate(salvaged)
    except pydantic.ValidationError:
        return []
    out = _raw_rule_references(data.get("rules"), spec, pos)
    inside = {pos.lookup((sec, name)) for sec, name in stand_ins} | {pos.lookup((sec, name), prefer_key=True) for sec, name in stand_ins}
    found = check_references(LoadedSpec(spec, pos, files))
    return out + [d for d in found if d.code in _PARTIAL_CODES and d.severity == "error" and d.location not in inside]


def _raw_rule_references(rules: Any, spec: NetworkSpec, pos: Positions) -> list[Diagnostic]:
    """Name references inside rules that failed the schema (the valid ones are checked fully)."""
    from netspec.registry import GAIT_STATES

    out: list[Diagnostic] = []
    if not isinstance(rules, dict):
        return out
    for name, raw in rules.items():
        if not isinstance(raw, dict) or name in spec.rules:
            continue
        for end in ("source", "target"):
            e = raw.get(end)
            pop = e.get("population") if isinstance(e, dict) else None
            if isinstance(pop, str) and pop not in spec.populations:
                out.append(Diagnostic(
                    "unknown-population", f"rule {name}: {end} population '{pop}': no such population{did_you_mean(pop, spec.populations)}",
                    pos.lookup(("rules", name, end, "population")), allowed_list(spec.populations)))
        when = raw.get("when")
        states = when.get("states") if isinstance(when, dict) else None
        for i, st in enumerate(states if isinstance(states, list) else []):
            if isinstance(st, str) and st not in GAIT_STATES:
                out.append(Diagnostic(
                    "unknown-state", f"gait state '{st}' is not registered{did_you_mean(st, GAIT_STATES)}",
                    pos.lookup(("rules", name, "when", "states", i)), ", ".join(GAIT_STATES)))
    return out


def _sorted(diags: list[Diagnostic]) -> list[Diagnostic]:
    seen: set[str] = set()
    unique = []
    for d in diags:
        key = d.format()
        if key not in seen:
            seen.add(key)
            unique.append(d)
    return sorted(unique, key=lambda d: (d.location or Location(""), d.code))
