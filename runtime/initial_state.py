"""Initial states: OpenSim .sto files, SCONE's initial-state offsets, and the initial load.

SCONE starts a simulation from a state file, adds the optimized offsets (``<coordinate>.offset``
and ``<coordinate>_u.offset`` rows of a .par file), then moves the pelvis vertically until the
feet carry a given fraction of body weight (``initial_load = 0.5``).
"""

from __future__ import annotations

from pathlib import Path

import casadi as ca
import numpy as np

from netspec.errors import Diagnostic, Location, SpecError
from netspec.plant import PlantSpec


def read_sto(path: str | Path, plant: PlantSpec, row: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates and speeds (``<name>`` and ``<name>_u`` columns) of one row of a .sto file.

    Coordinates the file lacks keep their default (locked ones always do).
    """
    lines = Path(path).read_text().splitlines()
    try:
        end = next(i for i, line in enumerate(lines) if line.strip().lower() == "endheader")
    except StopIteration:
        raise SpecError([Diagnostic("bad-model", "no 'endheader' line", Location(str(path), 1, 1))]) from None
    header = lines[end + 1].split()
    values = [float(v) for v in lines[end + 2 + row].split()]
    table = dict(zip(header, values, strict=False))
    in_degrees = any(line.strip().lower() == "indegrees=yes" for line in lines[:end])
    q = np.array([c.default for c in plant.coordinates.values()], float)
    u = np.zeros(len(plant.coordinates))
    for j, (name, c) in enumerate(plant.coordinates.items()):
        if c.locked:
            continue
        scale = np.pi / 180 if in_degrees and c.motion == "rotational" else 1.0
        if name in table:
            q[j] = table[name] * scale
        if f"{name}_u" in table:
            u[j] = table[f"{name}_u"] * scale
    return q, u


def apply_offsets(plant: PlantSpec, q: np.ndarray, u: np.ndarray, offsets: dict[str, float]) -> tuple[np.ndarray, np.ndarray]:
    """Add SCONE's initial-state offsets (``pelvis_tilt.offset``, ``knee_angle_r_u.offset``)."""
    q, u = q.copy(), u.copy()
    names = list(plant.coordinates)
    for key, value in offsets.items():
        coord = key.removesuffix(".offset")
        if coord.endswith("_u") and coord[:-2] in names:
            u[names.index(coord[:-2])] += value
        elif coord in names:
            q[names.index(coord)] += value
    return q, u


def vertical_load_function(plant: PlantSpec, pins: dict | None = None) -> ca.Function:
    """Total vertical ground force at a posture and speeds (the speeds enter through dissipation)."""
    from compiler.contact import sphere_force_of, spheres
    from compiler.geometry import Kinematics

    q = ca.SX.sym("q", len(plant.coordinates))
    u = ca.SX.sym("u", len(plant.coordinates))
    kin = Kinematics(plant, q, pins)
    total = ca.SX(0)
    for _, sph, hc in spheres(plant):
        f, _, _ = sphere_force_of(kin, u, sph, hc)
        total = total + f[1]
    return ca.Function("load", [q, u], [total])


def set_initial_load(plant: PlantSpec, q: np.ndarray, u: np.ndarray | None = None, load: float = 0.5,
                     pins: dict | None = None, height: str = "pelvis_ty") -> np.ndarray:
    """The posture with the pelvis moved vertically until the feet carry ``load`` body weights
    (vertical ground force at the state's speeds)."""
    f = vertical_load_function(plant, pins)
    u = np.zeros(len(q)) if u is None else u
    weight = load * sum(b.mass for b in plant.bodies.values()) * abs(plant.gravity[1])
    j = list(plant.coordinates).index(height)
    lo, hi = q[j] - 0.2, q[j] + 0.2  # the load falls as the pelvis rises
    q = q.copy()
    for _ in range(100):
        q[j] = 0.5 * (lo + hi)
        lo, hi = (lo, q[j]) if float(f(q, u)) < weight else (q[j], hi)
    q[j] = 0.5 * (lo + hi)
    return q
