"""What a run records, and the one home of the trajectory file's schema.

:class:`Recorder` holds a run's arrays, preallocated for its steps, and copies a backend's
:class:`~runtime.backends.base.View` into row ``k`` each control step; :meth:`Recorder.result`
cuts them to the steps taken as a :class:`RunResult`. :data:`TRAJECTORY` is the schema of
``trajectories.npz`` (``netspec simulate`` writes it with :func:`trajectory_arrays`; the imitation
stage, the mimic measure and the report read it through :func:`load_trajectory`).
"""

from __future__ import annotations

import io
import zipfile
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from netspec.errors import Diagnostic, Location, SpecError

#: the file a run folder holds
TRAJECTORY_FILE = "trajectories.npz"

#: every array of ``trajectories.npz``: name -> what it holds (rows are control steps, sampled at
#: the start of each step, before its update)
TRAJECTORY: dict[str, str] = {
    "time": "s, one row per control step",
    "q": "coordinates (the plant spec's order; rad or m)",
    "qdot": "coordinate speeds",
    "grf": "ground force per foot (right x, y, left x, y), N",
    "com": "whole-body centre of mass (x, y), m",
    "com_velocity": "its velocity (x, y), m/s",
    "excitation": "the network's excitations, in its muscle order (`muscles`)",
    "probes": "per motoneuron its CPG, reflex and balance inputs (`probe_names`)",
    "activation": "muscle activations, in the plant's order (`plant_muscles`)",
    "fiber_length": "fiber lengths, m, in the plant's order",
    "neurons": "every neuron's output state (`neuron_names`)",
    "gait_state": "per side (`sides`) the gait state in effect, its index in GAIT_STATES",
    "neuron_names": "names of the `neurons` columns",
    "coordinates": "names of the `q` columns",
    "muscles": "the network's muscles (side, then muscle): names of the `excitation` columns",
    "plant_muscles": "the plant's muscles: names of the `activation` and `fiber_length` columns",
    "probe_names": "names of the `probes` columns",
    "sides": "the network's sides, names of the `gait_state` columns",
    "drives": "every drive's value (`drive_names`; no columns when the network has no drives)",
    "drive_names": "names of the `drives` columns (the drives' nodes)",
}

#: what a run records per step: RunResult field -> the backend View's array
_RECORDED: tuple[tuple[str, str], ...] = (
    ("q", "q"), ("qdot", "qdot"), ("grf", "grf"), ("com", "com"), ("com_velocity", "com_velocity"),
    ("excitation", "excitation"), ("probes", "probes"), ("activation", "activation"),
    ("fiber_length", "fiber_length"), ("neurons", "neurons"), ("gait_state", "stance"),
)


@dataclass
class RunResult:
    """What one simulation produced (arrays sampled every control step; see :data:`TRAJECTORY`)."""

    time: np.ndarray
    q: np.ndarray
    qdot: np.ndarray
    grf: np.ndarray
    com: np.ndarray
    com_velocity: np.ndarray
    excitation: np.ndarray
    probes: np.ndarray
    activation: np.ndarray
    neurons: np.ndarray
    fiber_length: np.ndarray  # m, in the plant's muscle order (as activation); excitation is in the network's
    fell: bool = False
    fall_time: float | None = None
    failed: str | None = None
    wall_time: float = 0.0
    info: dict = field(default_factory=dict)
    #: per step and side (sides order) the gait state in effect, its index in GAIT_STATES
    gait_state: np.ndarray | None = None


class Recorder:
    """A run's arrays for ``steps`` control steps, filled from ``view`` (a backend's
    :class:`~runtime.backends.base.View`) one row per step."""

    def __init__(self, view: object, steps: int) -> None:
        self.steps = steps
        self.rows = {name: np.zeros((steps, len(getattr(view, src)))) for name, src in _RECORDED}
        self._pairs = [(self.rows[name], getattr(view, src)) for name, src in _RECORDED]

    def record(self, k: int) -> None:
        """Row ``k``: the view as it is now (the state at the start of step ``k``)."""
        for dst, src in self._pairs:
            dst[k] = src

    def result(self, m: int, dt: float, codes: object, **kw: object) -> RunResult:
        """The first ``m`` rows as a :class:`RunResult`; ``codes`` maps the recorded gait states to
        indices into ``GAIT_STATES`` (the gait machine's ``codes``)."""
        r = {k: v[:m] for k, v in self.rows.items()}
        r["gait_state"] = codes(r["gait_state"])
        return RunResult(time=np.arange(m) * dt, **r, **kw)


def drive_courses(graph: object, table: object, steps: int, dt: float) -> tuple[list[str], np.ndarray]:
    """Every drive's value in each of ``steps`` control steps, as the network evaluates it (its
    schedule at the step's middle, :func:`compiler.schedules.step_time`) with the parameter
    values of ``table``: (drive nodes, steps x drives)."""
    from compiler.schedules import schedule_value, step_time

    names = [n for n, d in graph.nodes(data=True) if d["kind"] == "drive"]
    out = np.zeros((steps, len(names)))
    for j, n in enumerate(names):
        d = graph.nodes[n]
        values = [float(table[q].value) for q in d["schedule_parameters"]]
        out[:, j] = [schedule_value(d["schedule"], values, step_time(k, dt)) for k in range(steps)]
    return names, out


def trajectory_arrays(run: RunResult, coordinates: Sequence[str], muscles: Sequence[str], plant_muscles: Sequence[str],
                      neurons: Sequence[str], probes: Sequence[str], sides: Sequence[str],
                      drives: tuple[Sequence[str], np.ndarray] | None = None) -> dict[str, np.ndarray]:
    """The arrays of ``trajectories.npz`` for a run (every key of :data:`TRAJECTORY`); ``drives``
    from :func:`drive_courses`."""
    data = {k: getattr(run, k) for k in ("time", "q", "qdot", "grf", "com", "com_velocity", "excitation", "probes",
                                          "activation", "fiber_length", "neurons", "gait_state")}
    names, values = drives if drives is not None else ([], np.zeros((len(run.time), 0)))
    data.update(neuron_names=np.array(neurons), coordinates=np.array(coordinates), muscles=np.array(muscles),
                plant_muscles=np.array(plant_muscles), probe_names=np.array(probes), sides=np.array(sides),
                drives=values, drive_names=np.array(list(names), dtype=str))
    assert set(data) == set(TRAJECTORY), "TRAJECTORY and trajectory_arrays disagree"
    return data


def npz_bytes(data: dict[str, np.ndarray]) -> bytes:
    """``data`` as a compressed npz archive (written atomically by the caller)."""
    buf = io.BytesIO()
    np.savez_compressed(buf, **data)
    return buf.getvalue()


def _bad(msg: str, where: str, allowed: str = "", code: str = "bad-value") -> SpecError:
    return SpecError([Diagnostic(code, msg, Location(where), allowed)])


def load_trajectory(path: str | Path, required: Sequence[str] = ("time", "coordinates", "muscles", "plant_muscles")
                    ) -> tuple[dict[str, np.ndarray], str]:
    """The arrays of a ``trajectories.npz`` (or of a run folder holding one), and its path.

    Raises
    ------
    SpecError
        ``io-error`` when there is no such file or it is not an npz archive, ``missing-key`` when
        it lacks one of ``required``, ``bad-value`` for arrays of the wrong shape or non-finite
        values.
    """
    p = Path(path)
    if p.is_dir():
        p = p / TRAJECTORY_FILE
    where = str(p)
    if not p.exists():
        raise _bad("no such file", where, f"a run folder of `netspec simulate` or its {TRAJECTORY_FILE}", "io-error")
    if not zipfile.is_zipfile(p):
        raise _bad("not an npz archive", where, f"{TRAJECTORY_FILE} written by `netspec simulate`", "io-error")
    try:
        with np.load(p, allow_pickle=False) as z:
            data = {k: z[k] for k in z.files}
    except (OSError, ValueError, zipfile.BadZipFile) as exc:
        raise _bad(f"not a readable npz archive ({exc})", where, f"{TRAJECTORY_FILE} written by `netspec simulate`",
                   "io-error") from None
    missing = [k for k in required if k not in data]
    if missing:
        raise _bad(f"the trajectory lacks {', '.join(missing)}", where,
                   f"arrays {', '.join(required)} (re-run `netspec simulate` to record them)", "missing-key")
    n = len(data["time"])
    if n < 2:
        raise _bad(f"the trajectory has {n} sample(s)", where, "at least 2 control steps")
    widths = {"q": "coordinates", "qdot": "coordinates", "activation": "plant_muscles", "fiber_length": "plant_muscles",
              "excitation": "muscles"}
    checked = [k for k in widths if k in data]
    for k in checked:
        width = len(data[widths[k]])
        if data[k].shape != (n, width):
            raise _bad(f"{k} has shape {data[k].shape}, expected ({n}, {width})", where, "arrays as `netspec simulate` writes them")
    if not all(np.all(np.isfinite(data[k])) for k in checked):
        raise _bad("the trajectory holds non-finite values", where, "a run without a non-finite state")
    return data, where
