"""Neural surrogates of the hydro-pneumatic strut, made by the project from its own physics model.

* :mod:`.data` -- training data: the strut rig, the real-time model's maneuvers, measured records;
* :mod:`.train` -- the formulations (``state-mlp``, ``narx``), seeded training with scikit-learn,
  the weights file (:mod:`offhighway.suspension.surrogate_weights`), the learning curve;
* :mod:`.checks` -- accuracy on held-out data, the rig's loops, the vehicle models with the
  surrogate against the physics strut;
* :mod:`.loop` -- the formulations in a fixed-step loop (a mass on the strut over a moving base);
* ``offhighway surrogate data|train|check`` is :mod:`offhighway.cli.surrogate`.

The inference kernel and the strut type the vehicle file names (``type = "surrogate"``) live
below the models, in :mod:`offhighway.suspension.surrogate_kernel` and
:mod:`offhighway.suspension.surrogate_strut`; see ``docs/surrogate.md``.
"""
