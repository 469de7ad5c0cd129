"""The K&C table files by their historic module path: :func:`read_kc` and :func:`write_kc` live in
:mod:`offhighway.kinematics.tables` with the tables they read and write."""

from .tables import CSV_MAGIC, FORMAT, VERSION, read_kc, write_kc

__all__ = ["read_kc", "write_kc", "FORMAT", "VERSION", "CSV_MAGIC"]
