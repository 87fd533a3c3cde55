"""Muscle-tendon geometry against OpenSim 4.6 (run in a subprocess)."""

from __future__ import annotations

import sys

import casadi as ca
import numpy as np
import pytest
from conftest import MODEL, ROOT

from compiler.plant.geometry import (
    Kinematics,
    fit_pin,
    function_value,
    geometry_function,
    spline_coefficients,
)
from netspec.plant import Spline, load_plant
from runtime.opensim_ref import opensim_available

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"


@pytest.fixture(scope="module")
def plant():
    return load_plant(PLANT)


def test_spline_interpolates_and_is_twice_smooth():
    x = [-2.0944, -1.74533, -1.39626, -1.0472, -0.698132, -0.349066, -0.174533, 0.197344, 0.337395, 0.490178, 1.52146, 2]
    y = [-0.0032, 0.00179, 0.00411, 0.0041, 0.00212, -0.001, -0.0031, -0.005227, -0.005435, -0.005574, -0.005435, -0.005]
    q = ca.SX.sym("q")
    s = function_value(Spline(x=x, y=y), q)
    f = ca.Function("s", [q], [s, ca.jacobian(s, q), ca.jacobian(ca.jacobian(s, q), q)])
    for xi, yi in zip(x, y, strict=True):
        assert float(f(xi)[0]) == pytest.approx(yi, abs=1e-15)
    for xi in x[1:-1]:
        left, right = f(xi - 1e-9), f(xi + 1e-9)
        assert float(left[1]) == pytest.approx(float(right[1]), abs=1e-6)
        assert float(left[2]) == pytest.approx(float(right[2]), abs=1e-4)
    # the value is its piece's cubic (the line beyond the knots) to the bit, whichever piece the
    # masks pick; the derivatives are that cubic's
    b, c, d = spline_coefficients(x, y)
    for qq in np.concatenate([np.linspace(-2.6, 2.5, 701), x]):
        i = min(max(int(np.searchsorted(x, qq, side="right")) - 1, -1), len(x) - 1)
        if i in (-1, len(x) - 1):
            k = max(i, 0)
            h = qq - x[k]
            want = (y[k] + h * b[k], b[k], 0.0)
        else:
            h = qq - x[i]
            want = (y[i] + h * (b[i] + h * (c[i] + h * d[i])), b[i] + h * (2 * c[i] + 3 * d[i] * h), 2 * c[i] + 6 * d[i] * h)
        got = [float(v) for v in f(qq)]
        assert got[0] == want[0], qq
        assert got[1] == pytest.approx(want[1], rel=1e-12, abs=1e-15) and got[2] == pytest.approx(want[2], rel=1e-12, abs=1e-12)
    b, c, d = spline_coefficients([0, 1], [1, 3])
    assert list(b) == [2, 2] and not c.any() and not d.any()


def test_conditional_point_switches_with_its_coordinate(plant):
    f = geometry_function(plant)
    names = list(plant.coordinates)
    k = names.index("knee_angle_r")
    i = list(plant.muscles).index("hamstrings_r")
    lo = plant.muscles["hamstrings_r"].path[1].range[0]
    q_in, q_out = np.zeros(len(names)), np.zeros(len(names))
    q_in[k], q_out[k] = lo + 1e-6, lo - 1e-6
    jump = float(f(q_in)[0][i]) - float(f(q_out)[0][i])
    assert abs(jump) < 1e-5  # OpenSim's conditional points are placed so the path stays continuous
    assert float(f(q_in)[1][i, k]) != pytest.approx(float(f(q_out)[1][i, k]), abs=2e-5)  # the moment arm kinks


def test_pin_knee_fit(plant):
    pin, err = fit_pin(plant, "tibia_r")
    assert err < 3e-3
    q = ca.SX.sym("q", len(plant.coordinates))
    exact, pinned = Kinematics(plant, q), Kinematics(plant, q, {"tibia_r": pin})
    f = ca.Function("o", [q], [exact.frames["tibia_r"].o, pinned.frames["tibia_r"].o])
    k = list(plant.coordinates).index("knee_angle_r")
    worst = 0.0
    for a in np.linspace(*plant.coordinates["knee_angle_r"].range, 50):
        qq = np.zeros(len(plant.coordinates))
        qq[k] = a
        e, p = f(qq)
        worst = max(worst, float(ca.norm_2(e - p)))
    assert worst <= err + 1e-9


@pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")
@pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")
def test_parity_with_opensim(plant):
    sys.path.insert(0, str(ROOT / "scripts"))
    from geometry_parity import compare

    out = compare(plant, MODEL, 240)
    exact = out["spline_knee"]
    assert exact["mtu_length_max_error_mm"] <= 0.5
    assert exact["moment_arm_max_error_mm"] <= 1.0
    assert exact["body_origin_max_error_mm"] <= 1e-6
    pinned = out["pin_knee"]  # what a pin knee costs (documented in docs/plant.md)
    assert pinned["mtu_length_max_error_mm"] < 5.0
    assert out["pin_fit_max_origin_error_mm"]["tibia_r"] < 3.0


@pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")
@pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")
def test_parity_with_opensim_past_the_ranges(plant):
    """23 deg past every rotational range (a collapsing model's knees reach -137 deg): OpenSim
    clamps a moving point's coordinate for its position but not for its moment arm; so do we
    (rect_fem and vasti were 7 mm off at -135 deg before)."""
    sys.path.insert(0, str(ROOT / "scripts"))
    from geometry_parity import compare

    exact = compare(plant, MODEL, 240, beyond=0.4)["spline_knee"]
    assert exact["mtu_length_max_error_mm"] <= 1e-6
    assert exact["moment_arm_max_error_mm"] <= 1e-6
    assert exact["body_origin_max_error_mm"] <= 1e-6


@pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")
@pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")
def test_whole_model_state_derivative_matches_opensim(plant):
    """Every coordinate's acceleration and every fiber velocity, all forces acting (muscles through
    their paths, contact in Simbody's visit order, limits, gravity), at random states with the
    feet in the ground and the knees and ankles past their ranges."""
    sys.path.insert(0, str(ROOT / "scripts"))
    from derivative_parity import compare

    out = compare(plant, MODEL, 150, max_speed=5.0)
    assert out["largest_acceleration"] > 1e3  # the sample reaches hard contact
    assert out["acceleration_max_relative_error"] < 1e-8
    assert out["fiber_velocity_max_error_lopt_per_s"] < 1e-8
