"""Navigation meshes (.mesh versions 2 and 3) as worlds, and the .scen batch on them."""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pytest
import shapely

import splinepath
from splinepath.cli import run
from splinepath.errors import GoalInCollision, MapError, NoPathExists, StartInCollision
from splinepath.experiments.scen import read_scen, run_scen, summarize
from splinepath.io import load_scenario
from splinepath.world.navmesh import load_mesh, read_mesh, scenario_from_mesh

# Two unit squares side by side, sharing the edge x = 1 (version 2: indices from 0; a polygon's
# neighbour j lies across the edge from vertex j-1 to vertex j).
TWO_SQUARES_V2 = """mesh
2
6 2
0 0 2 0 -1
1 0 3 0 1 -1
2 0 2 1 -1
2 1 2 1 -1
1 1 3 1 0 -1
0 1 2 0 -1
4 0 1 4 5 -1 -1 1 -1
4 1 2 3 4 0 -1 -1 -1
"""

# A 3 x 3 square around a blocked 1 x 1 square (version 3: indices from 1; the blocked face is listed).
SQUARE_WITH_HOLE_V3 = """mesh
3
8 5
0 0
3 0
3 3
0 3
1 1
2 1
2 2
1 2
1 4 1 2 6 5 4 0 2 -5
1 4 2 3 7 6 1 0 3 -5
1 4 3 4 8 7 2 0 4 -5
1 4 4 1 5 8 3 0 1 -5
0 4 5 6 7 8 1 2 3 4
"""


def ring_faces(outer: float, inner: float, centre: float = 0.0) -> list[list[tuple[float, float]]]:
    """The four trapezoids (counter-clockwise) between the squares of half-sides ``outer`` > ``inner``."""
    o = [(-outer, -outer), (outer, -outer), (outer, outer), (-outer, outer)]
    i = [(-inner, -inner), (inner, -inner), (inner, inner), (-inner, inner)]
    return [[(x + centre, y + centre) for x, y in (o[k], o[(k + 1) % 4], i[(k + 1) % 4], i[k])] for k in range(4)]


def mesh_v3(faces: list[tuple[int, list[tuple[float, float]]]], comment: bool = False) -> str:
    """A version-3 file of ``(traversable, vertices)`` faces (vertices shared by their coordinates)."""
    verts: dict[tuple[float, float], int] = {}
    lines = []
    for trav, pts in faces:
        ids = [verts.setdefault(p, len(verts) + 1) for p in pts]
        lines.append(f"{trav} {len(ids)} {' '.join(map(str, ids))} {' '.join('0' for _ in ids)}")
    head = ["mesh", "3" + (" // version" if comment else ""), f"{len(verts)} {len(faces)}"]
    return "\n".join(head + [f"{x:g} {y:g}" for x, y in verts] + lines) + "\n"


#: a free outer ring (half-sides 3 and 2), a blocked ring (2 and 1), a free centre (1): an
#: obstacle with a hole, the free centre inside it (centred on (3, 3))
ISLAND_V3 = mesh_v3([(1, f) for f in ring_faces(3, 2, 3)] + [(0, f) for f in ring_faces(2, 1, 3)]
                    + [(1, [(2, 2), (4, 2), (4, 4), (2, 4)])], comment=True)


def test_version_2_two_faces_sharing_an_edge() -> None:
    m = read_mesh(TWO_SQUARES_V2)
    assert m.version == 2 and m.vertices.shape == (6, 2) and m.n_faces == 2 and m.traversable.all()
    assert m.extent == (0.0, 0.0, 2.0, 1.0)
    assert np.allclose(m.face_areas(), [1.0, 1.0])
    assert m.free_space().area == pytest.approx(2.0) and m.free_space().geom_type == "Polygon"
    assert m.obstacle_polygons() == ()  # the faces fill their bounding box
    assert m.locate(np.array([[0.5, 0.5], [1.5, 0.5], [1.0, 0.5], [3.0, 0.5]])).tolist() == [0, 1, 0, -1]


def test_version_3_square_with_a_square_hole() -> None:
    m = read_mesh(SQUARE_WITH_HOLE_V3)
    assert m.version == 3 and m.n_faces == 5 and m.traversable.tolist() == [True] * 4 + [False]
    assert m.face_vertices[:4].tolist() == [0, 1, 5, 4]  # 1-based in the file
    assert m.free_space().area == pytest.approx(8.0)
    (ob,) = m.obstacle_polygons()
    assert ob.holes == () and shapely.Polygon(ob.vertices).equals(shapely.box(1, 1, 2, 2))
    sc = scenario_from_mesh(m, (0.5, 0.5), (2.5, 2.5))
    assert sc.domain == (0.0, 0.0, 3.0, 3.0) and len(sc.obstacles) == 1


def test_an_obstacle_enclosing_free_space_is_a_polygon_with_a_hole() -> None:
    m = read_mesh(ISLAND_V3)  # with a // comment
    (ob,) = m.obstacle_polygons()
    assert len(ob.holes) == 1
    assert shapely.Polygon(ob.holes[0]).equals(shapely.box(2, 2, 4, 4))
    assert shapely.Polygon(ob.vertices).equals(shapely.box(1, 1, 5, 5))
    with pytest.raises(NoPathExists):
        splinepath.plan(scenario_from_mesh(m, (0.5, 0.5), (3.2, 3.5)), seed=0)
    inside = splinepath.plan(scenario_from_mesh(m, (2.5, 2.5), (3.5, 3.6)), seed=0)
    assert inside.collision_free


def test_a_plan_across_a_mesh_is_collision_free_on_the_mesh_itself() -> None:
    m = read_mesh(SQUARE_WITH_HOLE_V3)
    r = splinepath.plan(scenario_from_mesh(m, (0.5, 0.5), (2.5, 2.5)), seed=0)
    assert r.collision_free
    assert r.front_end.length == pytest.approx(2 * math.sqrt(2.5), rel=1e-6)  # round a corner of the hole
    free = m.free_space()
    # checked against the faces themselves, not the obstacles made of them
    assert shapely.contains_xy(free, r.dense_path[:, 0], r.dense_path[:, 1]).all()
    assert free.covers(shapely.LineString(r.dense_path))


def test_ends_off_the_faces_or_on_their_edge_are_refused() -> None:
    m = read_mesh(SQUARE_WITH_HOLE_V3)
    with pytest.raises(StartInCollision, match="off the mesh's traversable faces"):
        scenario_from_mesh(m, (1.5, 1.5), (2.5, 2.5))
    with pytest.raises(GoalInCollision, match="on the edge"):
        scenario_from_mesh(m, (0.5, 0.5), (1.5, 1.0))


def test_load_scenario_and_plan_take_a_mesh_path(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "hole.mesh"
    path.write_text(SQUARE_WITH_HOLE_V3)
    sc = load_scenario(path, start=(0.5, 0.5), goal=(2.5, 2.5))
    assert sc.name == "hole" and "version 3" in sc.description
    assert load_mesh(path).source == str(path)
    assert run(["plan", str(path), "--start", "0.5", "0.5", "--goal", "2.5", "2.5", "--seed", "0"]) == 0
    assert run(["plan", str(path)]) == 1
    assert "needs a start and a goal" in capsys.readouterr().err


BAD = [
    ("", "first word must be 'mesh'"),
    ("grid\n3\n1 1\n", "first word must be 'mesh'"),
    ("mesh\n4\n3 1\n0 0\n1 0\n0 1\n1 3 1 2 3 0 0 0\n", "version '4'"),
    ("mesh\n3\n", "ends in its header"),
    ("mesh\n3\nthree 1\n", "counts of vertices and faces must be whole numbers"),
    ("mesh\n3\n3 0\n0 0\n1 0\n0 1\n", "declares 3 vertices and 0 faces"),
    ("mesh\n3\n4 1\n0 0\n1 0\n0 1\n", "ends early"),
    ("mesh\n3\n3 2\n0 0\n1 0\n0 1\n1 3 1 2 3 0 0 0\n", "ends early, in face 2"),
    ("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 3 1 2 3 0 0 0\n7\n", "1 numbers after its 3 vertices and 1 faces"),
    ("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 3 1 2 9 0 0 0\n", "face 1 names vertex 9, out of range 1..3"),
    ("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 3 0 1 2 0 0 0\n", "face 1 names vertex 0, out of range 1..3"),
    ("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 3 1 2 3 0 5 0\n", "names neighbour 5, out of range -1..1"),
    ("mesh\n2\n3 1\n0 0 1 0\n1 0 1 4\n0 1 1 0\n3 0 1 2 -1 -1 -1\n", "vertex 1 names face 4, out of range -1..0"),
    ("mesh\n3\n3 1\n0 0\n1 nan\n0 1\n1 3 1 2 3 0 0 0\n", "vertex 2 has a non-finite coordinate"),
    ("mesh\n3\n3 1\n0 0\n1 inf\n0 1\n1 3 1 2 3 0 0 0\n", "non-finite coordinate"),
    ("mesh\n3\n3 1\n0 0\n1 x\n0 1\n1 3 1 2 3 0 0 0\n", "'x') is not a number"),
    ("mesh\n3\n3 1\n0 0\n1 0\n0 1\n2 3 1 2 3 0 0 0\n", "traversable flag must be 0 or 1, got 2"),
    ("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 2 1 2 0 0\n", "face 1 has 2 vertices"),
    ("mesh\n3\n3 1\n0 0\n1 0\n0 1\n1 3 1 2.5 3 0 0 0\n", "2.5, not a whole number"),
    ("mesh\n3\n3 1\n0 0\n1 1\n2 2\n1 3 1 2 3 0 0 0\n", "face 0 has zero area"),
    ("mesh\n3\n3 1\n0 0\n1 0\n0 1\n0 3 1 2 3 0 0 0\n", "no traversable face"),
    ("mesh\n2\n3 1\n0 0 -1\n1 0 1 0\n0 1 1 0\n3 0 1 2 -1 -1 -1\n", "vertex 0's count of neighbouring faces"),
]


@pytest.mark.parametrize("text, expected", BAD)
def test_a_bad_mesh_is_refused_with_one_sentence(text: str, expected: str) -> None:
    with pytest.raises(MapError) as info:
        read_mesh(text, source="bad.mesh")
    message = str(info.value)
    assert expected in message and "\n" not in message and message.startswith("mesh bad.mesh")


@pytest.mark.parametrize("text, expected", BAD[::4])
def test_the_command_line_refuses_a_bad_mesh_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], text: str, expected: str
) -> None:
    path = tmp_path / "bad.mesh"
    path.write_text(text)
    assert run(["plan", str(path), "--start", "0.2", "0.2", "--goal", "0.3", "0.3"]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("splinepath: error: ") and expected in err
    assert "Traceback" not in err
    assert run(["benchmark-scen", str(path), str(path)]) == 1
    assert capsys.readouterr().err.count("\n") == 1


SCEN = """version 1
0\thole.mesh\t3\t3\t0.5\t0.5\t2.5\t2.5\t3.16228
0\thole.mesh\t3\t3\t0.5\t0.5\t2.5\t0.5\t2
1\thole.mesh\t3\t3\t0.5\t0.5\t0.5\t2.5\t1.5
1\thole.mesh\t3\t3\t1.5\t1\t2.5\t2.5\t3
1\thole.mesh\t3\t3\t1.5\t1.5\t2.5\t2.5\t3
"""


def test_scen_lines_and_their_rounding() -> None:
    qs = read_scen(SCEN)
    assert [q.id for q in qs] == [0, 1, 2, 3, 4] and qs[0].start == (0.5, 0.5) and qs[0].map == "hole.mesh"
    assert qs[0].length == 3.16228 and qs[0].rounding == pytest.approx(5e-6) and qs[1].rounding == 0.5
    with pytest.raises(splinepath.ScenarioError, match="'version 1'"):
        read_scen("0 a 1 1 0 0 1 1 1\n")
    with pytest.raises(splinepath.ScenarioError, match="line 2 has 3 fields"):
        read_scen("version 1\n0 a 1\n")


def test_the_scen_batch_on_a_hand_built_mesh(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    mesh, scen, out = tmp_path / "hole.mesh", tmp_path / "hole.scen", tmp_path / "res" / "rows.csv"
    mesh.write_text(SQUARE_WITH_HOLE_V3)
    scen.write_text(SCEN)
    # the third query's length is too short: ours is longer, a failure (exit 3)
    assert run(["benchmark-scen", str(mesh), str(scen), "--front-end-only", "--out", str(out)]) == 3
    text = capsys.readouterr().out
    assert "3 exact paths, 2 refused" in text and "within the scen's: 2 of 3" in text and "failures: 1" in text
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert [r["status"] for r in rows] == ["front_end"] * 3 + ["refused"] * 2
    assert [r["within_scen"] for r in rows] == ["1", "1", "0", "", ""]
    assert float(rows[0]["front_end_length"]) == pytest.approx(2 * math.sqrt(2.5), rel=1e-6)
    assert rows[3]["reason"].startswith("start [1.5, 1.0] lies on the edge")
    # the certified method on the first two: both certified, no failure
    assert run(["benchmark-scen", str(mesh), str(scen), "--limit", "2", "--out", str(out)]) == 0
    rows = list(csv.DictReader(out.read_text().splitlines()))
    assert [r["status"] for r in rows] == ["certified", "certified"]
    assert all(float(r["certified_length"]) >= float(r["front_end_length"]) * (1 - 1e-9) for r in rows)
    assert "2 certified" in capsys.readouterr().out
    batch = run_scen(read_mesh(SQUARE_WITH_HOLE_V3), read_scen(SCEN), front_end_only=True)
    s = summarize(batch.rows)
    assert (s["front_end"], s["refused"], s["failures"], s["within_scen"]) == (3, 2, 1, 2)
    assert batch.prepare_s >= 0.0


def test_the_scen_command_refuses_bad_options_and_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    mesh, scen = tmp_path / "hole.mesh", tmp_path / "hole.scen"
    mesh.write_text(SQUARE_WITH_HOLE_V3)
    scen.write_text("version 2\n")
    assert run(["benchmark-scen", str(mesh), str(scen)]) == 1
    assert "'version 1'" in capsys.readouterr().err
    assert run(["benchmark-scen", str(mesh), str(tmp_path / "none.scen")]) == 1
    assert "cannot read scen file" in capsys.readouterr().err
    assert run(["benchmark-scen", str(mesh), str(scen), "--limit", "0"]) == 1
    assert run(["benchmark-scen", str(mesh), str(scen), "--out", str(tmp_path / "x.json")]) == 1
    assert ".csv" in capsys.readouterr().err


DATA = Path(__file__).parent / "data" / "meshes"


def test_the_public_arena_mesh_and_its_grid_queries_from_the_cells_centres() -> None:
    m = load_mesh(DATA / "arena.mesh")
    assert (m.version, m.vertices.shape[0], m.n_faces) == (2, 112, 120)
    assert m.free_space().area == pytest.approx(np.abs(m.face_areas()).sum())
    queries = read_scen((DATA / "arena.scen").read_text())
    assert len(queries) == 160
    # Polyanya reads a query's cell as its corner, here always on a wall: refused, not failed
    corners = summarize(run_scen(m, queries[:3], front_end_only=True).rows)
    assert (corners["refused"], corners["failures"]) == (3, 0)
    # from the cells' centres the any-angle optimum is no longer than the octile one
    batch = run_scen(m, queries[::8], front_end_only=True, offset=0.5)
    s = summarize(batch.rows)
    assert (s["front_end"], s["within_scen"], s["failures"]) == (20, 20, 0)
    straight = [r for r in batch.rows if r.query.start[0] == r.query.goal[0]]
    assert straight
    assert all(r.front_end_length == pytest.approx(r.query.length, rel=1e-6) for r in straight)
