"""The energy and weighted objectives of the certified fit (issue 12): surrogate, settings, certificates."""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from splinepath import CollisionChecker, bundled, plan
from splinepath.cli import app
from splinepath.errors import SettingsError
from splinepath.motion import trajectory_of
from splinepath.motion.energy import DriveModel, drive_energy
from splinepath.motion.robot import TURTLEBOT3_BURGER as TB
from splinepath.results import PlanStatus
from splinepath.methods.certified.fit import FitObjective, initial_knots
from splinepath.methods.certified.objectives import EnergyTerm, sample_parameters
from splinepath.curves.spline import chord_parameters

from .conftest import WALL, make_scenario

LIMITS = {"v_max": TB.v_max, "omega_max": TB.omega_max}
DRIVE = DriveModel(mass=1.0, rolling_resistance=0.01, efficiency=0.8, regeneration=False)


def _numeric_grad(f, z, eps=1e-7):  # type: ignore[no-untyped-def]
    g = np.zeros_like(z)
    for i in range(z.size):
        e = np.zeros_like(z)
        e[i] = eps
        g[i] = (f(z + e)[0] - f(z - e)[0]) / (2 * eps)
    return g


def _exact_energy(res: object) -> tuple[float, float]:
    traj = trajectory_of(res, TB, ds=0.001)  # type: ignore[arg-type]
    return traj.duration, drive_energy(traj.profile, DRIVE).total


@pytest.mark.parametrize("regeneration", [False, True])
@pytest.mark.parametrize("with_time", [False, True])
def test_energy_surrogate_gradient_matches_finite_differences(regeneration: bool, with_time: bool) -> None:
    sc = make_scenario([WALL], start=(0.1, 0.5), goal=(0.9, 0.5))
    checker = CollisionChecker(sc, clearance=0.01)
    poly = np.array([[0.1, 0.5], [0.44, 0.72], [0.56, 0.72], [0.9, 0.5]])
    knots = initial_knots(poly, spacing=0.1, corner_offset=0.03)
    t = chord_parameters(knots)
    # a stiff robot (a_lat and omega both bind in the bends) and a heavy drive: every term counts
    term = EnergyTerm(0.22, 0.5, 2.84, mass=1.5, rolling_resistance=0.02, efficiency=0.8,
                      regeneration=regeneration, weight=3.0)
    fit = FitObjective(knots, t, checker, samples=np.linspace(0, t[-1], 300), target=0.02, mu=1e2,
               time_limits=(0.22, 0.5, 2.84) if with_time else None, energy=term)
    z = knots[1:-1].ravel() + np.random.default_rng(2).normal(0, 0.005, knots[1:-1].size)
    f, g = fit(z)
    assert math.isfinite(f) and np.abs(g).max() > 1.0
    np.testing.assert_allclose(g, _numeric_grad(fit, z), rtol=1e-4, atol=2e-5)


def test_energy_surrogate_on_a_straight_line_is_rolling_plus_one_stop() -> None:
    # x from rest to v_max at once, v_max along 1 m, back to rest: m g C_rr L / eta + (m/2) v^2 / eta
    s = np.c_[np.linspace(0.0, 1.0, 201), np.zeros(201)]
    d1 = np.tile([1.0, 0.0], (201, 1))
    d2 = np.zeros((201, 2))
    term = EnergyTerm(0.5, 0.0, 2.0, mass=2.0, rolling_resistance=0.01, efficiency=0.8,
                      regeneration=False, weight=1.0)
    f = term.terms(s, d1, d2, 1e-9, 0.005)[0]
    want = (2.0 * 9.80665 * 0.01 * 1.0 + 0.5 * 2.0 * 0.25) / 0.8
    assert f == pytest.approx(want, rel=2e-3)  # the soft max adds (10 % / 2)^2 of the rolling work
    regen = EnergyTerm(0.5, 0.0, 2.0, 2.0, 0.01, 0.8, True, 1.0).terms(s, d1, d2, 1e-9, 0.005)[0]
    assert regen == pytest.approx(want - 0.8 * 0.5 * 2.0 * 0.25, rel=2e-3)  # the stop partly recovered


def test_the_energy_objective_spends_less_than_the_length_objective_and_stays_certified() -> None:
    sc = bundled(1)  # the bent corridor: tight corners on the shortest path
    short = plan(sc, seed=1)
    thrifty = plan(sc, seed=1, objective="energy", **LIMITS)
    assert short.certified and thrifty.certified
    t_short, e_short = _exact_energy(short)
    t_thrifty, e_thrifty = _exact_energy(thrifty)
    assert e_thrifty < 0.85 * e_short  # wider turns: far less braking into the corners
    assert t_thrifty < t_short
    assert thrifty.metrics.length > short.metrics.length


def test_the_surrogate_tracks_the_exact_energy_of_the_result() -> None:
    res = plan(bundled(1), seed=1, objective="energy", **LIMITS)
    sp = res.spline
    u = sample_parameters(sp.breakpoints, 32)
    term = EnergyTerm(TB.v_max, 0.0, TB.omega_max, 1.0, 0.01, 0.8, False, 1.0)
    surrogate = term.terms(sp(u), sp(u, 1), sp(u, 2), 1e-9, res.metrics.length / u.size)[0]
    assert surrogate == pytest.approx(_exact_energy(res)[1], rel=0.02)


def test_weighted_with_zero_weight_is_the_time_objective() -> None:
    sc = bundled(6)
    fast = plan(sc, seed=1, objective="time", **LIMITS)
    zero = plan(sc, seed=1, objective="weighted", energy_weight=0.0, **LIMITS)
    np.testing.assert_array_equal(zero.knots, fast.knots)
    # A heavy weight changes the curve where energy matters: scenario 1's long bends. (On scenario 6's
    # short gap the polished curve can end a hair worse than the time curve on some CPUs, numba's code
    # differing in the last bits, and the time curve is then kept, rightly.)
    fast1 = plan(bundled(1), seed=1, objective="time", **LIMITS)
    heavy = plan(bundled(1), seed=1, objective="weighted", energy_weight=100.0, **LIMITS)
    assert heavy.certified and not np.array_equal(heavy.knots, fast1.knots)


def test_the_weighted_objective_keeps_both_certificates() -> None:
    res = plan(bundled(1), seed=1, objective="weighted", energy_weight=10.0, turn_radius=0.05, **LIMITS)
    assert res.curvature is not None
    # never a curve that fails either certificate passed off as certified
    if res.status is PlanStatus.COLLISION_FREE:
        assert res.certificate.collision_free and res.curvature.met
    else:
        assert res.status in (PlanStatus.CURVATURE_NOT_MET, PlanStatus.UNCERTIFIED, PlanStatus.IN_COLLISION)
    assert res.certified  # and here both are proven


@pytest.mark.parametrize("bad", [-1.0, float("nan"), float("inf"), None])
def test_a_bad_energy_weight_is_refused(bad: float | None) -> None:
    with pytest.raises(SettingsError, match="energy_weight"):
        plan(bundled(6), seed=1, objective="weighted", energy_weight=bad, **LIMITS)


@pytest.mark.parametrize(("setting", "value"), [
    ("drive_mass", 0.0), ("drive_mass", float("nan")), ("drive_efficiency", 1.5),
    ("drive_rolling_resistance", -0.1), ("drive_regeneration", "yes"),
])
def test_a_bad_drive_is_refused(setting: str, value: object) -> None:
    with pytest.raises(SettingsError, match=setting):
        plan(bundled(6), seed=1, objective="energy", **LIMITS, **{setting: value})


def test_the_energy_objectives_need_their_settings() -> None:
    with pytest.raises(SettingsError, match="needs v_max"):
        plan(bundled(6), seed=1, objective="energy")
    with pytest.raises(SettingsError, match="'weighted' objective"):
        plan(bundled(6), seed=1, objective="time", energy_weight=1.0, **LIMITS)
    with pytest.raises(SettingsError, match="objective must be one of"):
        plan(bundled(6), seed=1, objective="fuel", **LIMITS)


def test_cli_weighted_objective_prints_the_energy_and_refuses_a_bad_weight() -> None:
    runner = CliRunner()
    base = ["plan", "6", "--seed", "1", "--v-max", "0.22", "--omega-max", "2.84"]
    ok = runner.invoke(app, [*base, "--objective", "weighted", "--energy-weight", "5"])
    assert ok.exit_code == 0, ok.output
    assert " J" in ok.stdout.splitlines()[-1]
    bad = runner.invoke(app, [*base, "--objective", "weighted", "--energy-weight", "-1"])
    assert bad.exit_code == 1 and "energy_weight" in bad.stderr
    stray = runner.invoke(app, [*base, "--energy-weight", "1"])
    assert stray.exit_code == 1 and "--objective weighted" in stray.stderr


def test_reproduce_criterion_table_has_the_energy_objective() -> None:
    from splinepath.experiments.reproduce import criterion_table

    table = criterion_table([bundled(6)], 1)
    head, _, row = table.splitlines()[-3:]
    assert "objective energy: duration, s" in head
    cells = [c.strip() for c in row.strip("|").split("|")]
    assert len(cells) == 11 and cells[-1] == "yes / yes / yes"
    e_length, e_energy = float(cells[2]), float(cells[8])
    assert e_energy < e_length


def test_cli_drive_options_need_a_robot() -> None:
    res = CliRunner().invoke(app, ["plan", "6", "--seed", "1", "--mass", "2"])
    assert res.exit_code == 1 and "need a robot" in res.stderr
