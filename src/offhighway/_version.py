"""The package's version, in one place: ``offhighway.__version__``, the build (pyproject reads it
here) and every result's provenance take it from this module, which imports nothing."""

__version__ = "0.2.0"
