"""The world generators: one figure of every family, and how long large worlds take to make.

    python benchmarks/generators.py                       # figure + timings
    python benchmarks/generators.py --figure docs/generators.png --seed 0
    python benchmarks/generators.py --no-figure --sizes 1000,10000 --repeat 5

Timings are wall-clock medians over ``--repeat`` runs in this process (warm:
the first run is not counted), each a full ``generate`` call: drawing, exact
start/goal checks, the connectivity proof and building the Scenario.
"""

from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from splinepath import shortest_path
from splinepath.errors import NoPathFound
from splinepath.world.generate import GENERATORS, generate
from splinepath.io.plotting import new_figure, plot_scenario, save_figure


def draw_figure(path: Path, seed: int) -> None:
    fig, axes = new_figure(2, 3, panel_size=4.6)
    for ax, kind in zip(axes, GENERATORS):
        sc = generate(kind, seed=seed)
        plot_scenario(sc, ax, title=f"{kind}\n(seed {seed}, {len(sc.obstacles)} obstacles)")
        try:  # circles as 16-gons keep the visibility graph small; the drawing only
            best = shortest_path(sc)
        except NoPathFound:
            continue
        ax.plot(best.path[:, 0], best.path[:, 1], "-", color="tab:blue", lw=1.4, label="shortest path")
    axes[0].legend(loc="lower right", fontsize=7)
    save_figure(fig, path)
    print(f"wrote {path}")


def time_sizes(sizes: list[int], repeat: int, clearance: float) -> None:
    print("| kind | n | obstacles | time, s (median) | description tail |")
    print("|---|---|---|---|---|")
    for kind in ("forest", "balls_and_walls"):
        for n in sizes:
            side = 10.0 if kind == "forest" else 1.0
            c = clearance * side
            generate(kind, seed=0, n=n, clearance=c)  # warm
            times = []
            for seed in range(1, repeat + 1):
                t = time.perf_counter()
                sc = generate(kind, seed=seed, n=n, clearance=c)
                times.append(time.perf_counter() - t)
            tail = sc.description.split(": ", 1)[1]
            print(f"| {kind} | {n} | {len(sc.obstacles)} | {statistics.median(times):.3f} | {tail} |")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--figure", type=Path, default=Path("docs/generators.png"))
    ap.add_argument("--no-figure", action="store_true")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--sizes", default="1000,10000")
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--clearance", type=float, default=0.0, help="as a fraction of the domain's side")
    args = ap.parse_args(argv)
    if not args.no_figure:
        draw_figure(args.figure, args.seed)
    time_sizes([int(s) for s in args.sizes.split(",") if s], args.repeat, args.clearance)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
