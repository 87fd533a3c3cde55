"""The scenario language: which plant, which network, how a simulation starts and what it measures."""

from __future__ import annotations

from pathlib import Path

from pydantic import Field

from netspec.models import Strict
from netspec.priors import PriorField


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


class Perturbation(Strict):
    """A force on a body, on from ``start`` for ``duration`` s, repeated every ``interval``."""

    body: str = "pelvis"
    start: float = Field(ge=0)
    duration: float = Field(gt=0)
    interval: float | None = Field(None, gt=0)
    force: list[float] = Field(min_length=2, max_length=3, description="N, in ground")


class Measure(Strict):
    """A weighted term of the objective (defined by a later stage)."""

    kind: str
    weight: float = 1.0
    settings: dict[str, float | str | list[float]] = Field(default_factory=dict)


class ScenarioSpec(Strict):
    netspec: int = 1
    kind: str = "scenario"
    name: str
    description: str | None = None
    plant: str = Field(description="plant spec, relative to this file")
    network: str = Field(description="network spec, relative to this file")
    initial_state: InitialState
    duration: float = Field(10.0, gt=0, description="s")
    dt: float = Field(0.001, gt=0, description="control step, s")
    muscle_substeps: int = Field(1, ge=1)
    plant_substeps: int = Field(1, ge=1, description="skeleton and contact steps per control step (contact "
                                "forces recomputed each; muscles and network once per control step)")
    fall_height: float = Field(0.85, gt=0, lt=1, description="a fall: COM height below this fraction of its start")
    stance_threshold: float = Field(0.1, gt=0, description="vertical GRF in body weights that makes a leg a stance leg")
    sensor_noise: float = Field(0.0, ge=0, description="proportional noise on every sensor channel (std)")
    seed: int = 0
    perturbations: list[Perturbation] = Field(default_factory=list)
    measures: list[Measure] = Field(default_factory=list)


def load_scenario(path: str | Path) -> tuple[ScenarioSpec, Path]:
    """Load and validate a scenario spec; returns it and its folder (for relative paths)."""
    from netspec.loader import load_model

    spec, _ = load_model(path, ScenarioSpec)
    return spec, Path(path).resolve().parent
