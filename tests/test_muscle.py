"""Thelen 2003 muscles: curves, stability at 1 ms, parity with OpenSim 4.6."""

from __future__ import annotations

import sys

import casadi as ca
import numpy as np
import pytest
from conftest import MODEL, ROOT

from compiler.plant.muscle import Thelen, muscle_step
from netspec.plant import load_plant
from runtime.opensim_ref import opensim_available

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"
def needs_opensim(test):
    test = pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")(test)
    return pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")(test)


@pytest.fixture(scope="module")
def plant():
    return load_plant(PLANT)


def num(f, *args):
    xs = [ca.SX.sym(f"x{i}") for i in range(len(args))]
    return float(ca.Function("f", xs, [f(*xs)])(*args))


def test_curves(plant):
    th = Thelen(plant.muscles["soleus_r"])
    m = th.m
    assert num(th.fal, 1.0) == 1.0
    assert num(th.fpe, 1.0) == 0.0 and num(th.fpe, 1.0 + m.FmaxMuscleStrain) == pytest.approx(1.0)
    assert num(th.fse, 1.0 + m.FmaxTendonStrain) == pytest.approx(1.0)  # max isometric force at e0
    assert num(th.fse, 0.999) == 0.0
    e_toe = 99 * m.FmaxTendonStrain * np.e**3 / (166 * np.e**3 - 67)
    assert num(th.fse, 1 + e_toe - 1e-9) == pytest.approx(num(th.fse, 1 + e_toe + 1e-9), abs=1e-7)  # continuous
    a, fal = 0.6, 0.9
    assert num(lambda f: th.dlce_n(a, fal, f), a * fal) == 0.0  # isometric at a fal
    assert num(lambda f: th.dlce_n(a, fal, f), 0.5 * a * fal) < 0 < num(lambda f: th.dlce_n(a, fal, f), 1.2 * a * fal)
    # past the eccentric threshold the curve continues linearly, without a jump
    thr = m.fv_linear_extrap_threshold * a * fal * m.Flen
    assert num(lambda f: th.dlce_n(a, fal, f), thr - 1e-9) == pytest.approx(num(lambda f: th.dlce_n(a, fal, f), thr + 1e-9), abs=1e-6)


def test_explicit_euler_diverges_but_our_step_is_stable(plant):
    """At minimum activation, out of equilibrium, a 1 ms explicit Euler step of the fiber length
    blows up within a few steps for every muscle; the linearly implicit step settles."""
    for name, m in plant.muscles.items():
        th = Thelen(m)
        lce, lmt, a, u = (ca.SX.sym(n) for n in ("lce", "lmt", "a", "u"))
        rate = ca.Function("r", [lce, lmt], [th.fiber_velocity(0.01, lce, lmt)])
        an, ln = muscle_step(th, a, lce, lmt, 0.0, u, 0.001)
        step = ca.Function("s", [a, lce, lmt, u], [an, ln])
        length = m.tendon_slack_length * 1.01 + m.optimal_fiber_length * np.cos(m.pennation_angle_at_optimal)
        explicit = implicit = 0.5 * m.optimal_fiber_length
        act = 0.01
        blew_up = False
        for _ in range(2000):
            if not blew_up:
                explicit = explicit + 0.001 * float(rate(explicit, length))
                blew_up = not np.isfinite(explicit) or abs(explicit) > 1.0
            act, implicit = (float(v) for v in step(act, implicit, length, 0.01))
        assert blew_up, name
        assert np.isfinite(implicit) and abs(float(rate(implicit, length))) < 1e-6, name  # at rest


@needs_opensim
def test_instantaneous_parity_with_opensim(plant):
    sys.path.insert(0, str(ROOT / "scripts"))
    from muscle_parity import state_parity

    out = state_parity(plant, MODEL, 360)
    assert out["tendon_force_max_error_pct_fmax"] <= 0.5
    assert out["fiber_velocity_max_error_pct_vmax"] <= 0.5


@needs_opensim
def test_pulse_train_parity_with_opensim(plant):
    """Every muscle under full excitation pulses, stepped as the paper's replay scenario steps it
    (1 ms control steps, 8 trapezoidal muscle steps): the largest tendon-force error within 0.5 %
    of Fmax of OpenSim 4.6 at accuracy 1e-10; the schemes converge at their orders: trapezoidal's
    error falls below 1/8 from 2 to 8 steps (an order above 1.5 over two halvings; measured
    0.033-0.100; a single halving varies, 0.12-0.38), Euler's halves from 8 to 16 steps (first
    order; measured 0.503-0.511; from 4 to 8 glut_max is not yet asymptotic, 0.31). (With Flen 1.4, 4 steps leave glut_max at 0.65 %.)"""
    sys.path.insert(0, str(ROOT / "scripts"))
    from muscle_parity import pulse_parity

    from netspec.scenario import load_scenario

    spec, _ = load_scenario(ROOT / "specs" / "scenarios" / "dirusso2023_native.yaml")
    assert (spec.muscle_scheme, spec.muscle_substeps) == ("trapezoidal", 8)
    for name in (m for m in plant.muscles if m.endswith("_r")):
        out = pulse_parity(plant, name, substeps=(2, 4, 8, 16))
        err = {k: v["max_error_pct_fmax"] for k, v in out.items() if isinstance(v, dict) and "max_error_pct_fmax" in v}
        assert err["trapezoidal_8"] <= 0.5, name
        assert err["trapezoidal_8"] < err["trapezoidal_2"] / 8, (name, err)
        assert 0.4 < err["euler_16"] / err["euler_8"] < 0.6, (name, err)
