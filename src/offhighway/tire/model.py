"""The :class:`Tire`: one .tir file's Magic Formula 5.2 or 6.1/6.2, vertical, relaxation and contact models."""

from __future__ import annotations

import copy
import math
import os
from functools import lru_cache
from pathlib import Path
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING, Any, Self

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidValueError, MissingFieldError
from . import mf6, mf52, mf_common
from .coefficients import (
    COEFFICIENTS,
    INDEX,
    MF6_DEFAULTS,
    MF6_ONLY,
    MF52_ONLY,
    MF6_SETTINGS,
    N_PARAMS,
    PRESSURE_COEFFICIENTS,
    RANGES,
    SETTINGS,
)
from ._types import FloatArray
from .contact import Contact, RoadSurface, enveloping_contact, point_contact
from .limits import BITS
from .tir import TirFile, check_mf_format, read_tir
from .validity import check_file_values, check_model
from .vertical import VerticalModel

if TYPE_CHECKING:
    from _typeshed import SupportsKeysAndGetItem

CONTACT_MODELS = ("point", "enveloping")
SIDES = ("left", "right")
#: the (min, max) pairs of the validity ranges
_RANGE_PAIRS = (("FZMIN", "FZMAX"), ("KPUMIN", "KPUMAX"), ("ALPMIN", "ALPMAX"), ("CAMMIN", "CAMMAX"))
#: the names :meth:`Tire.with_coefficients` may change
_COEFFICIENT_NAMES = frozenset(c[1] for c in COEFFICIENTS)


def _brief_values(values: Mapping[str, object]) -> str:
    """``"LMUY=0.9, LKY=1.1"``: the changed coefficients as one short line."""
    text = ", ".join(f"{k}={v!r}" for k, v in values.items())
    return text if len(text) <= 120 else text[:117] + "..."


class _Params(dict[str, float]):
    """A tyre's ``params``: a plain ``name -> SI value`` dict that also keeps the packed kernel
    arrays of :meth:`Tire.steady_state`'s scalar path and forgets them on any change, so that
    ``tire.params["LKY"] = 1.1`` takes effect at the next call."""

    def _changed(self) -> None:
        packed = self.__dict__.get("_packed")  # absent while unpickling fills the items
        if packed:
            packed.clear()

    def packed_cache(self) -> dict[tuple[bool, int, bool, float | None], FloatArray]:
        """The memo ``key -> packed array`` (private: not to be written), emptied by every change."""
        cache: dict[tuple[bool, int, bool, float | None], FloatArray] = self.__dict__.setdefault("_packed", {})
        return cache

    def __setitem__(self, key: str, value: float) -> None:
        super().__setitem__(key, value)
        self._changed()

    def __delitem__(self, key: str) -> None:
        super().__delitem__(key)
        self._changed()

    # mypy checks an __ior__ override against dict's __or__, whose stub returns a widened dict where
    # __ior__ returns Self: every dict subclass that overrides __ior__ trips that check
    def __ior__(self, other: SupportsKeysAndGetItem[str, float] | Iterable[tuple[str, float]]) -> Self:  # type: ignore[misc,override]
        self._changed()
        return super().__ior__(other)

    def update(self, *args: Any, **kwargs: float) -> None:
        super().update(*args, **kwargs)
        self._changed()

    def setdefault(self, key: str, default: Any = None) -> Any:
        self._changed()
        return super().setdefault(key, default)

    def pop(self, *args: Any) -> Any:
        self._changed()
        return super().pop(*args)

    def popitem(self) -> tuple[str, float]:
        self._changed()
        return super().popitem()

    def clear(self) -> None:
        super().clear()
        self._changed()


def _scalar(x: Any) -> float | None:
    """``x`` as a finite Python float when it is one number (Python int/float, numpy scalar or 0-d
    array), else None."""
    t = type(x)
    if t is float or t is int:
        v = float(x)
    elif t is np.ndarray:
        if x.ndim != 0 or x.dtype.kind not in "fi":
            return None
        v = float(x)
    elif isinstance(x, (np.floating, np.integer)):
        v = float(x)
    else:
        return None
    return v if math.isfinite(v) else None


class Tire:
    """A Magic Formula 5.2 (PAC2002) or 6.1/6.2 tyre read from a TNO/Adams ``.tir`` file.

    :attr:`mf_version` (52, 61, 62) follows the file's FITTYP / PROPERTY_FILE_FORMAT.  An MF 6.x
    tyre has an inflation :attr:`pressure` [Pa] (default the file's INFLPRES, else NOMPRES; set it
    with ``pressure=`` or :meth:`with_pressure`), which the packed kernel arrays carry, so both
    vehicle models use it; the Magic Formula's pressure terms and the vertical stiffness
    (``1 + PFZ1 dpi``) follow it.

    All values SI.  Forces and moments are in the TYDEX/ISO W-axis system (see
    :mod:`offhighway.tire.mf52`).  ``params`` maps every MF coefficient and
    setting to its SI value (file value or the documented default,
    :mod:`offhighway.tire.coefficients`); ``given`` is the set of names the
    file gives.

    ``contact_model`` (``"point"`` | ``"enveloping"``) selects the road contact
    of :meth:`contact`; use :meth:`with_contact` for a per-wheel copy.

    ``limit_inputs`` (default True): the Magic Formula's inputs are limited to the file's
    validity ranges (:meth:`ranges`) as MF-Tyre does (rules: :mod:`offhighway.tire.limits`) --
    in :meth:`steady_state` and in the packed kernel arrays (:meth:`pack`, so in both vehicle
    models); set it False (or use :meth:`with_limits`) to evaluate the raw fit everywhere.
    """

    #: limit the MF inputs to the file's validity ranges (see the class docstring)
    limit_inputs: bool = True

    @property
    def params(self) -> dict[str, float]:
        """Every MF coefficient and setting -> SI value (a dict; changes take effect at the next
        evaluation; assigning a new mapping copies it)."""
        return self._params

    @params.setter
    def params(self, value: Mapping[str, float]) -> None:
        self._params = value if isinstance(value, _Params) else _Params(value)

    def __init__(self, tir: TirFile, contact: str | None = None, pressure: float | None = None):
        self.tir = tir
        self.path = tir.path
        self.format, self.mf_version = check_mf_format(tir)
        # every value the file gives within its plausibility limits (coefficients.VALIDITY)
        check_file_values(tir)
        self.params: dict[str, float] = {}
        self.given: set[str] = set()
        for _group, name, default, _doc in COEFFICIENTS:
            self._take(name, default)
        for name, default in SETTINGS.items():
            self._take(name, default)
        self._read_mf6()
        for name in RANGES:
            v = tir.get_si(name)
            if v is not None:
                self.params[name] = float(v)
                self.given.add(name)
        for name in ("Q_A1", "Q_A2"):
            v = tir.get_si(name)
            if v is not None:
                self.params[name] = float(v)
                self.given.add(name)
        for name in ("FNOMIN", "UNLOADED_RADIUS"):
            section = "VERTICAL" if name == "FNOMIN" else "DIMENSION"
            v = tir.get_si(name)
            if v is None:
                raise MissingFieldError(
                    tir.path, f"[{section}] {name}", None, "required parameter missing from the tyre property file"
                )
            if not (math.isfinite(v) and v > 0):
                raise InvalidValueError(tir.path, f"line {tir.line_of(name)}: {name}", v, "must be > 0")
            self.params[name] = float(v)
            self.given.add(name)
        for name in ("WIDTH", "RIM_RADIUS", "RIM_WIDTH", "ASPECT_RATIO"):
            v = tir.get_si(name)
            if v is not None:
                self.params[name] = float(v)
        for name in ("LONGVL", "VXLOW"):
            if not self.params[name] > 0:
                raise InvalidValueError(
                    tir.path, f"line {tir.line_of(name)}: {name}", self.params[name], "must be > 0 m/s"
                )
        if self.params["LFZO"] <= 0:
            raise InvalidValueError(tir.path, f"line {tir.line_of('LFZO')}: LFZO", self.params["LFZO"], "must be > 0")
        # USE_MODE
        um = tir.get("USE_MODE", 4.0)
        um_max = 20 if self.mf_version == 52 else 1000
        if (
            not isinstance(um, float)
            or not math.isfinite(um)
            or um != int(um)
            or abs(int(um)) % 10 > 4
            or abs(int(um)) >= um_max
        ):
            raise InvalidValueError(
                tir.path,
                f"line {tir.line_of('USE_MODE')}: USE_MODE",
                um,
                "MF 5.2 USE_MODE is 0..4 (Fz only, Fx/My, Fy/Mx/Mz, uncombined, combined), "
                "+10 with relaxation, negative for mirrored characteristics (MF 6.x: up to "
                "three digits, the last one 0..4)",
            )
        self.use_mode = int(um)
        side = str(tir.get("TYRESIDE", "LEFT")).strip().upper()
        self.tyreside = side if side in ("LEFT", "RIGHT") else "UNKNOWN"
        cm = tir.sections.get("CONTACT_COEFFICIENTS", {}).get("CONTACT_MODEL")
        default_contact = "enveloping" if (cm and "ENVELOP" in str(cm).upper()) else "point"
        self.contact_model = contact or default_contact
        if self.contact_model not in CONTACT_MODELS:
            raise InvalidValueError("<argument>", "contact", contact, f"one of {CONTACT_MODELS}")
        self._vertical_base = VerticalModel(tir, self.params["UNLOADED_RADIUS"], self.params["FNOMIN"])
        self._pressure = self._default_pressure()
        if pressure is not None:
            self._pressure = self._checked_pressure(pressure)
        # coefficient combinations that make the model non-finite where the file says it is valid
        check_model(self)

    def _take(self, name: str, default: float) -> None:
        v = self.tir.get_si(name)
        if v is None:
            self.params[name] = float(default)
        else:
            self.params[name] = float(v)
            self.given.add(name)

    def _read_mf6(self) -> None:
        """MF 6.x: the version slot, the defaults that are not 0/1, the operating conditions, the
        pressure range and the carcass stiffnesses; NOMPRES required where a pressure term is set."""
        tir = self.tir
        self.params["MFVER"] = 0.0 if self.mf_version == 52 else float(self.mf_version)
        if self.mf_version == 52:
            return
        for name, default in MF6_DEFAULTS.items():
            if name not in self.given:
                self.params[name] = default
        for name in MF6_SETTINGS:
            v = tir.get_si(name)
            if v is not None:
                self.params[name] = float(v)
                self.given.add(name)
        if "NOMPRES" not in self.given:
            used = [n for n in PRESSURE_COEFFICIENTS if self.params.get(n, 0.0) != 0.0]
            if used:
                raise MissingFieldError(
                    tir.path,
                    "[OPERATING_CONDITIONS] NOMPRES",
                    None,
                    f"the nominal inflation pressure is required: the file gives pressure "
                    f"coefficients ({tir.where(used[0])} = {tir.get(used[0])!r})",
                )

    def _default_pressure(self) -> float | None:
        """INFLPRES, else NOMPRES [Pa]; None for MF 5.2 (no pressure) or a 6.x file giving neither."""
        if self.mf_version == 52:
            return None
        return self.params.get("INFLPRES", self.params.get("NOMPRES"))

    def _checked_pressure(self, pressure: Any) -> float:
        """``pressure`` [Pa] as a float: finite, > 0, and a tyre whose file has pressure terms."""
        if self.mf_version == 52:
            raise InvalidValueError(
                self.path,
                "pressure",
                pressure,
                "an MF 5.2 (PAC2002) tyre has no inflation-pressure dependence; MF 6.1/6.2 files (FITTYP 61/62) have",
            )
        v = _scalar(pressure)
        if v is None or not v > 0.0:
            raise InvalidValueError(
                self.path, "pressure", pressure, "the inflation pressure must be a finite number > 0 Pa"
            )
        if "NOMPRES" not in self.params:
            raise InvalidValueError(
                self.path,
                "pressure",
                pressure,
                "the file gives no NOMPRES ([OPERATING_CONDITIONS]): its fit has no pressure dependence to evaluate",
            )
        return v

    # ------------------------------------------------------------ construction
    @classmethod
    def from_tir(
        cls, path: str | os.PathLike[str], contact: str | None = None, pressure: float | None = None
    ) -> "Tire":
        """Read ``path``; ``contact`` overrides the contact model (``"point"``/``"enveloping"``);
        ``pressure`` [Pa] the MF 6.x inflation pressure (None: the file's INFLPRES)."""
        return cls(read_tir(path), contact=contact, pressure=pressure)

    def with_pressure(self, pressure: float) -> "Tire":
        """A shallow copy at inflation ``pressure`` [Pa] (MF 6.x only; with :attr:`limit_inputs` the
        Magic Formula sees it clipped to [PRESMIN, PRESMAX], as MF-Tyre does)."""
        t = copy.copy(self)
        t._pressure = self._checked_pressure(pressure)
        return t

    def with_coefficients(self, values: Mapping[str, object], source: str = "<tyre>") -> "Tire":
        """A copy with the Magic Formula coefficients ``values`` (name -> SI value, names of
        :data:`~offhighway.tire.coefficients.COEFFICIENTS`: scaling factors and MF coefficients,
        LFZO included) replacing the file's, each checked against the plausibility limits a file's
        value is checked against, and the changed tyre evaluated where it is valid
        (:func:`~offhighway.tire.validity.check_model`).  Errors are
        :class:`~offhighway.errors.InvalidValueError` naming ``source`` and the coefficient."""
        from .coefficients import VALIDITY
        from .validity import why_limited

        if not values:
            return self
        params = dict(self.params)
        for name, value in values.items():
            if name not in _COEFFICIENT_NAMES:
                raise InvalidValueError(source, name, value, "not a Magic Formula coefficient of the tyre")
            v = _scalar(value)
            if v is None:
                raise InvalidValueError(source, name, value, "expected a finite number")
            lo, hi, unit = VALIDITY.get(name, (-math.inf, math.inf, ""))
            if not lo <= v <= hi:
                raise InvalidValueError(
                    source, name, value, f"outside the plausible range {lo:g} .. {hi:g} {unit}: {why_limited(name)}"
                )
            params[name] = v
        t = copy.copy(self)
        t.params = params
        t.given = set(self.given) | set(values)
        try:
            check_model(t)
        except InvalidValueError as exc:
            raise InvalidValueError(
                source,
                ", ".join(values),
                _brief_values(values),
                f"with it the tyre is not valid: {exc.field}: {exc.reason}",
            ) from None
        return t

    @property
    def pressure(self) -> float | None:
        """Inflation pressure [Pa] of an MF 6.x tyre as set (before any limiting); None for MF 5.2."""
        return self._pressure

    def effective_pressure(self, limit_inputs: bool | None = None) -> float | None:
        """The pressure [Pa] the equations use: :attr:`pressure`, clipped to [PRESMIN, PRESMAX] when
        limiting (``limit_inputs`` None: :attr:`limit_inputs`); None for MF 5.2."""
        if self._pressure is None:
            return None
        limit = self.limit_inputs if limit_inputs is None else bool(limit_inputs)
        lo, hi = mf6.pressure_range(self.params)
        return float(min(max(self._pressure, lo), hi)) if limit else self._pressure

    def _dpi(self) -> float:
        p = self.effective_pressure()
        pi0 = self.params.get("NOMPRES", 0.0)
        return 0.0 if p is None or not pi0 > 0.0 else (p - pi0) / pi0

    @property
    def vertical(self) -> VerticalModel:
        """The vertical model; MF 6.x: its elastic part scaled by ``1 + PFZ1 dpi`` at the pressure."""
        factor = 1.0 + self.params.get("PFZ1", 0.0) * self._dpi() if self.mf_version != 52 else 1.0
        if factor == 1.0:
            return self._vertical_base
        cache: dict[float, VerticalModel] = self.__dict__.setdefault("_vertical_scaled", {})
        v = cache.get(factor)
        if v is None:
            v = cache[factor] = self._vertical_base.scaled(factor)
        return v

    def with_contact(self, model: str) -> "Tire":
        """A shallow copy using contact ``model`` (for one wheel of a shared tyre)."""
        if model not in CONTACT_MODELS:
            raise InvalidValueError("<argument>", "contact", model, f"one of {CONTACT_MODELS}")
        t = copy.copy(self)
        t.contact_model = model
        return t

    def with_limits(self, on: bool = True) -> "Tire":
        """A shallow copy with :attr:`limit_inputs` set to ``on`` (False: the raw fit)."""
        t = copy.copy(self)
        t.limit_inputs = bool(on)
        return t

    def __repr__(self) -> str:
        pres = "" if self._pressure is None else f", p={self._pressure:g} Pa"
        return f"Tire({self.path!r}, {self.format}, FNOMIN={self.fnomin:g} N, R0={self.unloaded_radius:g} m{pres})"

    # ------------------------------------------------------------ basic data
    @property
    def fnomin(self) -> float:
        """Nominal load FNOMIN [N] (unscaled)."""
        return self.params["FNOMIN"]

    @property
    def unloaded_radius(self) -> float:
        """Free radius R0 [m]."""
        return self.params["UNLOADED_RADIUS"]

    @property
    def vertical_stiffness(self) -> float:
        """Vertical stiffness [N/m]: VERTICAL_STIFFNESS (or the load curve's secant at FNOMIN)."""
        return self.vertical.stiffness

    @property
    def vertical_damping(self) -> float:
        """Vertical damping [N s/m]."""
        return self.vertical.damping

    @property
    def relaxation(self) -> bool:
        """USE_MODE asks for relaxation behaviour (|USE_MODE| >= 10)."""
        return abs(self.use_mode) >= 10

    @property
    def combined(self) -> bool:
        """USE_MODE asks for combined slip (|USE_MODE| % 10 == 4)."""
        return abs(self.use_mode) % 10 == 4

    def ranges(self) -> dict[str, float | None]:
        """Validity ranges of the fit (SI: kappa [-], alpha/gamma [rad], Fz [N]); None when not given."""
        return {k: self.params.get(k) for k in RANGES}

    def limited(
        self, fz: ArrayLike, kappa: ArrayLike, alpha: ArrayLike, gamma: ArrayLike = 0.0, side: str | None = None
    ) -> dict[str, NDArray[np.bool_]]:
        """Which inputs lie outside the validity ranges (those :meth:`steady_state` limits when
        :attr:`limit_inputs`): ``{"fz_max", "fz_min", "kappa", "alpha", "gamma"} -> bool array``
        of the broadcast shape; ``fz`` [N] (<= 0: lift-off, nothing limited), ``kappa`` [-],
        ``alpha``, ``gamma`` [rad] of the tyre mounted on ``side`` (mirroring as in
        :meth:`steady_state`)."""
        m = mf_common.limit_flags(self.params, fz, kappa, alpha, gamma, mirror=self.mirrored(side))
        return {name: (m & bit) != 0 for name, bit in BITS.items()}

    def mirrored(self, side: str | None) -> bool:
        """Whether characteristics are mirrored when mounted on ``side`` (``"left"``/``"right"``/None):
        the file's TYRESIDE differs from ``side`` (an UNKNOWN TYRESIDE is never mirrored), XOR a
        negative USE_MODE."""
        if side is not None and side not in SIDES:
            raise InvalidValueError("<argument>", "side", side, f"one of {SIDES} or None")
        flip = side is not None and self.tyreside != "UNKNOWN" and side.upper() != self.tyreside
        return flip != (self.use_mode < 0)

    # ------------------------------------------------------------ steady state
    def steady_state(
        self,
        fz: ArrayLike,
        kappa: ArrayLike,
        alpha: ArrayLike,
        gamma: ArrayLike = 0.0,
        vx: ArrayLike | None = None,
        mode: str | None = None,
        mu: ArrayLike = 1.0,
        side: str | None = None,
        limit_inputs: bool | None = None,
    ) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray, FloatArray]:
        """Steady-state (Fx, Fy, Mx, My, Mz) [N, N, N m, N m, N m], W-axis system.

        ``fz`` [N] vertical load (<= 0: lift-off, all zero); ``kappa`` [-]
        longitudinal slip (positive driving); ``alpha`` [rad] slip angle
        (``atan(Vcy/|Vx|)``, positive -> Fy < 0 for PKY1 < 0); ``gamma`` [rad]
        inclination (rotation about x_W); ``vx`` [m/s] forward speed (None:
        LONGVL; below VXLOW the shifts fade out, see :mod:`mf52`); ``mode``
        ``"combined"``/``"pure"`` (None: from USE_MODE); ``mu`` road friction
        scaling (multiplies LMUX, LMUY); ``side`` mounting side for TYRESIDE
        mirroring; ``limit_inputs`` limit the inputs to the file's validity ranges
        (None: :attr:`limit_inputs`; :meth:`limited` tells which were).  USE_MODE 0/1/2 zero the
        groups the file switches off.  Inputs broadcast (numpy); outputs are arrays of the
        broadcast shape (0-d for scalar inputs).

        One point (every input a number or a 0-d array) goes through the compiled kernel
        :func:`~offhighway.tire.kernel.mf_eval` (a few microseconds; the packed parameters are
        kept with :attr:`params` until it changes); arrays through numpy
        (:func:`offhighway.tire.mf52.forces`).  Both give the same numbers (to rounding).
        """
        if mode is None:
            combined = self.combined
        elif mode in ("combined", "pure"):
            combined = mode == "combined"
        else:
            raise InvalidValueError("<argument>", "mode", mode, "'combined' or 'pure'")
        limit = self.limit_inputs if limit_inputs is None else bool(limit_inputs)
        mirror = self.mirrored(side)
        c = self._params
        f, k, a, g, m = _scalar(fz), _scalar(kappa), _scalar(alpha), _scalar(gamma), _scalar(mu)
        v = c["LONGVL"] if vx is None else _scalar(vx)
        if f is not None and k is not None and a is not None and g is not None and m is not None and v is not None:
            cache = c.packed_cache()
            key = (mirror, self.use_mode, limit, self._pressure)
            p = cache.get(key)
            if p is None:
                p = cache[key] = self._pack(mirror, limit)
            from .kernel import mf_eval  # the compiled kernel (numba) loads on first use

            r = mf_eval(p, f, k, a, g, v, m, 1 if combined else 0)
            return np.array(r[0]), np.array(r[1]), np.array(r[2]), np.array(r[3]), np.array(r[4])
        um = abs(self.use_mode) % 10
        return mf52.forces(
            c,
            fz,
            kappa,
            alpha,
            gamma,
            vx=vx,
            mu=mu,
            combined=combined,
            mirror=mirror,
            use_fx=um in (1, 3, 4),
            use_fy=um in (2, 3, 4),
            limit=limit,
            pressure=self._pressure,
        )

    def slip_stiffness(self, fz: ArrayLike, gamma: ArrayLike = 0.0) -> tuple[FloatArray, FloatArray]:
        """(Kx [N], Kya [N/rad]) at load ``fz`` [N]: dFx0/dkappa and dFy0/dalpha at zero slip
        (without shifts); Kya has the file's sign (negative for usual W-axis fits); MF 6.x at
        :attr:`pressure`."""
        if self.mf_version != 52:
            return mf6.slip_stiffnesses(self.params, fz, gamma, self._pressure, self.limit_inputs)
        return mf52.slip_stiffnesses(self.params, fz, gamma)

    def peak_factors(self, fz: ArrayLike, gamma: ArrayLike = 0.0, mu: ArrayLike = 1.0) -> tuple[FloatArray, FloatArray]:
        """(Dx, Dy) [N]: peak factors mu_x Fz and mu_y Fz of the pure-slip curves (MF 6.x at
        :attr:`pressure`)."""
        if self.mf_version != 52:
            return mf6.peak_factors(self.params, fz, gamma, mu, self._pressure, self.limit_inputs)
        return mf52.peak_factors(self.params, fz, gamma, mu)

    @staticmethod
    def steady_slips(
        vx: ArrayLike, vsx: ArrayLike, vcy: ArrayLike, vxlow: float = 1.0
    ) -> tuple[FloatArray, FloatArray]:
        """Steady-state slips from velocities: ``kappa = -vsx/max(|vx|, vxlow)``,
        ``alpha = atan(vcy/max(|vx|, vxlow))`` (the floor keeps them finite at standstill)."""
        d = np.maximum(np.abs(np.asarray(vx, dtype=float)), vxlow)
        return -np.asarray(vsx, dtype=float) / d, np.arctan(np.asarray(vcy, dtype=float) / d)

    # ------------------------------------------------------------ relaxation
    def relaxation_lengths(self, fz: ArrayLike, gamma: ArrayLike = 0.0) -> tuple[FloatArray, FloatArray]:
        """(sigma_kappa, sigma_alpha) [m] at load ``fz`` [N] (MF 5.2 PTX*, PTY*; MF 6.x: the slip
        stiffness over the carcass stiffness where the file gives LONGITUDINAL_STIFFNESS /
        LATERAL_STIFFNESS, :func:`offhighway.tire.mf6.relaxation_lengths`), floored at
        :data:`offhighway.tire.kernel.SIGMA_MIN` (a file without them, or no load)."""
        from .kernel import SIGMA_MIN

        c = self.params
        if self.mf_version != 52:
            sk, sa = mf6.relaxation_lengths(c, fz, gamma, self._pressure, self.limit_inputs)
            return np.maximum(sk, SIGMA_MIN), np.maximum(sa, SIGMA_MIN)
        Fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
        Fz0 = c["FNOMIN"] * c["LFZO"]
        dfz = (Fz - Fz0) / Fz0
        R0 = c["UNLOADED_RADIUS"]
        sk = Fz * (c["PTX1"] + c["PTX2"] * dfz) * np.exp(-c["PTX3"] * dfz) * (R0 / Fz0) * c["LSGKP"]
        sa = (
            c["PTY1"]
            * np.sin(2.0 * np.arctan(Fz / (c["PTY2"] * Fz0 + mf_common.EPS)))
            * (1.0 - c["PKY3"] * np.abs(np.asarray(gamma, dtype=float) * c["LGAY"]))
            * R0
            * c["LFZO"]
            * c["LSGAL"]
        )
        return np.maximum(sk, SIGMA_MIN), np.maximum(sa, SIGMA_MIN)

    def relaxation_rhs(
        self,
        state: tuple[ArrayLike, ArrayLike] | FloatArray,
        vx: ArrayLike,
        vsx: ArrayLike,
        vcy: ArrayLike,
        fz: ArrayLike,
        gamma: ArrayLike = 0.0,
    ) -> FloatArray:
        """d/dt of the slip states ``state = (kappa', alpha')`` [1/s, rad/s].

        ``sigma_k dkappa'/dt + |vx| kappa' = -vsx``;
        ``sigma_a dalpha'/dt + |vx| alpha' = vcy`` -- first-order lags of the
        slips with time constant ``sigma/|vx|``, a spring at standstill.  Feed the
        states to :meth:`steady_state` as ``kappa``, ``alpha``.  The compiled
        twin is :func:`offhighway.tire.kernel.relaxation_rhs`.
        """
        kp, ap = state
        sk, sa = self.relaxation_lengths(fz, gamma)
        avx = np.abs(np.asarray(vx, dtype=float))
        return np.array([(-np.asarray(vsx) - avx * kp) / sk, (np.asarray(vcy) - avx * ap) / sa])

    # ------------------------------------------------------------ vertical
    def vertical_force(self, deflection: ArrayLike, deflection_rate: ArrayLike = 0.0) -> FloatArray:
        """Fz [N] >= 0 at deflection [m] (R0 - loaded radius) and its rate [m/s]; 0 on lift-off."""
        return self.vertical.force(deflection, deflection_rate)

    def static_deflection(self, fz: ArrayLike) -> FloatArray | float:
        """Deflection [m] under static load ``fz`` [N] (stiffness or load curve, bottoming included)."""
        return self.vertical.static_deflection(fz)

    def loaded_radius(self, fz: ArrayLike) -> FloatArray:
        """Loaded radius [m] = R0 - static deflection under ``fz`` [N]."""
        rho: FloatArray = np.asarray(self.static_deflection(fz))
        return self.unloaded_radius - rho

    def effective_rolling_radius(self, fz: ArrayLike | None = None, deflection: ArrayLike | None = None) -> FloatArray:
        """Effective rolling radius Re [m] (MF 5.2):
        ``Re = R0 - rho_Fz0 (DREFF atan(BREFF rho_d) + FREFF rho_d)``, ``rho_d = rho/rho_Fz0``,
        ``rho_Fz0 = FNOMIN*LFZO / Cz``; give the deflection [m] or the load [N]."""
        if deflection is None:
            if fz is None:
                raise InvalidValueError("<argument>", "fz/deflection", None, "give one of them")
            deflection = self.static_deflection(fz)
        c = self.params
        rho: FloatArray = np.maximum(np.asarray(deflection, dtype=float), 0.0)
        rho0 = c["FNOMIN"] * c["LFZO"] / self.vertical_stiffness
        rd = rho / rho0
        return c["UNLOADED_RADIUS"] - rho0 * (c["DREFF"] * np.arctan(c["BREFF"] * rd) + c["FREFF"] * rd)

    # ------------------------------------------------------------ contact
    def contact(
        self,
        road: RoadSurface,
        center: ArrayLike,
        spin_axis: ArrayLike,
        model: str | None = None,
        deflection_hint: float | None = None,
    ) -> Contact:
        """Contact with ``road`` of the wheel at ``center`` [m] with unit ``spin_axis`` (inertial
        frame); ``model`` overrides :attr:`contact_model`.  See :mod:`offhighway.tire.contact`."""
        model = model or self.contact_model
        r0 = self.unloaded_radius
        if model == "point":
            return point_contact(road, center, spin_axis, r0)
        if model == "enveloping":
            c = self.params
            return enveloping_contact(
                road,
                center,
                spin_axis,
                r0,
                shift=c["ELLIPS_SHIFT"],
                length=c["ELLIPS_LENGTH"],
                height=c["ELLIPS_HEIGHT"],
                order=c["ELLIPS_ORDER"],
                q_a1=c.get("Q_A1"),
                q_a2=c.get("Q_A2"),
                deflection_hint=deflection_hint,
            )
        raise InvalidValueError("<argument>", "contact model", model, f"one of {CONTACT_MODELS}")

    # ------------------------------------------------------------ compiled kernel
    def pack(self, side: str | None = None, limit_inputs: bool | None = None) -> FloatArray:
        """Flat float64 parameter array for :func:`offhighway.tire.kernel.mf_eval` (one wheel
        mounted on ``side``; ``limit_inputs`` None: :attr:`limit_inputs`).  A new array each call."""
        limit = self.limit_inputs if limit_inputs is None else bool(limit_inputs)
        return self._pack(self.mirrored(side), limit)

    def _pack(self, mirror: bool, limit: bool) -> FloatArray:
        c = self.params
        p = np.zeros(N_PARAMS)
        for name, i in INDEX.items():
            if name in c:
                p[i] = c[name]
        um = abs(self.use_mode) % 10
        p[INDEX["FZ0"]] = c["FNOMIN"] * c["LFZO"]
        p[INDEX["R0"]] = c["UNLOADED_RADIUS"]
        p[INDEX["V0"]] = c["LONGVL"]
        p[INDEX["VXLOW"]] = c["VXLOW"]
        p[INDEX["USE_FX"]] = 1.0 if um in (1, 3, 4) else 0.0
        p[INDEX["USE_FY"]] = 1.0 if um in (2, 3, 4) else 0.0
        p[INDEX["MIRROR"]] = 1.0 if mirror else 0.0
        p[INDEX["LIMIT"]] = 1.0 if limit else 0.0
        for lo, hi in _RANGE_PAIRS:  # a range the file does not give is no limit
            p[INDEX[lo]] = c.get(lo, -math.inf)
            p[INDEX[hi]] = c.get(hi, math.inf)
        # MF 6.x: version, pressure (limited in the kernel), its range; 0 / +-inf for MF 5.2
        p[INDEX["MFVER"]] = c.get("MFVER", 0.0)
        p[INDEX["PRES"]] = self._pressure if self._pressure is not None else 0.0
        p[INDEX["NOMPRES"]] = c.get("NOMPRES", 0.0)
        p[INDEX["PRESMIN"]] = c.get("PRESMIN", -math.inf)
        p[INDEX["PRESMAX"]] = c.get("PRESMAX", math.inf)
        return p

    # ------------------------------------------------------------ summary
    def summary(self) -> dict[str, Any]:
        """Parameters (SI), defaults used, validity ranges: what ``offhighway tire show`` prints."""
        groups: dict[str, dict[str, float]] = {}
        for group, name, _d, _doc in COEFFICIENTS:
            groups.setdefault(group, {})[name] = self.params[name]
        return {
            "file": self.path,
            "format": self.format,
            "mf_version": self.mf_version,
            "use_mode": self.use_mode,
            "tyreside": self.tyreside,
            "pressure": self._pressure,
            "contact_model": self.contact_model,
            "dimension": {
                k: self.params.get(k) for k in ("UNLOADED_RADIUS", "WIDTH", "ASPECT_RATIO", "RIM_RADIUS", "RIM_WIDTH")
            },
            "vertical": {
                "FNOMIN": self.fnomin,
                "VERTICAL_STIFFNESS": self.vertical_stiffness,
                "VERTICAL_DAMPING": self.vertical_damping,
                "DEFLECTION_LOAD_CURVE": self.vertical.curve is not None,
                "BOTTOMING_CURVE": self.vertical.bottoming is not None,
                **{k: self.params[k] for k in ("BREFF", "DREFF", "FREFF")},
            },
            "model": {k: self.params[k] for k in ("LONGVL", "VXLOW")},
            "ranges": self.ranges(),
            "coefficients": groups,
            "defaulted": sorted(
                n
                for _g, n, _d, _doc in COEFFICIENTS
                if n not in self.given and n not in (MF6_ONLY if self.mf_version == 52 else MF52_ONLY)
            ),
            "vendor_sections": sorted(s for s in self.tir.sections if s not in _KNOWN_SECTIONS),
        }


_KNOWN_SECTIONS = {
    "MDI_HEADER",
    "UNITS",
    "MODEL",
    "DIMENSION",
    "SHAPE",
    "VERTICAL",
    "LONG_SLIP_RANGE",
    "SLIP_ANGLE_RANGE",
    "INCLINATION_ANGLE_RANGE",
    "VERTICAL_FORCE_RANGE",
    "SCALING_COEFFICIENTS",
    "LONGITUDINAL_COEFFICIENTS",
    "OVERTURNING_COEFFICIENTS",
    "LATERAL_COEFFICIENTS",
    "ROLLING_COEFFICIENTS",
    "ALIGNING_COEFFICIENTS",
    "DEFLECTION_LOAD_CURVE",
    "BOTTOMING_CURVE",
    "CONTACT_COEFFICIENTS",
    "INERTIA",
    "STRUCTURAL",
    "TURNSLIP_COEFFICIENTS",
    "OPERATING_CONDITIONS",
    "INFLATION_PRESSURE_RANGE",
    "CONTACT_PATCH",
}


@lru_cache(maxsize=64)
def _load_cached(path: str) -> Tire:
    return Tire.from_tir(path)


def load_tire(path: str | os.PathLike[str]) -> Tire:
    """:meth:`Tire.from_tir` cached by resolved path (the same object for the same file)."""
    try:
        resolved = str(Path(path).resolve())
    except (OSError, ValueError, RuntimeError):  # e.g. a NUL byte in the path
        return Tire.from_tir(path)  # uncached: the reader names the bad path
    return _load_cached(resolved)


def pack_params(tire: Tire, side: str | None = None, limit_inputs: bool | None = None) -> FloatArray:
    """The flat parameter array of ``tire`` mounted on ``side`` for the compiled kernel
    (``limit_inputs``: see :meth:`Tire.pack`)."""
    return tire.pack(side, limit_inputs)
