"""Drive energy of a trajectory: a documented, deliberately simple model.

The robot is a point mass ``m`` pushed along its path by its drives against
rolling resistance. On each interval of the velocity profile the tangential
acceleration ``a`` is constant (:class:`~splinepath.motion.profile.VelocityProfile`),
so the tractive force is constant too,

    F = m a + m g C_rr,

and the mechanical work on an interval of length ``ds`` is exactly
``W = F ds``. The drives draw ``W / eta`` from the battery when ``W > 0``;
when ``W < 0`` (braking harder than rolling resistance does) they return
``eta |W|`` with regeneration, nothing without (the brakes take it).

What the model leaves out, on purpose: aerodynamic drag (negligible at
indoor speeds), the extra wheel scrub of turning in place, idle electronics.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .profile import VelocityProfile
from .robot import DriveModel

__all__ = ["G", "DriveModel", "Energy", "drive_energy"]

#: standard gravity, m/s^2
G = 9.80665


@dataclass(frozen=True)
class Energy:
    """What :func:`drive_energy` found, joules.

    Attributes
    ----------
    total : float
        Drawn from the battery, net of what regeneration returned.
    traction : float
        Drawn while the drives push (work / efficiency).
    recovered : float
        Returned by regeneration (0 without it).
    work : float
        Net mechanical work at the wheels.
    """

    total: float
    traction: float
    recovered: float
    work: float


def drive_energy(profile: VelocityProfile, drive: DriveModel) -> Energy:
    """The energy the drives spend on ``profile`` under ``drive`` (see the module's model)."""
    ds = np.diff(profile.s)
    force = drive.mass * (np.asarray(profile.a, dtype=float) + G * drive.rolling_resistance)
    work = force * ds
    push = work[work > 0].sum()
    brake = -work[work < 0].sum()
    traction = float(push / drive.efficiency)
    recovered = float(brake * drive.efficiency) if drive.regeneration else 0.0
    return Energy(total=traction - recovered, traction=traction, recovered=recovered, work=float(work.sum()))
