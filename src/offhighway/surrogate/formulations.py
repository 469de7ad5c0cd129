"""The surrogate's formulations by name (no imports: the command line lists them without loading
the training code or numba)."""

#: ``state-mlp``: a network of the strut's states and inputs; ``narx``: of lagged inputs and outputs
FORMULATIONS = ("state-mlp", "narx")
