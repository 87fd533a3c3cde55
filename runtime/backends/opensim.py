"""The OpenSim backend: the referee. OpenSim 4.6 integrates the paper's own model (its knee
splines, its muscles, its contact) in a process of its own; the network runs here, compiled.

casadi and opensim cannot share a process, so the plant is a ``runtime.opensim_worker --serve``
subprocess answering one command per control step over pipes (float64 vectors): the network
reads OpenSim's readings (coordinates, speeds, per muscle the normalized fiber velocity, length
and tendon force, ground forces per foot), the compiled ``controller_step`` gives the
excitations, OpenSim integrates one control step with them held (``SemiExplicitEuler2`` at
accuracy 0.001 by default: the paper's ``ModelAndIntegrationSettings.scone``). OpenSim 3.3's
muscle constants come from the plant spec (``Flen`` 1.8), not OpenSim 4.6's defaults; the scenario's ``plant_substeps`` and ``muscle_substeps`` do not apply (OpenSim's
integrator chooses its own steps within each control step). The start is SCONE's, with OpenSim's own ``equilibrateMuscles`` (which solves the fibers
for the initial speeds).

A scenario with ``custom_joints: pinned`` runs a copy of the model whose knee translations are
the pin's (:func:`pinned_model`), so that the referee can show what the pin alone changes.

Perturbations are OpenSim ``PrescribedForce`` s, one per pushed (body, point), their force set
each control step with the excitations. Slow (OpenSim runs at about 0.6x real time); correct is
the point.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import casadi as ca
import numpy as np

from compiler.build import bind
from netspec.errors import Diagnostic, Location, SpecError
from runtime.assembly import Assembly
from runtime.backends import PLANT_BACKENDS
from runtime.backends.base import PlantBackend, View

ROOT = Path(__file__).resolve().parents[2]
#: where the paper's model files are looked for, after the plant spec's folder
MODEL_DIRS = (ROOT.parent / "shared" / "reference" / "dirusso2023" / "import" / "models",)


def model_path(asm: Assembly) -> Path:
    """The OpenSim model the plant spec was imported from (``NETSPEC_OSIM_MODEL`` overrides)."""
    env = os.environ.get("NETSPEC_OSIM_MODEL")
    if env:
        return Path(env)
    plant_dir = (asm.base / asm.spec.plant).parent
    for d in (plant_dir, *MODEL_DIRS):
        if (d / asm.plant.source).exists():
            return d / asm.plant.source
    raise SpecError([Diagnostic("io-error", f"the opensim backend needs the model {asm.plant.source}, which is not found",
                                Location(str(asm.base / asm.spec.plant)),
                                f"the file beside the plant spec, in {MODEL_DIRS[0]}, or NETSPEC_OSIM_MODEL")])


def pinned_model(source: Path, pins: dict, dest: Path, samples: int = 601) -> Path:
    """A copy of the OpenSim model ``source`` whose custom joints named in ``pins`` (by child body)
    translate as the pin does: each coordinate-dependent translation's spline resampled from
    ``centre + Rz(q) offset`` at ``samples`` knots over +-120 deg (the pinned skeleton's motion, to
    1e-9 m)."""
    import re

    text = source.read_text()
    for child, pin in pins.items():
        # OpenSim 3 files: each body holds the joint that attaches it to its parent
        start = text.find(f'<Body name="{child}">')
        joint = text.find("<CustomJoint", start)
        end = text.find("</CustomJoint>", joint)
        if start < 0 or joint < 0 or end < 0 or joint > text.find("</Body>", start):
            raise ValueError(f"no custom joint found in {source} for the body {child}")
        qs = np.linspace(-2.0944, 2.0944, samples)
        values = dict(zip(("translation1", "translation2"), pin.translation(qs), strict=True))
        block = text[joint:end]
        for name, ys in values.items():
            a = block.find(f'<TransformAxis name="{name}">')
            b = block.find("</TransformAxis>", a)
            if a < 0 or "<SimmSpline>" not in block[a:b]:
                raise ValueError(f"the {name} of {child}'s joint in {source} is not a spline")
            axis = re.sub(r"<x>.*?</x>", "<x> " + " ".join(f"{v:.12g}" for v in qs) + "</x>", block[a:b], flags=re.S)
            axis = re.sub(r"<y>.*?</y>", "<y> " + " ".join(f"{v:.12g}" for v in ys) + "</y>", axis, flags=re.S)
            block = block[:a] + axis + block[b:]
        text = text[:joint] + block + text[end:]
    dest.write_text(text)
    return dest


#: the Thelen muscle constants the plant spec states and the referee sets on OpenSim's model, so
#: that OpenSim 3.3's defaults (Flen 1.8) and a plant overlay's changes (a weakened muscle) reach it
MUSCLE_CONSTANTS = ("max_isometric_force", "optimal_fiber_length", "tendon_slack_length", "pennation_angle_at_optimal",
                    "max_contraction_velocity", "activation_time_constant", "deactivation_time_constant",
                    "FmaxTendonStrain", "FmaxMuscleStrain", "KshapeActive", "KshapePassive", "Af", "Flen",
                    "fv_linear_extrap_threshold", "maximum_pennation_angle", "minimum_activation")


@PLANT_BACKENDS.implement("opensim")
class OpenSimBackend(PlantBackend):
    """OpenSim in the loop (see the module's docstring)."""

    name = "opensim"

    def __init__(self, assembly: Assembly, cache: Path | None = None, integrator: str = "SemiExplicitEuler2",
                 accuracy: float = 1e-3) -> None:
        from compiler.build import compile_functions

        super().__init__(assembly, cache)
        asm, spec, lay, plant = assembly, assembly.spec, assembly.layout, assembly.plant
        n, nm, sides = len(asm.coordinates), len(plant.muscles), len(asm.sides)
        self.n, self.nm = n, nm
        q, qd = ca.SX.sym("q", n), ca.SX.sym("qdot", n)
        psens, grf = ca.SX.sym("sensors", 3 * nm), ca.SX.sym("grf", 4)
        xn, prev = ca.SX.sym("x", lay.n_x), ca.SX.sym("stance_prev", sides)
        p, noise = ca.SX.sym("p", len(lay.parameters)), ca.SX.sym("noise", len(lay.sensors))
        sig = asm.inputs(q, qd, psens, grf, prev, p)
        x_next, exc, probes = asm.network.step(xn, sig.sensors * (1.0 + noise), sig.events, p)
        step = ca.Function("controller_step", [q, qd, psens, grf, xn, prev, p, noise],
                           [x_next, sig.stance, exc, asm.to_plant(exc), probes, sig.sensors],
                           ["q", "qdot", "sensors", "grf", "x", "stance_prev", "p", "noise"],
                           ["x_next", "stance", "excitation", "plant_excitation", "probes", "channels"])
        t0 = time.perf_counter()
        funcs, info = compile_functions([step, asm.network.init], cache=cache)
        self.build_seconds, self.build_backend = time.perf_counter() - t0, info.backend
        self.step_fn, self.init_fn = funcs["controller_step"], funcs["network_init"]
        model = model_path(asm)
        self._pinned = None
        if asm.lowered_plant.pins:  # custom_joints: pinned
            fd, name = tempfile.mkstemp(suffix=".osim")
            os.close(fd)
            self._pinned = pinned_model(model, asm.lowered_plant.pins, Path(name))
            model = self._pinned
        req = {"model": str(model), "coordinates": asm.coordinates, "muscles": list(plant.muscles),
               "dt": spec.dt, "integrator": integrator, "accuracy": accuracy,
               # each perturbation row: a PrescribedForce (ground x, y) at its body's point
               "pushes": [{"body": b, "point": None if pt is None else list(pt)} for b, pt in asm.pushes],
               # OpenSim 4.6 refuses min_control below the minimum activation (0.01); the network's
               # excitations never go below 0.01, so the file's 0 changes nothing here
               "overrides": {m: {k: getattr(mu, k) for k in MUSCLE_CONSTANTS} for m, mu in plant.muscles.items()}}
        self.proc = self._spawn(req)
        line = self.proc.stdout.readline().decode().split()
        if not line or line[0] != "ready":
            raise RuntimeError(f"the {self.name} worker did not start")
        self.width = int(line[1])
        self._arrays()

    def _spawn(self, req: dict) -> subprocess.Popen:
        """The worker process serving ``req`` (here ``python -m runtime.opensim_worker --serve``)."""
        self._req = tempfile.NamedTemporaryFile("w", suffix=".json", delete=False)
        json.dump(req, self._req)
        self._req.close()
        env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
        return subprocess.Popen([sys.executable, "-m", "runtime.opensim_worker", "--serve", self._req.name],
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE, cwd=str(ROOT), env=env)

    def _arrays(self) -> None:
        lay, n, nm, sides = self.assembly.layout, self.n, self.nm, len(self.assembly.sides)
        self.r = np.zeros(self.width)  # the worker's readings (layout: opensim_worker.Session)
        o = np.cumsum([0, n, n, 3 * nm, nm, nm, 4, 2, 2])
        self.q, self.qdot, self.psens, act, lce, self.grf, com, com_v = (self.r[o[i]:o[i + 1]] for i in range(8))
        a = self.a = {"x": np.zeros(lay.n_x), "prev": np.zeros(sides), "p": np.zeros(len(lay.parameters)),
                      "x_next": np.zeros(lay.n_x), "stance": np.zeros(sides), "exc": np.zeros(nm),
                      "plant_exc": np.zeros(nm), "probes": np.zeros(len(lay.probes)), "channels": np.zeros(len(lay.sensors))}
        # raw pointers into these arrays: keep them alive
        self._buf, self._trigger = bind(self.step_fn, (self.q, self.qdot, self.psens, self.grf, a["x"], a["prev"], a["p"],
                                                       self.noise),
                                        [a[k] for k in ("x_next", "stance", "exc", "plant_exc", "probes", "channels")])
        self.view = View(self.q, self.qdot, self.grf, com, com_v, a["exc"], a["probes"], act, lce,
                         a["x"][: len(lay.neurons)], a["stance"])

    def _call(self, cmd: bytes, payload: np.ndarray) -> None:
        self.proc.stdin.write(cmd + np.ascontiguousarray(payload, dtype=np.float64).tobytes())
        self.proc.stdin.flush()
        data = self.proc.stdout.read(8 * self.width)
        if len(data) != 8 * self.width:
            raise RuntimeError(f"the {self.name} worker stopped (exit code {self.proc.poll()})")
        self.r[:] = np.frombuffer(data, dtype=np.float64)

    def reset(self, p: np.ndarray, q0: np.ndarray, u0: np.ndarray) -> float:
        a = self.a
        a["p"][:] = p
        init = self.assembly.spec.initial_state
        self._call(b"R", np.concatenate([q0, u0, [init.activation, float(init.fibers == "moving")]]))
        self.noise[:] = 0.0
        a["prev"][:] = self.assembly.machine.start
        self._trigger()  # the channels at the start fill the delay lines
        a["x"][:] = np.array(self.init_fn(a["p"], a["channels"])).ravel()
        self._trigger()
        self._call(b"A", a["plant_exc"])  # each activation set to the controller's first output
        self._trigger()
        a["prev"][:] = a["stance"]
        return float(self.view.com[1])

    def observe(self) -> None:
        self._trigger()

    def finite(self) -> bool:
        return bool(np.isfinite(self.r.sum()) and np.isfinite(self.a["x_next"].sum()))

    def advance(self) -> None:
        a = self.a
        np.copyto(a["x"], a["x_next"])
        np.copyto(a["prev"], a["stance"])
        if self.assembly.pushes:
            self._call(b"S", np.concatenate([a["plant_exc"], self.perturbation.ravel()]))
        else:
            self._call(b"S", a["plant_exc"])

    def close(self) -> None:
        if getattr(self, "proc", None) is not None and self.proc.poll() is None:
            try:
                self.proc.stdin.write(b"Q")
                self.proc.stdin.flush()
                self.proc.wait(timeout=10)
            except (OSError, subprocess.TimeoutExpired):
                self.proc.kill()
        if getattr(self, "_req", None) is not None and os.path.exists(self._req.name):
            os.unlink(self._req.name)
        if getattr(self, "_pinned", None) is not None and self._pinned.exists():
            self._pinned.unlink()


#: where ``scripts/opensim3/build.sh`` installs the OpenSim 3.3 worker by default
OSIM3_PREFIX = Path.home() / ".cache" / "netspec" / "opensim3"
#: the integrators the OpenSim 3.3 worker builds (Simbody 3.5's, as SCONE's ModelOpenSim3 offers them)
OSIM3_INTEGRATORS = ("SemiExplicitEuler2", "RungeKuttaMerson", "RungeKutta3", "RungeKutta2", "SemiExplicitEuler")


def osim3_worker() -> Path | None:
    """The OpenSim 3.3 worker's executable: ``NETSPEC_OSIM3_WORKER``, else under
    ``NETSPEC_OSIM3_PREFIX`` or :data:`OSIM3_PREFIX`; None when it is not built."""
    env = os.environ.get("NETSPEC_OSIM3_WORKER")
    if env:
        return Path(env) if Path(env).is_file() else None
    prefix = Path(os.environ.get("NETSPEC_OSIM3_PREFIX", OSIM3_PREFIX))
    exe = prefix / "bin" / "netspec_osim3_worker"
    return exe if exe.is_file() else None


@PLANT_BACKENDS.implement("opensim3")
class OpenSim3Backend(OpenSimBackend):
    """OpenSim 3.3 in the loop, stepped as SCONE steps it: the paper's own engine (SCONE's patched
    OpenSim 3.3, ``tgeijten/opensim3-scone``, on Simbody 3.5.4), built by
    ``scripts/opensim3/build.sh`` into a worker of its own (``scripts/opensim3/netspec_osim3_worker.cpp``).

    ``stepping="scone"`` (default) is SCONE's fixed-control-step loop: one time stepper for the
    whole run, each control step a ``stepTo`` from the advanced state's time, continued from the
    advanced state, the controls injected from held values (so OpenSim's controls cache gives the
    activation dynamics the previous step's excitation for the step's first half, as in SCONE);
    ``"fresh"`` re-initializes the stepper at each control step as the OpenSim 4.6 referee does.
    The worker also reports the state's time: :attr:`time` and, after a run, :attr:`max_time_drift`
    (how far the control instants moved off the ``dt`` grid)."""

    name = "opensim3"

    def __init__(self, assembly: Assembly, cache: Path | None = None, integrator: str = "SemiExplicitEuler2",
                 accuracy: float = 1e-3, stepping: str = "scone") -> None:
        where = Location("<command line>")
        if integrator not in OSIM3_INTEGRATORS:
            raise SpecError([Diagnostic("bad-value", f"the opensim3 backend has no integrator {integrator}", where,
                                        ", ".join(OSIM3_INTEGRATORS))])
        if stepping not in ("scone", "fresh"):
            raise SpecError([Diagnostic("bad-value", f"stepping {stepping!r} is not known", where, "scone or fresh")])
        self.stepping = stepping
        self.exe = osim3_worker()
        if self.exe is None:
            raise SpecError([Diagnostic("io-error", "the opensim3 backend needs the OpenSim 3.3 worker, which is not built",
                                        where, "scripts/opensim3/build.sh (about 25 minutes on two cores), or "
                                        "NETSPEC_OSIM3_WORKER=PATH")])
        self.max_time_drift = 0.0
        super().__init__(assembly, cache, integrator, accuracy)

    def _spawn(self, req: dict) -> subprocess.Popen:
        lines = [f"model {req['model']}", f"dt {req['dt']!r}", f"integrator {req['integrator']}",
                 f"accuracy {req['accuracy']!r}", f"stepping {self.stepping}",
                 f"coordinates {len(req['coordinates'])} {' '.join(req['coordinates'])}",
                 f"muscles {len(req['muscles'])} {' '.join(req['muscles'])}"]
        lines += [f"override {m} {k} {v!r}" for m, props in req["overrides"].items() for k, v in props.items()]
        lines += [f"push {p['body']} " + ("com" if p["point"] is None else " ".join(repr(float(v)) for v in p["point"]))
                  for p in req["pushes"]]
        self._req = tempfile.NamedTemporaryFile("w", suffix=".txt", delete=False)
        self._req.write("\n".join(lines) + "\n")
        self._req.close()
        return subprocess.Popen([str(self.exe), self._req.name], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                cwd=str(ROOT))

    @property
    def time(self) -> float:
        """The OpenSim state's time (s) after the last command."""
        return float(self.r[self.width - 2])

    def reset(self, p: np.ndarray, q0: np.ndarray, u0: np.ndarray) -> float:
        self._steps, self.max_time_drift = 0, 0.0
        return super().reset(p, q0, u0)

    def advance(self) -> None:
        super().advance()
        self._steps += 1
        self.max_time_drift = max(self.max_time_drift, abs(self.time - self._steps * self.assembly.spec.dt))

    def facts(self) -> dict[str, object]:
        return {"stepping": self.stepping, "max_time_drift": self.max_time_drift,
                "integrator_steps": int(self.r[self.width - 1]) if self.width else 0}
