"""The numba decorator every compiled kernel uses, and its cache policy."""

from __future__ import annotations

import functools
import hashlib
import os
from collections.abc import Callable
from typing import Any, TypeVar, cast

import numba

_F = TypeVar("_F", bound=Callable[..., Any])

#: set to "0" to load splinepath's cached kernels as numba itself does (see :func:`_lean_cache_loading`)
LEAN_CACHE_ENV = "SPLINEPATH_LEAN_NUMBA_CACHE"

#: the package's modules that define compiled kernels (a test holds the list to the sources): a kernel
#: compiles the kernels it calls into its own machine code, globals included, so its cache entry is
#: keyed by all of them (:func:`_kernel_sources_stamp`)
KERNEL_MODULES = (
    "geometry/__init__.py", "geometry/box.py", "geometry/disc.py", "geometry/edge.py", "geometry/index.py",
    "geometry/queries.py", "planners/exact/lattice_bound.py", "planners/grid/search.py",
    "planners/sampling/rrt.py", "planners/sampling/rrt_star.py", "planners/sampling/tree.py",
    "methods/certified/objectives.py", "methods/certified/rounding_kernels.py", "curves/cubic.py",
    "curves/spline.py",
    "planners/exact/candidate_kernels.py", "planners/exact/free_cells.py", "planners/exact/lattice_dijkstra.py",
    "planners/exact/kept_graph.py", "planners/exact/lattice_walk.py", "planners/exact/occluders.py",
    "planners/exact/search_kernel.py", "planners/se2/pose_kernels.py",
    "planners/se2/reeds_shepp.py", "planners/se2/car_kernels.py",
)


@functools.cache
def _kernel_sources_stamp() -> str:
    """A digest of the kernel modules' sources (their bytes: a checkout that rewrites a file
    unchanged keeps every cache entry).

    numba keys a kernel's cache entry by its own bytecode and checks its own
    file's stamp only: after an edit to a kernel it calls (another module's,
    or a constant there), the cached machine code still ran the old callee
    (seen: a changed ``lattice_bound.SLACK`` ignored by ``visibility._shell``).
    With this digest in every key, any edit to a kernel module recompiles.
    """
    here = os.path.dirname(os.path.abspath(__file__))
    digest = hashlib.sha256()
    for name in KERNEL_MODULES:
        digest.update(name.encode())
        try:
            with open(os.path.join(here, name), "rb") as fh:
                digest.update(fh.read())
        except OSError:
            digest.update(b"-")
    return digest.hexdigest()


def jit(fn: _F) -> _F:
    """Compile ``fn`` with numba: nopython mode, machine code cached on disk
    (``__pycache__`` beside the source, or ``NUMBA_CACHE_DIR``), and numpy's
    floating-point rules (division by zero gives inf, not an exception)."""
    return cast(_F, _cached(numba.njit(nogil=True, error_model="numpy")(fn)))


def jit_inline(fn: _F) -> _F:
    """As :func:`jit`, and inlined into its callers at numba's IR level (for small per-item
    kernels called in hot loops with many array arguments, whose call overhead dominates)."""
    return cast(_F, _cached(numba.njit(nogil=True, error_model="numpy", inline="always")(fn)))


class _LazyCache:
    """numba's disk cache of one kernel (``cache=True``), set up when the kernel is first compiled
    or loaded rather than when its module is imported.

    Setting it up finds and probes the cache folder (a test file is written
    there) and stamps the source, ~0.5 ms a kernel: 60 kernels cost ~30 ms
    at every import of the package, though a plan uses a dozen.
    """

    def __init__(self, py_func: Callable[..., Any]) -> None:
        self._py_func = py_func
        self._cache: Any = None

    def _real(self) -> Any:
        if self._cache is None:
            from numba.core.caching import FunctionCache

            cache: Any = FunctionCache(self._py_func)  # type: ignore[no-untyped-call]
            own_key = cache._index_key

            def index_key(sig: Any, codegen: Any) -> Any:
                return (*own_key(sig, codegen), _kernel_sources_stamp())

            cache._index_key = index_key
            self._cache = cache
        return self._cache

    def load_overload(self, sig: Any, target_context: Any) -> Any:
        return self._real().load_overload(sig, target_context)

    def save_overload(self, sig: Any, data: Any) -> None:
        self._real().save_overload(sig, data)

    def enable(self) -> None:
        self._real().enable()

    def disable(self) -> None:
        self._real().disable()

    def flush(self) -> None:
        self._real().flush()

    @property
    def cache_path(self) -> str:
        return str(self._real().cache_path)


def _cached(dispatcher: Any) -> Any:
    """``dispatcher`` with numba's disk cache (as ``cache=True``), made lazily (:class:`_LazyCache`)."""
    if not isinstance(dispatcher, numba.core.dispatcher.Dispatcher):  # NUMBA_DISABLE_JIT: the function itself
        return dispatcher
    dispatcher._cache = _LazyCache(dispatcher.py_func)  # type: ignore[attr-defined]
    return dispatcher


def _lean_cache_loading() -> bool:
    """Load splinepath's kernels from numba's disk cache without numba's full context refresh.

    Before loading *any* cached kernel, numba refreshes its whole typing and
    lowering registries (``BaseContext.refresh``): it imports much of numba
    (typed containers, jitclass, the random generators, ...) and installs
    every implementation, 0.15-0.3 s on the project's machine, the largest
    single cost of a warm ``splinepath plan`` after the imports. Rebuilding
    cached machine code needs none of it, only numba's runtime (NRT), which
    is initialized here. Compiling does need the registries, and numba's
    compiler refreshes them itself (``compile_extra``), so a cache miss
    compiles as before.

    Only splinepath's own kernels take this path; any other function, and
    any failure, goes through numba's own ``load_overload``. Returns whether
    the lean path is installed (not when :data:`LEAN_CACHE_ENV` is ``"0"``,
    or when numba's cache lacks the methods it relies on).
    """
    if os.environ.get(LEAN_CACHE_ENV, "1") == "0":
        return False
    try:
        from numba.core.caching import FunctionCache
        from numba.core.runtime.nrt import rtsys
    except ImportError:  # pragma: no cover - another numba layout
        return False
    original: Callable[[Any, Any, Any], Any] = FunctionCache.load_overload
    if getattr(original, "_splinepath_lean", False):
        return True
    if not all(hasattr(FunctionCache, name) for name in ("_load_overload", "_guard_against_spurious_io_errors")):
        return False  # pragma: no cover - another numba version

    def load_overload(self: Any, sig: Any, target_context: Any) -> Any:
        py_func = getattr(self, "_py_func", None)
        if not getattr(py_func, "__module__", "").startswith(__package__ + "."):
            return original(self, sig, target_context)
        try:
            rtsys.initialize(target_context)
            with self._guard_against_spurious_io_errors():
                return self._load_overload(sig, target_context)
        except Exception:
            return original(self, sig, target_context)

    load_overload._splinepath_lean = True  # type: ignore[attr-defined]
    FunctionCache.load_overload = load_overload  # type: ignore[method-assign]
    return True


LEAN_CACHE = _lean_cache_loading()
