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


def read_sto_rows(path: str | Path, first: int = 0, count: int | None = None, what: str = "the state file"
                  ) -> tuple[list[str], list[list[float]], bool]:
    """The column labels of an OpenSim .sto file, ``count`` data rows from row ``first`` (with
    ``None``: every non-blank row from there), and whether it says ``inDegrees=yes``.

    Every error is located at its line: no ``endheader``, no such row, a row whose number of
    values differs from the labels', a value that is not a number.
    """
    file = str(path)
    try:
        lines = Path(path).read_text().splitlines()
    except OSError as exc:
        raise SpecError([Diagnostic("io-error", f"cannot read {what}: {exc.strerror}", Location(file))]) from None
    try:
        end = next(i for i, line in enumerate(lines) if line.strip().lower() == "endheader")
    except StopIteration:
        raise SpecError([Diagnostic("bad-model", "no 'endheader' line", Location(file, 1, 1), "an OpenSim .sto file")]) from None
    if len(lines) < end + 3 + first:
        raise SpecError([Diagnostic("bad-model", f"no data row {first} after the column labels", Location(file, end + 2, 1))])
    header = lines[end + 1].split()
    stop = len(lines) if count is None else min(len(lines), end + 2 + first + count)
    rows = []
    for i in range(end + 2 + first, stop):
        cells = lines[i].split()
        if count is None and not cells:
            continue
        if len(cells) != len(header):
            raise SpecError([Diagnostic("bad-model", f"{len(cells)} values for {len(header)} column labels", Location(file, i + 1, 1))])
        try:
            rows.append([float(v) for v in cells])
        except ValueError as exc:
            raise SpecError([Diagnostic("bad-model", f"not a number: {exc}", Location(file, i + 1, 1))]) from None
    in_degrees = any(line.strip().lower() == "indegrees=yes" for line in lines[:end])
    return header, rows, in_degrees


def read_sto(path: str | Path, plant: PlantSpec, row: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Coordinates and speeds (``<name>`` and ``<name>_u`` columns) of one row of a .sto file.

    Coordinates the file lacks keep their default (locked ones always do).
    """
    header, (values,), in_degrees = read_sto_rows(path, row, 1)
    table = dict(zip(header, values, strict=True))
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


_LOAD_FUNCTIONS: dict[tuple, tuple] = {}  # (plant, pins, kind) -> function (the objects kept: ids stay theirs)


def vertical_load_function(plant: PlantSpec, pins: dict | None = None, magnitude: bool = False) -> ca.Function:
    """Total vertical ground force (or, with ``magnitude``, the sum of the contact forces'
    magnitudes, as SCONE sums them) at a posture and speeds (speeds enter through dissipation).

    Cached: building it costs about 30 ms, which every optimizer evaluation would otherwise pay.
    """
    key = (id(plant), id(pins), magnitude)
    if key not in _LOAD_FUNCTIONS:
        _LOAD_FUNCTIONS[key] = (_build_load_function(plant, pins, magnitude), plant, pins)
    return _LOAD_FUNCTIONS[key][0]


def _build_load_function(plant: PlantSpec, pins: dict | None, magnitude: bool) -> ca.Function:
    from compiler.plant.contact import sphere_forces
    from compiler.plant.geometry import Kinematics

    q = ca.SX.sym("q", len(plant.coordinates))
    u = ca.SX.sym("u", len(plant.coordinates))
    kin = Kinematics(plant, q, pins)
    total = ca.SX(0)
    for _, _, f, _ in sphere_forces(plant, kin, u):
        total = total + (ca.norm_2(f) if magnitude else f[1])
    return ca.Function("load", [q, u], [total])


def set_initial_load(plant: PlantSpec, q: np.ndarray, u: np.ndarray | None = None, load: float = 0.5,
                     pins: dict | None = None, height: str = "pelvis_ty", tolerance: float = 0.0,
                     magnitude: bool = False) -> np.ndarray:
    """The posture with the pelvis moved vertically until the feet carry ``load`` body weights.

    With ``tolerance`` 0 the load is solved exactly (vertical force at the state's speeds).
    SCONE's routine (``tolerance=0.1, magnitude=True``) steps the pelvis by 0.1 m until the
    load is past the target, then bisects and stops at the first height within 10 % of it,
    summing the magnitudes of the contact forces.
    """
    f = vertical_load_function(plant, pins, magnitude)
    u = np.zeros(len(q)) if u is None else u
    target = load * plant.weight
    j = list(plant.coordinates).index(height)
    q = q.copy()

    def force(y: float) -> float:
        q[j] = y
        return float(f(q, u))

    y = q[j]
    if tolerance <= 0.0:
        lo, hi = y - 0.2, y + 0.2  # the load falls as the pelvis rises
        for _ in range(100):
            mid = 0.5 * (lo + hi)
            lo, hi = (lo, mid) if force(mid) < target else (mid, hi)
        q[j] = 0.5 * (lo + hi)
        return q
    lo = hi = y
    if force(y) > target:
        while force(hi) > target:
            hi += 0.1
    else:
        while force(lo) < target:
            lo -= 0.1
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        value = force(mid)
        if abs(value - target) <= tolerance * target:
            break
        lo, hi = (mid, hi) if value > target else (lo, mid)
    q[j] = mid
    return q
