"""Seeded, deterministic world generators: one function per family, one entry point.

=======================  ====  ==========================================================
kind                     size  what it draws (``n`` counts ...)
=======================  ====  ==========================================================
``balls_and_walls``      1     random circles and thin walls, some walls touching a ball
                               (``n``: obstacles)
``narrow_tunnels``       1     parallel thick walls across the domain, each pierced by
                               1-3 narrow tunnels of different widths; one tunnel may be
                               plugged (``n``: walls)
``branching_corridors``  1     a tree of corridors carved out of solid, dead ends
                               included (``n``: corridor segments)
``forest``               10    mixed shapes: circles, rectangles, rotated rectangles,
                               convex and concave polygons (``n``: obstacles)
``maze``                 10    a perfect maze (randomized depth-first search), thin walls
                               (``n``: cells a side)
``office``               10    rooms along a hallway, door gaps, furniture boxes and
                               circles (``n``: rooms)
=======================  ====  ==========================================================

The first three are the paper's families (its conclusions: "randomly set balls
and walls, multiple narrow tunnels, multiple branching corridors").

Every random choice goes through one :func:`numpy.random.default_rng` made
from ``seed`` (or the Generator passed), so a seed gives the same scenario,
obstacle for obstacle (``generate(k, seed=s).to_dict()`` repeats exactly), for
a given numpy version (numpy keeps a Generator's streams stable only within
its compatibility policy, NEP 19).

Start and goal lie far apart (opposite corners or ends) and are valid for
:class:`~splinepath.world.collision.CollisionChecker` at ``clearance`` (checked with
exact distances). Unless ``connected=False``, start and goal are also proven
connected: by a cheap grid test above 300 obstacles, else exactly, with
shapely (see :mod:`~splinepath.world.generate.connectivity`; above
:data:`CONNECTIVITY_LIMIT` obstacles the exact test is not run).

A world that fails is drawn again from the same Generator, deterministically,
at most :data:`MAX_ATTEMPTS` times, then a :class:`~splinepath.errors.ScenarioError`
says why. The structured families (tunnels, corridors, maze, office) are
connected by construction (except a tunnel plugged on request), and checked
all the same.

The package's modules: ``registry`` (:data:`GENERATORS`, :func:`generate`);
the families in ``paper``, ``forests``, ``mazes`` and ``offices``; and what
they share: ``checks`` (parameter checks), ``builders`` (shapes and boxes),
``connectivity`` (the proofs about the ends) and ``drafts`` (the redraw loop).

Examples
--------
>>> from splinepath.world.generate import generate
>>> sc = generate("maze", seed=1, n=6)
>>> sc.name
'maze-seed1'
>>> generate("maze", seed=1, n=6).to_dict() == sc.to_dict()
True
"""

from __future__ import annotations

from .builders import FloatArray as FloatArray  # the type aliases the module had, kept importable
from .checks import Seed as Seed
from .connectivity import CONNECTIVITY_LIMIT, ends_connected
from .drafts import MAX_ATTEMPTS
from .forests import forest
from .mazes import maze
from .offices import office
from .paper import balls_and_walls, branching_corridors, narrow_tunnels
from .registry import GENERATORS, generate

__all__ = [
    "CONNECTIVITY_LIMIT",
    "GENERATORS",
    "MAX_ATTEMPTS",
    "balls_and_walls",
    "branching_corridors",
    "ends_connected",
    "forest",
    "generate",
    "maze",
    "narrow_tunnels",
    "office",
]
