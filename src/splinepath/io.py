"""Reading scenarios (JSON, YAML) and writing results (JSON, CSV)."""

from __future__ import annotations

import dataclasses
import json
import os
import stat
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from .errors import ScenarioError
from .scenario import Scenario, bundled, resolve_bundled

if TYPE_CHECKING:
    from .pipeline import PlanResult


def load_scenario_text(text: str, *, fmt: str, default_name: str = "scenario") -> Scenario:
    """Parse a scenario from JSON or YAML text (``fmt`` is ``"json"`` or ``"yaml"``)."""
    try:
        data = json.loads(text) if fmt == "json" else yaml.safe_load(text)
    except (json.JSONDecodeError, yaml.YAMLError) as exc:
        first = str(exc).splitlines()[0] if str(exc) else type(exc).__name__
        raise ScenarioError(f"malformed {fmt.upper()}: {first}") from None
    return Scenario.from_dict(data, default_name=default_name)


def load_scenario(source: str | Path) -> Scenario:
    """Load a scenario from a ``.json``/``.yaml``/``.yml`` file, or a bundled one by name or number."""
    path = Path(source)
    if not path.exists():
        if resolve_bundled(str(source)) is not None:
            return bundled(str(source))
        raise ScenarioError(
            f"no scenario {str(source)!r}: not a file, nor a bundled name or number "
            "(see 'splinepath scenarios')"
        )
    if path.is_dir():
        raise ScenarioError(f"{path} is a folder, not a scenario file")
    if not stat.S_ISREG(os.stat(path).st_mode):  # a FIFO or a device would block or never end
        raise ScenarioError(f"{path} is not a regular file (a pipe or a device?): give a scenario file")
    suffix = path.suffix.lower()
    fmt = "yaml" if suffix in (".yaml", ".yml") else "json"
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ScenarioError(f"cannot read {path}: {exc}") from None
    try:
        return load_scenario_text(text, fmt=fmt, default_name=path.stem)
    except ScenarioError as exc:
        raise ScenarioError(f"{path}: {exc}") from None


def write_json(data: Any, path: str | Path) -> None:
    """Write ``data`` as indented JSON, creating parent folders."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1, allow_nan=False) + "\n", encoding="utf-8")


def _points(a: Any) -> list[list[float]]:
    return [[float(x), float(y)] for x, y in a]


def result_to_dict(result: PlanResult) -> dict[str, Any]:
    """The JSON form of a :class:`~splinepath.pipeline.PlanResult` (the CLI's contract)."""
    cert = result.certificate
    fe = result.front_end
    out: dict[str, Any] = {
        "scenario": result.scenario.name,
        "method": result.method,
        "seed": result.seed,
        "clearance": result.clearance,
        "clearance_shape": result.clearance_shape,
        "status": result.status.value,
        "collision_free": result.collision_free,
        "clearance_model": {
            "radius": result.clearance,
            "shape": result.clearance_shape,
            "rule": (
                "Euclidean distance from every obstacle and the border (a disc robot)"
                if result.clearance_shape == "disc"
                else "rectangles grown into larger rectangles; Euclidean from circles, polygons and the border"
            ),
        },
        "front_end": {
            "planner": fe.planner,
            "path": _points(fe.path),
            "length": fe.length,
            "seed_margin": fe.margin,
            **{k: v for k, v in fe.info.items()},
        },
        "diluted_path": _points(result.diluted_path),
        "knots": _points(result.knots),
        "knot_params": [float(v) for v in result.spline.breakpoints],
        "path": _points(result.path),
        "dense_path": _points(result.dense_path),
        "lengths": result.lengths,
        "cr": result.cr,
        "convergence": [float(v) for v in result.optimization.history],
        "certificate": {
            "status": cert.status.value,
            "required_clearance": cert.required_clearance,
            "min_clearance": cert.min_clearance,
            "min_clearance_lower": cert.min_clearance_lower,
            "witness": None if cert.witness is None else dict(zip(("s", "x", "y"), cert.witness)),
            "n_intervals": cert.n_intervals,
            "tol": cert.tol,
        },
        "metrics": dataclasses.asdict(result.metrics),
        "counts": {"U": len(result.knots), "J": len(result.path)},
        "settings": dataclasses.asdict(result.settings),
        "timings_s": result.timings_s,
    }
    if result.rrt is not None:  # RRT*'s keys only when it ran
        out["rrt_path"] = _points(result.rrt.path)
        out["rrt"] = {
            "status": result.rrt.status.value,
            "iterations": result.rrt.n_iter,
            "nodes": result.rrt.n_nodes,
            "first_solution_iteration": result.rrt.first_solution_iter,
        }
        out["counts"] = {"K": len(result.rrt.path), **out["counts"]}
    return out


def write_result(result: PlanResult, path: str | Path) -> None:
    """Write a plan result as JSON (see :func:`result_to_dict`)."""
    write_json(result_to_dict(result), path)
