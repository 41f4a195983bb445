"""errors.py and validation.py: one error family, each failure a sentence."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from typing import Any

import numpy as np
import pytest

import splinepath as sp
from splinepath.errors import (
    EXIT_BAD_INPUT,
    EXIT_NO_PATH_EXISTS,
    EXIT_NO_PATH_FOUND,
    InputTypeError,
    NoPathExists,
    NoPathFound,
    PrecisionError,
    ScenarioError,
    SettingsError,
    SplinepathError,
    exit_code,
)
from splinepath.world.validation import check_precision

from .conftest import WALL, make_scenario

FAST = {"method": "paper", "rrt_iterations": 200, "n_iter": 2, "n_particles": 4}


@pytest.fixture(scope="module")
def world() -> sp.Scenario:
    return make_scenario([WALL])


def test_the_family() -> None:
    for cls in (ScenarioError, SettingsError, PrecisionError):
        assert issubclass(cls, SplinepathError) and issubclass(cls, ValueError)
    assert issubclass(InputTypeError, SplinepathError) and issubclass(InputTypeError, TypeError)
    for cls in (NoPathExists, NoPathFound):
        assert issubclass(cls, SplinepathError) and not issubclass(cls, ValueError)
    assert exit_code(NoPathExists("x")) == EXIT_NO_PATH_EXISTS == 4
    assert exit_code(NoPathFound("x")) == EXIT_NO_PATH_FOUND == 5
    assert exit_code(SettingsError("x")) == exit_code(ValueError("x")) == EXIT_BAD_INPUT == 1


@pytest.mark.parametrize("scenario", [{"domain": [0, 0, 1, 1]}, "scenario-1-bent", None, 3, [0, 0, 1, 1]])
def test_plan_needs_a_scenario(scenario: Any) -> None:
    with pytest.raises(InputTypeError, match=r"plan\(\) needs a Scenario.*(from_dict|load_scenario)"):
        sp.plan(scenario)


@pytest.mark.parametrize(
    ("kwargs", "error", "needle"),
    [
        ({"seed": -1}, SettingsError, "seed"),
        ({"seed": 2**63}, SettingsError, "seed"),
        ({"seed": 1.5}, InputTypeError, "seed"),
        ({"seed": True}, InputTypeError, "seed"),
        ({"seed": "3"}, InputTypeError, "seed"),
        ({"seed": np.float64(2.0)}, InputTypeError, "seed"),
        ({"clearance": "0.01"}, InputTypeError, "clearance"),
        ({"clearance": None}, InputTypeError, "clearance"),
        ({"clearance": np.array([0.01])}, InputTypeError, "clearance"),
        ({"clearance": True}, InputTypeError, "clearance"),
        ({"clearance": -0.1}, SettingsError, "clearance"),
        ({"clearance": float("nan")}, SettingsError, "clearance"),
        ({"clearance": float("inf")}, SettingsError, "clearance"),
        ({"method": "magic"}, SettingsError, "unknown method"),
        ({"method": None}, InputTypeError, "method"),
        ({"clearance_shape": "round"}, SettingsError, "clearance shape"),
        ({"clearance_shape": 1}, InputTypeError, "clearance_shape"),
        ({"rrt_iterations": 1.5}, InputTypeError, "rrt_iterations"),
        ({"rrt_iterations": True}, InputTypeError, "rrt_iterations"),
        ({"rrt_iterations": "500"}, InputTypeError, "rrt_iterations"),
        ({"rrt_iterations": 0}, SettingsError, "rrt_iterations"),
        ({"w": "0.7"}, InputTypeError, "setting w"),
        ({"w": float("nan")}, SettingsError, "setting w"),
        ({"rrt_time_limit": -1}, SettingsError, "rrt_time_limit"),
        ({"no_such_setting": 1}, SettingsError, "unknown setting"),
    ],
)
def test_bad_arguments_get_a_sentence(world: sp.Scenario, kwargs: dict[str, Any], error: type, needle: str) -> None:
    with pytest.raises(error, match=needle) as info:
        sp.plan(world, **{**FAST, **kwargs})
    assert isinstance(info.value, SplinepathError)
    assert len(str(info.value).splitlines()) == 1


def test_numpy_scalars_are_numbers(world: sp.Scenario) -> None:
    result = sp.plan(
        world, method="paper", seed=np.int64(3), clearance=np.float32(0.01), rrt_iterations=np.int64(200),
        n_iter=np.int32(2), n_particles=np.uint8(4), w=np.float64(0.7),
    )
    assert result.seed == 3 and type(result.seed) is int
    assert type(result.clearance) is float
    assert type(result.settings.rrt_iterations) is int and result.settings.rrt_iterations == 200
    assert type(result.settings.w) is float
    same = sp.plan(world, seed=3, clearance=0.01, **{**FAST, "n_particles": 4})
    assert np.array_equal(result.rrt.path, same.rrt.path)


def test_settings_dataclasses_check_types_directly() -> None:
    with pytest.raises(InputTypeError, match="rrt_iterations"):
        sp.CertifiedSettings(rrt_iterations=2.5)  # type: ignore[arg-type]
    assert sp.PaperSettings(n_iter=np.int64(7)).n_iter == 7  # type: ignore[arg-type]
    assert sp.PaperSettings(corner_delta=None).corner_delta is None


def shifted(scale: float, offset: float) -> sp.Scenario:
    def f(v: float) -> float:
        return v * scale + offset

    b = tuple(f(v) for v in WALL)
    return make_scenario([b], start=(f(0.1), f(0.1)), goal=(f(0.9), f(0.9)), domain=(f(0), f(0), f(1), f(1)))


@pytest.mark.parametrize(
    ("scale", "offset", "needle"),
    [(1.0, 1e14, "resolution"), (1e308, -0.5e308, "diagonal"), (1e-300, 0.0, "diagonal"), (1e13, 0.0, "diagonal")],
)
def test_precision_is_refused_with_a_sentence(scale: float, offset: float, needle: str) -> None:
    with pytest.raises(PrecisionError, match=needle):
        sp.plan(shifted(scale, offset), **FAST)


def test_precision_rule() -> None:
    check_precision((0, 0, 1, 1), [(0.5, 0.5)])
    check_precision((4e6, 4e6, 4e6 + 1, 4e6 + 1))  # 1 m at 4000 km: resolution 9e-10 m
    with pytest.raises(PrecisionError):
        check_precision((7e6, 7e6, 7e6 + 1, 7e6 + 1))  # 1.5e-9 m
    with pytest.raises(PrecisionError):
        check_precision((0, 0, 1, 1), [(1e10, 0.5)])  # an obstacle far away counts too
    check_precision((-1e9, -1e9, 1e9, 1e9))


def test_import_is_lazy_and_complete() -> None:
    code = (
        "import sys, splinepath as sp\n"
        "heavy = [m for m in ('numpy', 'numba', 'scipy', 'shapely', 'matplotlib') if m in sys.modules]\n"
        "assert not heavy, heavy\n"
        "missing = [n for n in sp.__all__ if not hasattr(sp, n)]\n"
        "assert not missing, missing\n"
        "assert 'numba' in sys.modules\n"
        "from splinepath import *\n"
        "print(plan.__module__)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "splinepath.pipeline"
    with pytest.raises(AttributeError, match="no attribute 'nope'"):
        sp.nope  # noqa: B018


@pytest.mark.parametrize(
    ("change", "error", "needle"),
    [
        ({"obstacles": [[0.4, 0.4, 0.6, 0.6]]}, InputTypeError, "obstacle 0 must be a shape"),
        ({"obstacles": [{"type": "rectangle", "bounds": [0.4, 0.4]}]}, ScenarioError, r"obstacle 0 \(rectangle\) bounds must have 4"),
        ({"obstacles": None}, InputTypeError, "obstacles"),
        ({"domain": (0, 0, 1)}, ScenarioError, "domain must have 4 numbers"),
        ({"domain": "0 0 1 1"}, InputTypeError, "domain"),
        ({"start": (0.1,)}, ScenarioError, "start must have 2 numbers"),
        ({"goal": (0.9, "0.9")}, InputTypeError, "goal must hold numbers"),
        ({"start": (True, 0.1)}, InputTypeError, "start must hold numbers"),
    ],
)
def test_scenario_fields_get_a_sentence(change: dict[str, Any], error: type, needle: str) -> None:
    fields: dict[str, Any] = {"name": "x", "domain": (0, 0, 1, 1), "start": (0.1, 0.1), "goal": (0.9, 0.9), "obstacles": ()}
    with pytest.raises(error, match=needle):
        sp.Scenario(**{**fields, **change})


def test_scenario_fields_take_numpy() -> None:
    sc = sp.Scenario(np.array([0, 0, 1, 1.0]), (np.float32(0.1), np.int64(0)), (0.9, 0.9), [sp.Rectangle(0.4, 0.4, 0.6, 0.6)], name="x")  # type: ignore[arg-type]
    assert sc.domain == (0.0, 0.0, 1.0, 1.0) and sc.start == (pytest.approx(0.1), 0.0)


def test_a_prepared_world_is_checked_for_precision_once_and_its_ends_every_time() -> None:
    from splinepath.world.collision import prepare

    far = sp.Scenario((0, 0, 1, 1), (0.1, 0.1), (0.9, 0.9), [sp.Rectangle(1e10, 0.4, 1e10 + 0.1, 0.6)])
    world = prepare(far)
    for _ in range(2):  # an obstacle too far out: refused, and again on the next call
        with pytest.raises(PrecisionError):
            sp.plan(far, world=world, **FAST)
    assert not world.precision_checked
    sc = sp.Scenario((0, 0, 1, 1), (0.1, 0.1), (0.9, 0.9), [sp.Rectangle(0.4, 0.4, 0.6, 0.6)])
    world = prepare(sc)
    sp.plan(sc, world=world, **FAST)
    assert world.precision_checked  # later plans on it skip its obstacles
    assert sp.plan(dataclasses.replace(sc, goal=(0.8, 0.9)), world=world, **FAST).scenario.goal == (0.8, 0.9)
