"""Eigenmodes of a linearisation: eigenvalues, natural frequency, damping ratio, shapes, participation.

For ``x' = J x`` with ``J = V diag(lambda) V^-1`` (right eigenvectors ``v_i``,
left eigenvectors ``w_i`` the rows of ``V^-1``, so ``w_i . v_i = 1``):

* natural frequency ``omega_n = |lambda|`` [rad/s], ``f_n = omega_n / 2 pi`` [Hz];
* damping ratio ``zeta = -Re(lambda) / |lambda|`` (1 for a real decay, < 0 if unstable);
* damped frequency ``f_d = |Im lambda| / 2 pi``;
* mode shape ``v_i`` (normalised to unit largest component);
* participation factor of state ``k`` in mode ``i``: ``p_ki = |v_ki w_ik|``, normalised to
  sum 1 over ``k`` (Perez-Arriaga, Verghese, Schweppe 1982) -- the share of the state
  in the mode and of the mode in the state, independent of the states' units.

States are grouped into physical degrees of freedom (:data:`STATE_GROUPS`): the
position and velocity of one motion belong together, so a mode is named by
the group with the largest summed participation ("chassis heave",
"front-left tyre lateral relaxation", "front-left wheel hop" ...).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

WHEELS = ("front-left", "front-right", "rear-left", "rear-right")


def _groups():
    from ..realtime.layout import N_STATES_STRUT, X_ALP, X_ANG, X_KAP, X_OMG, X_POS, X_S, X_SD, X_STRUT, X_VEL, X_W

    g = [""] * N_STATES_STRUT
    for k, name in enumerate(("chassis longitudinal", "chassis lateral", "chassis heave")):
        g[X_POS + k] = name
        g[X_VEL + k] = name
    for k, name in enumerate(("chassis roll", "chassis pitch", "chassis yaw")):
        g[X_ANG + k] = name
        g[X_OMG + k] = name
    for k, w in enumerate(WHEELS[:2]):
        g[X_S + k] = f"{w} wheel hop (suspension travel)"
        g[X_SD + k] = f"{w} wheel hop (suspension travel)"
    for k, w in enumerate(WHEELS):
        g[X_W + k] = f"{w} wheel spin"
        g[X_KAP + k] = f"{w} tyre longitudinal relaxation"
        g[X_ALP + k] = f"{w} tyre lateral relaxation"
    for k, w in enumerate(WHEELS[:2]):
        g[X_STRUT + 3 * k] = f"{w} strut gas temperature"
        g[X_STRUT + 3 * k + 1] = f"{w} strut gas temperature"
        g[X_STRUT + 3 * k + 2] = f"{w} strut oil volume (levelling)"
    return tuple(g)


def rt_state_names(n: int = 28) -> tuple[str, ...]:
    """The real-time model's first ``n`` state names (28; 34 with hydro-pneumatic struts)."""
    from ..realtime.layout import STATE_NAMES

    return tuple(STATE_NAMES[:n])


#: the physical motion each real-time state belongs to (the first 28 without struts)
STATE_GROUPS = _groups()
#: the state counts of the real-time model: without and with hydro-pneumatic struts
RT_SIZES = (28, 34)


@dataclass
class Mode:
    """One eigenmode (for a complex pair, the member with Im >= 0 is kept, ``pair`` is True)."""

    index: int
    eigenvalue: complex
    omega_n: float
    zeta: float
    freq_hz: float
    damped_freq_hz: float
    shape: np.ndarray
    participation: np.ndarray
    name: str
    kind: str = ""
    pair: bool = False
    contributions: list = field(default_factory=list)  # [(state name, participation)], largest first
    groups: list = field(default_factory=list)  # [(group name, participation)], largest first

    def to_dict(self, top: int = 5) -> dict:
        return {
            "index": self.index,
            "name": self.name,
            "kind": self.kind,
            "eigenvalue_per_s": [self.eigenvalue.real, self.eigenvalue.imag],
            "pair": self.pair,
            "omega_n_rad_s": self.omega_n,
            "freq_hz": self.freq_hz,
            "damped_freq_hz": self.damped_freq_hz,
            "zeta": self.zeta if math.isfinite(self.zeta) else None,
            "states": [[n, float(v)] for n, v in self.contributions[:top]],
            "groups": [[n, float(v)] for n, v in self.groups[:3]],
        }


def eigen(J: np.ndarray):
    """(eigenvalues, right eigenvectors V, left eigenvectors W with W @ V = I)."""
    lam, V = np.linalg.eig(np.asarray(J, dtype=float))
    try:
        W = np.linalg.inv(V)
    except np.linalg.LinAlgError:
        W = None
    if W is None or not np.all(np.isfinite(W)):
        # defective (e.g. repeated zero eigenvalues of states nothing restores: position, levelled
        # oil): pseudo-inverse (the participation of a Jordan block is ill-defined)
        W = np.linalg.pinv(V)
    return lam, V, W


def participation_factors(V: np.ndarray, W: np.ndarray) -> np.ndarray:
    """``P[k, i] = |V[k, i] W[i, k]|`` normalised over ``k`` (columns sum to 1)."""
    P = np.abs(V * W.T)
    s = P.sum(axis=0)
    s[s == 0] = 1.0
    return P / s


def modes(J: np.ndarray, state_names=None, groups=None, *, conjugate_pairs: bool = True) -> list[Mode]:
    """The eigenmodes of ``J``, fastest (largest |lambda|) first; a conjugate pair is one mode."""
    from .stability import classify

    lam, V, W = eigen(J)
    n = lam.size
    names = (
        list(state_names)
        if state_names is not None
        else (list(rt_state_names(n)) if n in RT_SIZES else [f"x{k}" for k in range(n)])
    )
    grp = list(groups) if groups is not None else (list(STATE_GROUPS[:n]) if n in RT_SIZES else names)
    P = participation_factors(V, W)
    kinds = classify(lam)
    out = []
    for i in range(n):
        l = complex(lam[i])
        if conjugate_pairs and l.imag < 0 and np.min(np.abs(lam - np.conj(l))) <= 1e-9 * max(abs(l), 1.0):
            continue
        v = V[:, i]
        k = int(np.argmax(np.abs(v)))
        shape = v / v[k] if abs(v[k]) > 0 else v
        wn = abs(l)
        zeta = -l.real / wn if wn > 0 else math.nan
        contrib = sorted(((names[k], float(P[k, i])) for k in range(n)), key=lambda t: -t[1])
        gsum: dict[str, float] = {}
        for k in range(n):
            gsum[grp[k]] = gsum.get(grp[k], 0.0) + float(P[k, i])
        gs = sorted(gsum.items(), key=lambda t: -t[1])
        name = gs[0][0] if gs[1][1] < 0.6 * gs[0][1] else f"{gs[0][0]} + {gs[1][0]}"
        out.append(
            Mode(
                i,
                l,
                wn,
                zeta,
                wn / (2 * math.pi),
                abs(l.imag) / (2 * math.pi),
                shape,
                P[:, i],
                name,
                str(kinds[i]),
                abs(l.imag) > 0,
                contrib,
                gs,
            )
        )
    out.sort(key=lambda m: -m.omega_n)
    return out


def mode_of(modes_list: list[Mode], index: int) -> Mode | None:
    """The mode of eigenvalue ``index`` (or of its conjugate)."""
    for m in modes_list:
        if m.index == index:
            return m
    return None


def suspect_mode(modes_list: list[Mode], state_name: str) -> Mode | None:
    """The constrained mode in which the state ``state_name`` (a STATE_NAMES entry) participates most --
    the mode a divergence reported on that state most likely is."""
    best, val = None, -1.0
    names = list(rt_state_names(len(modes_list[0].participation) if modes_list else 28))
    if state_name not in names:
        return None
    k = names.index(state_name)
    for m in modes_list:
        if m.kind not in ("damped", "undamped"):
            continue
        if m.participation[k] > val:
            best, val = m, float(m.participation[k])
    return best
