"""Big worlds (issue 24, "Scale"): ``splinepath.plan`` cold on 10 000 / 30 000 random rectangles and 100 000 tiny squares.

    python benchmarks/big_worlds.py                       # the three worlds, each in a fresh process
    python benchmarks/big_worlds.py --worlds rects-10000  # one of them
    python benchmarks/big_worlds.py --profile rects-30000 # cProfile of one plan (top 30 by cumulative time)

Worlds:

* ``rects-N``: N random rectangles in a 10 m square covering 12 % of it
  (:func:`scale.random_world`, seed 0), start and goal near opposite corners;
* ``squares-N``: N squares of side 5e-4 m spread uniformly in a unit square
  (seed 0; 2.5 % covered at N = 100 000, so they seldom overlap), start
  (0.005, 0.005) and goal (0.995, 0.995), the squares within 5 mm of either removed.

Each world is planned by ``splinepath.plan(sc, seed=0)`` (the default
certified method) in a new interpreter, after imports and warm-up plans of a
bundled scenario and of a small world of the same kind (:func:`warm_world`: so
numba's compilation, the loading of its cached kernels and scipy's imports are
not counted; ``--first-in-process`` leaves the second out), capped at
``--cap-s`` seconds of CPU and ``--cap-gb`` of address space
(``resource.setrlimit``) so the machine survives. It prints the stages'
times (``result.timings_s``), the length, whether certified, and the
process's peak resident set (VmHWM) and the plan's own peak of Python
allocations (tracemalloc, numpy's arrays included; only with ``--tracemalloc``,
which slows the plan).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

WORLDS = ("rects-10000", "rects-30000", "squares-100000")


def tiny_squares(n: int, *, side: float = 5e-4, seed: int = 0):  # type: ignore[no-untyped-def]
    """``n`` squares of side ``side`` uniformly in the unit square, ends near opposite corners."""
    from splinepath.world.scenario import Rectangle, Scenario

    rng = np.random.default_rng(seed)
    xy = rng.uniform(0.0, 1.0 - side, (n, 2))
    c = xy + side / 2
    keep = (np.hypot(*(c - 0.005).T) > 0.005) & (np.hypot(*(c - 0.995).T) > 0.005)
    rects = tuple(Rectangle(float(x), float(y), float(x + side), float(y + side)) for x, y in xy[keep])
    return Scenario((0.0, 0.0, 1.0, 1.0), (0.005, 0.005), (0.995, 0.995), rects, name=f"squares-{n}")


def make_world(name: str):  # type: ignore[no-untyped-def]
    kind, count = name.rsplit("-", 1)
    n = int(count)
    if kind == "rects":
        from scale import random_world

        return random_world(n, 10.0, seed=0, coverage=0.12)
    if kind == "squares":
        return tiny_squares(n)
    raise SystemExit(f"unknown world {name!r}; choose rects-N or squares-N")


def vm_hwm_mb() -> float:
    for line in open("/proc/self/status"):
        if line.startswith("VmHWM"):
            return int(line.split()[1]) / 1024
    return float("nan")


def warm_world(name: str) -> str:
    """A small world of ``name``'s kind (a tenth of its obstacles, 10 to 1 000), planned first so
    that the kernels ``name`` runs are loaded (the same code paths: shells, occluders, free cells)."""
    kind, count = name.rsplit("-", 1)
    return f"{kind}-{min(max(int(count) // 10, 10), 1000)}"


def child(name: str, cap_s: float, cap_gb: float, trace: bool, profile: bool, first_in_process: bool = False) -> None:
    """Plan ``name`` once in this process (after the warm-up plans) and print one JSON line."""
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (int(cap_gb * 2**30), int(cap_gb * 2**30)))
    resource.setrlimit(resource.RLIMIT_CPU, (int(cap_s), int(cap_s) + 5))
    from threadpoolctl import threadpool_limits

    threadpool_limits(limits=1)
    import splinepath as sp

    # numba's kernels compiled and loaded from its cache, scipy's modules imported: what follows is
    # the world's own cost (a process's first plan of a large world pays ~0.1-0.5 s more, once)
    sp.plan(sp.bundled("3"), seed=0)
    if not first_in_process:
        sp.plan(make_world(warm_world(name)), seed=0)
    t0 = time.perf_counter()
    sc = make_world(name)
    t_make = time.perf_counter() - t0
    base_mb = vm_hwm_mb()
    if profile:
        import cProfile
        import pstats

        pr = cProfile.Profile()
        pr.enable()
        r = sp.plan(sc, seed=0)
        pr.disable()
        pstats.Stats(pr, stream=sys.stderr).sort_stats("cumulative").print_stats(40)
        pstats.Stats(pr, stream=sys.stderr).sort_stats("tottime").print_stats(25)
    else:
        if trace:
            import tracemalloc

            tracemalloc.start()
        t0 = time.perf_counter()
        r = sp.plan(sc, seed=0)
        wall = time.perf_counter() - t0
    peak_py = float("nan")
    if trace and not profile:
        import tracemalloc

        peak_py = tracemalloc.get_traced_memory()[1] / 2**20
    out = {"world": name, "obstacles": len(sc.obstacles), "make_s": t_make,
           "timings_s": {k: round(v, 4) for k, v in r.timings_s.items()},
           "length": r.metrics.length, "certified": bool(r.certified), "status": r.status.value,
           "hwm_before_mb": base_mb, "hwm_mb": vm_hwm_mb(), "python_peak_mb": peak_py}
    print(json.dumps(out))


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--worlds", default=",".join(WORLDS))
    ap.add_argument("--cap-s", type=float, default=300.0, help="CPU seconds per run")
    ap.add_argument("--cap-gb", type=float, default=8.0, help="address space per run, GB")
    ap.add_argument("--tracemalloc", action="store_true", help="also the plan's peak of Python allocations")
    ap.add_argument("--profile", metavar="WORLD", help="cProfile one plan of WORLD (to stderr)")
    ap.add_argument("--first-in-process", action="store_true",
                    help="no warm-up on a small world of the kind: the plan also loads its kernels and imports")
    ap.add_argument("--child", metavar="WORLD", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        child(args.child, args.cap_s, args.cap_gb, args.tracemalloc, bool(args.profile), args.first_in_process)
        return 0
    names = [args.profile] if args.profile else args.worlds.split(",")
    for name in names:
        cmd = [sys.executable, __file__, "--child", name, "--cap-s", str(args.cap_s), "--cap-gb", str(args.cap_gb)]
        if args.tracemalloc:
            cmd.append("--tracemalloc")
        if args.first_in_process:
            cmd.append("--first-in-process")
        if args.profile:
            cmd += ["--profile", name]
        t0 = time.perf_counter()
        p = subprocess.run(cmd, capture_output=not args.profile, text=True)
        wall = time.perf_counter() - t0
        if p.returncode != 0:
            tail = (p.stderr or "").strip().splitlines()[-1:] if p.stderr else []
            print(f"{name}: failed (exit {p.returncode}, {wall:.0f} s): {' '.join(tail)}")
            continue
        if args.profile:
            continue
        row = json.loads(p.stdout.strip().splitlines()[-1])
        t = row["timings_s"]
        stages = " ".join(f"{k}={v:.3f}" for k, v in t.items() if k != "total")
        print(f"{name}: {row['obstacles']} obstacles, plan {t['total']:.3f} s ({stages}); "
              f"length {row['length']:.9f}, {row['status']}, certified {row['certified']}; "
              f"peak RSS {row['hwm_mb']:.0f} MB (before the plan {row['hwm_before_mb']:.0f} MB)"
              + (f", Python peak {row['python_peak_mb']:.0f} MB" if row["python_peak_mb"] == row["python_peak_mb"] else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
