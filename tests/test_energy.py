"""The drive energy model against hand computations on straight lines and arcs."""

from __future__ import annotations

import numpy as np
import pytest

from splinepath.errors import MotionError
from splinepath.motion.energy import G, DriveModel, drive_energy
from splinepath.motion.profile import velocity_profile
from splinepath.motion.robot import RobotModel
from splinepath.curves.spline import PathSpline


def test_a_straight_line_at_constant_speed_costs_rolling_resistance_over_efficiency() -> None:
    line = PathSpline(np.array([[0.0, 0.0], [10.0, 0.0]]))
    prof = velocity_profile(line, RobotModel(v_max=1.0, start_speed=1.0, end_speed=1.0))
    e = drive_energy(prof, DriveModel(mass=20.0, rolling_resistance=0.02, efficiency=0.8))
    assert e.total == pytest.approx(20.0 * G * 0.02 * 10.0 / 0.8, rel=1e-9)
    assert e.recovered == 0.0


def test_accelerating_and_braking_with_and_without_regeneration() -> None:
    line = PathSpline(np.array([[0.0, 0.0], [10.0, 0.0]]))
    prof = velocity_profile(line, RobotModel(v_max=2.0, a_max=1.0))  # 0 -> 2 m/s in 2 m, cruise, brake in 2 m
    m, crr, eta = 10.0, 0.01, 0.9
    kinetic = 0.5 * m * 2.0**2
    rolling = m * G * crr
    # pushing: kinetic energy plus rolling over the 8 m before braking; braking: rolling helps, drives brake
    pushed = (kinetic + rolling * 8.0) / eta
    braked = kinetic - rolling * 2.0  # the work the drives absorb
    plain = drive_energy(prof, DriveModel(mass=m, rolling_resistance=crr, efficiency=eta))
    regen = drive_energy(prof, DriveModel(mass=m, rolling_resistance=crr, efficiency=eta, regeneration=True))
    assert plain.total == pytest.approx(pushed, rel=1e-3)
    assert regen.recovered == pytest.approx(braked * eta, rel=1e-3)
    assert regen.total == pytest.approx(pushed - braked * eta, rel=1e-3)
    assert plain.work == pytest.approx(rolling * 10.0, rel=1e-3)


def test_an_arc_costs_what_its_length_does_at_constant_speed() -> None:
    ang = np.linspace(0.0, np.pi / 2, 9)
    arc = PathSpline(np.column_stack([np.cos(ang), np.sin(ang)]) * 5.0)
    prof = velocity_profile(arc, RobotModel(v_max=0.5, start_speed=0.5, end_speed=0.5))
    e = drive_energy(prof, DriveModel(mass=30.0))
    assert e.total == pytest.approx(30.0 * G * 0.01 * arc.length() / 0.8, rel=1e-6)


@pytest.mark.parametrize("bad", [{"mass": 0.0}, {"mass": 1.0, "efficiency": 1.5}, {"mass": 1.0, "rolling_resistance": -0.1}])
def test_bad_parameters_get_a_sentence(bad: dict[str, float]) -> None:
    with pytest.raises(MotionError, match="drive"):
        DriveModel(**bad)  # type: ignore[arg-type]
