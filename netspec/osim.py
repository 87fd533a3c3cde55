"""Import an OpenSim 3 model file (``.osim``) into a plant spec.

The model's XML is read with its line numbers kept, so that an element the plant spec cannot
represent (a wrap object, another muscle model, a constraint, ...) is reported with its
location, as every other user-facing error. Muscle properties the file does not set are filled
with OpenSim 3.3's Thelen2003Muscle defaults (the paper's simulator); the spec records which.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any
from xml.parsers import expat

from netspec.errors import Diagnostic, Location, SpecError
from netspec.plant import PlantSpec

#: OpenSim 3.3's Thelen2003Muscle defaults: ``Thelen2003Muscle::constructProperties`` in SCONE's
#: OpenSim 3.3 (tgeijten/opensim3-scone ffa32e4, OpenSim/Actuators/Thelen2003Muscle.cpp, as in
#: opensim-core's v3.0.0-v3.2.0 tags). FmaxTendonStrain 0.04 and Flen 1.4 there (their comments:
#: "was 0.033", "was 1.8", the OpenSim 2.x values), the same as OpenSim 4.6's; what 4.x changed is
#: min_control, set to minimum_activation. The paper's SCONE used OpenSim 3.3. (Until 2026-12-20
#: netspec stated Flen 1.8 and FmaxTendonStrain 0.033 here, the 2.x values: docs/fidelity.md.)
THELEN_DEFAULTS_33: dict[str, float] = {
    "activation_time_constant": 0.015,
    "deactivation_time_constant": 0.050,
    "FmaxTendonStrain": 0.04,
    "FmaxMuscleStrain": 0.6,
    "KshapeActive": 0.45,
    "KshapePassive": 5.0,
    "Af": 0.25,
    "Flen": 1.4,
    "fv_linear_extrap_threshold": 0.95,
    "maximum_pennation_angle": math.acos(0.1),
    "minimum_activation": 0.01,
}
_MUSCLE_KEYS = {
    "max_isometric_force", "optimal_fiber_length", "tendon_slack_length", "pennation_angle_at_optimal",
    "max_contraction_velocity", *THELEN_DEFAULTS_33,
}
_IGNORED = {"isDisabled", "optimal_force", "VisibleObject", "GeometrySet", "display", "groups"}


def _parse(path: Path) -> ET.Element:
    """Parse with expat, recording each element's line as attribute ``__line``."""
    text = path.read_text(encoding="utf-8", errors="replace")
    # OpenSim writes tags such as <HuntCrossleyForce::ContactParameters>: not XML names
    text = re.sub(r"<(/?)([A-Za-z0-9_]+)::([A-Za-z0-9_]+)", r"<\1\2__\3", text)
    parser = expat.ParserCreate()
    stack: list[ET.Element] = []
    root: list[ET.Element] = []

    def start(tag: str, attrs: dict[str, str]) -> None:
        el = ET.Element(tag, {**attrs, "__line": str(parser.CurrentLineNumber)})
        el.text = ""
        if stack:
            stack[-1].append(el)
        else:
            root.append(el)
        stack.append(el)

    def end(tag: str) -> None:
        stack.pop()

    def data(chunk: str) -> None:
        if stack:
            stack[-1].text = (stack[-1].text or "") + chunk

    parser.StartElementHandler, parser.EndElementHandler, parser.CharacterDataHandler = start, end, data
    try:
        parser.Parse(text, True)
    except expat.ExpatError as exc:
        raise SpecError([Diagnostic("bad-model", f"not well-formed XML: {expat.ErrorString(exc.code)}",
                                    Location(str(path), exc.lineno, exc.offset + 1))]) from None
    return root[0]


class _Importer:
    def __init__(self, path: Path) -> None:
        self.path = path
        self.file = str(path)
        self.diags: list[Diagnostic] = []

    def loc(self, el: ET.Element) -> Location:
        return Location(self.file, int(el.get("__line", "0")), 1)

    def unsupported(self, el: ET.Element, what: str) -> None:
        self.diags.append(Diagnostic("unsupported-element", f"{el.tag} '{el.get('name', '')}': {what}", self.loc(el),
                                     "bodies with Planar/Pin/Custom/Weld joints, Thelen2003Muscle with Path, Conditional "
                                     "and Moving path points, HuntCrossleyForce, CoordinateLimitForce, ContactSphere/HalfSpace"))

    def need(self, el: ET.Element, tag: str) -> ET.Element:
        found = el.find(tag)
        if found is None:
            raise SpecError([Diagnostic("bad-model", f"{el.tag} '{el.get('name', '')}' has no <{tag}>", self.loc(el))])
        return found

    @staticmethod
    def floats(text: str | None) -> list[float]:
        return [float(x) for x in (text or "").split()]

    def function(self, el: ET.Element | None) -> dict[str, Any]:
        if el is None or len(el) == 0:
            raise SpecError([Diagnostic("bad-model", "a function element is empty", self.loc(el) if el is not None else Location(self.file))])
        f = el if el.tag in ("Constant", "LinearFunction", "SimmSpline") else el[0]
        if f.tag == "Constant":
            return {"kind": "constant", "value": float(f.findtext("value") or 0)}
        if f.tag == "LinearFunction":
            a, b = self.floats(f.findtext("coefficients"))
            return {"kind": "linear", "slope": a, "intercept": b}
        if f.tag == "SimmSpline":
            x, y = self.floats(f.findtext("x")), self.floats(f.findtext("y"))
            if len(x) != len(y):
                raise SpecError([Diagnostic("bad-model", f"SimmSpline with {len(x)} x and {len(y)} y values", self.loc(f))])
            return {"kind": "spline", "x": x, "y": y}
        self.unsupported(f, "function type not supported")
        return {"kind": "constant", "value": 0.0}

    def run(self) -> PlantSpec:
        root = _parse(self.path)
        model = root.find("Model")
        if model is None:
            raise SpecError([Diagnostic("bad-model", "no <Model> element", Location(self.file, 1, 1))])
        version = root.get("Version", "")
        gravity = self.floats(model.findtext("gravity"))
        bodies, joints, coords = {}, {}, {}
        for b in self.need(model, "BodySet/objects"):
            if b.tag != "Body":
                self.unsupported(b, "not a Body")
                continue
            name = b.get("name")
            i = [float(b.findtext(k) or 0) for k in ("inertia_xx", "inertia_yy", "inertia_zz", "inertia_xy", "inertia_xz", "inertia_yz")]
            bodies[name] = {"mass": float(b.findtext("mass") or 0), "com": self.floats(b.findtext("mass_center")), "inertia": i}
            wraps = b.find("WrapObjectSet/objects")
            for w in wraps if wraps is not None else []:
                self.unsupported(w, "wrap objects are not supported")
            jset = b.find("Joint")
            for j in jset if jset is not None else []:
                kind = {"PlanarJoint": "planar", "PinJoint": "pin", "CustomJoint": "custom", "WeldJoint": "weld"}.get(j.tag)
                if kind is None:
                    self.unsupported(j, "joint type not supported")
                    continue
                jc = []
                for c in j.findall("CoordinateSet/objects/Coordinate"):
                    cname = c.get("name")
                    jc.append(cname)
                    coords[cname] = {
                        "motion": c.findtext("motion_type") or "rotational",
                        "range": self.floats(c.findtext("range")),
                        "default": float(c.findtext("default_value") or 0),
                        "locked": (c.findtext("locked") or "false").strip() == "true",
                        "clamped": (c.findtext("clamped") or "false").strip() == "true",
                    }
                transform = []
                if kind == "custom":
                    for ta in self.need(j, "SpatialTransform"):
                        cn = (ta.findtext("coordinates") or "").split()
                        transform.append({
                            "kind": "rotation" if ta.get("name", "").startswith("rotation") else "translation",
                            "axis": self.floats(ta.findtext("axis")),
                            "coordinate": cn[0] if cn else None,
                            "function": self.function(ta.find("function")),
                        })
                joints[name] = {  # keyed by child body: OpenSim joint names need not be unique
                    "name": j.get("name"), "type": kind, "parent": j.findtext("parent_body"), "child": name,
                    "location_in_parent": self.floats(j.findtext("location_in_parent")),
                    "orientation_in_parent": self.floats(j.findtext("orientation_in_parent")),
                    "location": self.floats(j.findtext("location")),
                    "orientation": self.floats(j.findtext("orientation")),
                    "coordinates": jc, "transform": transform,
                }
        cset = model.find("ConstraintSet/objects")
        for c in cset if cset is not None else []:
            self.unsupported(c, "constraints are not supported")
        muscles, contacts, limits = {}, {}, {}
        for f in self.need(model, "ForceSet/objects"):
            name = f.get("name")
            if f.tag == "Thelen2003Muscle":
                muscles[name] = self.muscle(f)
            elif f.tag == "HuntCrossleyForce":
                for cp in f.findall("HuntCrossleyForce__ContactParametersSet/objects/HuntCrossleyForce__ContactParameters"):
                    contacts[name] = {
                        "geometry": (cp.findtext("geometry") or "").split(),
                        **{k: float(cp.findtext(k) or 0) for k in ("stiffness", "dissipation", "static_friction", "dynamic_friction", "viscous_friction")},
                        "transition_velocity": float(f.findtext("transition_velocity") or 0.001),
                        "separation": "simbody",  # OpenSim's own engine (docs/plant.md)
                    }
            elif f.tag == "CoordinateLimitForce":
                limits[name] = {"coordinate": f.findtext("coordinate"),
                                **{k: float(f.findtext(k) or 0) for k in ("upper_stiffness", "upper_limit", "lower_stiffness", "lower_limit", "damping", "transition")}}
            else:
                self.unsupported(f, "force type not supported")
        geometry = {}
        for gobj in model.findall("ContactGeometrySet/objects/*"):
            if gobj.tag == "ContactSphere":
                geometry[gobj.get("name")] = {"body": gobj.findtext("body_name"), "location": self.floats(gobj.findtext("location")),
                                              "radius": float(gobj.findtext("radius") or 0)}
            elif gobj.tag == "ContactHalfSpace":
                geometry[gobj.get("name")] = {"body": gobj.findtext("body_name"), "location": self.floats(gobj.findtext("location")),
                                              "orientation": self.floats(gobj.findtext("orientation"))}
            else:
                self.unsupported(gobj, "contact geometry not supported")
        if self.diags:
            raise SpecError(self.diags)
        return PlantSpec.model_validate({
            "name": self.path.stem,
            "source": self.path.name,
            "semantics": f"OpenSim 3.3 (model file version {version}); Thelen2003Muscle defaults of OpenSim 3.3 where the file sets none",
            "gravity": gravity, "bodies": bodies, "joints": joints, "coordinates": coords, "muscles": muscles,
            "contact_geometry": geometry, "contact_forces": contacts, "limit_forces": limits,
            "notes": [
                "Limit forces: stiffness in N m/deg and limits in deg, transition in deg, as OpenSim's CoordinateLimitForce.",
                "OpenSim 4.x has the same Thelen2003Muscle defaults but sets min_control to minimum_activation where the file sets none.",
            ],
        })

    def muscle(self, f: ET.Element) -> dict[str, Any]:
        out: dict[str, Any] = {}
        used = []
        for c in f:
            if c.tag in _MUSCLE_KEYS:
                out[c.tag] = float(c.text or 0)
            elif c.tag in ("min_control", "max_control"):
                out[c.tag] = float(c.text or 0)
            elif c.tag == "GeometryPath":
                out["path"] = self.path_points(c)
            elif c.tag not in _IGNORED and c.tag != "__line":
                self.unsupported(c, "muscle property not supported")
        for k, v in THELEN_DEFAULTS_33.items():
            if k not in out:
                out[k] = v
                used.append(k)
        out["defaults_used"] = used
        return out

    def path_points(self, gp: ET.Element) -> list[dict[str, Any]]:
        wraps = gp.find("PathWrapSet/objects")
        for w in wraps if wraps is not None else []:
            self.unsupported(w, "path wrapping is not supported")
        pts = []
        for pp in self.need(gp, "PathPointSet/objects"):
            base = {"body": pp.findtext("body"), "location": self.floats(pp.findtext("location"))}
            if pp.tag == "PathPoint":
                pts.append({"kind": "fixed", **base})
            elif pp.tag == "ConditionalPathPoint":
                pts.append({"kind": "conditional", **base, "coordinate": pp.findtext("coordinate"), "range": self.floats(pp.findtext("range"))})
            elif pp.tag == "MovingPathPoint":
                coords = {pp.findtext(f"{a}_coordinate") for a in "xyz"} - {None}
                if len(coords) != 1:
                    self.unsupported(pp, "a moving point must follow one coordinate")
                pts.append({"kind": "moving", **base, "coordinate": next(iter(coords), None),
                            **{a: self.function(pp.find(f"{a}_location")) for a in "xyz"}})
            else:
                self.unsupported(pp, "path point type not supported")
        return pts


def import_osim(path: str | Path) -> PlantSpec:
    """Read an OpenSim 3 model into a :class:`~netspec.plant.PlantSpec`.

    Raises
    ------
    SpecError
        ``unsupported-element`` (with each element's line) or ``bad-model``.
    """
    p = Path(path)
    if not p.is_file():
        raise SpecError([Diagnostic("io-error", "no such file", Location(str(path)))])
    return _Importer(p).run()


def plant_yaml(spec: PlantSpec) -> str:
    """The plant spec as YAML (lists of numbers on one line)."""
    import yaml

    class _Dumper(yaml.SafeDumper):
        pass

    def _list(dumper: yaml.SafeDumper, data: list) -> yaml.Node:
        flow = all(not isinstance(v, dict | list) for v in data)
        return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)

    _Dumper.add_representer(list, _list)
    head = (f"# Plant spec imported by `netspec import-osim` from {spec.source}.\n"
            "# Generated: edit the model and re-import rather than editing by hand.\n")
    body = yaml.dump(spec.model_dump(mode="json", exclude_none=True), Dumper=_Dumper, sort_keys=False, width=110)
    return head + body
