"""The time-optimal velocity profile along a path, under a :class:`RobotModel`'s limits.

With ``x = v^2`` over arc length ``s``, the tangential acceleration is
``a_t = dx/ds / 2``. Every limit but ``alpha_max`` and ``wheel_a_max`` is a
cap on the speed that does not depend on the speed itself:

* ``v <= v_max``, ``v^2 |kappa| <= a_lat_max``, ``v |kappa| <= omega_max``,
* the wheels of a differential drive: ``v (1 + |kappa| b / 2) <= wheel_v_max``.

For those, the forward-backward pass (:func:`forward_backward`) is the exact
time-optimal solution on its grid: ``x`` linear between grid points (constant
acceleration), the pointwise minimum of the forward envelope from the start
speed (accelerating at ``a_max``) and the backward one from the end speed.
The caps hold between grid points too: ``|kappa|`` is bounded on four
sub-intervals of each grid interval (the larger end value plus twice the
linear-interpolation error estimate), and since ``|x_{i+1} - x_i| <= 2 a_max
h``, grid point ``i`` is capped by ``cap(s)^2 - 2 a_max |s - s_i|`` over the
half-intervals around it (without ``a_max``: by the minimum over both
intervals).

``alpha_max`` and ``wheel_a_max`` bound ``c_u u + c_x x`` (``u = a_t``),
which depends on the speed: the profile is then computed by TOPP-RA
(:func:`toppra_profile`, needs the optional ``toppra`` package) with the same
caps and these limits as exact linear constraints. TOPP-RA keeps them at both
ends of every grid interval in the spline's own parameter; the arc-length
profile it is mapped back to keeps them to the grid's resolution (a test
path: within 6 % at ``ds`` = 2 cm, 2 % at 5 mm).
"""

from __future__ import annotations

import dataclasses
import enum
import math
from dataclasses import dataclass

import numpy as np

from ..errors import MotionError, TurnTooTight
from ..curves.spline import PathSpline
from .robot import RobotModel
from .._types import FloatArray


#: sub-samples per grid interval at which the speed caps are evaluated (even)
CAP_SUBSAMPLES = 4
#: grid intervals are split where 2 a_max h exceeds this fraction of their smallest cap^2 ...
REFINE_RATIO = 0.05
#: ... in at most this many rounds, pieces per round, and down to this step (fraction of the length)
REFINE_ROUNDS = 2
REFINE_MAX_SPLIT = 64
REFINE_MIN_STEP = 1e-7


class ProfileMethod(str, enum.Enum):
    """Which algorithm computed a :class:`VelocityProfile`."""

    #: exact forward-backward pass (speed-independent limits)
    FORWARD_BACKWARD = "forward_backward"
    #: TOPP-RA via toppra (speed-dependent limits)
    TOPPRA = "toppra"


@dataclass(frozen=True)
class VelocityProfile:
    """Speed as a function of arc length, and the time it takes.

    Between grid points the acceleration is constant, so ``v^2`` is linear in
    ``s`` and ``s`` is quadratic in ``t``.

    Attributes
    ----------
    s : ndarray, shape (N,), metres
        Arc-length grid, from 0 to the length.
    param : ndarray, shape (N,)
        Spline parameter at each grid point.
    v : ndarray, shape (N,), m/s
        Speed at each grid point.
    a : ndarray, shape (N - 1,), m/s^2
        Tangential acceleration on each grid interval.
    t : ndarray, shape (N,), seconds
        Time at each grid point; ``t[-1]`` is the duration.
    v_cap : ndarray, shape (N,), m/s
        The speed-independent cap at each grid point.
    curvature : ndarray, shape (N,), 1/metres
    method : ProfileMethod
    """

    s: FloatArray
    param: FloatArray
    v: FloatArray
    a: FloatArray
    t: FloatArray
    v_cap: FloatArray
    curvature: FloatArray
    method: ProfileMethod

    @property
    def duration(self) -> float:
        """Time from start to goal, seconds."""
        return float(self.t[-1])

    @property
    def length(self) -> float:
        """Arc length of the path, metres."""
        return float(self.s[-1])


def _v_max(robot: RobotModel) -> float:
    """The robot's speed limit, or a MotionError: a profile needs one."""
    if robot.v_max is None:
        raise MotionError("timing a path needs the robot's v_max (m/s): give v_max (--v-max, or robot: v_max)")
    return robot.v_max


def speed_cap(curvature: FloatArray, robot: RobotModel) -> FloatArray:
    """The speed-independent speed limit at points of curvature ``curvature`` (1/m), m/s, same shape."""
    k = np.abs(np.asarray(curvature, dtype=float))
    cap = np.full(k.shape, _v_max(robot))
    with np.errstate(divide="ignore"):
        if robot.a_lat_max is not None:
            cap = np.minimum(cap, np.sqrt(robot.a_lat_max / k))
        if robot.omega_max is not None:
            cap = np.minimum(cap, robot.omega_max / k)
    if robot.wheel_v_max is not None and robot.track_width is not None:
        cap = np.minimum(cap, robot.wheel_v_max / (1.0 + 0.5 * robot.track_width * k))
    return cap


def forward_backward(
    s: FloatArray, x_cap: FloatArray, *, a_max: float | None, x_start: float, x_end: float
) -> FloatArray:
    """Time-optimal ``x = v^2`` on a grid ``s`` (m) under caps and ``|a_t| <= a_max``.

    ``x_i = min(cap_i, min_j (x_cap_j + 2 a_max |s_i - s_j|))`` with the ends
    fixed to ``x_start`` / ``x_end``: both envelopes by one cumulative minimum
    each, no loop.

    Parameters
    ----------
    s : ndarray, shape (N,), metres
        Increasing grid.
    x_cap : ndarray, shape (N,), m^2/s^2
    a_max : float or None, m/s^2
        None: unlimited (the speed may jump).
    x_start, x_end : float, m^2/s^2

    Returns
    -------
    ndarray, shape (N,)
    """
    cap = np.array(x_cap, dtype=float)
    cap[0] = min(cap[0], x_start)
    cap[-1] = min(cap[-1], x_end)
    if a_max is None:
        return cap
    ramp = 2.0 * a_max * (np.asarray(s, dtype=float) - s[0])
    forward = ramp + np.minimum.accumulate(cap - ramp)
    backward = np.minimum.accumulate((cap + ramp)[::-1])[::-1] - ramp
    out: FloatArray = np.minimum(np.minimum(forward, backward), cap)
    return out


@dataclass(frozen=True)
class _Grid:
    s: FloatArray
    param: FloatArray
    curvature: FloatArray
    caps: _Caps


@dataclass(frozen=True)
class _Caps:
    """Caps on ``x = v^2`` (m^2/s^2): at the grid points (rules A and B), per sub-interval, per interval."""

    a: FloatArray
    b: FloatArray
    fine: FloatArray
    interval_min: FloatArray


def _caps(spline: PathSpline, robot: RobotModel, s: FloatArray, param: FloatArray, kappa: FloatArray) -> _Caps:
    """The caps of a grid (see :class:`_Caps`), from a bound on ``|kappa|`` over each sub-interval."""
    n = s.size - 1
    frac = np.arange(CAP_SUBSAMPLES) / CAP_SUBSAMPLES
    fine_param = np.append((param[:-1, None] + np.diff(param)[:, None] * frac).ravel(), param[-1])
    fine_k = spline.curvature(fine_param)
    fine_k[::CAP_SUBSAMPLES] = kappa
    if robot.min_turn_radius is not None and robot.min_turn_radius > 0:
        worst = int(np.argmax(np.abs(fine_k)))
        k = abs(float(fine_k[worst]))
        if k * robot.min_turn_radius > 1.0 + 1e-9:
            raise TurnTooTight(
                f"the path turns with radius {1.0 / k:.4g} m at s = {s[worst // CAP_SUBSAMPLES]:.4g} m, "
                f"tighter than the robot's min_turn_radius {robot.min_turn_radius:g} m"
            )
    # |kappa| on each sub-interval: the larger end plus the linear-interpolation
    # error bound h^2 max|kappa''| / 8, with h^2 kappa'' from second differences.
    kf = np.abs(fine_k)
    d2 = np.zeros_like(kf)
    if kf.size >= 3:
        d2[1:-1] = np.abs(kf[:-2] - 2.0 * kf[1:-1] + kf[2:])
        d2[0], d2[-1] = d2[1], d2[-2]
    k_bound = np.maximum(kf[:-1], kf[1:]) + 0.25 * np.maximum(d2[:-1], d2[1:])
    x_fine = speed_cap(k_bound, robot).reshape(n, CAP_SUBSAMPLES) ** 2
    interval_min = x_fine.min(axis=1)
    # A: both ends of an interval under its smallest cap keep it (x is linear in s)
    x_a = np.minimum(np.append(interval_min, np.inf), np.insert(interval_min, 0, np.inf))
    if robot.a_max is None:
        return _Caps(x_a, x_a, x_fine, interval_min)
    # B: |x_{i+1} - x_i| <= 2 a h, so within h/2 of grid point i, x(s) <= x_i + 2 a |s - s_i|;
    # x_i <= cap(s)^2 - 2 a |s - s_i| there keeps the cap whatever the neighbours do.
    half = CAP_SUBSAMPLES // 2
    far = 2.0 * robot.a_max * np.diff(s)[:, None] * (np.arange(1, half + 1) / CAP_SUBSAMPLES)[None, :]
    right = (x_fine[:, :half] - far).min(axis=1)  # first half of interval i, for point i
    left = (x_fine[:, half:] - far[:, ::-1]).min(axis=1)  # second half of interval i, for point i + 1
    x_b = np.maximum(np.minimum(np.append(right, np.inf), np.insert(left, 0, np.inf)), 0.0)
    return _Caps(x_a, x_b, x_fine, interval_min)


def _profile_x(caps: _Caps, s: FloatArray, robot: RobotModel) -> tuple[FloatArray, FloatArray]:
    """Time-optimal ``x`` whose linear interpolation keeps every sub-interval's cap, and the caps used.

    Starts from the larger of the caps A and B at each grid point; an
    interval whose interpolation then crosses a cap gets the always-safe cap
    B at both ends, and the pass is run again. Lower caps only lower ``x``,
    so this ends (in practice after one or two passes).
    """
    x_start, x_end = robot.start_speed**2, robot.end_speed**2
    x_cap = np.maximum(caps.a, caps.b)
    lam = np.arange(CAP_SUBSAMPLES + 1) / CAP_SUBSAMPLES
    for _ in range(s.size + 1):
        x = forward_backward(s, x_cap, a_max=robot.a_max, x_start=x_start, x_end=x_end)
        lin = (1.0 - lam)[None, :] * x[:-1, None] + lam[None, :] * x[1:, None]
        worst = np.maximum(lin[:, :-1], lin[:, 1:])  # x is linear: its largest on a sub-interval is at an end
        bad = (worst > caps.fine * (1.0 + 1e-12)).any(axis=1)
        if not bad.any():
            break
        switch = np.zeros(x.size, dtype=bool)
        switch[:-1] |= bad
        switch[1:] |= bad
        x_cap = np.where(switch, np.minimum(x_cap, caps.b), x_cap)
    return x, x_cap


def _grid(spline: PathSpline, robot: RobotModel, ds: float) -> _Grid:
    """Arc-length grid (step ``<= ds``, refined where the acceleration term would eat the cap) and its caps."""
    if not (math.isfinite(ds) and ds > 0):
        raise MotionError(f"the profile's grid step ds must be > 0 m, got {ds!r}")
    length = spline.length()
    if not length > 0:
        raise MotionError("the path has zero length: there is no motion to time")
    n = max(2, math.ceil(length / ds - 1e-9))
    geo = spline.at_length(np.linspace(0.0, length, n + 1))
    s, param, kappa = geo.s, geo.param, geo.curvature
    for round_ in range(REFINE_ROUNDS + 1):
        caps = _caps(spline, robot, s, param, kappa)
        if robot.a_max is None or round_ == REFINE_ROUNDS:
            break
        # split an interval (in equal parameter steps) where 2 a h exceeds REFINE_RATIO of its smallest cap^2
        h = np.diff(s)
        pieces = np.ceil(2.0 * robot.a_max * h / np.maximum(REFINE_RATIO * caps.interval_min, 1e-300))
        pieces = np.clip(pieces, 1, np.maximum(1, np.floor(h / (REFINE_MIN_STEP * length)))).astype(int)
        pieces = np.minimum(pieces, REFINE_MAX_SPLIT)
        if (pieces <= 1).all():
            break
        start = np.repeat(np.cumsum(pieces) - pieces, pieces)
        j = np.arange(int(pieces.sum())) - start
        param = np.append(np.repeat(param[:-1], pieces) + np.repeat(np.diff(param) / pieces, pieces) * j, param[-1])
        s = spline.length_at_param(param)
        s[-1] = length
        kappa = spline.curvature(param)
    return _Grid(s, param, kappa, caps)


def _check_ends(cap: FloatArray, robot: RobotModel) -> None:
    for name, i in (("start_speed", 0), ("end_speed", -1)):
        speed = getattr(robot, name)
        if speed > cap[i] * (1.0 + 1e-12):
            raise MotionError(
                f"robot {name} {speed:g} m/s is above what the limits allow where the path "
                f"{'starts' if i == 0 else 'ends'} ({cap[i]:.4g} m/s): no motion can meet them"
            )


def _times(s: FloatArray, v: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Accelerations per interval and times at the grid points for ``v^2`` linear in ``s``."""
    ds = np.diff(s)
    vsum = v[1:] + v[:-1]
    if (vsum <= 0).any():
        where = float(s[int(np.argmax(vsum <= 0))])
        raise MotionError(f"the limits allow no speed near s = {where:.4g} m: the robot cannot move on")
    a = (v[1:] ** 2 - v[:-1] ** 2) / (2.0 * ds)
    t = np.concatenate([[0.0], np.cumsum(2.0 * ds / vsum)])
    return a, t


def velocity_profile(spline: PathSpline, robot: RobotModel, *, ds: float = 0.005) -> VelocityProfile:
    """The time-optimal speed along ``spline`` under every limit of ``robot``.

    Parameters
    ----------
    spline : PathSpline
    robot : RobotModel
    ds : float, metres
        Arc-length grid step: equal steps ``length / ceil(length / ds)``,
        split further (in equal parameter steps) where the robot is slow
        (where ``2 a_max h`` exceeds 5 % of the smallest ``cap^2`` of an
        interval). The profile keeps every
        limit between grid points too, so finer grids are faster, towards
        the continuous optimum.

    Returns
    -------
    VelocityProfile
        By the forward-backward pass; by TOPP-RA when ``robot`` has a
        speed-dependent limit (``alpha_max``, ``wheel_a_max``).

    Raises
    ------
    MotionError
        When no motion can meet the limits (an end speed above the cap there)
        or the path has zero length; :class:`~splinepath.errors.TurnTooTight`
        when the path turns tighter than ``min_turn_radius``.
    """
    _v_max(robot)
    if robot.speed_dependent:
        return toppra_profile(spline, robot, ds=ds)
    g = _grid(spline, robot, ds)
    _check_ends(np.sqrt(np.maximum(g.caps.a, g.caps.b)), robot)
    x, x_cap = _profile_x(g.caps, g.s, robot)
    v = np.sqrt(np.maximum(x, 0.0))
    a, t = _times(g.s, v)
    return VelocityProfile(g.s, g.param, v, a, t, np.sqrt(x_cap), g.curvature, ProfileMethod.FORWARD_BACKWARD)


def toppra_constraints(spline: PathSpline, robot: RobotModel, *, speed_cap_of_param: FloatArray | None = None) -> list[object]:
    """toppra constraints equivalent to ``robot``'s limits on ``spline``'s own parameter.

    With ``u = dds``, ``x = ds^2`` in the spline parameter and ``c' = dc/dparam``:

    * the speed caps become ``x <= cap^2 / |c'|^2`` (an ``xbound``);
    * ``a_t = |c'| u + (c'.c''/|c'|) x``;
    * the yaw rate is ``w sqrt(x)`` with ``w = (c' x c'') / |c'|^2``, so
      ``alpha = w u + w' x``;
    * a wheel's speed is ``(|c'| -+ w b/2) sqrt(x)``, its acceleration
      ``(|c'| -+ w b/2) u + (c'.c''/|c'| -+ w' b/2) x``;

    each a row ``a u + b x`` of a canonical linear constraint bounded by
    ``[-limit, limit]``: exact, not the per-axis boxes of toppra's joint
    constraints. The caps hold at the gridpoints (collocation), the
    acceleration rows at both ends of every interval (toppra's
    interpolation scheme).

    Parameters
    ----------
    speed_cap_of_param : ndarray, shape (N,), optional
        The cap (m/s) at the gridpoints the constraints will be evaluated on;
        default, from the curvature there.
    """
    from toppra.constraint import DiscretizationType, LinearConstraint
    from toppra.constraint.linear_constraint import canlinear_colloc_to_interpolate

    class _SpeedCaps(LinearConstraint):  # type: ignore[misc]
        """``x <= cap^2 / |c'|^2`` at the gridpoints."""

        def __init__(self) -> None:
            super().__init__()
            self.discretization_type = DiscretizationType.Collocation

        def compute_constraint_params(self, path: PathSpline, gridpoints: FloatArray, *args: object, **kwargs: object) -> tuple[object, ...]:
            d1, d2 = path(gridpoints, 1), path(gridpoints, 2)
            sp = np.hypot(d1[:, 0], d1[:, 1])
            if speed_cap_of_param is not None and len(speed_cap_of_param) == len(gridpoints):
                cap = np.asarray(speed_cap_of_param, dtype=float)
            else:
                cross12 = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
                cap = speed_cap(cross12 / sp**3, robot)
            xbound = np.c_[np.zeros(len(gridpoints)), (cap / sp) ** 2]
            return None, None, None, None, None, None, xbound

    class _Accelerations(LinearConstraint):  # type: ignore[misc]
        """``|a u + b x| <= limit`` rows, at both ends of every interval (toppra's interpolation scheme)."""

        def __init__(self) -> None:
            super().__init__()
            self.discretization_type = DiscretizationType.Interpolation
            self.identical = True

        def compute_constraint_params(self, path: PathSpline, gridpoints: FloatArray, *args: object, **kwargs: object) -> tuple[object, ...]:
            d1, d2, d3 = path(gridpoints, 1), path(gridpoints, 2), path(gridpoints, 3)
            sp = np.hypot(d1[:, 0], d1[:, 1])
            dot = (d1 * d2).sum(axis=1)
            cross12 = d1[:, 0] * d2[:, 1] - d1[:, 1] * d2[:, 0]
            cross13 = d1[:, 0] * d3[:, 1] - d1[:, 1] * d3[:, 0]
            w = cross12 / sp**2
            dw = cross13 / sp**2 - 2.0 * cross12 * dot / sp**4
            dsp = dot / sp
            rows_a: list[FloatArray] = []
            rows_b: list[FloatArray] = []
            limits: list[float] = []
            if robot.a_max is not None:
                rows_a.append(sp)
                rows_b.append(dsp)
                limits.append(robot.a_max)
            if robot.alpha_max is not None:
                rows_a.append(w)
                rows_b.append(dw)
                limits.append(robot.alpha_max)
            if robot.wheel_a_max is not None and robot.track_width is not None:
                half = 0.5 * robot.track_width
                for sign in (-1.0, 1.0):
                    rows_a.append(sp + sign * half * w)
                    rows_b.append(dsp + sign * half * dw)
                    limits.append(robot.wheel_a_max)
            m = len(rows_a)
            a = np.stack(rows_a, axis=1)
            b = np.stack(rows_b, axis=1)
            g = np.array(limits * 2)
            f = np.vstack([np.eye(m), -np.eye(m)])
            out: tuple[object, ...] = canlinear_colloc_to_interpolate(
                a, b, np.zeros_like(a), f, g, None, None, gridpoints, identical=True
            )
            return out

    constraints: list[object] = [_SpeedCaps()]
    if robot.a_max is not None or robot.alpha_max is not None or robot.wheel_a_max is not None:
        constraints.append(_Accelerations())
    return constraints


def toppra_profile(spline: PathSpline, robot: RobotModel, *, ds: float = 0.005) -> VelocityProfile:
    """The time-optimal profile by TOPP-RA (toppra) on the same grid and caps as :func:`velocity_profile`.

    toppra works on ``spline`` as it is (its own parameter), with the exact
    constraints of :func:`toppra_constraints`; its speeds are mapped back to
    arc length. Needs the optional ``toppra`` package (``pip install
    'splinepath[motion]'``).
    """
    try:
        import toppra
    except ImportError:
        raise MotionError(
            "alpha_max and wheel_a_max depend on the speed and need TOPP-RA: pip install 'splinepath[motion]' (toppra)"
        ) from None
    g = _grid(spline, robot, ds)
    s, param, kappa = g.s, g.param, g.curvature
    _check_ends(np.sqrt(np.maximum(g.caps.a, g.caps.b)), robot)
    cap = np.sqrt(_profile_x(g.caps, s, dataclasses.replace(robot, alpha_max=None, wheel_a_max=None))[1])
    param = param.copy()
    param[0], param[-1] = 0.0, spline.duration
    speed = np.hypot(*spline(param, 1).T)
    algo = toppra.algorithm.TOPPRA(
        toppra_constraints(spline, robot, speed_cap_of_param=cap), spline, gridpoints=param, solver_wrapper="seidel"
    )
    sd_start = robot.start_speed / speed[0]
    sd_end = robot.end_speed / speed[-1]
    _, sd, _ = algo.compute_parameterization(sd_start, sd_end)
    if sd is None:
        raise MotionError(f"TOPP-RA found no motion that meets the limits ({algo.problem_data.return_code.value})")
    v = np.asarray(sd, dtype=float) * speed
    a, t = _times(s, v)
    return VelocityProfile(s, param, v, a, t, cap, kappa, ProfileMethod.TOPPRA)
