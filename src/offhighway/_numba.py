"""numba, optional at import: ``njit`` falls back to the plain function.

Every compiled kernel in the package is plain Python that also runs
uncompiled (set ``NUMBA_DISABLE_JIT=1``); tests compare the two.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, Callable, TypeVar, overload

F = TypeVar("F", bound=Callable[..., Any])

try:
    import numba
    from numba import prange  # noqa: F401

    HAVE_NUMBA = True
    #: whether kernels run compiled (numba present, and not disabled by ``NUMBA_DISABLE_JIT=1``)
    JIT_ENABLED: bool = not numba.config.DISABLE_JIT  # type: ignore[attr-defined]  # set by numba at import

    #: compile options of the package's kernels: numpy's floating-point error model (no Python
    #: ZeroDivisionError checks in the hot loops) and fused multiply-add contraction
    FAST: dict[str, Any] = {"error_model": "numpy", "fastmath": {"contract", "arcp", "nsz"}}

    def _njit(*args: Any, **kwargs: Any) -> Any:
        """``numba.njit`` with :data:`FAST` options unless given."""
        opts = dict(FAST)
        opts.update(kwargs)
        if args and callable(args[0]):
            return numba.njit(**opts)(args[0])
        return numba.njit(*args, **opts)

    def _njit_default(*args: Any, **kwargs: Any) -> Any:
        """``numba.njit`` itself: numba's own defaults where no option is given (Python's error
        model, no fast-math), for kernels whose results must keep the bits of plain arithmetic.
        Naming those defaults instead (``error_model="python", fastmath=False``) was measured to
        change the last bits of the compiled callers' results."""
        return numba.njit(*args, **kwargs)
except ImportError:  # pragma: no cover
    HAVE_NUMBA = False
    JIT_ENABLED = False

    def _njit(*args: Any, **kwargs: Any) -> Any:
        if args and callable(args[0]):
            return args[0]
        return lambda f: f

    _njit_default = _njit
    prange = range  # type: ignore[misc]

#: compile options of a hot-path kernel that allocates nothing: numba's reference counting (NRT)
#: off.  A compiled function that calls another increments and decrements the count of each array
#: argument and view it holds, atomically, on every call -- in the real-time model's step some 150
#: pairs, about a tenth of its time.  Without it the function must not create arrays (numba refuses
#: to compile one that does) and must not keep a view beyond its caller's arrays, which the caller
#: keeps alive.  numba compiles a callee that names no setting of its own with its caller's, so
#: every kernel that takes arrays and is called from one of these names one (:data:`REFCOUNT` if it
#: allocates; an ``inline="always"`` kernel becomes part of its caller and needs none): otherwise
#: its code, and the last bits of what inlines it, would depend on which caller compiled it first.
NO_REFCOUNT: dict[str, Any] = {"_nrt": False}
#: the opposite, for a kernel that allocates and may be called from a :data:`NO_REFCOUNT` one
REFCOUNT: dict[str, Any] = {"_nrt": True}

if TYPE_CHECKING:
    # for a type checker a compiled function keeps its own signature
    @overload
    def njit(f: F) -> F: ...
    @overload
    def njit(**options: Any) -> Callable[[F], F]: ...
    def njit(*args: Any, **kwargs: Any) -> Any: ...

    njit_default = njit
else:
    njit = _njit
    njit_default = _njit_default
