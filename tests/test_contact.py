"""Foot contact and coordinate limit forces, against the law and against OpenSim 4.6."""

from __future__ import annotations

import math
import sys

import casadi as ca
import numpy as np
import pytest
from conftest import MODEL, ROOT

from compiler.plant.contact import forces_function, smooth_step, sphere_force
from compiler.plant.geometry import Kinematics
from netspec.plant import ContactSphere, load_plant
from runtime.opensim_ref import opensim_available

PLANT = ROOT / "specs" / "plants" / "gait9dof18musc.yaml"


@pytest.fixture(scope="module")
def plant():
    return load_plant(PLANT)


def test_hunt_crossley_law(plant):
    """52.70 N for R = 5 cm at 1 cm depth (k = 5e5 on both surfaces), dissipation, friction."""
    q = ca.SX.sym("q", len(plant.coordinates))
    qd = ca.SX.sym("qd", len(plant.coordinates))
    kin = Kinematics(plant, q)
    names = list(plant.coordinates)
    sph = ContactSphere(body="pelvis", location=[0.0, 0.0, 0.0], radius=0.05)
    f, point, depth = sphere_force(kin, qd, sph, 5e5, 1.0, 0.8, 0.1)
    fn = ca.Function("f", [q, qd], [f, point, depth])
    x = np.zeros(len(names))
    x[names.index("pelvis_ty")] = 0.04
    v = np.zeros(len(names))
    force, pt, d = fn(x, v)
    assert float(d) == pytest.approx(0.01)
    assert float(force[1]) == pytest.approx(math.sqrt(2) / 3 * 5e5 * math.sqrt(0.05) * 0.01**1.5, rel=1e-12)
    assert float(force[1]) == pytest.approx(52.70, abs=0.005)
    assert float(pt[1]) == pytest.approx(-0.005)  # halfway into the overlap
    v[names.index("pelvis_ty")] = -0.2  # approaching at 0.2 m/s: (1 + 1.5 c v)
    assert float(fn(x, v)[0][1]) == pytest.approx(52.70 * 1.3, rel=1e-3)
    v[:] = 0
    v[names.index("pelvis_tx")] = 0.05  # half the transition velocity: mu / 2
    assert float(fn(x, v)[0][0]) == pytest.approx(-0.4 * float(force[1]))
    v[names.index("pelvis_tx")] = 0.0
    v[names.index("pelvis_tilt")] = 2.0  # spin: slip speed omega (R - d/2) = 0.09 m/s
    assert float(fn(x, v)[0][0]) == pytest.approx(-0.8 * 0.9 * float(force[1]))
    x[names.index("pelvis_ty")] = 0.06
    assert float(fn(x, v)[0][1]) == 0.0


def test_smooth_step():
    x = ca.SX.sym("x")
    f = ca.Function("s", [x], [smooth_step(x, 1.0, 2.0, 0.0, 10.0)])
    assert [float(f(v)) for v in (0.5, 1.0, 1.5, 2.0, 3.0)] == [0.0, 0.0, 5.0, 10.0, 10.0]


def test_generalized_forces_carry_body_weight(plant):
    f = forces_function(plant)
    names = list(plant.coordinates)
    q = np.zeros(len(names))
    q[names.index("pelvis_ty")] = 0.94
    tau_c, tau_l, spheres = (np.array(v) for v in f(q, np.zeros(len(names))))
    assert tau_c[names.index("pelvis_ty")] == pytest.approx(spheres[1].sum())  # vertical sum
    assert tau_c[names.index("pelvis_tx")] == pytest.approx(spheres[0].sum(), abs=1e-9)
    assert not np.any(tau_l)  # every joint inside its limits


@pytest.mark.skipif(not opensim_available(), reason="opensim (OpenSim 4.6) is not installed: pip install -e .[test]")
@pytest.mark.skipif(not MODEL.exists(), reason="reference model not available")
def test_parity_with_opensim(plant):
    sys.path.insert(0, str(ROOT / "scripts"))
    from contact_parity import compare

    for speed in (1.5, 10.0):  # walking's joint speeds, and those of impacts and lift-offs
        out = compare(plant, MODEL, 300, max_speed=speed)
        assert out["states_in_contact"] > 50
        assert out["limit_force_max_error_Nm"] < 1e-9
        assert out["contact_moment_max_error_Nm"] < 1e-6
        assert out["contact_force_max_relative_error"] < 1e-9
        assert out["states_off_by_more_than_1pct"] == 0
    assert out["states_where_simbodys_visit_order_acts"] >= 2  # the rule was exercised, and it is OpenSim's
