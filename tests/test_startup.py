"""Start-up (issue 15): what a plan imports, and how its kernels come from numba's cache.

Speed figures are in benchmarks/startup.py; these tests hold the mechanisms.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path


def _run(code: str, **env: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, timeout=300, env={**os.environ, **env}
    )


def test_the_plan_path_imports_no_scipy_interpolate_matplotlib_or_shapely() -> None:
    # nor, until a fit or a shortcut runs, scipy.optimize (0.3 s) and scipy.sparse; nor, for a
    # spline, scipy.linalg (0.1 s: the spline solves its tridiagonal system itself); nor the
    # planners of the registry (the default front-end is none of them), nor, without a robot,
    # the trajectory's modules
    code = (
        "import sys\n"
        "import numpy as np\n"
        "import splinepath.cli, splinepath.pipeline, splinepath.request, splinepath.io.summary, splinepath.io\n"
        "from splinepath.curves.spline import PathSpline, basis_matrix, heading_tangent\n"
        "k = np.array([[0.0, 0.0], [1.0, 0.5], [2.0, 0.0]])\n"
        "sp = PathSpline(k, start_tangent=heading_tangent(0.3))\n"
        "sp(np.linspace(0, sp.duration, 9), 2); sp.dense(max_gap=0.1, max_sag=1e-3)\n"
        "basis_matrix(sp.breakpoints, np.linspace(0, sp.duration, 9), 1, clamped=(True, False))\n"
        "bad = [m for m in ('scipy.interpolate', 'matplotlib', 'shapely', 'scipy.optimize', 'scipy.sparse',\n"
        "                   'scipy.linalg', 'splinepath.planners.sampling',\n"
        "                   'splinepath.planners.grid', 'splinepath.planners.optimizing', 'splinepath.planners.peers',\n"
        "                   'splinepath.motion.profile', 'splinepath.motion.export') if m in sys.modules]\n"
        "assert not bad, bad\n"
    )
    out = _run(code)
    assert out.returncode == 0, out.stderr


#: loads a small kernel (compiling and caching it the first time), checks it against numpy, and
#: prints whether it came from the cache and whether numba refreshed its registries
_KERNEL = (
    "import sys\n"
    "import numpy as np\n"
    "from splinepath.curves.cubic import _natural_moments, natural_moments\n"
    "t = np.cumsum(np.full((3, 6), 0.2), axis=1)\n"
    "y = np.random.default_rng(0).uniform(0, 1, (3, 6, 2))\n"
    "m = natural_moments(t, y)\n"
    "for s in range(3):\n"
    "    h = np.diff(t[s]); a = np.zeros((6, 6)); r = np.zeros((6, 2)); a[0, 0] = a[5, 5] = 1\n"
    "    for i in range(1, 5):\n"
    "        a[i, i - 1:i + 2] = h[i - 1], 2 * (h[i - 1] + h[i]), h[i]\n"
    "        r[i] = 6 * ((y[s, i + 1] - y[s, i]) / h[i] - (y[s, i] - y[s, i - 1]) / h[i - 1])\n"
    "    assert np.allclose(m[s], np.linalg.solve(a, r), rtol=0, atol=1e-12)\n"
    "hits = sum(_natural_moments.stats.cache_hits.values())\n"
    "print(hits, 'numba.np.random.generator_methods' in sys.modules)\n"
)


def test_cached_kernels_load_without_numba_refreshing_its_registries(tmp_path: Path) -> None:
    cache = str(tmp_path / "numba-cache")
    first = _run(_KERNEL, NUMBA_CACHE_DIR=cache)  # an empty cache: compiles, and saves it there
    assert first.returncode == 0, first.stderr
    assert first.stdout.split() == ["0", "True"]  # compiling refreshes numba's registries
    lean = _run(_KERNEL, NUMBA_CACHE_DIR=cache)
    assert lean.returncode == 0, lean.stderr
    assert lean.stdout.split() == ["1", "False"]  # from the cache, and numba's registries untouched
    full = _run(_KERNEL, NUMBA_CACHE_DIR=cache, SPLINEPATH_LEAN_NUMBA_CACHE="0")  # numba's own loading
    assert full.returncode == 0, full.stderr
    assert full.stdout.split() == ["1", "True"]


def test_other_packages_kernels_load_as_numba_loads_them(tmp_path: Path) -> None:
    (tmp_path / "foreign.py").write_text(
        "import numba\n\n@numba.njit(cache=True)\ndef twice(x):\n    return 2.0 * x\n", encoding="utf-8"
    )
    code = (
        "import sys\n"
        f"sys.path.insert(0, {str(tmp_path)!r})\n"
        "import splinepath._jit as jit\n"
        "import foreign\n"
        "assert jit.LEAN_CACHE and foreign.twice(1.5) == 3.0\n"
        "print(sum(foreign.twice.stats.cache_hits.values()), 'numba.np.random.generator_methods' in sys.modules)\n"
    )
    assert _run(code).returncode == 0
    again = _run(code)
    assert again.returncode == 0, again.stderr
    assert again.stdout.split() == ["1", "True"]  # from the cache, through numba's own refresh


def test_a_warm_plan_3_imports_and_loads_only_what_it_uses(tmp_path: Path) -> None:
    # the whole command, as `splinepath plan 3` runs it (its kernels compile here if the cache is cold)
    out = tmp_path / "plan.json"
    code = (
        "import sys\n"
        "import numba\n"
        "from splinepath.cli import run\n"
        f"assert run(['plan', '3', '--seed', '1', '-o', {str(out)!r}]) == 0\n"
        "bad = [m for m in ('scipy.linalg', 'scipy.sparse', 'scipy.optimize', 'scipy.interpolate', 'shapely',\n"
        "                   'matplotlib', 'rich', 'splinepath.planners.sampling', 'splinepath.planners.grid',\n"
        "                   'splinepath.motion.profile', 'splinepath.methods.paper.vct_pso') if m in sys.modules]\n"
        "assert not bad, bad\n"
        "twice = [f'{m}.{n}' for m, mod in list(sys.modules.items()) if m.startswith('splinepath')\n"
        "         for n, d in vars(mod).items()\n"
        "         if isinstance(d, numba.core.dispatcher.Dispatcher) and len(d.signatures) > 1]\n"
        "assert not twice, twice  # each kernel in one signature: loading one costs ~5-10 ms\n"
    )
    res = _run(code)
    assert res.returncode == 0, res.stderr
    assert out.is_file()


def test_the_kernel_modules_list_names_every_module_with_compiled_kernels() -> None:
    """A kernel's cache is keyed by every kernel module's stamp (``_jit.KERNEL_MODULES``): a module
    left out would let an edit to its kernels leave stale machine code in its callers' caches."""
    from pathlib import Path

    from splinepath import _jit

    root = Path(_jit.__file__).parent
    using = {
        p.relative_to(root).as_posix() for p in root.rglob("*.py")
        if p.name != "_jit.py" and "_jit import" in p.read_text(encoding="utf-8")
    }
    assert using == set(_jit.KERNEL_MODULES)
    assert len(_jit._kernel_sources_stamp()) == 64
