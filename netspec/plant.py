"""The plant language: a musculoskeletal model as data (bodies, joints, muscles, contact).

Written by ``netspec import-osim`` from an OpenSim model; every constant the simulation uses is
stated here, including the Thelen 2003 muscle properties that OpenSim fills in by default and
whose defaults changed between OpenSim 3.3 (used by the paper) and 4.x.
"""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field, model_validator

from netspec.models import Strict

Vec3 = Annotated[list[float], Field(min_length=3, max_length=3)]


class Constant(Strict):
    """A constant function of a coordinate (a joint axis or a moving point that does not move)."""

    kind: Literal["constant"] = "constant"
    value: float


class Linear(Strict):
    """A linear function of a coordinate: ``slope * q + intercept``."""

    kind: Literal["linear"] = "linear"
    slope: float
    intercept: float = 0.0


class Spline(Strict):
    """OpenSim's SimmSpline: a cubic spline with Forsythe-Malcolm-Moler end conditions."""

    kind: Literal["spline"] = "spline"
    x: list[float] = Field(min_length=2, description="knots, strictly increasing")
    y: list[float] = Field(min_length=2, description="values at the knots, as many as x")

    @model_validator(mode="after")
    def _knots(self) -> Spline:
        if len(self.x) != len(self.y):
            raise ValueError(f"x has {len(self.x)} knots and y {len(self.y)} values: one value per knot")
        if any(b <= a for a, b in zip(self.x, self.x[1:], strict=False)):
            raise ValueError("the knots x must increase strictly")
        return self


Function = Annotated[Constant | Linear | Spline, Field(discriminator="kind")]


class Body(Strict):
    """A rigid body: its mass, centre of mass and inertia about it, in its own frame."""

    mass: float = Field(ge=0, description="kg")
    com: Vec3 = Field(description="centre of mass in the body frame (m)")
    inertia: list[float] = Field(min_length=6, max_length=6, description="xx yy zz xy xz yz about the COM (kg m^2)")


class Coordinate(Strict):
    """A generalized coordinate: rotational (rad) or translational (m), its range, default and whether it is locked."""

    motion: Literal["rotational", "translational"]
    range: list[float] = Field(min_length=2, max_length=2, description="rad or m")
    default: float = 0.0
    locked: bool = False
    clamped: bool = False


class Axis(Strict):
    """One axis of a custom joint's spatial transform: a function of (at most) one coordinate."""

    kind: Literal["rotation", "translation"]
    axis: Vec3
    coordinate: str | None = None
    function: Function


class Joint(Strict):
    """The joint that attaches a body (its child) to its parent; keyed by the child's name."""

    name: str = Field(description="OpenSim's joint name (not necessarily unique)")
    type: Literal["planar", "pin", "custom", "weld"]
    parent: str
    child: str
    location_in_parent: Vec3
    orientation_in_parent: Vec3
    location: Vec3
    orientation: Vec3
    coordinates: list[str] = Field(default_factory=list)
    transform: list[Axis] = Field(default_factory=list, description="custom joints only, in OpenSim's order")


class PathPoint(Strict):
    """A muscle path point: fixed, conditional (active while a coordinate is in a range) or
    moving (its location a function of a coordinate)."""

    kind: Literal["fixed", "conditional", "moving"] = "fixed"
    body: str
    location: Vec3
    coordinate: str | None = None
    range: list[float] | None = Field(None, min_length=2, max_length=2)
    x: Function | None = None
    y: Function | None = None
    z: Function | None = None


class ThelenMuscle(Strict):
    """Thelen 2003 muscle (OpenSim's Thelen2003Muscle), every property explicit."""

    max_isometric_force: float = Field(gt=0, description="N")
    optimal_fiber_length: float = Field(gt=0, description="m")
    tendon_slack_length: float = Field(gt=0, description="m")
    pennation_angle_at_optimal: float = Field(ge=0, description="rad")
    max_contraction_velocity: float = Field(gt=0, description="optimal fiber lengths per s")
    activation_time_constant: float = Field(gt=0, description="s")
    deactivation_time_constant: float = Field(gt=0, description="s")
    FmaxTendonStrain: float = Field(gt=0, description="tendon strain at max isometric force")
    FmaxMuscleStrain: float = Field(gt=0, description="passive fiber strain at max isometric force")
    KshapeActive: float = Field(gt=0, description="shape of the active force-length Gaussian")
    KshapePassive: float = Field(gt=0, description="exponential shape of the passive force-length curve")
    Af: float = Field(gt=0, description="force-velocity shape factor")
    Flen: float = Field(gt=0, description="maximum normalized lengthening force")
    fv_linear_extrap_threshold: float = Field(gt=0)
    maximum_pennation_angle: float = Field(gt=0, description="rad")
    minimum_activation: float = Field(ge=0)
    min_control: float = 0.0
    max_control: float = 1.0
    path: list[PathPoint] = Field(min_length=2)
    defaults_used: list[str] = Field(default_factory=list, description="properties taken from the defaults")


class ContactSphere(Strict):
    """A contact sphere fixed to a body (Hunt-Crossley contact with the ground)."""

    body: str
    location: Vec3
    radius: float = Field(gt=0)


class HalfSpace(Strict):
    """The ground: a contact half space fixed to a body (usually ``ground``), its normal along the rotated x axis."""

    body: str
    location: Vec3
    orientation: Vec3


class HuntCrossley(Strict):
    """OpenSim/Simbody Hunt-Crossley contact between spheres and a half space."""

    geometry: list[str]
    stiffness: float = Field(gt=0)
    dissipation: float = Field(ge=0)
    static_friction: float = Field(ge=0)
    dynamic_friction: float = Field(ge=0)
    viscous_friction: float = Field(ge=0)
    transition_velocity: float = Field(gt=0)
    separation: Literal["simbody", "per_contact"] = Field(
        "simbody",
        description="how a contact separating faster than 1 / (1.5 dissipation) acts. simbody: as Simbody's "
        "HuntCrossleyForce (OpenSim 3.3 and 4.x) computes it: the force's contacts are visited in its contact "
        "subsystem's sweep order (by the low end of each surface's bounding sphere along the ground axis over which "
        "the surfaces' centres spread most) and the first one whose Hunt-Crossley force is not positive ends the "
        "visit, so the contacts after it apply no force either; per_contact: each contact that is not pulling "
        "applies its own force")


class LimitForce(Strict):
    """OpenSim CoordinateLimitForce: stiffness in N m / deg, limits in deg (as in the file)."""

    coordinate: str
    upper_stiffness: float
    upper_limit: float
    lower_stiffness: float
    lower_limit: float
    damping: float
    transition: float


class PlantSpec(Strict):
    """A musculoskeletal plant: an OpenSim 3 model as netspec simulates it, every constant stated."""

    netspec: Literal[1] = 1
    kind: Literal["plant"] = "plant"
    extends: str | None = Field(None, description="a plant spec this one changes (a plant overlay: its values merge "
                                "onto the base's key by key, e.g. a weakened muscle's max_isometric_force)")
    name: str
    source: str = Field(description="the model file this was imported from")
    semantics: str = Field(description="which OpenSim version's defaults the constants follow")
    gravity: Vec3
    bodies: dict[str, Body]
    joints: dict[str, Joint] = Field(description="child body name -> the joint that attaches it")
    coordinates: dict[str, Coordinate]
    muscles: dict[str, ThelenMuscle]
    contact_geometry: dict[str, ContactSphere | HalfSpace]
    contact_forces: dict[str, HuntCrossley]
    limit_forces: dict[str, LimitForce]
    notes: list[str] = Field(default_factory=list)

    @property
    def mass(self) -> float:
        """Total body mass, kg."""
        return sum(b.mass for b in self.bodies.values())

    @property
    def weight(self) -> float:
        """Body weight, N: what ground forces are normalized by."""
        return self.mass * abs(self.gravity[1])


def load_plant(path: str | Path) -> PlantSpec:
    """Load and check a plant spec (same diagnostics as network specs).

    Raises
    ------
    SpecError
        With every schema and reference error, each with its location.
    """
    from netspec.errors import Diagnostic, SpecError, allowed_list
    from netspec.loader import load_model

    spec, pos = load_model(path, PlantSpec)
    errs: list[Diagnostic] = []
    bodies = set(spec.bodies)
    for child, j in spec.joints.items():
        for end, body in (("parent", j.parent), ("child", j.child)):
            if body not in bodies:
                errs.append(Diagnostic("unknown-body", f"joints.{child}.{end} '{body}': no such body", pos.lookup(("joints", child, end)), allowed_list(bodies)))
        for i, c in enumerate(j.coordinates):
            if c not in spec.coordinates:
                errs.append(Diagnostic("unknown-coordinate", f"joints.{child}.coordinates[{i}] '{c}': no such coordinate", pos.lookup(("joints", child, "coordinates", i)), allowed_list(spec.coordinates)))
    for name, m in spec.muscles.items():
        for i, pt in enumerate(m.path):
            if pt.body not in bodies:
                errs.append(Diagnostic("unknown-body", f"muscles.{name}.path[{i}].body '{pt.body}': no such body", pos.lookup(("muscles", name, "path", i, "body")), allowed_list(bodies)))
            if pt.coordinate is not None and pt.coordinate not in spec.coordinates:
                errs.append(Diagnostic("unknown-coordinate", f"muscles.{name}.path[{i}].coordinate '{pt.coordinate}'", pos.lookup(("muscles", name, "path", i, "coordinate")), allowed_list(spec.coordinates)))
        if m.path[0].kind == "conditional" or m.path[-1].kind == "conditional":
            errs.append(Diagnostic("bad-value", f"muscles.{name}: the first and last path points cannot be conditional", pos.lookup(("muscles", name, "path")), "fixed or moving end points"))
    for name, lf in spec.limit_forces.items():
        if lf.coordinate not in spec.coordinates:
            errs.append(Diagnostic("unknown-coordinate", f"limit_forces.{name}.coordinate '{lf.coordinate}'", pos.lookup(("limit_forces", name, "coordinate")), allowed_list(spec.coordinates)))
    if errs:
        raise SpecError(errs)
    return spec
