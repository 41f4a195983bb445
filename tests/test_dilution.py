"""dilution.py: eq. (4) keeps start, goal, every n-th point and the points near obstacle corners."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from splinepath.methods.paper.dilution import dilute, dilution_indices

from .conftest import make_scenario

NO_CORNERS = np.empty((0, 2))


def straight(k: int) -> np.ndarray:
    return np.c_[np.linspace(0.0, 1.0, k), np.zeros(k)]


def test_every_nth_point_with_start_and_goal() -> None:
    # k = 1..10 (1-based, as the paper): k = 3, 6, 9 are kept, plus start and goal
    np.testing.assert_array_equal(dilution_indices(straight(10), NO_CORNERS, order=3), [0, 2, 5, 8, 9])
    np.testing.assert_array_equal(dilution_indices(straight(10), NO_CORNERS, order=4), [0, 3, 7, 9])
    np.testing.assert_array_equal(dilution_indices(straight(7), NO_CORNERS, order=1), np.arange(7))


@pytest.mark.parametrize("k", [2, 3, 5])
def test_start_and_goal_kept_even_when_order_exceeds_length(k: int) -> None:
    path = straight(k)
    out = dilute(path, NO_CORNERS, order=50)
    np.testing.assert_array_equal(out, path[[0, -1]])


def test_corner_points_are_kept() -> None:
    path = straight(11)  # x = 0, 0.1, ..., 1
    corners = np.array([[0.1, 0.03], [0.7, -0.049], [0.4, 0.2]])  # near k=2 and k=8; the third is far
    idx = dilution_indices(path, corners, delta=0.05, order=5)
    # every 5th: k = 5, 10 -> indices 4, 9; corners: indices 1, 7; ends: 0, 10
    np.testing.assert_array_equal(idx, [0, 1, 4, 7, 9, 10])


def test_corner_threshold_is_inclusive_and_euclidean() -> None:
    path = np.array([[0.0, 0.0], [0.5, 0.5], [1.0, 1.0]])
    d = 0.0625  # dyadic: exact distances
    at = np.array([[0.5 + d, 0.5]])
    beyond = np.array([[0.5 + d * 1.000001, 0.5]])
    diag = np.array([[0.5 + 0.05, 0.5 + 0.05]])  # |.|_inf = 0.05 < d but |.|_2 = 0.0707 > d
    assert 1 in dilution_indices(path, at, delta=d, order=10)
    assert 1 not in dilution_indices(path, beyond, delta=d, order=10)
    assert 1 not in dilution_indices(path, diag, delta=d, order=10)


def test_dilute_on_a_scenario_keeps_points_at_its_corners() -> None:
    sc = make_scenario([(0.4, 0.0, 0.6, 0.5)], start=(0.1, 0.1), goal=(0.9, 0.1))
    path = np.array(
        [[0.1, 0.1], [0.2, 0.3], [0.3, 0.45], [0.39, 0.52], [0.5, 0.56], [0.61, 0.51], [0.7, 0.4], [0.8, 0.2], [0.9, 0.1]]
    )
    out = dilute(path, sc.corners, delta=0.05, order=4)
    # kept: ends, k = 4 and 8 (indices 3, 7), and the two points near (0.4, 0.5) and (0.6, 0.5)
    np.testing.assert_array_equal(out, path[[0, 3, 5, 7, 8]])


@given(
    path=hnp.arrays(np.float64, st.tuples(st.integers(2, 40), st.just(2)), elements=st.floats(0, 1)),
    corners=hnp.arrays(np.float64, st.tuples(st.integers(0, 8), st.just(2)), elements=st.floats(0, 1)),
    delta=st.floats(0, 0.3),
    order=st.integers(1, 7),
)
def test_dilution_matches_eq4_by_brute_force(path: np.ndarray, corners: np.ndarray, delta: float, order: int) -> None:
    idx = dilution_indices(path, corners, delta=delta, order=order)
    k_count = path.shape[0]
    expected = [
        i
        for i in range(k_count)
        if i in (0, k_count - 1)
        or (i + 1) % order == 0
        or any(np.hypot(*(path[i] - c)) <= delta for c in corners)
    ]
    np.testing.assert_array_equal(idx, expected)
    out = dilute(path, corners, delta=delta, order=order)
    np.testing.assert_array_equal(out, path[expected])
    assert out.shape[0] <= k_count


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"order": 0}, "order must be >= 1"), ({"delta": -0.1}, "delta must be >= 0")],
)
def test_bad_parameters_raise(kwargs: dict[str, float], match: str) -> None:
    with pytest.raises(ValueError, match=match):
        dilute(straight(5), NO_CORNERS, **kwargs)  # type: ignore[arg-type]


@pytest.mark.parametrize("shape", [(1, 2), (5, 3), (5,)])
def test_bad_path_shape_raises(shape: tuple[int, ...]) -> None:
    with pytest.raises(ValueError, match="path must have shape"):
        dilute(np.zeros(shape), NO_CORNERS)
