"""benchmarks/footprint_fuzz.py's logic on a handful of worlds: the world generator, the pipeline
(pose_search -> curve -> certify_footprint) and the independent checks that judge it, and that
those checks can fail (a false verdict fed to them is caught)."""

from __future__ import annotations

import importlib.util
import math
import sys
from pathlib import Path
from types import ModuleType

import numpy as np
import pytest

import splinepath as sp
from splinepath.curves.spline import PathSpline
from splinepath.planners.se2.hybrid_astar import pose_search
from splinepath.verify.certificate import CertificateStatus
from splinepath.verify.footprint import FootprintCertificate, FootprintWitness
from splinepath.world.collision import CollisionChecker
from splinepath.motion.footprint import Footprint

from .test_pose_search import RECT, slot


@pytest.fixture(scope="module")
def fuzz() -> ModuleType:
    path = Path(__file__).resolve().parents[1] / "benchmarks" / "footprint_fuzz.py"
    spec = importlib.util.spec_from_file_location("footprint_fuzz", path)
    assert spec and spec.loader
    mod = importlib.util.module_from_spec(spec)
    sys.modules["footprint_fuzz"] = mod  # dataclasses look their module up
    spec.loader.exec_module(mod)
    return mod


def test_the_same_seed_gives_the_same_worlds(fuzz: ModuleType) -> None:
    a, b, c = fuzz.fuzz_world(3, 7), fuzz.fuzz_world(3, 7), fuzz.fuzz_world(3, 8)
    assert a.scenario == b.scenario and a.footprint == b.footprint and a.yaws == b.yaws
    assert a.scenario != c.scenario


def test_the_worlds_hold_what_the_issue_asks_for(fuzz: ModuleType) -> None:
    """Over 40 worlds: every family and footprint kind, thin walls, obstacles small enough to sit
    inside the footprint, the ends where the footprint fits."""
    import shapely

    worlds = [fuzz.fuzz_world(0, k) for k in range(40)]
    assert {w.family for w in worlds} == set(fuzz.FAMILIES)
    assert {w.kind for w in worlds} == set(fuzz.FOOTPRINTS)
    thin = small = 0
    for w in worlds:
        inner = 2 * w.footprint.inscribed_radius
        for o in w.scenario.obstacles:
            g = shapely.Polygon(o.vertices) if isinstance(o, sp.Polygon) else None
            if isinstance(o, sp.Rectangle):
                x0, y0, x1, y1 = o.bounds
                side, size = min(x1 - x0, y1 - y0), math.hypot(x1 - x0, y1 - y0)
            elif isinstance(o, sp.Circle):
                side = size = 2 * o.radius
            else:
                assert g is not None
                rect = shapely.minimum_rotated_rectangle(g)
                e = np.diff(np.asarray(rect.exterior.coords), axis=0)[:2]
                side, size = float(np.hypot(*e.T).min()), float(np.hypot(*(e.sum(axis=0))))
            thin += 0.01 <= side <= 0.05 and size > 0.4
            small += size < inner
        checker = CollisionChecker(w.scenario, clearance=w.clearance)
        heads = np.linspace(-math.pi, math.pi, 24, endpoint=False)
        for end, yaw in ((w.scenario.start, w.start_yaw), (w.scenario.goal, w.goal_yaw)):
            if yaw is not None:  # a yaw is drawn only where the footprint fits (then jittered 0.01 rad)
                assert fuzz._fits(checker, w.footprint, np.asarray(end), heads).size
    assert thin >= 5 and small >= 5


def test_the_pipeline_and_its_checks_on_a_handful_of_worlds(fuzz: ModuleType) -> None:
    rows = [fuzz.run_world(0, k) for k in (5, 15, 35, 47)]
    for r in rows:
        assert "crash" not in r, r.get("trace")
        assert r["problems"] == [], r["problems"]
    curves = [c for r in rows for c in r["curves"]]
    verdicts = {c["status"] for c in curves}
    assert {"certified", "collision"} <= verdicts  # the bent curves give collisions to compare
    found = [r for r in rows if r["status"] == "found"]
    assert found
    for r in found:
        search = next(c for c in r["curves"] if c["curve"] == "search")
        if search["status"] == "certified":  # then the oracle saw no closer pose than the proof allows
            assert search["oracle"] > r["clearance"]
            assert search["lower"] <= search["oracle"] + 1e-9 or search["oracle"] == fuzz.Oracle.SEARCH  # (capped)
            assert search["check_ok"]
    text = fuzz.summary(rows)
    assert "certified but colliding" in text and "problems: 0" in text


def test_the_checks_catch_a_false_verdict(fuzz: ModuleType, monkeypatch: pytest.MonkeyPatch) -> None:
    """Fed a certificate that calls a colliding line clear, or a witness far from everything, the
    fuzz's judge says so: it is not a tautology."""
    import splinepath.verify.footprint as vf

    sc = slot(0.45)  # the line start -> goal crosses the wall beside the slot's 0.45 m: the body hits it
    world = fuzz.FuzzWorld(0, 0, "gap", sc, Footprint(RECT), "rect", 0.0, None, None)
    checker, oracle = CollisionChecker(sc), fuzz.Oracle(sc)
    line = PathSpline(np.array([sc.start, sc.goal]))
    honest = fuzz.check_curve("line", line, world, checker, oracle)
    assert honest["status"] == "collision" and honest["problems"] == [] and honest["witness_oracle"] <= 0.0
    assert honest["oracle"] == 0.0  # the oracle sees the body meet the wall (GEOS: 0 when they overlap)
    lie = FootprintCertificate(CertificateStatus.CERTIFIED, 0.0, 0.1, 0.05, None, 1, 1e-4)
    monkeypatch.setattr(vf, "certify_footprint", lambda *a, **k: lie)
    problems = fuzz.check_curve("line", line, world, checker, oracle, swept=True)["problems"]
    assert any("certified but" in p for p in problems) and any("lower bound" in p for p in problems)
    far = FootprintWitness(0.0, 2.0, 0.8, math.pi / 2, (2.0, 1.2), (0.4, 0.0), 0, 0.0, False)
    lie = FootprintCertificate(CertificateStatus.COLLISION, 0.0, 0.0, 0.0, far, 1, 1e-4)
    monkeypatch.setattr(vf, "certify_footprint", lambda *a, **k: lie)
    problems = fuzz.check_curve("line", line, world, checker, oracle)["problems"]
    assert any("witness pose" in p for p in problems)


def test_the_oracle_measures_exactly(fuzz: ModuleType) -> None:
    """A rectangle 0.1 m from a circle and 0.2 m from a box, and one overlapping the box."""
    sc = sp.Scenario((0, 0, 4, 2), (0.5, 1.0), (3.5, 1.0),
                     [sp.Circle((2.0, 1.0 + 0.25 + 0.1 + 0.2), 0.2), sp.Rectangle(2.0 + 0.45 + 0.2, 0.5, 3.0, 1.5)])
    oracle = fuzz.Oracle(sc, search=1.0)
    poses = np.array([[2.0, 1.0, 0.0], [2.5, 1.0, 0.0]])
    clr, near = oracle.clearance(fuzz.posed(np.asarray(RECT, dtype=float), poses))
    assert clr[0] == pytest.approx(0.1, abs=1e-12) and near[0] == 0
    assert clr[1] <= 0.0 and near[1] == 1


def test_no_path_is_checked_by_the_flood_fill(fuzz: ModuleType) -> None:
    """The 0.45 m slot: "no path exists" (the 0.5 m body's inscribed disc, radius 0.25 m, has none),
    and the grid flood fill finds none; at 0.62 m the flood fill finds the disc's path."""
    narrow, wide = slot(0.45), slot(0.62)
    r_in = Footprint(RECT).inscribed_radius
    found = pose_search(CollisionChecker(narrow), RECT, narrow.start, narrow.goal)
    assert found.status.value == "no_path"
    assert fuzz.disc_path_exists(narrow, r_in) is False
    assert fuzz.disc_path_exists(wide, r_in) is True
    assert fuzz.disc_path_exists(wide, 0.3) is False  # 0.6 m of disc through 0.62 m: less than a cell to spare
