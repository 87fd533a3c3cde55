"""The study language: variants of a scenario (network and plant overlays, parameter changes)
crossed with parameter sets, each replayed (the acute lesion) or re-optimized from the parameter
set (the adapted gait)."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import Field, PrivateAttr

from netspec.errors import Diagnostic, Location, SpecError
from netspec.models import Strict

#: a variant's or a parameter set's name: a folder name
FOLDER_NAME = r"^[A-Za-z0-9][A-Za-z0-9_.-]*$"


class Variant(Strict):
    """One condition: the scenario with some of its parts changed."""

    name: str = Field(pattern=FOLDER_NAME, description="the variant's folder in the study's output")
    description: str | None = None
    network: str | None = Field(None, description="a network spec or overlay replacing the scenario's (relative to "
                                "the study file)")
    plant: str | None = Field(None, description="a plant spec or plant overlay replacing the scenario's (relative to "
                              "the study file)")
    parameters: dict[str, float] = Field(default_factory=dict, description="parameter values set after the parameter "
                                         "file (a lesion of a weight); an adaptation keeps them frozen")


class Adaptation(Strict):
    """How the adapted gait is searched for: CMA-ES from the parameter set, on the variant."""

    generations: int = Field(30, ge=1)
    popsize: int | None = Field(20, ge=2)
    sigma: float = Field(0.3, gt=0, description="initial step in prior standard deviations")
    seed: int = Field(1, ge=0)
    freeze: list[str] = Field(default_factory=list, description="globs or @groups kept at their start value")


class StudySpec(Strict):
    """Variants crossed with parameter sets, replayed and/or re-optimized."""

    netspec: int = 1
    kind: Literal["study"] = "study"
    name: str
    description: str | None = None
    scenario: str = Field(description="the scenario every variant changes (relative to this file)")
    backend: str | None = Field(None, description="plant backend (default: the scenario's plant_backend)")
    duration: float | None = Field(None, gt=0, description="s per run (default: the scenario's)")
    params: dict[str, str] = Field(min_length=1, description="named parameter files (relative to this file), the "
                                   "healthy solutions the variants start from")
    variants: list[Variant] = Field(min_length=1, description="the first is the one the others are compared with")
    modes: list[Literal["replay", "adapt"]] = Field(default_factory=lambda: ["replay"], min_length=1,
                                                    description="replay: the acute lesion; adapt: a re-optimization "
                                                    "from the parameter set")
    adapt: Adaptation = Field(default_factory=Adaptation)
    _positions: object = PrivateAttr(None)
    _source: str = PrivateAttr("<study>")

    def where(self, *path: str | int) -> Location:
        loc = self._positions.lookup(tuple(path)) if self._positions is not None else None
        return loc or Location(self._source)


def load_study(path: str | Path) -> tuple[StudySpec, Path]:
    """Load and validate a study; every file it names must exist (located at its line), names are
    unique. Returns the spec and its folder.

    Raises
    ------
    SpecError
        Schema errors, missing files and repeated names, each located.
    """
    from netspec.loader import load_model

    spec, pos = load_model(path, StudySpec)
    spec._positions, spec._source = pos, str(path)
    base = Path(path).resolve().parent
    diags: list[Diagnostic] = []

    def exists(value: str | None, *key: str | int) -> None:
        if value is not None and not (base / value).is_file():
            diags.append(Diagnostic("io-error", f"{'.'.join(map(str, key))}: '{value}' does not exist (relative to the "
                                    "study's folder)", spec.where(*key), "an existing file"))

    exists(spec.scenario, "scenario")
    for name, file in spec.params.items():
        exists(file, "params", name)
    seen: set[str] = set()
    for i, v in enumerate(spec.variants):
        exists(v.network, "variants", i, "network")
        exists(v.plant, "variants", i, "plant")
        if v.name in seen:
            diags.append(Diagnostic("duplicate-name", f"variants[{i}].name {v.name!r} is used twice", spec.where("variants", i, "name"),
                                    "a name per variant"))
        seen.add(v.name)
    if len(set(spec.modes)) != len(spec.modes):
        diags.append(Diagnostic("bad-value", "modes lists a mode twice", spec.where("modes"), "replay, adapt"))
    if diags:
        raise SpecError(diags)
    return spec, base


# ---------------------------------------------------------------- speed sweeps


class SweepCondition(Strict):
    """One configuration of the controller in a sweep: which parameters stay at the base solution."""

    name: str = Field(pattern=FOLDER_NAME, description="the condition's folder in the sweep's output")
    description: str | None = None
    freeze: list[str] = Field(default_factory=list, description="globs over parameter names or @groups (@reflex, @cpg, "
                              "@balance, @gait, @scenario, @drive) kept at the base solution's values; none: full control")


class Search(Strict):
    """The CMA-ES search run for every target of every condition."""

    generations: int = Field(50, ge=1)
    popsize: int | None = Field(20, ge=2)
    sigma: float = Field(0.3, gt=0, description="initial step in prior standard deviations")
    seed: int = Field(1, ge=0)
    step_scale: dict[str, float] = Field(default_factory=dict, description="PATTERN: FACTOR pairs: the initial step of "
                                         "the free parameters a pattern (a glob or @group, as freeze) selects is "
                                         "multiplied by FACTOR (> 0), e.g. phase_oscillator.omega: 10")


class Range(Strict):
    """A published range of a gait figure: [min, max]."""

    speed: list[float] | None = Field(None, min_length=2, max_length=2, description="m/s")
    step_length: list[float] | None = Field(None, min_length=2, max_length=2, description="m")
    step_duration: list[float] | None = Field(None, min_length=2, max_length=2, description="s")


class SweepSpec(Strict):
    """Target speeds crossed with controller conditions, each an optimization continued from the
    nearest target already solved (``netspec sweep``)."""

    netspec: int = 1
    kind: Literal["sweep"] = "sweep"
    name: str
    description: str | None = None
    scenario: str = Field(description="the scenario optimized (relative to this file); its gait measures' window is "
                          "moved to each target")
    replay_scenario: str | None = Field(None, description="the scenario of the fresh replay each table row is measured "
                                        "on (default: scenario), e.g. without the pushes and noise")
    backend: str | None = Field(None, description="plant backend of the optimizations (default: the scenario's)")
    replay_backend: str | None = Field(None, description="plant backend of the replays (default: backend)")
    base: str = Field(description="the solution every condition starts from and freezes its parameters at (relative "
                      "to this file)")
    base_speed: float = Field(gt=0, description="m/s: the base solution's speed, where the continuation starts")
    targets: list[float] = Field(min_length=1, description="target speeds in m/s")
    window: float = Field(0.05, gt=0, description="m/s: each target's gait window is [target - window, target + window]")
    duration: float | None = Field(None, gt=0, description="s per evaluation (default: the scenario's)")
    start_speed: Literal["scenario", "target"] = Field(
        "scenario", description="scenario: every optimization and replay starts as the scenario does; target: each "
        "target's optimization and replays start with start_coordinate's speed at the target (initial_state.speeds), "
        "as the paper's repository's speed-scaled state files (f0918_init_walk_20170205_050txu.sto ... _200txu.sto) "
        "start; the base's rows keep the scenario's start")
    start_coordinate: str = Field("pelvis_tx", description="the coordinate whose speed start_speed: target sets")
    replay_duration: float | None = Field(None, gt=0, description="s per table replay (default: the replay scenario's "
                                          "own, 10 s for the paper's)")
    also_score: list[str] = Field(default_factory=list, description="more scenarios every candidate is run on (relative "
                                  "to this file; the scenario's network and plant, e.g. without the pushes or with "
                                  "another noise seed): the optimizations minimize the mean objective over the scenario "
                                  "and these, so that a solution must walk in each")
    conditions: list[SweepCondition] = Field(min_length=1)
    search: Search = Field(default_factory=Search)
    reference: dict[str, Range] = Field(default_factory=dict, description="published ranges per condition name, shown "
                                        "beside the sweep's (e.g. the paper's Table 2)")
    _positions: object = PrivateAttr(None)
    _source: str = PrivateAttr("<sweep>")

    def where(self, *path: str | int) -> Location:
        loc = self._positions.lookup(tuple(path)) if self._positions is not None else None
        return loc or Location(self._source)


def load_sweep(path: str | Path) -> tuple[SweepSpec, Path]:
    """Load and validate a sweep; every file it names must exist, names and targets are unique,
    every window is a speed window and every reference names a condition (each error located).

    Raises
    ------
    SpecError
        Schema errors, missing files, repeated names or targets, windows below zero, references
        to no condition.
    """
    from netspec.loader import load_model

    spec, pos = load_model(path, SweepSpec)
    spec._positions, spec._source = pos, str(path)
    base = Path(path).resolve().parent
    diags: list[Diagnostic] = []
    for key in ("scenario", "replay_scenario", "base"):
        value = getattr(spec, key)
        if value is not None and not (base / value).is_file():
            diags.append(Diagnostic("io-error", f"{key}: '{value}' does not exist (relative to the sweep's folder)",
                                    spec.where(key), "an existing file"))
    for i, value in enumerate(spec.also_score):
        if not (base / value).is_file():
            diags.append(Diagnostic("io-error", f"also_score[{i}]: '{value}' does not exist (relative to the sweep's folder)",
                                    spec.where("also_score", i), "an existing scenario file"))
        elif (base / value).resolve() in {(base / spec.scenario).resolve(),
                                          *((base / v).resolve() for v in spec.also_score[:i])}:
            diags.append(Diagnostic("bad-value", f"also_score[{i}]: '{value}' is scored already",
                                    spec.where("also_score", i), "other scenarios than `scenario`, each once"))
    seen: set[str] = set()
    for i, c in enumerate(spec.conditions):
        if c.name in seen:
            diags.append(Diagnostic("duplicate-name", f"conditions[{i}].name {c.name!r} is used twice",
                                    spec.where("conditions", i, "name"), "a name per condition"))
        seen.add(c.name)
    targets: set[str] = set()
    for i, t in enumerate(spec.targets):
        if t - spec.window < 0 or t <= 0:
            diags.append(Diagnostic("bad-value", f"targets[{i}] {t:g}: the window [{t - spec.window:g}, {t + spec.window:g}] "
                                    "reaches below 0 m/s", spec.where("targets", i), f"targets of at least window ({spec.window:g})"))
        if target_name(t) in targets:
            diags.append(Diagnostic("duplicate-name", f"targets[{i}] {t:g} is listed twice", spec.where("targets", i),
                                    "each target once"))
        targets.add(target_name(t))
    for name in spec.reference:
        if name not in seen:
            diags.append(Diagnostic("unknown-condition", f"reference.{name}: no condition of that name",
                                    spec.where("reference", name), ", ".join(sorted(seen))))
    if diags:
        raise SpecError(diags)
    return spec, base


def target_name(speed: float) -> str:
    """A target's folder name: its speed to the centimetre per second (``0.30``)."""
    return f"{speed:.2f}"
