"""Thelen 2003 muscle-tendon units as CasADi expressions (OpenSim's Thelen2003Muscle).

State per muscle: activation ``a`` and fiber length ``lce``. Given the MTU length and speed from
the geometry, the tendon force follows from the tendon strain, and the fiber velocity from
inverting the force-velocity relation at force equilibrium between the tendon and the fiber
along it, as OpenSim's Thelen2003Muscle does (fixed-width pennation, exponential toe and linear
tendon, Gaussian active and exponential passive force-length curves, Thelen's force-velocity
curve with linear extrapolation past the threshold of the eccentric asymptote).

Integration: the fiber-length equation is stiff when activation is low (a 1 ms explicit Euler
step diverges), so :func:`muscle_step` takes linearly implicit Euler steps (one Newton step of
backward Euler per substep, the derivative by automatic differentiation), which is stable for
any step of the linearized system; activation dynamics are integrated the same way.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca

from netspec.plant import ThelenMuscle

SIGNIFICANT = 1e-12


@dataclass(frozen=True)
class Thelen:
    """The constants of one muscle and its curves."""

    m: ThelenMuscle

    # ---------------------------------------------------------------- constants
    @property
    def height(self) -> float:
        return self.m.optimal_fiber_length * math.sin(self.m.pennation_angle_at_optimal)

    @property
    def min_fiber_length(self) -> float:
        s = math.sin(self.m.maximum_pennation_angle)
        lmin = self.height / s if s > 1e-12 else 0.0
        return max(lmin, SIGNIFICANT)

    # ---------------------------------------------------------------- curves
    def fal(self, lce_n: ca.SX) -> ca.SX:
        return ca.exp(-((lce_n - 1.0) ** 2) / self.m.KshapeActive)

    def fpe(self, lce_n: ca.SX) -> ca.SX:
        kpe, e0 = self.m.KshapePassive, self.m.FmaxMuscleStrain
        return ca.if_else(lce_n > 1.0, (ca.exp(kpe * (lce_n - 1.0) / e0) - 1.0) / (math.exp(kpe) - 1.0), 0.0)

    def fse(self, tl_n: ca.SX) -> ca.SX:
        e0 = self.m.FmaxTendonStrain
        k_toe, f_toe = 3.0, 0.33
        e3 = math.exp(3.0)
        e_toe = 99.0 * e0 * e3 / (166.0 * e3 - 67.0)
        k_lin = 0.67 / (e0 - e_toe)
        x = tl_n - 1.0
        toe = f_toe / (math.exp(k_toe) - 1.0) * (ca.exp(k_toe * x / e_toe) - 1.0)
        return ca.if_else(x > e_toe, k_lin * (x - e_toe) + f_toe, ca.if_else(x > 0.0, toe, 0.0))

    def dlce_n(self, a: ca.SX, fal: ca.SX, force: ca.SX) -> ca.SX:
        """Normalized fiber velocity for the active force ``force = a fal fv`` (Thelen eqs. 6, 7)."""
        af, flen, thr = self.m.Af, self.m.Flen, self.m.fv_linear_extrap_threshold
        afl = a * fal
        scale = 0.25 + 0.75 * a

        def b_of(fm: ca.SX) -> tuple[ca.SX, ca.SX]:
            conc = (afl + fm / af, 1.0 / af)
            ecc = ((2.0 + 2.0 / af) * (afl * flen - fm) / (flen - 1.0), -(2.0 + 2.0 / af) / (flen - 1.0))
            return ca.if_else(fm <= afl, conc[0], ecc[0]), ca.if_else(fm <= afl, conc[1], ecc[1])

        b, _ = b_of(force)
        inside = scale * (force - afl) / b
        fm0 = ca.if_else(force <= 0.0, 0.0, thr * afl * flen)
        b0, db0 = b_of(fm0)
        v0 = scale * (fm0 - afl) / b0
        slope = scale / b0 - scale * (fm0 - afl) / (b0 * b0) * db0
        outside = v0 + slope * (force - fm0)
        return ca.if_else(ca.logic_and(force > 0.0, force < thr * afl * flen), inside, outside)

    # ---------------------------------------------------------------- state functions
    def kinematics(self, lce: ca.SX, lmt: ca.SX) -> tuple[ca.SX, ca.SX, ca.SX]:
        """Clamped fiber length, cos(pennation), tendon length."""
        lce_c = ca.fmax(lce, self.min_fiber_length)
        h = self.height
        sin_phi = ca.fmin(h / lce_c, math.sin(self.m.maximum_pennation_angle))
        cos_phi = ca.sqrt(1.0 - sin_phi**2)
        return lce_c, cos_phi, lmt - lce_c * cos_phi

    def tendon_force(self, lce: ca.SX, lmt: ca.SX) -> ca.SX:
        _, _, tl = self.kinematics(lce, lmt)
        return self.m.max_isometric_force * self.fse(tl / self.m.tendon_slack_length)

    def fiber_velocity(self, a: ca.SX, lce: ca.SX, lmt: ca.SX) -> ca.SX:
        """dlce/dt from force equilibrium (OpenSim's calcFiberVelocityInfo)."""
        m = self.m
        a_c = ca.fmin(ca.fmax(a, m.minimum_activation), 1.0)
        lce_c, cos_phi, tl = self.kinematics(lce, lmt)
        lce_n = lce_c / m.optimal_fiber_length
        fal = self.fal(lce_n)
        afalfv = self.fse(tl / m.tendon_slack_length) / cos_phi - self.fpe(lce_n)
        v_n = self.dlce_n(a_c, fal, afalfv)
        clamped = ca.logic_and(lce <= self.min_fiber_length, v_n <= 0.0)
        return ca.if_else(clamped, 0.0, v_n * m.max_contraction_velocity * m.optimal_fiber_length)

    def activation_rate(self, a: ca.SX, u: ca.SX) -> ca.SX:
        """Thelen's first-order activation dynamics (activation faster than deactivation)."""
        m = self.m
        lo = m.minimum_activation
        u_c = ca.fmin(ca.fmax(u, lo), 1.0)
        a_c = ca.fmin(ca.fmax(a, lo), 1.0)
        tau = ca.if_else(u_c > a_c, m.activation_time_constant * (0.5 + 1.5 * a_c),
                         m.deactivation_time_constant / (0.5 + 1.5 * a_c))
        return (u_c - a_c) / tau


def _rates(model: Thelen) -> tuple[ca.Function, ca.Function]:
    """Activation and fiber rates with their diagonal derivatives, as functions."""
    a, u, lce, lmt = (ca.SX.sym(n) for n in ("a", "u", "lce", "lmt"))
    fa = model.activation_rate(a, u)
    fl = model.fiber_velocity(a, lce, lmt)
    return (ca.Function("activation_rate", [a, u], [fa, ca.jacobian(fa, a)]),
            ca.Function("fiber_rate", [a, lce, lmt], [fl, ca.jacobian(fl, lce)]))


#: the muscle integration schemes (:func:`muscle_step`)
MUSCLE_SCHEMES = ("trapezoidal", "euler")


def muscle_step(model: Thelen, a: ca.SX, lce: ca.SX, lmt: ca.SX, vmt: ca.SX, u: ca.SX, dt: float, substeps: int = 1,
                scheme: str = "trapezoidal") -> tuple[ca.SX, ca.SX]:
    """Advance activation and fiber length by ``dt`` in ``substeps`` linearly implicit substeps.

    - ``euler``: ``x + h f(x) / (1 - h df/dx)``, one Newton step of backward Euler (first order;
      L-stable), the fiber rate at the substep's end (new activation, MTU length at ``t + h``);
    - ``trapezoidal``: ``x + h f / (1 - h/2 df/dx)``, the linearly implicit trapezoidal rule
      (second order; A-stable), the fiber rate at the substep's middle (mean activation, MTU length
      at ``t + h/2``).

    Either is exact for a linear rate's fixed point and stable for any step of a decaying one.
    The MTU length moves linearly over the step (``lmt + vmt t``). Against OpenSim 4.6 under full
    excitation pulses (``scripts/muscle_parity.py``), the largest tendon-force error of any muscle
    at 1 ms is 17.5 / 7.9 / 1.5 / 0.75 / 0.39 % of Fmax with 1 / 2 / 4 / 8 / 16 Euler substeps and
    8.0 / 0.61 / 0.096 / 0.024 % with 1 / 2 / 4 / 8 trapezoidal ones.
    """
    if scheme not in MUSCLE_SCHEMES:
        raise ValueError(f"unknown muscle scheme {scheme!r}; one of {MUSCLE_SCHEMES}")
    act, fib = _rates(model)
    h = dt / substeps
    half = scheme == "trapezoidal"
    for k in range(substeps):
        fa, dfa = act(a, u)
        if half:
            a_next = a + h * fa / (1.0 - 0.5 * h * dfa)
            f, df = fib(0.5 * (a + a_next), lce, lmt + vmt * (k + 0.5) * h)
            lce = lce + h * f / (1.0 - 0.5 * h * df)
            a = a_next
        else:
            a = a + h * fa / (1.0 - h * dfa)
            f, df = fib(a, lce, lmt + vmt * (k + 1) * h)
            lce = lce + h * f / (1.0 - h * df)
    return a, lce
