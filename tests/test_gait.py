"""Gait analysis on synthetic trajectories with known answers."""

import numpy as np
import pytest

from runtime.gait import analyse, events


def synthetic(speed=1.2, stride=1.3, stance=0.6, duration=8.0, dt=0.001, weight=700.0):
    t = np.arange(0, duration, dt)
    grf = np.zeros((len(t), 4))
    for i, shift in enumerate((0.0, 0.5)):
        phase = ((t / stride) - shift) % 1.0
        grf[:, 2 * i + 1] = np.where(phase < stance, weight * 1.0, 0.0)
    com_x = speed * t
    return t, grf, com_x, np.full(len(t), speed), weight


def test_events_and_cycles():
    t, grf, x, vx, w = synthetic()
    s, o = events(t, grf[:, 1], w)
    assert s[:2] == pytest.approx([1.3, 2.6], abs=2e-3)
    assert o[0] == pytest.approx(0.78, abs=2e-3)
    g = analyse(t, grf, x, vx, w)
    assert g.stride_duration == pytest.approx(1.3, abs=2e-3) and g.step_duration == pytest.approx(0.65, abs=1e-3)
    assert g.stride_length == pytest.approx(1.2 * 1.3, abs=3e-3) and g.step_length == pytest.approx(0.78, abs=2e-3)
    assert g.speed == pytest.approx(1.2) and g.stance_fraction == pytest.approx(0.6, abs=2e-3)
    # 8 s: right strikes at 1.3 .. 7.8 (6), left at 0.65 .. 7.15 (6); first cycle dropped
    assert g.cycles == (len(g.heel_strikes["right"]) - 2) + (len(g.heel_strikes["left"]) - 2)


def test_no_gait():
    t = np.arange(0, 1, 0.001)
    g = analyse(t, np.zeros((len(t), 4)), np.zeros(len(t)), np.zeros(len(t)), 700.0)
    assert g.cycles == 0 and g.step_length is None and g.speed == 0.0


def test_chatter_is_one_event():
    t = np.arange(0, 1, 0.001)
    fy = np.zeros(len(t))
    fy[300:305] = 100  # a 5 ms blip: no step
    fy[500:502] = 100
    fy[504:800] = 100  # lands at 0.5 s after a brief chatter
    s, o = events(t, fy, 700.0)
    assert s == [0.504] and o == [0.8]
