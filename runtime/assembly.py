"""A scenario assembled: every piece a run needs, built once, shared by the closed loop (any plant
backend), the imitation stage and the optimizer.

:func:`assemble` loads the scenario, its plant and network, builds the parameter table (the
network's parameters and the initial-state offsets), lowers the network and the plant's
expressions, and picks the gait machine through its registry. The result is frozen; a backend
compiles what it needs from it.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections import OrderedDict
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import casadi as ca
import numpy as np

from compiler import compile_spec
from compiler.expand import Circuit
from compiler.layout import NetworkLayout
from compiler.lower import LoweredNetwork, lower
from compiler.params import Parameter, ParameterTable
from compiler.plant.gait import GaitMachine, gait_machine
from compiler.plant.signals import PlantSignals, network_inputs
from compiler.plant.step import LoweredPlant, default_pins, lower_plant_stepped
from netspec.errors import Diagnostic, Location, SpecError
from netspec.plant import PlantSpec, load_plant
from netspec.priors import Prior
from netspec.scenario import (
    ScenarioSpec,
    check_driven_muscles,
    check_initial_speeds,
    check_perturbations,
    check_speeds,
    check_step_settings,
    free_coordinates,
    load_scenario,
    named_by,
    scenario_file,
)
from runtime.initial_state import apply_offsets, read_sto, set_initial_load
from runtime.measures import clear_signals

EXACT_KNEES: dict = {}  # no pins: the geometry's own knee splines (one object, so the load function is cached once)


@dataclass(frozen=True)
class Assembly:
    """A scenario's parts. ``source`` is the scenario's path as given (for messages)."""

    spec: ScenarioSpec
    base: Path
    source: str
    plant: PlantSpec
    circuit: Circuit
    table: ParameterTable
    network: LoweredNetwork
    lowered_plant: LoweredPlant
    machine: GaitMachine
    #: what a backend derives from the parts above (its compiled functions), shared by every
    #: assembly of the same parts (:func:`assemble`'s memo; see :meth:`derived`)
    shared: dict = field(default_factory=dict, compare=False, repr=False)

    def derived(self, key: tuple, build: Callable[[], Any]) -> Any:
        """``build()``, once per ``key`` for all the assemblies that share these parts (the same
        scenario but for :data:`RUN_TIME_FIELDS`, the same plant and network files): a sweep's
        optimizations and replays at other speed windows reuse them. ``key`` names the backend
        and whatever else the result depends on (its settings, the pushes' bodies and points)."""
        if key not in self.shared:
            self.shared[key] = build()
        return self.shared[key]

    @property
    def layout(self) -> NetworkLayout:
        return self.network.layout

    @property
    def sides(self) -> list[str]:
        return list(self.circuit.spec.sides.names)

    @property
    def coordinates(self) -> list[str]:
        return list(self.plant.coordinates)

    @property
    def pushes(self) -> list[tuple[str, tuple[float, float, float] | None]]:
        """The distinct (body, point) pairs the scenario's perturbations push, in order of first
        appearance (a point of ``None``: the body's centre of mass); see :meth:`push_index`."""
        out: list[tuple[str, tuple[float, float, float] | None]] = []
        for pz in self.spec.perturbations:
            key = (pz.body, tuple(pz.point) if pz.point is not None else None)
            if key not in out:
                out.append(key)
        return out

    def push_index(self) -> list[int]:
        """For each perturbation, the row of :attr:`pushes` (and of a backend's ``perturbation``) it adds to."""
        keys = self.pushes
        return [keys.index((pz.body, tuple(pz.point) if pz.point is not None else None)) for pz in self.spec.perturbations]

    @property
    def state_file(self) -> Path:
        return self.base / self.spec.initial_state.file

    def parameters(self, table: ParameterTable | None = None) -> np.ndarray:
        """The network's parameter vector (layout order) from ``table`` (default: the spec's values)."""
        values = dict(zip((table or self.table).names, (table or self.table).values(), strict=True))
        return np.array([values[n] for n in self.layout.parameters], float)

    def initial_state(self, table: ParameterTable | None = None) -> tuple[np.ndarray, np.ndarray]:
        """SCONE's start: the state file's first row, the table's offsets, then the initial load."""
        table = table or self.table
        values = dict(zip(table.names, table.values(), strict=True))
        q, u = read_sto(self.state_file, self.plant)
        names = list(self.plant.coordinates)
        for name, value in self.spec.initial_state.speeds.items():  # netspec.scenario.check_initial_speeds
            u[names.index(name)] = value
        offsets = {k: v for k, v in values.items() if k.endswith(".offset") and k in self.table
                   and self.table[k].group == "scenario"}
        q, u = apply_offsets(self.plant, q, u, offsets)
        init = self.spec.initial_state
        if init.load is not None:
            # on the model's own kinematics (the spline knee), whatever the backend's skeleton, so
            # that every backend starts where SCONE does
            q = set_initial_load(self.plant, q, u, init.load, EXACT_KNEES, tolerance=init.load_tolerance,
                                 magnitude=init.load_force == "magnitude")
        return q, u

    def inputs(self, q: ca.SX, qd: ca.SX, psens: ca.SX, grf: ca.SX, prev: ca.SX, p: ca.SX) -> PlantSignals:
        """The network's inputs from the plant's readings (:func:`compiler.plant.signals.network_inputs`)."""
        return network_inputs(self.plant, self.layout, self.circuit.spec.sides.names, self.machine, q, qd, psens, grf,
                              prev, p, self.source)

    def to_plant(self, excitation: ca.SX) -> ca.SX:
        """The network's excitations (its order: side, then muscle) in the plant's muscle order."""
        lay = self.layout
        return ca.vertcat(*[excitation[lay.muscles.index(m)] for m in self.lowered_plant.muscles])

    def plant_order(self) -> np.ndarray:
        """Index into the network's excitations of each plant muscle."""
        return np.array([self.layout.muscles.index(m) for m in self.lowered_plant.muscles])


def _parameter_table(spec: ScenarioSpec, plant: PlantSpec, circuit: Circuit) -> ParameterTable:
    """The network's parameters plus the initial-state offsets (group ``scenario``)."""
    init = spec.initial_state
    rows = list(circuit.parameters)
    if init.offsets is not None:
        prior: Prior = init.offsets
        free = free_coordinates(plant)
        for name in free:
            if name not in init.exclude:
                rows.append(Parameter(f"{name}.offset", "scenario", "state_offset", prior, prior.mean, prior.is_constant, (),
                                      "initial_state"))
        for name in free:
            rows.append(Parameter(f"{name}_u.offset", "scenario", "state_offset", prior, prior.mean, prior.is_constant, (),
                                  "initial_state"))
    return ParameterTable(rows)


#: the pseudo-override that sets the gait measures' speed window (see :func:`assemble`)
SPEED_WINDOW = "speed_window"
#: the pseudo-override that sets coordinate speeds of the start (see :func:`assemble`)
START_SPEEDS = "start_speeds"


def network_override(network: str | Path | None, plant: str | Path | None = None,
                     speed: Sequence[float] | None = None, start_speeds: Mapping[str, float] | None = None) -> dict:
    """The scenario overrides that swap its network for ``network`` and its plant for ``plant``
    (paths from the current folder, made absolute: the scenario reads its paths from its own
    folder), set its gait measures' window to ``speed`` (min, max in m/s: a target speed) and
    its start's coordinate speeds to ``start_speeds`` (:func:`with_start_speeds`); empty
    without any."""
    out = {"network": str(Path(network).resolve())} if network else {}
    if plant:
        out["plant"] = str(Path(plant).resolve())
    if speed is not None:
        out[SPEED_WINDOW] = [float(v) for v in speed]
    if start_speeds:
        out[START_SPEEDS] = {str(k): float(v) for k, v in dict(start_speeds).items()}
    return out


def with_start_speeds(spec: ScenarioSpec, speeds: Mapping[str, float]) -> ScenarioSpec:
    """``spec`` starting with these coordinate speeds in place of its state file's (added to
    ``initial_state.speeds``; e.g. ``{"pelvis_tx": 1.9}``, how a sweep starts each target at its
    speed as the paper's speed-scaled state files do). :func:`assemble` checks the names given
    to a run against the plant first, located at the command line, then the scenario's own
    (:func:`netspec.scenario.check_speeds`)."""
    init = spec.initial_state.model_dump()
    init["speeds"] = {**init.get("speeds", {}), **{str(k): float(v) for k, v in speeds.items()}}
    return spec.replace({"initial_state": init})


def with_speed_window(spec: ScenarioSpec, window: Sequence[float], where: str = "--speed") -> ScenarioSpec:
    """``spec`` with every gait measure's ``min_velocity`` and ``max_velocity`` set to ``window``
    (how a target speed is asked for: the paper's speed study moves this window) and its
    ``threshold`` set to 0, so that the window binds: the paper's threshold of 0.05 counts a gait
    result below it as 0, and the result is the steps' time-weighted mean violation relative to
    the window's lower speed, so under it any speed within 5 % of the window costs nothing (a 1.25-1.35 m/s window
    would accept 1.19 m/s, and a sweep's solutions would bunch near the speed they started from).

    Raises
    ------
    SpecError
        ``bad-value`` for a window that is not two speeds with min <= max, ``missing-key`` for a
        scenario without a gait measure (the window would change nothing).
    """
    lo, hi = (float(v) for v in window) if len(window) == 2 else (math.nan, math.nan)
    if not (0 <= lo <= hi and math.isfinite(hi)):
        raise SpecError([Diagnostic("bad-value", f"{where} {list(window)} is not a speed window", Location("<command line>"),
                                    "two speeds in m/s, min <= max, e.g. --speed 0.45 0.55")])
    gait = [i for i, m in enumerate(spec.measures) if m.kind == "gait"]
    if not gait:
        raise SpecError([Diagnostic("missing-key", f"{where}: the scenario has no gait measure whose speed window could "
                                    "be set", spec.where("measures"), "a scenario with a `kind: gait` measure")])
    measures = [m.model_dump() for m in spec.measures]
    for i in gait:
        measures[i].update(min_velocity=lo, max_velocity=hi, threshold=0.0)
    return spec.replace({"measures": measures})


def _same_but_delays(own: Mapping[str, dict], other: Mapping[str, dict]) -> bool:
    """The same muscles with the same roles and antagonists, differing at most in their delays."""
    strip = lambda d: {k: v for k, v in d.items() if k != "delay"}  # noqa: E731
    return own.keys() == other.keys() and all(strip(own[m]) == strip(other[m]) for m in own)


def overlay_scope(scenario: str | Path, network: str | Path | None) -> Diagnostic | None:
    """A warning when the network ``network`` (a ``--network`` overlay) differs from the
    scenario's own network in more than its patches, populations, rules, drives and muscle delays
    (what a variant of the circuit adds or lesions): an overlay written for another circuit
    (``specs/pathologies/*.yaml`` extend the paper's circuit as written, ``native/*.yaml`` the
    circuit as its fork runs it) changes the gait machine or the phase reset too, and the variant
    then differs from its healthy gait by more than the lesion. ``None`` when it does not."""
    if not network:
        return None
    from netspec.loader import load_spec

    spec, base = load_scenario(scenario)
    own = load_spec(scenario_file(spec, base, "network")).spec.model_dump()
    other = load_spec(network).spec.model_dump()
    # what a variant of the circuit adds (its neurons, pathways, drives and patches) is the variant;
    # the warning is for the rest: the machine, the rhythm, the muscles, the balance, the names
    skip = {"name", "description", "patches", "extends", "netspec", "kind", "populations", "rules", "drives",
            "references"}
    keys = sorted(k for k in set(own) | set(other) if k not in skip and own.get(k) != other.get(k))
    if "muscles" in keys and _same_but_delays(own["muscles"], other["muscles"]):
        keys.remove("muscles")  # a conduction delay is a lesion of the circuit (slowed_conduction.yaml)
    if not keys:
        return None
    return Diagnostic("overlay-scope", f"{network} differs from the scenario's network ({spec.network}) in "
                      f"{', '.join(keys)}, not only in its patches: the variant changes more than the lesion",
                      Location(str(network)), "an overlay that extends the scenario's own network (for the "
                      "dirusso2023_native* scenarios: specs/pathologies/native/)", severity="warning")


@dataclass(frozen=True)
class _Parts:
    """What :func:`assemble` lowers (the expensive, symbolic part of a closed loop's build) and
    what backends derive from it (:meth:`Assembly.derived`)."""

    circuit: Circuit
    network: LoweredNetwork
    lowered_plant: LoweredPlant
    machine: GaitMachine
    derived: dict


#: the lowered parts of the last few scenarios assembled in this process, by :func:`_parts_key`
_PARTS: OrderedDict[str, _Parts] = OrderedDict()
#: how many of them are kept (each holds the symbolic graphs of a plant and a network, a few MB)
PARTS_KEPT = 6


#: the scenario's fields that only a run reads (its start, length, noise, pushes' schedule, fall
#: and score), never the lowering or a backend's compiled functions: scenarios that differ only
#: in these share their lowered parts (a backend keys what it compiles by the pushes' bodies and
#: points, :attr:`Assembly.pushes`). Any other field, one added later included, is in the key.
RUN_TIME_FIELDS = frozenset({"name", "description", "extends", "initial_state", "duration", "fall_height", "sensor_noise",
                             "seed", "perturbations", "measures", "plant_backend"})


def _parts_key(spec: ScenarioSpec, base: Path, plant: PlantSpec, network: Path) -> str:
    """What the lowered parts depend on: the scenario's fields but :data:`RUN_TIME_FIELDS`
    (the speed window of a sweep's target, or the pushes of its replay scenario, change only
    those), where it lives, the plant spec's content (it names no other file) and the bytes of
    the network file and of every file it extends (read again here: an edited file is a new
    key, whatever its time stamp)."""
    from netspec.loader import load_spec

    files = load_spec(network).files
    h = hashlib.sha256()
    h.update(json.dumps([str(base), spec.model_dump(mode="json", exclude=set(RUN_TIME_FIELDS)),
                         plant.model_dump(mode="json"), [str(f) for f in files]], sort_keys=True, default=str).encode())
    for f in files:
        h.update(Path(f).read_bytes())
    return h.hexdigest()


def clear_parts() -> None:
    """Forget every scenario's lowered parts, and the evaluators' signal functions built on their
    pins (:func:`runtime.measures.clear_signals`: kept by those pins, they could not be reused
    once the parts are gone), for a benchmark that times a build from scratch."""
    _PARTS.clear()
    clear_signals()


def assemble(scenario: str | Path, overrides: Mapping[str, object] | None = None) -> Assembly:
    """Load and lower a scenario. ``overrides`` replace top-level fields of the spec (e.g.
    ``{"plant_substeps": 1}`` for a benchmark), validated as the spec is; ``speed_window``
    (:data:`SPEED_WINDOW`, ``[min, max]``) sets the gait measures' window instead
    (:func:`with_speed_window`) and ``start_speeds`` (:data:`START_SPEEDS`) the start's
    coordinate speeds (:func:`with_start_speeds`).

    Raises
    ------
    SpecError
        Every error in the scenario, its plant or its network, located; ``unknown-muscle`` when the
        network drives fewer muscles than the plant has.
    """
    spec, base = load_scenario(scenario)
    overrides = dict(overrides or {})
    window = overrides.pop(SPEED_WINDOW, None)
    start_speeds = overrides.pop(START_SPEEDS, None)
    if overrides:
        spec = spec.replace(overrides)
    if window is not None:
        spec = with_speed_window(spec, window)
    with named_by(spec, "plant"):
        plant = load_plant(scenario_file(spec, base, "plant"))
    if start_speeds:  # given to the run (--start-speed, a sweep's start), not written in the scenario
        given = check_speeds(start_speeds, plant, lambda _name: Location("<command line>"), "start speed")
        if given:
            raise SpecError(given)
        spec = with_start_speeds(spec, start_speeds)
    bad = check_perturbations(spec, plant) + check_step_settings(spec) + check_initial_speeds(spec, plant)
    if bad:
        raise SpecError(bad)
    scenario_file(spec, base, "initial_state", "file")
    network_path = scenario_file(spec, base, "network")
    with named_by(spec, "network"):
        key = _parts_key(spec, base, plant, network_path)
    parts = _PARTS.get(key)
    if parts is None:
        with named_by(spec, "network"):
            circuit = compile_spec(network_path, spec.inputs, lambda *k: spec.where("inputs", *k))
        network = lower(circuit, spec.dt)
        lp = lower_plant_stepped(plant, spec.dt, spec.muscle_substeps, spec.plant_substeps, spec.muscle_forces,
                                 default_pins(plant) if spec.custom_joints == "pinned" else {}, spec.muscle_scheme)
        lay = network.layout
        bad = check_driven_muscles(spec, plant, list(lay.muscles))
        if bad:
            raise SpecError(bad)
        machine = gait_machine(circuit.graph.graph.get("gait"), plant, lp.pins,
                               [sd.suffix for sd in circuit.spec.sides.names.values()], lay.parameters,
                               str(base / spec.network), spec.stance_threshold)
        parts = _Parts(circuit, network, lp, machine, {})
        _PARTS[key] = parts
        while len(_PARTS) > PARTS_KEPT:
            _PARTS.popitem(last=False)
    else:
        _PARTS.move_to_end(key)
    circuit, network, lp, machine = parts.circuit, parts.network, parts.lowered_plant, parts.machine
    return Assembly(spec, base, str(scenario), plant, circuit, _parameter_table(spec, plant, circuit), network, lp, machine,
                    parts.derived)
