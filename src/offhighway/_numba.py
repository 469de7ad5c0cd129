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
