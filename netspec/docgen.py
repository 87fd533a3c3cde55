"""Documentation generated from the models and registries (derive, do not restate).

``docs/spec-reference.md`` (every file kind: network, plant, scenario, parameters) and the JSON
Schemas ``docs/netspec.schema.json`` (network), ``docs/plant.schema.json``,
``docs/scenario.schema.json`` and ``docs/parameters.schema.json`` are written by ``netspec reference`` and ``netspec schema [--kind
KIND]``; a test fails when any is out of date.
"""

from __future__ import annotations

import typing
from typing import Any

from pydantic import BaseModel
from pydantic_core import PydanticUndefined

from netspec import models, paramfile, plant, scenario, study
from netspec.errors import CODES
from netspec.priors import Prior
from netspec.registry import (
    ACTIVATIONS,
    BALANCE_SIGNALS,
    EVENTS,
    GAIT_MACHINES,
    GAIT_STATES,
    OSCILLATORS,
    PATTERN_SHAPES,
    RECEPTORS,
)

#: Models in the order the reference presents them.
SECTIONS: list[type[BaseModel]] = [
    models.NetworkSpec,
    models.Defaults,
    models.Sides,
    models.Side,
    models.Population,
    models.Offset,
    models.Muscle,
    models.Rule,
    models.Endpoint,
    models.Condition,
    models.CPG,
    models.FrequencyDrive,
    models.Pattern,
    models.PatternWeights,
    models.Balance,
    models.Gains,
    models.GaitMachine,
    models.Reflex,
    models.ReflexChannel,
    models.Drive,
    models.MuscleGroup,
    models.ConstantSchedule,
    models.StepSchedule,
    models.RampSchedule,
    models.PulsesSchedule,
    models.Naming,
    models.SetPatch,
    models.ScalePatch,
    models.RemovePatch,
    models.AddPatch,
    models.EdgeSpec,
]


#: The plant spec's models (``netspec import-osim`` writes these from an OpenSim 3 model).
PLANT_SECTIONS: list[type[BaseModel]] = [
    plant.PlantSpec, plant.Body, plant.Coordinate, plant.Joint, plant.Axis, plant.Constant, plant.Linear, plant.Spline,
    plant.ThelenMuscle, plant.PathPoint, plant.ContactSphere, plant.HalfSpace, plant.HuntCrossley, plant.LimitForce,
]

#: The scenario spec's models: a network on a plant, its start, its pushes and its objective.
SCENARIO_SECTIONS: list[type[BaseModel]] = [
    scenario.ScenarioSpec, scenario.InitialState, scenario.Perturbation, scenario.Measure, scenario.GaitMeasure,
    scenario.EffortMeasure, scenario.DofLimitMeasure, scenario.BodyMeasure, scenario.Band, scenario.MimicMeasure,
    scenario.ReferenceRun,
]

#: The YAML parameter file's models (``netspec params import``, ``optimize``'s ``best.yaml``).
PARAMETER_SECTIONS: list[type[BaseModel]] = [paramfile.ParameterFileModel, paramfile.ParameterEntry]

#: The study and sweep specs' models (``netspec study``, ``netspec sweep``).
STUDY_SECTIONS: list[type[BaseModel]] = [study.StudySpec, study.Variant, study.Adaptation]
SWEEP_SECTIONS: list[type[BaseModel]] = [study.SweepSpec, study.SweepCondition, study.Search, study.Range]

#: kind -> the reference's part title
TITLES = {"network": "Network specs", "plant": "Plant specs", "scenario": "Scenario specs", "parameters": "Parameter files",
          "study": "Study specs", "sweep": "Sweep specs"}

#: kind -> (root model, the reference's sections, schema title)
KINDS: dict[str, tuple[type[BaseModel], list[type[BaseModel]], str]] = {
    "network": (models.NetworkSpec, SECTIONS, "netspec network spec"),
    "plant": (plant.PlantSpec, PLANT_SECTIONS, "netspec plant spec"),
    "scenario": (scenario.ScenarioSpec, SCENARIO_SECTIONS, "netspec scenario spec"),
    "parameters": (paramfile.ParameterFileModel, PARAMETER_SECTIONS, "netspec parameter file"),
    "study": (study.StudySpec, STUDY_SECTIONS, "netspec study spec"),
    "sweep": (study.SweepSpec, SWEEP_SECTIONS, "netspec sweep spec"),
}


def json_schema(kind: str = "network") -> dict[str, Any]:
    """JSON Schema of a spec of ``kind`` (a key of :data:`KINDS`)."""
    root, _, title = KINDS[kind]
    schema = root.model_json_schema(mode="validation")
    schema["$schema"] = "https://json-schema.org/draft/2020-12/schema"
    schema["title"] = title
    return schema


def _type_name(tp: Any) -> str:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin is typing.Annotated:
        base = args[0]
        if base is Prior:
            return "prior"
        return _type_name(base)
    if tp is Prior:
        return "prior"
    if origin is typing.Literal:
        return " \\| ".join(f"`{a}`" for a in args)
    if origin in (typing.Union, getattr(__import__("types"), "UnionType", None)):
        parts = [_type_name(a) for a in args if a is not type(None)]
        text = " \\| ".join(parts)
        return text + (" or null" if type(None) in args else "")
    if origin is list:
        return f"list of {_type_name(args[0])}"
    if origin is dict:
        return f"mapping name → {_type_name(args[1])}"
    if isinstance(tp, type) and issubclass(tp, BaseModel):
        return f"[{tp.__name__}](#{tp.__name__.lower()})"
    return getattr(tp, "__name__", str(tp))


def _default(field: Any) -> str:
    if field.is_required():
        return "**required**"
    if field.default_factory is not None:
        value = field.default_factory()
        if isinstance(value, BaseModel):
            return "(defaults)"
        return f"`{value!r}`" if value not in ([], {}) else "empty"
    if field.default is PydanticUndefined or field.default is None:
        return "—"
    value = field.default
    if isinstance(value, Prior):
        return f"`{value.to_scone()}`"
    return f"`{value}`"


def _table(rows: list[tuple[str, ...]], head: tuple[str, ...]) -> list[str]:
    out = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    out += ["| " + " | ".join(r) + " |" for r in rows]
    return out


def spec_reference() -> str:
    """The Markdown spec reference."""
    lines = [
        "# Spec reference",
        "",
        "Generated from the pydantic models and registries by `netspec reference -o docs/spec-reference.md`;",
        "do not edit by hand. Every mapping rejects keys it does not list here.",
        "",
        "A **prior** is written as SCONE writes it: `mean~std<lo,hi>` (`0.5~0.1<0,2>`), `~v` (mean v,",
        "std max(0.1|v|, 0.01)), `<lo,hi>` (mean at the middle, std a quarter of the range), `m<lo,hi>`,",
        "`m~s` (unbounded), a plain number (a constant), or a mapping `{mean, std, min, max}`.",
        "Inside a `{...}` flow mapping, quote it: a comma ends a value there.",
        "",
    ]
    intros = {
        "network": "A **network spec** (`kind: network`, the default) states the circuit: sides, populations, muscles "
                   "and their roles, pathway rules, CPG, balance, gait machine, patches.",
        "plant": "A **plant spec** (`kind: plant`) is the musculoskeletal model, as `netspec import-osim` writes it "
                 "from an OpenSim 3 model: bodies, coordinates, joints, Thelen muscles and their paths, contact, "
                 "coordinate limits, every constant stated.",
        "scenario": "A **scenario spec** (`kind: scenario`) puts a network on a plant: its files, the start, the "
                    "step settings, the perturbations and the objective (measures, SCONE's semantics). Paths are "
                    "relative to the scenario's folder.",
        "parameters": "A **parameter file** in YAML (`netspec_parameters: 1`), as `netspec params import` and "
                      "`netspec optimize` write it; a `.par` file (SCONE's) holds the same rows (docs/tutorial.md).",
        "study": "A **study spec** (`kind: study`, `netspec study`) crosses variants of a scenario (network and plant "
                 "overlays, parameter changes) with parameter sets, each replayed and/or re-optimized "
                 "(docs/studies.md). Paths are relative to the study's folder.",
        "sweep": "A **sweep spec** (`kind: sweep`, `netspec sweep`) optimizes controller conditions (parameter groups "
                 "frozen at a base solution) for a list of target speeds, each continued from the nearest speed "
                 "solved (docs/speed_modulation.md). Paths are relative to the sweep's folder.",
    }
    models_in_order = [(kind, m) for kind, (_, sections, _) in KINDS.items() for m in sections]
    current = None
    for kind, model in models_in_order:
        if kind != current:
            lines += [f"# {TITLES[kind]}", "", intros[kind], ""]
            current = kind
        lines += [f"## {model.__name__}", "", (model.__doc__ or "").strip().split("\n\n")[0].replace("\n", " "), ""]
        rows = []
        for name, field in model.model_fields.items():
            rows.append((f"`{name}`", _type_name(field.annotation), _default(field), (field.description or "").replace("|", "\\|")))
        lines += _table(rows, ("key", "type", "default", "meaning"))
        rest = (model.__doc__ or "").strip().split("\n\n")[1:]
        if rest:
            lines += [""] + [" ".join(r.split()) for r in rest]
        lines.append("")
    lines += ["## Registered names", "", "Adding one is one entry in `netspec/registry.py`.", ""]
    lines += ["### Activation functions", ""]
    lines += _table([(f"`{a.name}`", f"`{a.formula}`") for a in ACTIVATIONS.values()], ("name", "f(y)"))
    lines += ["", "### Receptors", ""]
    lines += _table([(f"`{r.name}`", f"`{r.signal}`", r.scope, f"`{r.formula}`") for r in RECEPTORS.values()], ("name", "plant signal", "scope", "r(t)"))
    lines += ["", "### Gait states", "", "In SCONE's order (bit i of a state mask such as `S00011` is state i): "
              + ", ".join(f"`{s}`" for s in GAIT_STATES) + ".", ""]
    shapes = {k: v.formula for k, v in PATTERN_SHAPES.items()}
    # dicts of name -> description and registry.Registry objects alike: .items() gives (name, description)
    for title, table in (("Gait-state machines", GAIT_MACHINES), ("Events", EVENTS), ("Balance signals", BALANCE_SIGNALS), ("Oscillators", OSCILLATORS), ("Pattern shapes", shapes)):
        lines += [f"### {title}", ""] + _table([(f"`{k}`", v) for k, v in table.items()], ("name", "meaning")) + [""]
    lines += ["## Diagnostic codes", "", "Printed as `FILE:LINE:COL: error[CODE]: what; allowed: ...`; any error exits with code 2.", ""]
    lines += _table([(f"`{k}`", v) for k, v in CODES.items()], ("code", "meaning"))
    return "\n".join(lines) + "\n"
