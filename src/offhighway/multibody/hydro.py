"""The hydro-pneumatic front struts on the multibody model: their states, the force element's
user function, the commit after a converged step and the levelling controller.

The force comes from the shared compiled kernel
:func:`offhighway.suspension.hydropneumatic.strut_step` (the strut rig and the real-time model
call the same physics).  Per front side the strut carries three states (piston- and annulus-side
gas temperatures [K], oil volume added [m^3], :data:`~offhighway.suspension.hydropneumatic.STATE_NAMES`).
They are integrated by the **trapezoidal rule over the implicit step**, like the tyres' transient
slips: the Exudyn ``springForceUserFunction`` advances them from the committed start values
``state0`` / ``dstate0`` to the current Newton iterate's end state (``state1``, not kept), and
:meth:`HydroStruts.commit`, called once per converged step, evaluates the strut at the converged
compression and rate and makes ``state1`` / ``dstate1`` the next step's start values.  In the
static equilibrium (:attr:`HydroStruts.h` = 0) the states are held.

Levelling: the digital ride-height controller
(:func:`~offhighway.suspension.hydropneumatic.levelling_step`) is sampled with the driver at the
start of a step, on the committed compression; its flow is held until the next sample (the start
derivative is re-evaluated with the new flow: a zero-order hold over the step).
"""

from __future__ import annotations

import numpy as np

from ..suspension.hydropneumatic import N_OUT, N_STATES, levelling_params, levelling_step, strut_eval, strut_step

#: per side, the values :meth:`HydroStruts.record` returns: the strut channels' order
RECORD = ("force", "pressure", "gas_temperature", "oil_volume")


class HydroStruts:
    """States and force law of the two front struts (``tags`` in order, e.g. ("fl", "fr")) of
    :class:`~offhighway.suspension.hydropneumatic.HydroStrut` ``strut``."""

    def __init__(self, strut, tags=("fl", "fr")):
        self.strut = strut
        self.tags = tuple(tags)
        self.index = {t: i for i, t in enumerate(self.tags)}
        n = len(self.tags)
        self.sp = strut.packed()
        self.lv = levelling_params(strut)
        self.state0 = np.tile(strut.initial_state(), (n, 1))
        self.dstate0 = np.zeros((n, N_STATES))
        self.state1 = self.state0.copy()
        self.dstate1 = np.zeros((n, N_STATES))
        self.out_it = np.zeros((n, N_OUT))  # the current Newton iterate's outputs (scratch)
        self.out = np.zeros((n, N_OUT))  # at the committed state
        self.q = np.zeros(n)  # levelling flow [m^3/s], held between samples
        self.mem = np.zeros((n, 2))  # controller memory (valve mode, time outside the band)
        self.x = np.zeros(n)  # committed compression [m] and rate [m/s]
        self.v = np.zeros(n)
        self.force = np.zeros(n)  # committed push-apart force [N]
        self.h = 0.0  # the step [s]; 0: states held (static equilibrium)
        self._scratch = np.zeros(N_STATES)
        self._scratch_out = np.zeros(N_OUT)
        self._ufs = {}

    # ------------------------------------------------------------------ the force element
    def user_function(self, tag):
        """Exudyn ``springForceUserFunction`` of strut ``tag``: compression ``x = -deltaL``, rate
        ``v = -deltaL_t``; returns the tension force ``-F``."""
        i = self.index[tag]
        sp, q = self.sp, self.q
        s0, ds0, s1, ds1, out = self.state0[i], self.dstate0[i], self.state1[i], self.dstate1[i], self.out_it[i]

        def strut_force(mbs_, t, itemNumber, deltaL, deltaL_t, stiffness, damping, force):
            return -strut_step(sp, -deltaL, -deltaL_t, s0, ds0, q[i], self.h, s1, ds1, out)

        self._ufs[tag] = strut_force  # keep it alive
        return strut_force

    # ------------------------------------------------------------------ states
    def set_state(self, tag, state, x, v=0.0):
        """Set strut ``tag``'s state (3) at compression ``x``, rate ``v``: its derivative and
        outputs evaluated there (with the held levelling flow)."""
        i = self.index[tag]
        self.state0[i] = state
        self.x[i], self.v[i] = x, v
        self.force[i] = strut_eval(self.sp, float(x), float(v), self.state0[i], self.q[i], self.dstate0[i], self.out[i])
        self.state1[i] = self.state0[i]
        self.dstate1[i] = self.dstate0[i]
        return self.force[i]

    def static_force(self, tag, x):
        """Push-apart force [N] of strut ``tag`` at rest at compression ``x`` with its held state."""
        i = self.index[tag]
        return float(strut_eval(self.sp, float(x), 0.0, self.state0[i], self.q[i], self._scratch, self._scratch_out))

    def commit(self, tag, x, v):
        """End of a converged step ending at compression ``x``, rate ``v``: advance the states over
        the step (trapezoidal, :func:`strut_step`) and make them the next step's start values."""
        i = self.index[tag]
        s1, ds1 = self.state1[i], self.dstate1[i]
        F = strut_step(
            self.sp, float(x), float(v), self.state0[i], self.dstate0[i], self.q[i], self.h, s1, ds1, self.out[i]
        )
        self.state0[i] = s1
        self.dstate0[i] = ds1
        self.x[i], self.v[i], self.force[i] = x, v, F
        return F

    def level(self, period):
        """One sample of each side's levelling controller on the committed compression; a new flow
        re-evaluates the start derivative (the flow is held over the coming steps)."""
        for i in range(len(self.tags)):
            qn = levelling_step(self.lv, self.mem[i], float(self.x[i]), float(period))
            if qn != self.q[i]:
                self.q[i] = qn
                strut_eval(
                    self.sp, float(self.x[i]), float(self.v[i]), self.state0[i], qn, self.dstate0[i], self._scratch_out
                )

    def record(self) -> np.ndarray:
        """(n sides, 4): :data:`RECORD` at the committed state (force [N], piston-side cylinder
        pressure [Pa], piston-side gas temperature [K], oil volume added [m^3])."""
        return np.column_stack([self.force, self.out[:, 0], self.state0[:, 0], self.state0[:, 2]])
