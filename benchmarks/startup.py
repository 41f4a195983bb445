"""Start-up time of splinepath: import, --help, a warm `plan 3` (whole processes).

    python benchmarks/startup.py [--runs 7] [--importtime] [--breakdown]

Each command runs once untimed (so that numba's cache and the OS file cache
are warm), then ``--runs`` times; the median, min and max wall time and CPU
time (user + sys) of the whole process are printed (targets of issue 15:
import <= 0.3 s, --help <= 0.3 s, plan 3 <= 0.8 s), with the 1-minute load
average before and after. ``--importtime`` adds the modules that dominate the
import of ``plan`` (``python -X importtime``), cumulative milliseconds.
``--breakdown`` times, in fresh processes, the stages of a warm ``plan 3``
one after the other (median of ``--runs``): the imports it needs, loading
the first kernel from numba's cache, the first plan (which loads the other
kernels it calls) and the same plan again (the planning alone).
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

EXE = str(Path(sys.executable).with_name("splinepath"))
COMMANDS = {
    "import splinepath": [sys.executable, "-c", "import splinepath"],
    "splinepath --help": [EXE, "--help"],
    "splinepath plan 3 --seed 1": [EXE, "plan", "3", "--seed", "1"],
    "import splinepath.pipeline": [sys.executable, "-c", "import splinepath.pipeline"],
}
TARGETS = {"import splinepath": 0.3, "splinepath --help": 0.3, "splinepath plan 3 --seed 1": 0.8}


def times(cmd: list[str], runs: int) -> tuple[list[float], list[float]]:
    """(wall, CPU) seconds of ``runs`` whole-process runs of ``cmd`` after one untimed warm-up."""
    subprocess.run(cmd, capture_output=True, check=False)  # warm-up, not counted
    wall, cpu = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=False)
        wall.append(time.perf_counter() - t0)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return wall, cpu


#: the stages of a warm `splinepath plan 3`, timed one after the other in one process
_STAGES = r"""
import json, time
t = [time.perf_counter()]
import numpy; t.append(time.perf_counter())
import numba; t.append(time.perf_counter())
import typer, typer.main, typer.core
try:
    import typer._adapters  # typer >= 0.2x coerces parameters with pydantic
except ImportError:
    pass
t.append(time.perf_counter())
import splinepath.cli, splinepath.request, splinepath.pipeline, splinepath.io, splinepath.io.summary
t.append(time.perf_counter())
import numpy as np
from splinepath.world.collision import CollisionChecker
from splinepath.pipeline import plan
from splinepath.world.scenario import bundled
sc = bundled(3)
CollisionChecker(sc).points_valid(np.array([[0.5, 0.5]])); t.append(time.perf_counter())
plan(sc, seed=1); t.append(time.perf_counter())
plan(sc, seed=1); t.append(time.perf_counter())
print(json.dumps([b - a for a, b in zip(t, t[1:])]))
"""
STAGE_NAMES = (
    "numpy", "numba", "typer (and pydantic)", "splinepath's modules (a plan needs no scipy.linalg, no planner)",
    "numba runtime + first kernel from the cache", "first plan (loads its other kernels)",
    "the same plan again (planning alone)",
)


def breakdown(runs: int) -> list[tuple[str, float]]:
    """Median seconds of each stage of a warm plan over ``runs`` fresh processes."""
    subprocess.run([sys.executable, "-c", _STAGES], capture_output=True, check=False)  # warm-up
    rows = []
    for _ in range(runs):
        out = subprocess.run([sys.executable, "-c", _STAGES], capture_output=True, text=True, check=True)
        rows.append(json.loads(out.stdout.strip().splitlines()[-1]))
    return [(name, statistics.median(r[i] for r in rows)) for i, name in enumerate(STAGE_NAMES)]


def importtime(top: int = 12) -> list[tuple[int, str]]:
    """(cumulative microseconds, module) of the slowest imports of a plan run."""
    res = subprocess.run([sys.executable, "-X", "importtime", "-m", "splinepath", "plan", "3", "--seed", "1"],
                         capture_output=True, text=True, check=False)
    rows = []
    for line in res.stderr.splitlines():
        if line.startswith("import time:") and "|" in line:
            _, cum, name = (p.strip() for p in line.removeprefix("import time:").split("|"))
            if cum.isdigit():
                rows.append((int(cum), name))
    return sorted(rows, reverse=True)[:top]


def bytecode_cache() -> str:
    """Whether the runs can read splinepath's compiled bytecode (``.pyc``): without it every
    process compiles the ~370 kB of source a plan imports (~0.06 s on the project's machine)."""
    import splinepath

    src = Path(splinepath.__file__).parent
    if sys.pycache_prefix:
        return f"under {sys.pycache_prefix} (PYTHONPYCACHEPREFIX)"
    if any((src / "__pycache__").glob("*.pyc")):
        return "on (.pyc beside the sources)"
    if sys.dont_write_bytecode:
        return "off (PYTHONDONTWRITEBYTECODE is set and no .pyc exists: every run compiles the sources)"
    return "written by the first run"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--importtime", action="store_true")
    ap.add_argument("--breakdown", action="store_true")
    args = ap.parse_args(argv)
    print(f"load average (1 min) before: {os.getloadavg()[0]:.2f}")
    print(f"bytecode cache: {bytecode_cache()}")
    print("| command | wall median s | wall min s | wall max s | CPU median s | target s |")
    print("|---|---|---|---|---|---|")
    for label, cmd in COMMANDS.items():
        wall, cpu = times(cmd, args.runs)
        target = TARGETS.get(label)
        print(f"| `{label}` | {statistics.median(wall):.3f} | {min(wall):.3f} | {max(wall):.3f} | "
              f"{statistics.median(cpu):.3f} | {'' if target is None else target} |")
    if args.importtime:
        print("\nslowest imports of `splinepath plan 3` (cumulative ms):")
        for us, name in importtime():
            print(f"  {us / 1000:8.1f}  {name}")
    if args.breakdown:
        stages = breakdown(args.runs)
        print("\nstages of a warm `plan 3`, one process, median of the runs (s):")
        for name, sec in stages:
            print(f"  {sec:6.3f}  {name}")
        print(f"  {sum(s for _, s in stages[:-1]):6.3f}  total without the second plan")
    print(f"load average (1 min) after: {os.getloadavg()[0]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
