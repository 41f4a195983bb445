"""The paper's criterion: duration and drive energy of the length-, time-, energy- and weighted-optimal paths.

    python benchmarks/objectives.py [--seeds 3] [--energy-weight 10] [--regeneration] [--csv benchmarks/results/objectives.csv]

Worlds: the six bundled scenarios, and ``--seeds`` seeds (1 ..) of each
generated family in ``--families`` (default branching_corridors,
balls_and_walls, office; :func:`splinepath.world.generate`). Each world is planned
by the certified method (seed 1, a point robot) with each objective:

* ``length``: the default, the shortest certified curve;
* ``time``: the time surrogate under TurtleBot3 Burger limits (0.22 m/s,
  2.84 rad/s);
* ``energy``: the drive-energy surrogate under those limits and the drive of
  ``splinepath reproduce`` (1 kg, C_rr 0.01, 80 % efficient, no regeneration;
  ``--regeneration``: braking returns 80 % of its work);
* ``weighted``: duration + ``--energy-weight`` (s/J) x energy.

Every result is then driven exactly: the time-optimal profile at those
limits (``ds`` = 0.2 mm) gives the duration, :func:`drive_energy` on it the
energy (and the braking part of it: what the brakes took). The turn columns
measure "wider, faster turns": the tightest radius of curvature on the curve
and the slowest speed the profile drives away from the ends. A run counts
only when it is certified (clearance proven on the continuous curve); others
are listed and left out of the medians. ``surrogate error`` is the energy
surrogate on the energy-optimal curve against its exact energy.

Prints Markdown tables (per bundled scenario; medians per world set, relative
to the length objective) and writes every run as CSV.
"""

from __future__ import annotations

import argparse
import csv
import os
import platform
import statistics
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np

from splinepath import SplinepathError, bundled, plan
from splinepath.experiments.reproduce import BURGER_DRIVE
from splinepath.world.generate import generate
from splinepath.motion import trajectory_of
from splinepath.motion.energy import G, DriveModel, drive_energy
from splinepath.motion.robot import TURTLEBOT3_BURGER as TB
from splinepath.world.scenario import Scenario
from splinepath.methods.certified.fit import EnergyTerm, sample_parameters

OBJECTIVES = ("length", "time", "energy", "weighted")
DRIVE = DriveModel(**BURGER_DRIVE)  # type: ignore[arg-type]
#: the profile's grid step, metres: fine enough that its curvature bound between grid points does not
#: slow the robot where the curvature merely changes fast (a 1 mm grid did, once, on balls_and_walls 2)
DS = 0.0002


def _settings(objective: str, weight: float, drive: DriveModel) -> dict[str, Any]:
    if objective == "length":
        return {}
    out: dict[str, Any] = {"objective": objective, "v_max": TB.v_max, "omega_max": TB.omega_max}
    if objective == "weighted":
        out["energy_weight"] = weight
    if objective in ("energy", "weighted"):
        out.update(drive_mass=drive.mass, drive_rolling_resistance=drive.rolling_resistance,
                   drive_efficiency=drive.efficiency, drive_regeneration=drive.regeneration)
    return out


def _surrogate(res: Any, drive: DriveModel) -> float:
    sp = res.spline
    u = sample_parameters(sp.breakpoints, 32)
    term = EnergyTerm(TB.v_max, 0.0, TB.omega_max, drive.mass, drive.rolling_resistance, drive.efficiency,
                      drive.regeneration, 1.0)
    return float(term.terms(sp(u), sp(u, 1), sp(u, 2), 1e-9, res.metrics.length / u.size)[0])


def run_one(world: str, group: str, sc: Scenario, objective: str, weight: float,
            drive: DriveModel = DRIVE) -> dict[str, Any]:
    row: dict[str, Any] = {"world": world, "group": group, "objective": objective}
    t0 = time.perf_counter()
    try:
        res = plan(sc, seed=1, **_settings(objective, weight, drive))
    except SplinepathError as exc:
        return {**row, "status": type(exc).__name__, "certified": False}
    row["plan_s"] = time.perf_counter() - t0
    row["status"] = res.status.value
    row["certified"] = res.certified
    traj = trajectory_of(res, TB, ds=DS)
    prof = traj.profile
    energy = drive_energy(prof, drive)
    # braking work at the wheels: where the drives' work is negative
    work = drive.mass * (prof.a + G * drive.rolling_resistance) * np.diff(prof.s)
    inner = (prof.s > 0.02 * prof.length) & (prof.s < 0.98 * prof.length)
    row.update(
        duration_s=traj.duration,
        energy_j=energy.total,
        braked_j=float(-work[work < 0].sum()),
        length_m=res.metrics.length,
        tightest_radius_m=1.0 / max(float(np.abs(prof.curvature).max()), 1e-300),
        slowest_speed=float(prof.v[inner].min()) if inner.any() else float("nan"),
    )
    if objective == "energy":
        row["surrogate_error"] = _surrogate(res, drive) / energy.total - 1.0
    return row


def worlds(seeds: int, families: list[str]) -> list[tuple[str, str, Scenario]]:
    out = [(bundled(n).name, "bundled six", bundled(n)) for n in range(1, 7)]
    for fam in families:
        for seed in range(1, seeds + 1):
            out.append((f"{fam} {seed}", fam, generate(fam, seed=seed)))
    return out


def _median(values: list[float]) -> float:
    return statistics.median(values) if values else float("nan")


def summary(rows: list[dict[str, Any]]) -> str:
    """Medians per group of each objective's duration and energy over the length objective's,
    on the worlds where all four are certified."""
    by = {(r["world"], r["objective"]): r for r in rows}
    groups = list(dict.fromkeys(r["group"] for r in rows))
    lines = ["| worlds | n | objective | duration / length-optimal | energy / length-optimal | braked, J "
             "| tightest radius, mm | slowest speed, m/s |", "|---|---|---|---|---|---|---|---|"]
    for g in groups:
        names = list(dict.fromkeys(r["world"] for r in rows if r["group"] == g))
        full = [w for w in names if all(by.get((w, o), {}).get("certified") for o in OBJECTIVES)]
        for o in OBJECTIVES:
            rel_t = [by[(w, o)]["duration_s"] / by[(w, "length")]["duration_s"] for w in full]
            rel_e = [by[(w, o)]["energy_j"] / by[(w, "length")]["energy_j"] for w in full]
            lines.append(
                f"| {g} | {len(full)}/{len(names)} | {o} | {_median(rel_t):.3f} | {_median(rel_e):.3f} "
                f"| {_median([by[(w, o)]['braked_j'] for w in full]):.4f} "
                f"| {1e3 * _median([by[(w, o)]['tightest_radius_m'] for w in full]):.1f} "
                f"| {_median([by[(w, o)]['slowest_speed'] for w in full]):.3f} |"
            )
    return "\n".join(lines)


def per_world(rows: list[dict[str, Any]], group: str) -> str:
    by = {(r["world"], r["objective"]): r for r in rows}
    names = list(dict.fromkeys(r["world"] for r in rows if r["group"] == group))
    head = "| world | " + " | ".join(f"{o}: duration, s | energy, J" for o in OBJECTIVES) + " | certified |"
    lines = [head, "|" + "---|" * (2 + 2 * len(OBJECTIVES))]
    for w in names:
        cells, ok = [], []
        for o in OBJECTIVES:
            r = by.get((w, o), {})
            if "duration_s" in r:
                cells += [f"{r['duration_s']:.3f}", f"{r['energy_j']:.4f}"]
            else:
                cells += ["-", "-"]
            ok.append("yes" if r.get("certified") else "no")
        lines.append(f"| {w} | " + " | ".join(cells) + f" | {'/'.join(ok)} |")
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--families", nargs="+", default=["branching_corridors", "balls_and_walls", "office"])
    ap.add_argument("--energy-weight", type=float, default=10.0, help="lambda of the weighted objective, s/J")
    ap.add_argument("--regeneration", action="store_true", help="the drive returns braking energy")
    ap.add_argument("--csv", type=Path, default=None,
                    help="default benchmarks/results/objectives.csv (objectives_regen.csv with --regeneration)")
    args = ap.parse_args()
    drive = DriveModel(**{**BURGER_DRIVE, "regeneration": args.regeneration})  # type: ignore[arg-type]
    out = args.csv or Path(f"benchmarks/results/objectives{'_regen' if args.regeneration else ''}.csv")
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], capture_output=True, text=True).stdout.strip()
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"# commit {commit}, {platform.node()} {platform.machine()}, {os.cpu_count()} cores, load {load:.2f}; "
          f"TurtleBot3 limits (v <= {TB.v_max} m/s, omega <= {TB.omega_max} rad/s), drive {drive}, "
          f"lambda {args.energy_weight} s/J")
    rows: list[dict[str, Any]] = []
    t0 = time.perf_counter()
    for name, group, sc in worlds(args.seeds, args.families):
        for o in OBJECTIVES:
            row = run_one(name, group, sc, o, args.energy_weight, drive)
            rows.append(row)
            print(f"#   {name} {o}: {row.get('status')} {row.get('duration_s', float('nan')):.3f} s "
                  f"{row.get('energy_j', float('nan')):.4f} J", flush=True)
    out.parent.mkdir(parents=True, exist_ok=True)
    keys = list(dict.fromkeys(k for r in rows for k in r))
    with out.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=keys)
        w.writeheader()
        w.writerows(rows)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    print(f"# {len(rows)} plans in {time.perf_counter() - t0:.0f} s, load {load:.2f} after\n")
    print(per_world(rows, "bundled six") + "\n")
    print(summary(rows) + "\n")
    errs = [abs(r["surrogate_error"]) for r in rows if "surrogate_error" in r and r.get("certified")]
    if errs:
        print(f"energy surrogate against the exact energy on the energy-optimal curves: median |error| "
              f"{100 * _median(errs):.2f} %, max {100 * max(errs):.2f} % ({len(errs)} curves)")
    bad = [f"{r['world']} {r['objective']}: {r['status']}" for r in rows if not r.get("certified")]
    if bad:
        print("not certified (left out of the medians): " + "; ".join(bad))


if __name__ == "__main__":
    main()
