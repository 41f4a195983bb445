"""The house stays clean: no import circle, no import back up a floor, a bounded number of floors.

Every import counts, wherever it stands: at the top of a module, inside a
function (imported on first use) or under ``TYPE_CHECKING`` (for the types
only). Three views of the import graph must each be free of circles:

* the modules themselves;
* the package's rooms: each folder directly under ``src/splinepath`` as one
  room, each module there as its own (the floors of the folder tree);
* inside every folder, its own files and sub-folders.

In a graph without circles every import runs down to a lower floor, so
"no import back up a floor" is the same rule; the test also names the
arrow, which a circle makes run back up, when it fails.
"""

from __future__ import annotations

import ast
import pathlib
from collections.abc import Iterable, Mapping

ROOT = pathlib.Path(__file__).resolve().parents[1] / "src" / "splinepath"
PACKAGE = "splinepath"

#: the most floors the package's rooms may stand on, and the most modules directly under it
MAX_FLOORS = 12
MAX_TOP_MODULES = 12
#: no source file is longer than this
MAX_LINES = 800


def _module_name(path: pathlib.Path) -> tuple[str, bool]:
    rel = path.relative_to(ROOT.parent).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__":
        return ".".join(parts[:-1]), True
    return ".".join(parts), False


def modules() -> dict[str, pathlib.Path]:
    """Dotted name -> file, for every module of the package."""
    out = {}
    for path in sorted(ROOT.rglob("*.py")):
        if "__pycache__" in path.parts:
            continue
        out[_module_name(path)[0]] = path
    return out


def import_graph() -> dict[str, set[str]]:
    """Module -> the package's modules it imports (anywhere in its source)."""
    mods = modules()
    graph: dict[str, set[str]] = {m: set() for m in mods}
    for name, path in mods.items():
        is_pkg = path.name == "__init__.py"
        package = name if is_pkg else name.rpartition(".")[0]
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            targets: list[str] = []
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names if a.name.split(".")[0] == PACKAGE]
            elif isinstance(node, ast.ImportFrom):
                if node.level:
                    parts = package.split(".")
                    base = ".".join(parts[: len(parts) - node.level + 1])
                    base = f"{base}.{node.module}" if node.module else base
                else:
                    base = node.module or ""
                if base.split(".")[0] != PACKAGE:
                    continue
                subs = [f"{base}.{a.name}" for a in node.names if f"{base}.{a.name}" in mods]
                targets = subs if len(subs) == len(node.names) else [base, *subs]
            for t in targets:
                while t not in mods and "." in t:
                    t = t.rpartition(".")[0]
                if t in mods and t != name:
                    graph[name].add(t)
    return graph


def rooms(graph: Mapping[str, set[str]], folder: str) -> dict[str, set[str]]:
    """The graph between the direct children (files and folders) of ``folder``: a child's imports are
    its modules' imports of modules under another child of the same folder."""
    prefix = folder + "."

    def child(m: str) -> str | None:
        if not m.startswith(prefix):
            return None
        return prefix + m[len(prefix):].split(".")[0]

    out: dict[str, set[str]] = {}
    for m, deps in graph.items():
        c = child(m)
        if c is None:
            continue
        out.setdefault(c, set())
        for d in deps:
            cd = child(d)
            if cd is not None and cd != c:
                out[c].add(cd)
    return out


def circles(graph: Mapping[str, Iterable[str]]) -> list[list[str]]:
    """The strongly connected parts of more than one node (Tarjan), each sorted."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []
    counter = [0]

    def visit(v: str) -> None:
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while True:
                w = stack.pop()
                on.discard(w)
                part.append(w)
                if w == v:
                    break
            if len(part) > 1:
                found.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def floors(graph: Mapping[str, Iterable[str]]) -> dict[str, int]:
    """Each node's floor in a graph without circles: 1 + the highest floor it imports (1: imports none)."""
    memo: dict[str, int] = {}

    def floor(v: str) -> int:
        if v not in memo:
            memo[v] = 0  # guards against a circle (the test of circles reports it)
            memo[v] = 1 + max((floor(w) for w in graph.get(v, ())), default=0)
        return memo[v]

    for v in graph:
        floor(v)
    return memo


def folders() -> list[str]:
    return sorted({_module_name(p)[0] for p in ROOT.rglob("__init__.py") if "__pycache__" not in p.parts})


def test_no_module_imports_itself_round_a_circle() -> None:
    assert circles(import_graph()) == []


def test_no_circle_between_the_rooms_of_any_folder() -> None:
    graph = import_graph()
    bad = {folder: found for folder in folders() if (found := circles(rooms(graph, folder)))}
    assert bad == {}


def test_every_import_runs_down_a_floor_of_the_package() -> None:
    top = rooms(import_graph(), PACKAGE)
    level = floors(top)
    up = sorted(f"{a} -> {b}" for a, deps in top.items() for b in deps if level[b] >= level[a])
    assert up == []
    assert max(level.values()) <= MAX_FLOORS, sorted(level.items(), key=lambda kv: -kv[1])


def test_few_modules_stand_directly_in_the_package() -> None:
    top = sorted(p.name for p in ROOT.glob("*.py"))
    assert len(top) <= MAX_TOP_MODULES, top


def test_no_source_file_is_too_long() -> None:
    long = {str(p.relative_to(ROOT)): n for p in ROOT.rglob("*.py")
            if (n := len(p.read_text(encoding="utf-8").splitlines())) > MAX_LINES}
    assert long == {}


def test_the_checks_see_a_circle_and_an_arrow_back_up() -> None:
    """The rules above can fail: a planted circle and an upward arrow are found."""
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert circles(graph) == [["a", "b", "c"]]
    chain = {"low": set(), "high": {"low"}}
    level = floors(chain)
    assert level == {"low": 1, "high": 2}
    nested = {"p.x.m": {"p.y.n"}, "p.y.n": {"p.x.k"}, "p.x.k": set()}
    assert circles(rooms(nested, "p")) == [["p.x", "p.y"]]
