"""The scenario language: which plant, which network, how a simulation starts and what it measures."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Literal

from pydantic import Field, PrivateAttr

from netspec.errors import Diagnostic, Location, SpecError
from netspec.models import Schedule, Strict
from netspec.priors import PriorField

if TYPE_CHECKING:
    from netspec.plant import PlantSpec


class InitialState(Strict):
    """Where a simulation starts (SCONE's state_init_file, initial_state_offset, initial_load)."""

    file: str = Field(description="OpenSim .sto state file, relative to this spec")
    offsets: PriorField | None = Field("0~0.01<-0.5,0.5>", description="prior of the optimized offsets (null: none)")
    exclude: list[str] = Field(default_factory=lambda: ["pelvis_tx", "pelvis_ty"],
                               description="coordinates without a position offset (their speeds keep one)")
    load: float | None = Field(0.5, ge=0, description="move the pelvis until the feet carry this many body weights")
    load_tolerance: float = Field(0.1, ge=0, description="SCONE's search stops within this fraction (0: solve exactly)")
    load_force: str = Field("magnitude", pattern="^(magnitude|vertical)$",
                            description="what carries the load: SCONE sums contact-force magnitudes")
    activation: float = Field(0.05, gt=0, le=1, description="muscle activation while the fibers are first equilibrated "
                              "(SCONE: 0.05; then activations are set to the controller's first output)")
    speeds: dict[str, float] = Field(
        default_factory=dict, description="coordinate speeds (m/s or rad/s) set in place of the state file's, before "
        "the optimized offsets are added, e.g. {pelvis_tx: 1.9}: the paper's speed-scaled starts "
        "(f0918_init_walk_20170205_XXXtxu.sto) are its state file with pelvis_tx_u changed, and nothing else")
    fibers: Literal["moving", "rest"] = Field(
        "moving", description="moving: each fiber's velocity consistent with its MTU's lengthening speed at the initial "
        "joint speeds, as OpenSim's equilibrateMuscles (SCONE's start); rest: every fiber at rest (qdot = 0)")


class Perturbation(Strict):
    """A force on a body, on from ``start`` for ``duration`` s, repeated every ``interval``."""

    body: str = Field("pelvis", description="the plant body pushed")
    point: list[float] | None = Field(None, min_length=3, max_length=3,
                                      description="where on the body, in its frame (m); default its centre of mass")
    start: float = Field(ge=0)
    duration: float = Field(gt=0)
    interval: float | None = Field(None, gt=0)
    force: list[float] = Field(min_length=2, max_length=3, description="N, in ground (x forward, y up; z must be 0 "
                               "on a planar plant)")


class Measure(Strict):
    """A weighted term of the objective, with SCONE's Measure semantics: the term is
    ``weight * (result + offset)``, or 0 when ``threshold`` is not 0 and ``result + offset`` is
    below it."""

    name: str | None = Field(None, description="label in reports (default: the kind)")
    weight: float = 1.0
    threshold: float = Field(0.0, description="a result below this counts as 0 (0: no threshold)")
    offset: float = 0.0


class Band(Strict):
    """A range penalty (SCONE RangePenalty): outside [min, max] a sample costs
    ``abs_penalty |v| + squared_penalty v^2`` of its violation ``v``; the result is the time
    average."""

    min: float = 0.0
    max: float = 0.0
    abs_penalty: float = Field(0.0, ge=0)
    squared_penalty: float = Field(0.0, ge=0)


class GaitMeasure(Measure):
    """SCONE's GaitMeasure: the time-weighted share of steps slower than ``min_velocity`` (or
    faster than ``max_velocity``), with the time left after a fall counted as standing still.

    A step ends where either leg's load (contact-force magnitude in body weights) rises through
    ``load_threshold``, at least ``min_step_duration`` after the previous one. The distance
    walked is the mean of the two rearmost of the COM and the ``base_bodies``. The fall height
    is the scenario's ``fall_height``."""

    kind: Literal["gait"]
    min_velocity: float = Field(0.0, ge=0, description="m/s")
    max_velocity: float = Field(299792458.0, description="m/s (SCONE: a value below min_velocity penalizes every speed)")
    load_threshold: float = Field(0.1, gt=0)
    min_step_duration: float = Field(0.1, ge=0, description="s")
    initiation_steps: int = Field(2, ge=0, description="steps not scored at the start")
    base_bodies: list[str] = Field(default_factory=lambda: ["toes_l", "toes_r"], min_length=2, max_length=2)


class EffortMeasure(Measure):
    """Muscle effort per time or, with ``use_cost_of_transport``, per kg and metre walked."""

    kind: Literal["effort"]
    measure_type: Literal["uchida2016", "squared_activation", "cubed_activation"] = Field(
        description="uchida2016: Umberger's metabolic model with Uchida 2016's updates (W); "
        "squared_activation / cubed_activation: sum over muscles")
    use_cost_of_transport: bool = False
    specific_tension: float = Field(0.25e6, gt=0, description="Pa, for muscle mass")
    muscle_density: float = Field(1059.7, gt=0, description="kg/m^3")
    default_slow_twitch_ratio: float = Field(0.5, ge=0, le=1)
    slow_twitch_ratios: dict[str, Annotated[float, Field(ge=0, le=1)]] = Field(
        default_factory=dict, description="muscle name pattern (glob) -> slow-twitch fibre ratio")
    min_distance: float = Field(1.0, gt=0, description="m: the least distance cost of transport divides by")


class DofLimitMeasure(Measure):
    """Penalties on coordinates: their limit-force torques and, optionally, a range in
    degrees; per coordinate a time average, summed over ``dofs``."""

    kind: Literal["dof_limit"]
    dofs: list[str] = Field(min_length=1)
    squared_force_penalty: float = Field(0.0, ge=0)
    abs_force_penalty: float = Field(0.0, ge=0)
    min_deg: float = 0.0
    max_deg: float = 0.0
    squared_range_penalty: float = Field(0.0, ge=0)
    abs_range_penalty: float = Field(0.0, ge=0)


class BodyMeasure(Measure):
    """Range penalties on a body point's position, velocity or acceleration along ``direction``."""

    kind: Literal["body"]
    body: str
    point: list[float] = Field(default_factory=lambda: [0.0, 0.0, 0.0], min_length=3, max_length=3,
                               description="in the body's frame, m")
    direction: list[float] = Field(min_length=3, max_length=3, description="ground axes weights")
    position: Band | None = None
    velocity: Band | None = None
    acceleration: Band | None = None


class ReferenceRun(Strict):
    """A replay that makes a reference trajectory: a scenario and a parameter file (both relative
    to the scenario that names them), simulated for the scenario's duration."""

    scenario: str
    params: str


class MimicMeasure(Measure):
    """Mean squared difference between the run's states and a reference trajectory (SCONE's
    MimicMeasure), averaged over time; a run that stops early pays ``peak_error_limit`` per
    second missing, and the measure ends the scoring once the running average exceeds
    ``average_error_limit`` or one sample exceeds ``peak_error_limit``.

    Channels are named as SCONE names states: ``<coordinate>``, ``<coordinate>_u``,
    ``<muscle>.activation``, ``<muscle>.fiber_length``, and ``<muscle>.excitation``."""

    kind: Literal["mimic"]
    file: str = Field(description="reference: a trajectories.npz of `netspec simulate` or an OpenSim .sto")
    generate: ReferenceRun | None = Field(None, description="how to make `file` when it does not exist: a replay "
                                          "(`netspec simulate`) written to its folder; `file` must then be a "
                                          "trajectories.npz")
    include: list[str] = Field(default_factory=lambda: ["*"], description="glob patterns of channels")
    exclude: list[str] = Field(default_factory=list)
    average_error_limit: float = Field(1.0, gt=0)
    peak_error_limit: float = Field(1.0, gt=0)


AnyMeasure = Annotated[GaitMeasure | EffortMeasure | DofLimitMeasure | BodyMeasure | MimicMeasure,
                       Field(discriminator="kind")]


class ScenarioSpec(Strict):
    """A network on a plant: the files, the start, the step settings, the pushes and the objective."""

    netspec: int = 1
    kind: Literal["scenario"] = "scenario"
    extends: str | None = Field(None, description="a scenario this one changes (its path, relative to this file)")
    name: str
    description: str | None = None
    plant: str = Field(description="plant spec, relative to this file")
    network: str = Field(description="network spec, relative to this file")
    initial_state: InitialState
    duration: float = Field(10.0, gt=0, description="s")
    dt: float = Field(0.001, gt=0, description="control step, s")
    muscle_substeps: int = Field(4, ge=1, description="muscle steps per control step (4 trapezoidal ones: every "
                                 "tendon force within 0.1 % of Fmax of OpenSim's under full excitation pulses)")
    muscle_scheme: Literal["trapezoidal", "euler"] = Field(
        "trapezoidal", description="muscle integration: trapezoidal (linearly implicit, second order) or euler "
        "(linearly implicit, first order: what the results optimized before 2026-12-15 used, with 1 substep)")
    custom_joints: Literal["exact", "pinned"] = Field(
        "exact", description="the knees: exact (the tibia translates on the femur as the model's splines say, in every "
        "backend) or pinned (a fixed axis fitted by least squares, as the results optimized before 2026-12-15 were)")
    plant_substeps: int = Field(1, ge=1, description="skeleton and contact steps per control step (contact "
                                "forces recomputed each; the network once per control step)")
    plant_backend: str = Field("pybullet", description="the plant backend that runs this scenario unless a command's "
                               "--backend names another: pybullet (the co-simulation, the default), compiled (the whole "
                               "closed loop in one generated C function) or opensim (the referee)")
    muscle_forces: Literal["held", "substep"] = Field(
        "held", description="held: the muscles step once per control step and their forces are held over the plant "
        "substeps (what every committed result was optimized with); substep: the muscles step with the skeleton at "
        "every plant substep (geometry, fibers and forces recomputed each; muscle_substeps shared equally among them), "
        "under the network's excitation held over the control step, as OpenSim integrates them")
    fall_height: float = Field(0.85, gt=0, lt=1, description="a fall: COM height below this fraction of its start")
    stance_threshold: float = Field(0.1, gt=0, description="vertical GRF in body weights that makes a leg a stance leg")
    sensor_noise: float = Field(0.0, ge=0, description="proportional noise on every sensor channel (std)")
    seed: int = 0
    perturbations: list[Perturbation] = Field(default_factory=list)
    inputs: dict[str, Schedule] = Field(default_factory=dict, description="the network's drives set by name: each "
                                        "schedule replaces the one its drive states (a scenario changes a descending "
                                        "command without touching the network)")
    _positions: object = PrivateAttr(None)  # where each value was written (for located errors)
    _source: str = PrivateAttr("<scenario>")
    _files: tuple = PrivateAttr(())  # the file, then the ones it extends
    measures: list[AnyMeasure] = Field(default_factory=list, description="the objective: a sum of weighted terms")

    @property
    def source(self) -> str:
        """The file this scenario was loaded from (``<scenario>`` when built in code)."""
        return self._source

    @property
    def files(self) -> tuple[str, ...]:
        """The files this scenario was read from: itself, then what it extends."""
        return self._files or (self._source,)

    def where(self, *path: str | int) -> Location:
        """Where the value at ``path`` (keys and indices) was written; the file itself when unknown."""
        loc = self._positions.lookup(tuple(path)) if self._positions is not None else None
        return loc or Location(self._source)

    def replace(self, overrides: Mapping[str, object]) -> ScenarioSpec:
        """A copy with top-level fields replaced, validated as the spec is; locations are kept."""
        new = ScenarioSpec.model_validate({**self.model_dump(), **overrides})
        new._positions, new._source, new._files = self._positions, self._source, self._files
        return new


#: the scenario's keys that hold file paths (relative to the file that wrote them)
PATH_KEYS: tuple[tuple[str | int, ...], ...] = (("plant",), ("network",), ("initial_state", "file"))


def _path_keys(data: dict) -> list[tuple[str | int, ...]]:
    keys = [k for k in PATH_KEYS if _get(data, k) is not None]
    for i, m in enumerate(data.get("measures") or []):
        if isinstance(m, dict):
            keys += [("measures", i, *k) for k in (("file",), ("generate", "scenario"), ("generate", "params"))
                     if _get(m, k) is not None]
    return keys


def _get(data: object, path: tuple) -> object:
    for k in path:
        if isinstance(data, dict) and k in data:
            data = data[k]
        elif isinstance(data, list) and isinstance(k, int) and k < len(data):
            data = data[k]
        else:
            return None
    return data


def load_scenario(path: str | Path) -> tuple[ScenarioSpec, Path]:
    """Load and validate a scenario spec; returns it and its folder (for relative paths).

    A scenario may ``extends:`` another and change a few keys (mappings merge key by key, a list
    or a value replaces the base's, ``null`` deletes), as network overlays do; each file path
    stays relative to the file that wrote it.
    """
    import os

    import pydantic

    from netspec.loader import _load_chain, _sorted, pydantic_diagnostics, wrong_kind

    path = Path(path)
    diags: list[Diagnostic] = []
    data, pos, files = _load_chain(path, (), diags, None)
    if data is None:
        raise SpecError(diags or [Diagnostic("io-error", "cannot load", Location(str(path)))])
    if (bad := wrong_kind(data, pos, "scenario", files[0])) is not None:
        raise SpecError([bad])
    top = path.resolve().parent
    for key in _path_keys(data):  # a path a base file wrote: relative to the base, made relative to this file
        loc = pos.lookup(key)
        value = _get(data, key)
        if loc is not None and loc.file and isinstance(value, str) and Path(loc.file).resolve() != path.resolve():
            where = Path(loc.file).resolve().parent
            target = data
            for k in key[:-1]:
                target = target[k]
            target[key[-1]] = os.path.relpath(where / value, top)
    try:
        spec = ScenarioSpec.model_validate(data)
    except pydantic.ValidationError as exc:
        raise SpecError(_sorted(pydantic_diagnostics(exc, pos, ScenarioSpec, files[0]))) from None
    spec._positions, spec._source, spec._files = pos, str(path), tuple(files)
    return spec, top


def free_coordinates(plant: PlantSpec) -> list[str]:
    """The plant's coordinates that are not locked, in its order."""
    return [n for n, c in plant.coordinates.items() if not c.locked]


def check_initial_speeds(spec: ScenarioSpec, plant: PlantSpec) -> list[Diagnostic]:
    """Every coordinate ``initial_state.speeds`` names is a free coordinate of the plant, its speed finite."""
    return check_speeds(spec.initial_state.speeds, plant, lambda name: spec.where("initial_state", "speeds", name),
                        "initial_state.speeds")


def check_speeds(speeds: Mapping[str, float], plant: PlantSpec, where: Callable[[str], Location],
                 what: str) -> list[Diagnostic]:
    """Every coordinate of ``speeds`` (named ``what`` in the messages, each located by ``where``)
    is a free coordinate of the plant, its speed finite: a scenario's ``initial_state.speeds``, or
    start speeds a run is given (``--start-speed``)."""
    free = free_coordinates(plant)
    bad = []
    for name, value in speeds.items():
        if name not in plant.coordinates or plant.coordinates[name].locked:
            kind = "a locked coordinate" if name in plant.coordinates else "not a coordinate of the plant"
            bad.append(Diagnostic("unknown-coordinate", f"{what}: {name!r} is {kind}", where(name), ", ".join(free)))
        elif not math.isfinite(value):
            bad.append(Diagnostic("bad-value", f"{what}.{name} is {value}", where(name), "a finite speed"))
    return bad


def check_perturbations(spec: ScenarioSpec, plant: PlantSpec) -> list[Diagnostic]:
    """Each perturbation against the plant: its body exists (not the ground), and a planar plant
    gets no out-of-plane force. Located at the scenario's line."""
    from netspec.errors import allowed_list, did_you_mean

    bodies = [b for b in plant.bodies if b != "ground"]
    diags = []
    for i, pz in enumerate(spec.perturbations):
        if pz.body not in bodies:
            diags.append(Diagnostic("unknown-body", f"perturbations[{i}].body {pz.body!r}: no such body in the plant"
                                    f"{did_you_mean(pz.body, bodies)}", spec.where("perturbations", i, "body"),
                                    allowed_list(bodies)))
        if len(pz.force) == 3 and pz.force[2] != 0.0:
            diags.append(Diagnostic("bad-value", f"perturbations[{i}].force has z = {pz.force[2]:g} N: the plant moves in "
                                    "the x-y plane only, so the push would be dropped", spec.where("perturbations", i, "force"),
                                    "a force [x, y] or [x, y, 0]"))
    return diags


def check_step_settings(spec: ScenarioSpec) -> list[Diagnostic]:
    """With ``muscle_forces: substep`` each plant substep takes an equal share of the muscle steps."""
    if spec.muscle_forces == "substep" and spec.muscle_substeps % spec.plant_substeps:
        return [Diagnostic("bad-value", f"muscle_substeps {spec.muscle_substeps} cannot be shared equally among "
                           f"plant_substeps {spec.plant_substeps} (muscle_forces: substep steps the muscles with each "
                           "plant substep)", spec.where("muscle_substeps"),
                           f"a multiple of {spec.plant_substeps}, or muscle_forces: held")]
    return []


def scenario_file(spec: ScenarioSpec, base: Path, *key: str) -> Path:
    """The file a scenario names at ``key`` (``"network"``, ``"plant"``, ``"initial_state",
    "file"``), relative to its folder; a missing one is an error at the key's line, with the path
    as written."""
    written = _get(spec.model_dump(), key)
    path = base / str(written)
    if not path.is_file():
        raise SpecError([Diagnostic("io-error", f"{'.'.join(key)}: '{written}' does not exist (relative to the "
                                    "scenario's folder)", spec.where(*key), "an existing file")])
    return path


@contextmanager
def named_by(spec: ScenarioSpec, *key: str) -> Iterator[None]:
    """Loading the spec a scenario names at ``key``: a spec of the wrong kind is one error at the
    scenario's line that names it."""
    try:
        yield
    except SpecError as exc:
        kinds = [d for d in exc.diagnostics if d.code == "wrong-kind"]
        if not kinds:
            raise
        written = _get(spec.model_dump(), key)
        raise SpecError([Diagnostic("wrong-kind", f"{'.'.join(key)}: '{written}' {kinds[0].message.removeprefix('this ')}",
                                    spec.where(*key), kinds[0].allowed)]) from None


def check_driven_muscles(spec: ScenarioSpec, plant: PlantSpec, network_muscles: list[str]) -> list[Diagnostic]:
    """Every muscle of the plant needs a motoneuron in the network (``network_muscles``: the
    network's muscles with their side suffixes, e.g. ``soleus_r``); one error at the scenario's
    ``network:`` line otherwise. A plant muscle the network should leave alone has to leave the
    plant spec (or get a motoneuron whose inputs hold it at minimum excitation): netspec never
    drives a muscle by default (docs/tutorial.md)."""
    missing = [m for m in plant.muscles if m not in network_muscles]
    if not missing:
        return []
    return [Diagnostic("unknown-muscle", f"network: '{spec.network}' drives no motoneuron for the plant's muscles "
                       f"{', '.join(missing)}", spec.where("network"),
                       "a network whose muscles and sides cover the plant's: " + ", ".join(network_muscles[:12])
                       + (" ..." if len(network_muscles) > 12 else ""))]
