"""The compiled backend: the whole closed loop, skeleton included, in generated C.

``compiled_step`` is one control step: the network fused with the plant's forces (the PyBullet
backend's ``closed_loop_step``: sensors, gait state, network, muscles, contact, limits, pushes),
then the scenario's ``plant_substeps`` skeleton substeps (:func:`compiler.plant.skeleton.integrate`:
the Lagrangian of the model's exact kinematics, the knee's spline translations included, or of
the pins of ``custom_joints: pinned``; semi-implicit Euler, PyBullet's integrator; contact and
limits recomputed each substep, and the muscles either held, as PyBullet's substeps hold them,
or stepped with each substep, ``muscle_forces: substep``). ``compiled_block_c`` is 100 of those in
one call, a C loop over the step in the same library (:func:`block_source`; CasADi's MX form,
``compiled_block``, gives the same rows and stays for CasADi's ``map``), which
:meth:`CompiledBackend.run_block` calls and :class:`runtime.closed_loop.ClosedLoop` uses for
whole blocks of a run: no physics engine, no Python between the steps of a block. Several
candidates' blocks run side by side in vector lanes through :mod:`runtime.backends.lanes`.

It is the PyBullet backend with PyBullet's multibody replaced by the Lagrangian of the same
kinematics: the two differ by PyBullet's constraint solver on the knee's ties (its tolerance) and
by the order of floating-point sums, and both are checked against OpenSim (docs/plant.md).
"""

from __future__ import annotations

import ctypes
import shutil
import time
from pathlib import Path

import casadi as ca
import numpy as np

from compiler.build import (
    bind,
    build_key,
    compile_source,
    configured_flags,
    generated_source,
    merged,
)
from compiler.plant.geometry import Pin
from compiler.plant.skeleton import integrate, later_substeps, skeleton_update, substep_length
from compiler.plant.step import LoweredPlant
from netspec.plant import PlantSpec
from runtime.assembly import Assembly
from runtime.backends import PLANT_BACKENDS
from runtime.backends.base import View
from runtime.backends.fused import INPUTS, OUTPUTS, FusedBackend, closed_loop_function

#: ``compiled_step``'s outputs: ``closed_loop_step``'s without the forces, then the next skeleton state
STEP_OUTPUTS = tuple(k for k in OUTPUTS if k not in ("tau", "tau_held", "tau_push", "plant_excitation")) + ("q_next", "qdot_next")


def compiled_step_function(asm: Assembly, split: bool | None = None) -> tuple[ca.Function, ca.Function, ca.Function]:
    """``(compiled_step, plant_sense, sensor_channels)`` for an assembly: ``compiled_step(INPUTS)
    -> STEP_OUTPUTS``, the fused step and then the skeleton's substeps
    (:func:`compiler.plant.skeleton.integrate`) expanded into one SX function; with ``split``
    (default: more than two substeps), the fused step and the first skeleton update are one SX
    function and each later substep a call of one more, so that the generated code of a step at
    four substeps stays small enough to run from the processor's caches (docs/plant.md)."""
    fused = closed_loop_function(asm)
    spec = asm.spec
    mx_in = [ca.MX.sym(k, fused.step.size_in(i)) for i, k in enumerate(INPUTS)]
    res = dict(zip(OUTPUTS, fused.step(*mx_in), strict=True))
    if split is None:
        split = spec.plant_substeps > 2
    if split and spec.plant_substeps > 1:
        return _split_step(asm, fused, mx_in, res), fused.sense, fused.channels
    res["q_next"], res["qdot_next"], res["muscles_next"] = integrate(
        asm.lowered_plant, spec.dt, spec.plant_substeps, spec.muscle_forces == "substep", mx_in[0], mx_in[1], res["tau"],
        res["muscles_next"], res["plant_excitation"], res["tau_push"], res["tau_held"])
    step = ca.Function("compiled_step", mx_in, [res[k] for k in STEP_OUTPUTS], list(INPUTS), list(STEP_OUTPUTS))
    # one SX function, its common subexpressions merged across the parts (the frames' sines and
    # cosines and transforms the geometry, the contact and the Lagrangian each computed at the same
    # state): 1.6-1.9x faster than the MX calls of the parts, bit-identical (docs/plant.md)
    return merged(step.expand()), fused.sense, fused.channels


def _split_step(asm: Assembly, fused: object, mx_in: list[ca.MX], res: dict[str, ca.MX]) -> ca.Function:
    """``compiled_step`` as a head (the fused step and the first skeleton update, one SX function)
    and ``plant_substeps - 1`` calls of the substep's SX function (the same arithmetic as the one
    expanded function: bit-identical)."""
    spec, lp = asm.spec, asm.lowered_plant
    coupled = spec.muscle_forces == "substep"
    h = substep_length(lp, spec.dt, spec.plant_substeps, coupled)
    head, head_out = split_head(asm, mx_in, res)
    o = head(*mx_in)
    out = dict(zip(head_out, o[: len(head_out)], strict=True))
    q, qd = o[len(head_out)], o[len(head_out) + 1]
    u, push, held, ms = o[len(head_out) + 2:]
    q, qd, ms = later_substeps(lp, h, spec.plant_substeps - 1, coupled, q, qd, ms, u, push, held)
    out.update({"q_next": q, "qdot_next": qd, "muscles_next": ms})
    return ca.Function("compiled_step", mx_in, [out[k] for k in STEP_OUTPUTS], list(INPUTS), list(STEP_OUTPUTS))


#: what :func:`split_head` passes on to the later substeps, after its outputs and the first update's state
HEAD_CARRIED = ("plant_excitation", "tau_push", "tau_held", "muscles_next")


def split_head(asm: Assembly, mx_in: list[ca.MX], res: dict[str, ca.MX]) -> tuple[ca.Function, list[str]]:
    """The split step's head: ``compiled_head(INPUTS) -> (head_out..., q1, qdot1, HEAD_CARRIED...)``,
    the fused step (``res``, its outputs at ``mx_in``) and the first skeleton update as one SX
    function with its common subexpressions merged, and the names of its first outputs
    (:data:`STEP_OUTPUTS` but the next state)."""
    spec, lp = asm.spec, asm.lowered_plant
    h = substep_length(lp, spec.dt, spec.plant_substeps, spec.muscle_forces == "substep")
    q1, qd1 = skeleton_update(lp.plant, lp.pins, h)(mx_in[0], mx_in[1], res["tau"])
    head_out = [k for k in STEP_OUTPUTS if k not in ("q_next", "qdot_next", "muscles_next")]
    head = ca.Function("compiled_head", mx_in, [res[k] for k in head_out] + [q1, qd1] + [res[k] for k in HEAD_CARRIED])
    return merged(head.expand()), head_out


def open_loop_function(lp: LoweredPlant, dt: float, plant_substeps: int, coupled: bool) -> ca.Function:
    """``plant_open_loop(q, qdot, muscles, excitation) -> (q_next, qdot_next, muscles_next)``: one
    control step ``dt`` of the plant alone (``lp.step``, then the skeleton's substeps)."""
    n, nm = len(lp.coordinates), len(lp.muscles)
    q, qd, ms, u = ca.MX.sym("q", n), ca.MX.sym("qdot", n), ca.MX.sym("muscles", 2 * nm), ca.MX.sym("excitation", nm)
    tau, ms_next, _, _, tau_mus = lp.step(q, qd, ms, u)
    out = integrate(lp, dt, plant_substeps, coupled, q, qd, tau, ms_next, u, ca.MX.zeros(n), tau_mus)
    return merged(ca.Function("plant_open_loop", [q, qd, ms, u], list(out), ["q", "qdot", "muscles", "excitation"],
                              ["q_next", "qdot_next", "muscles_next"]).expand())


class Placement:
    """Puts a state into the compiled skeleton's arrays with the locked coordinates at their value
    and at rest, as PyBullet's welds hold them."""

    def __init__(self, plant: PlantSpec) -> None:
        self.locked = np.array([c.locked for c in plant.coordinates.values()])
        self.defaults = np.array([c.default for c in plant.coordinates.values()])

    def __call__(self, q: np.ndarray, qdot: np.ndarray, q_out: np.ndarray, qdot_out: np.ndarray) -> None:
        q_out[:] = np.where(self.locked, self.defaults, q)
        qdot_out[:] = np.where(self.locked, 0.0, qdot)


class CompiledPlantSimulator:
    """The plant alone on the compiled skeleton, open loop (the compiled twin of
    :class:`runtime.backends.pybullet.PlantSimulator`): set :attr:`excitation`, call :meth:`step`."""

    def __init__(self, plant: PlantSpec, dt: float = 0.001, substeps: int = 4, cache: Path | None = None,
                 plant_substeps: int = 1, scheme: str = "trapezoidal", pins: dict[str, Pin] | None = None,
                 muscle_forces: str = "held") -> None:
        from compiler.build import compile_functions
        from compiler.plant.step import lower_plant_stepped

        self.plant = plant
        self.lowered = lower_plant_stepped(plant, dt, substeps, plant_substeps, muscle_forces, pins, scheme)
        funcs, self.build_info = compile_functions(
            [open_loop_function(self.lowered, dt, plant_substeps, muscle_forces == "substep")], cache=cache)
        n, nm = len(self.lowered.coordinates), len(self.lowered.muscles)
        self.q, self.qdot, self.muscles, self.excitation = np.zeros(n), np.zeros(n), np.zeros(2 * nm), np.zeros(nm)
        self._next = (np.zeros(n), np.zeros(n), np.zeros(2 * nm))
        self._place = Placement(plant)
        self._buf, self._trigger = bind(funcs["plant_open_loop"], (self.q, self.qdot, self.muscles, self.excitation),
                                        self._next)

    def reset(self, q: np.ndarray, qdot: np.ndarray, activation: float | np.ndarray = 0.01,
              fiber_lengths: np.ndarray | None = None) -> None:
        """Set the skeleton's state and the muscles' (fibers at equilibrium unless given)."""
        self._place(q, qdot, self.q, self.qdot)
        lce = self.lowered.equilibrium(self.q, activation) if fiber_lengths is None else np.asarray(fiber_lengths)
        self.muscles[0::2] = activation
        self.muscles[1::2] = lce

    def step(self) -> None:
        """One control step with :attr:`excitation`: one compiled call."""
        self._trigger()
        for dst, src in zip((self.q, self.qdot, self.muscles), self._next, strict=True):
            np.copyto(dst, src)

    def read(self) -> tuple[np.ndarray, np.ndarray]:
        return self.q, self.qdot

    def close(self) -> None:
        pass


#: what :func:`block_function` records per step (the state at the step's start, then its outputs), in order
BLOCK_RECORDS = ("q", "qdot", "muscles", "neurons", "stance", "excitation", "probes", "grf", "com", "com_velocity",
                 "next_sum", "x_sum")


def block_function(step: ca.Function, steps: int, neurons: int) -> ca.Function:
    """``compiled_block``: ``steps`` control steps of ``step`` (``compiled_step``, MX) in one call.

    Inputs: the state (``q, qdot, x, muscles, stance_prev``), ``p``, and per step the perturbation
    and the sensor noise (one column each). Outputs: the state after the block, then per step
    (one column each, :data:`BLOCK_RECORDS`) the state at its start (the network's first
    ``neurons`` states), its outputs, the sum of every next state (finite exactly when each part
    is: :meth:`CompiledBackend.finite`) and the sum of the network's state at the start
    (:meth:`CompiledBackend.network_finite` there)."""
    sym = {k: ca.MX.sym(k, step.size_in(i)) for i, k in enumerate(INPUTS)}
    force = ca.MX.sym("perturbation", step.size1_in("perturbation"), steps)
    noise = ca.MX.sym("noise", step.size1_in("noise"), steps)
    q, qd, x, ms, prev = (sym[k] for k in ("q", "qdot", "x", "muscles", "stance_prev"))
    rec: dict[str, list] = {k: [] for k in BLOCK_RECORDS}
    for k in range(steps):
        o = dict(zip(STEP_OUTPUTS, step(q, qd, x, ms, prev, sym["p"], force[:, k], noise[:, k]), strict=True))
        for name, v in (("q", q), ("qdot", qd), ("muscles", ms), ("neurons", x[:neurons]), ("x_sum", ca.sum1(x))):
            rec[name].append(v)
        for name in ("stance", "excitation", "probes", "grf", "com", "com_velocity"):
            rec[name].append(o[name])
        rec["next_sum"].append(ca.sum1(o["q_next"]) + ca.sum1(o["qdot_next"]) + ca.sum1(o["muscles_next"]) + ca.sum1(o["x_next"]))
        q, qd, x, ms, prev = o["q_next"], o["qdot_next"], o["x_next"], o["muscles_next"], o["stance"]
    names = ["q", "qdot", "x", "muscles", "stance_prev"]
    return ca.Function("compiled_block", [sym[k] for k in (*names, "p")] + [force, noise],
                       [q, qd, x, ms, prev] + [ca.horzcat(*rec[k]) for k in BLOCK_RECORDS],
                       [*names, "p", "perturbation", "noise"], [f"{k}_end" for k in names] + [f"{k}_rows" for k in BLOCK_RECORDS])


def block_source(step: ca.Function, steps: int, neurons: int) -> str:
    """C of ``compiled_block_c(in, out)``: :func:`block_function`'s block (the same inputs and
    outputs, rows ``[step][element]``) as a loop calling ``compiled_step`` (CasADi's code, in the
    same file) once per step, its records and sums written as the MX block computes them (each
    sum in element order from zero), without the MX function's copies between the steps."""
    n = {k: step.nnz_in(i) for i, k in enumerate(INPUTS)}
    o = {k: step.nnz_out(j) for j, k in enumerate(STEP_OUTPUTS)}
    nq, nx, nms, ns, nf, nn = n["q"], n["x"], n["muscles"], n["stance_prev"], n["perturbation"], n["noise"]
    idx = {k: 5 + i for i, k in enumerate(BLOCK_RECORDS)}
    size = {"q": nq, "qdot": nq, "muscles": nms, "neurons": neurons, "stance": ns, "next_sum": 1, "x_sum": 1,
            **{k: o[k] for k in ("excitation", "probes", "grf", "com", "com_velocity")}}
    row = {k: f"(out[{idx[k]}] + (size_t)k * {size[k]})" for k in BLOCK_RECORDS}
    res = {"x_next": "xn", "muscles_next": "msn", "stance": "st", "q_next": "qn", "qdot_next": "qdn",
           **{k: row[k] for k in ("excitation", "probes", "grf", "com", "com_velocity")}}

    def total(arr: str, count: int) -> str:
        return f"({{ casadi_real s_ = 0.0; for (int e = 0; e < {count}; e++) s_ += {arr}[e]; s_; }})"

    return f"""
#include <stddef.h>
#include <string.h>
CASADI_SYMBOL_EXPORT void compiled_block_c(const casadi_real* const* in, casadi_real* const* out) {{
  const casadi_real* arg[{max(step.sz_arg(), 8)}]; casadi_real* res[{max(step.sz_res(), 10)}];
  casadi_int iw[{step.sz_iw() + 1}]; casadi_real w[{step.sz_w() + 1}];
  casadi_real q[{nq}], qd[{nq}], x[{nx}], ms[{nms}], prev[{ns}], xn[{nx}], msn[{nms}], st[{ns}], qn[{nq}], qdn[{nq}];
  memcpy(q, in[0], sizeof q); memcpy(qd, in[1], sizeof qd); memcpy(x, in[2], sizeof x);
  memcpy(ms, in[3], sizeof ms); memcpy(prev, in[4], sizeof prev);
  for (int k = 0; k < {steps}; k++) {{
    memcpy({row['q']}, q, sizeof q); memcpy({row['qdot']}, qd, sizeof qd); memcpy({row['muscles']}, ms, sizeof ms);
    memcpy({row['neurons']}, x, sizeof(casadi_real) * {neurons});
    *{row['x_sum']} = {total('x', nx)};
    arg[0] = q; arg[1] = qd; arg[2] = x; arg[3] = ms; arg[4] = prev; arg[5] = in[5];
    arg[6] = in[6] + (size_t)k * {nf}; arg[7] = in[7] + (size_t)k * {nn};
    {' '.join(f'res[{j}] = {res[k]};' for j, k in enumerate(STEP_OUTPUTS))}
    compiled_step(arg, res, iw, w, 0);
    memcpy({row['stance']}, st, sizeof st);
    *{row['next_sum']} = {total('qn', nq)} + {total('qdn', nq)} + {total('msn', nms)} + {total('xn', nx)};
    memcpy(q, qn, sizeof q); memcpy(qd, qdn, sizeof qd); memcpy(ms, msn, sizeof ms);
    memcpy(x, xn, sizeof x); memcpy(prev, st, sizeof prev);
  }}
  memcpy(out[0], q, sizeof q); memcpy(out[1], qd, sizeof qd); memcpy(out[2], x, sizeof x);
  memcpy(out[3], ms, sizeof ms); memcpy(out[4], prev, sizeof prev);
}}
"""


@PLANT_BACKENDS.implement("compiled")
class CompiledBackend(FusedBackend):
    """The closed loop in one compiled call per control step (:func:`compiled_step_function`),
    or per block of :attr:`BLOCK` steps (:func:`block_function`)."""

    name = "compiled"
    #: control steps per call of ``compiled_block`` (:meth:`run_block`)
    BLOCK = 100

    def __init__(self, assembly: Assembly, cache: Path | None = None) -> None:
        from compiler.build import compile_functions

        super().__init__(assembly, cache)
        asm = assembly

        def build() -> tuple:
            step, sense, channels = compiled_step_function(asm)
            block = block_function(step, self.BLOCK, len(asm.layout.neurons))
            if shutil.which("gcc") is None:  # CasADi's virtual machine (compile_functions warns)
                funcs, info = compile_functions([step, block, asm.network.init], cache=cache)
                return sense, channels, funcs, info.backend, None
            # one library: CasADi's code of the step, the MX block and the network's start, and
            # the block as a C loop over the step (what run_block calls)
            parts = [step, block, asm.network.init]
            lib = compile_source("compiled", lambda: generated_source(parts) + block_source(step, self.BLOCK,
                                                                                          len(asm.layout.neurons)),
                                 cache=cache, key=build_key(parts, "gcc", configured_flags()) + "+c-block-1")
            funcs = {f.name(): ca.external(f.name(), str(lib)) for f in (step, block, asm.network.init)}
            return sense, channels, funcs, "c", lib

        t0 = time.perf_counter()
        self.sense, self.channels, funcs, backend, lib = asm.derived(("compiled", self.BLOCK, str(cache), tuple(asm.pushes)),
                                                                     build)
        self.build_seconds, self.build_backend = time.perf_counter() - t0, backend
        self.step_fn, self.init_fn, self.block_fn = funcs["compiled_step"], funcs["network_init"], funcs["compiled_block"]
        self._clib = None if lib is None else ctypes.CDLL(str(lib))  # compiled_block_c: run_block's call
        lay, n, nm = asm.layout, len(asm.coordinates), len(asm.lowered_plant.muscles)
        self.q, self.qdot = np.zeros(n), np.zeros(n)
        self._placement = Placement(asm.plant)
        a = self.a = {
            "x": np.zeros(lay.n_x), "muscles": np.zeros(2 * nm), "prev": np.zeros(len(asm.sides)),
            "p": np.zeros(len(lay.parameters)), "x_next": np.zeros(lay.n_x), "muscles_next": np.zeros(2 * nm),
            "stance": np.zeros(len(asm.sides)), "exc": np.zeros(nm), "probes": np.zeros(len(lay.probes)),
            "grf": np.zeros(4), "com": np.zeros(2), "com_v": np.zeros(2), "q_next": np.zeros(n), "qdot_next": np.zeros(n),
            "sensors0": np.zeros(len(lay.sensors)),
        }
        # raw pointers into self.a: keep them alive
        self._buf, self._trigger = bind(
            self.step_fn, (self.q, self.qdot, a["x"], a["muscles"], a["prev"], a["p"], self.perturbation.reshape(-1), self.noise),
            [a[k] for k in ("x_next", "muscles_next", "stance", "exc", "probes", "grf", "com", "com_v", "q_next", "qdot_next")])
        self.view = View(self.q, self.qdot, a["grf"], a["com"], a["com_v"], a["exc"], a["probes"], a["muscles"][0::2],
                         a["muscles"][1::2], a["x"][: len(lay.neurons)], a["stance"])
        self._first = asm.plant_order()
        # the block: per step one row of each array (C order: CasADi's columns)
        K = self.BLOCK
        self.block_force = np.zeros((K, self.perturbation.size))
        self.block_noise = np.zeros((K, self.noise.size))
        self.block_end = {k: np.zeros_like(v) for k, v in (("q", self.q), ("qdot", self.qdot), ("x", a["x"]),
                                                            ("muscles", a["muscles"]), ("prev", a["prev"]))}
        self.block_rows = {k: np.zeros((K, self.block_fn.size1_out(f"{k}_rows"))) for k in BLOCK_RECORDS}
        ins = (self.q, self.qdot, a["x"], a["muscles"], a["prev"], a["p"], self.block_force, self.block_noise)
        outs = [self.block_end[k] for k in ("q", "qdot", "x", "muscles", "prev")] + [self.block_rows[k] for k in BLOCK_RECORDS]
        if self._clib is None:
            self._bbuf, self._btrigger = bind(self.block_fn, ins, outs)
        else:
            dp = ctypes.POINTER(ctypes.c_double)
            fn, cin = self._clib.compiled_block_c, (dp * len(ins))(*[x.ctypes.data_as(dp) for x in ins])
            cout = (dp * len(outs))(*[x.ctypes.data_as(dp) for x in outs])
            fn.restype = None
            self._bbuf = (ins, outs, cin, cout)  # the pointers point into these arrays: keep them alive
            self._btrigger = lambda: fn(cin, cout)

    def _place(self, q0: np.ndarray, u0: np.ndarray) -> None:
        self._placement(q0, u0, self.q, self.qdot)

    def observe(self) -> None:
        self._trigger()

    def run_block(self) -> dict[str, np.ndarray]:
        """:attr:`BLOCK` control steps in one compiled call, under :attr:`block_force` and
        :attr:`block_noise` (one row per step), from the current state: returns the rows
        (:data:`BLOCK_RECORDS`), each step's state at its start and its outputs, as
        :meth:`observe` would have left them in :attr:`view`. The state is left at the block's
        end (a run that stops inside the block reads what it needs from the rows)."""
        self._btrigger()
        for k, dst in (("q", self.q), ("qdot", self.qdot), ("x", self.a["x"]), ("muscles", self.a["muscles"]),
                       ("prev", self.a["prev"])):
            np.copyto(dst, self.block_end[k])
        return self.block_rows

    def finite(self) -> bool:
        a = self.a
        return bool(np.isfinite(a["q_next"].sum()) and np.isfinite(a["qdot_next"].sum())
                    and np.isfinite(a["muscles_next"].sum()) and np.isfinite(a["x_next"].sum()))

    def advance(self) -> None:
        a = self.a
        np.copyto(a["x"], a["x_next"])
        np.copyto(a["muscles"], a["muscles_next"])
        np.copyto(a["prev"], a["stance"])
        np.copyto(self.q, a["q_next"])
        np.copyto(self.qdot, a["qdot_next"])

    def close(self) -> None:
        pass
