"""Start-up time of splinepath: import, --help, a warm `plan 3` (whole processes).

    python benchmarks/startup.py [--runs 7] [--importtime]

Each command runs once untimed (so that numba's cache and the OS file cache
are warm), then ``--runs`` times; the median, min and max wall time of the
whole process are printed (targets of issue 15: import <= 0.3 s, --help <=
0.3 s, plan 3 <= 0.8 s). ``--importtime`` adds the modules that dominate the
import of ``plan`` (``python -X importtime``), cumulative milliseconds.
"""

from __future__ import annotations

import argparse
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


def wall_times(cmd: list[str], runs: int) -> list[float]:
    subprocess.run(cmd, capture_output=True, check=False)  # warm-up, not counted
    out = []
    for _ in range(runs):
        t0 = time.perf_counter()
        subprocess.run(cmd, capture_output=True, check=False)
        out.append(time.perf_counter() - t0)
    return out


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


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=7)
    ap.add_argument("--importtime", action="store_true")
    args = ap.parse_args(argv)
    print("| command | median s | min s | max s | target s |")
    print("|---|---|---|---|---|")
    for label, cmd in COMMANDS.items():
        t = wall_times(cmd, args.runs)
        target = TARGETS.get(label)
        print(f"| `{label}` | {statistics.median(t):.3f} | {min(t):.3f} | {max(t):.3f} | "
              f"{'' if target is None else target} |")
    if args.importtime:
        print("\nslowest imports of `splinepath plan 3` (cumulative ms):")
        for us, name in importtime():
            print(f"  {us / 1000:8.1f}  {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
