"""Write synthetic ROS map_server maps like Nav2's depot and warehouse (PGM + YAML).

    python benchmarks/make_maps.py OUT_DIR [--seed 0]

- ``depot.yaml``: 600 x 300 cells at 0.05 m (30 m x 15 m), like Nav2's depot:
  outer walls, two inner walls with doors, rows of shelves, pillars, an
  unknown (grey) strip outside the walls and a little speckle.
- ``warehouse.yaml``: 1000 x 1700 cells at 0.03 m (30 m x 51 m), like Nav2's
  warehouse: ragged walls (edges jitter by a few cells, as a scanned map's
  do), long ragged racks with aisles, pillars, speckle, unknown margins;
  about 260 000 cells (15 %) are occupied or unknown.

Pixels are map_saver's: 0 occupied, 254 free, 205 unknown (trinary, the
default thresholds). Deterministic for a given seed.
"""

from __future__ import annotations

import argparse
import os

import numpy as np
from numpy.typing import NDArray

OCC, FREE, UNKNOWN = 0, 254, 205
Image = NDArray[np.uint8]


def _walk(rng: np.random.Generator, n: int, rag: int) -> NDArray[np.int64]:
    """A random walk of n steps in {-1, 0, 1}, clipped to [-rag, rag]: the jitter of a ragged edge."""
    if rag == 0:
        return np.zeros(n, dtype=np.int64)
    steps = rng.integers(-1, 2, size=n)
    out = np.empty(n, dtype=np.int64)
    v = 0
    for i, s in enumerate(steps):  # short loops (one per edge cell)
        v = min(rag, max(-rag, v + int(s)))
        out[i] = v
    return out


def block(img: Image, r0: int, r1: int, c0: int, c1: int, rng: np.random.Generator, *, rag: int = 0,
          value: int = OCC) -> None:
    """Fill image rows r0..r1-1, cols c0..c1-1 with ``value``, each edge jittered by up to ``rag`` cells."""
    h, w = img.shape
    rr0, rr1 = max(r0 - rag, 0), min(r1 + rag, h)
    cc0, cc1 = max(c0 - rag, 0), min(c1 + rag, w)
    rows = np.arange(rr0, rr1)[:, None]
    cols = np.arange(cc0, cc1)[None, :]
    top = r0 + _walk(rng, cc1 - cc0, rag)[None, :]
    bot = r1 + _walk(rng, cc1 - cc0, rag)[None, :]
    left = c0 + _walk(rng, rr1 - rr0, rag)[:, None]
    right = c1 + _walk(rng, rr1 - rr0, rag)[:, None]
    mask = (rows >= top) & (rows < bot) & (cols >= left) & (cols < right)
    img[rr0:rr1, cc0:cc1][mask] = value


def speckle(img: Image, rng: np.random.Generator, density: float) -> None:
    """Isolated occupied pixels in free space (sensor noise)."""
    hit = (rng.random(img.shape) < density) & (img == FREE)
    img[hit] = OCC


def depot(rng: np.random.Generator) -> Image:
    h, w = 300, 600
    img = np.full((h, w), FREE, dtype=np.uint8)
    img[:, :] = UNKNOWN
    block(img, 10, 290, 8, 592, rng, value=FREE)
    # Outer walls, 3 cells (15 cm) thick.
    for r0, r1, c0, c1 in ((8, 11, 6, 594), (289, 292, 6, 594), (8, 292, 6, 9), (8, 292, 591, 594)):
        block(img, r0, r1, c0, c1, rng)
    # Two inner walls with doors (1.2 m).
    block(img, 11, 289, 200, 203, rng)
    img[130:154, 200:203] = FREE
    img[250:274, 200:203] = FREE
    block(img, 150, 153, 203, 591, rng)
    img[150:153, 380:404] = FREE
    # Shelves: rows of 8 m x 0.6 m, aisles of 1.8 m.
    for k in range(5):
        r = 30 + 24 * k
        block(img, r, r + 12, 230, 390, rng, rag=1)
        block(img, r, r + 12, 420, 570, rng, rag=1)
    # Pillars in the left hall.
    for r in (60, 120, 180, 240):
        for c in (60, 130):
            block(img, r, r + 8, c, c + 8, rng)
    speckle(img, rng, 0.0005)
    return img


def warehouse(rng: np.random.Generator) -> Image:
    h, w = 1700, 1000
    img = np.full((h, w), UNKNOWN, dtype=np.uint8)
    block(img, 14, 1686, 14, 986, rng, rag=2, value=FREE)
    # Ragged outer walls, about 8 cells (24 cm) thick.
    for r0, r1, c0, c1 in ((10, 18, 10, 990), (1682, 1690, 10, 990), (10, 1690, 10, 18), (10, 1690, 982, 990)):
        block(img, r0, r1, c0, c1, rng, rag=2)
    # A cross wall with three doors, and an office block.
    block(img, 400, 407, 24, 976, rng, rag=2)
    for c in (120, 480, 850):
        img[396:411, c:c + 45] = FREE
    block(img, 24, 400, 500, 506, rng, rag=2)
    img[200:245, 496:510] = FREE
    # Racks: long ragged blocks (0.66 m deep) with 3 m aisles, in three bays.
    for bay_c0, bay_c1 in ((70, 330), (380, 640), (690, 950)):
        for k in range(9):
            r = 470 + 125 * k
            block(img, r, r + 22, bay_c0, bay_c1, rng, rag=2)
    # Pillars between the bays and in the offices.
    for r in range(480, 1650, 160):
        for c in (350, 660):
            block(img, r, r + 12, c, c + 12, rng, rag=1)
    for r in (100, 250):
        for c in (150, 300, 700, 850):
            block(img, r, r + 10, c, c + 10, rng, rag=1)
    speckle(img, rng, 0.002)
    return img


def write_map(folder: str, name: str, img: Image, resolution: float, origin: tuple[float, float]) -> str:
    """Write NAME.pgm (P5) and NAME.yaml; return the YAML's path."""
    h, w = img.shape
    pgm = os.path.join(folder, f"{name}.pgm")
    with open(pgm, "wb") as f:
        f.write(f"P5\n# splinepath benchmarks/make_maps.py\n{w} {h}\n255\n".encode())
        f.write(np.ascontiguousarray(img).tobytes())
    path = os.path.join(folder, f"{name}.yaml")
    with open(path, "w") as f:
        f.write(
            f"image: {name}.pgm\nmode: trinary\nresolution: {resolution}\n"
            f"origin: [{origin[0]}, {origin[1]}, 0.0]\nnegate: 0\n"
            "occupied_thresh: 0.65\nfree_thresh: 0.196\n"
        )
    return path


def make_maps(folder: str, *, seed: int = 0) -> dict[str, str]:
    """Write depot and warehouse into ``folder``; return name -> YAML path."""
    os.makedirs(folder, exist_ok=True)
    rng = np.random.default_rng(seed)
    return {
        "depot": write_map(folder, "depot", depot(rng), 0.05, (-15.0, -7.5)),
        "warehouse": write_map(folder, "warehouse", warehouse(rng), 0.03, (0.0, 0.0)),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out_dir")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    from splinepath.world.maps import load_map

    for name, path in make_maps(args.out_dir, seed=args.seed).items():
        m = load_map(path)
        rows, cols = m.shape
        print(f"{name}: {path}  {cols} x {rows} cells at {m.resolution} m, "
              f"{int(m.occupied.sum())} occupied or unknown ({int(m.unknown.sum())} unknown), "
              f"{len(m.rectangles())} rectangles")


if __name__ == "__main__":
    main()
