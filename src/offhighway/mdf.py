"""ASAM MDF4 files (``.mf4``): a :class:`~offhighway.result.Result` written and read back, and the
numeric channels of any MDF4 file (a logger's measurement).

The layout, the limits and the errors are those of the codec, :mod:`offhighway.mdf_codec`, which
this module names in full; :func:`read_mdf` is :meth:`Result.from_mdf
<offhighway.result.Result.from_mdf>` (the result type builds itself from the codec's parts, so the
codec and the result type do not import each other).
"""

from __future__ import annotations

from pathlib import Path

from .mdf_codec import (
    GROUP_COMMENT,
    MAX_MDF_BYTES,
    MDF_SUFFIXES,
    META_ATTACHMENT,
    MdfChannel,
    MdfFile,
    attach_meta,
    is_mdf,
    mdf_bytes,
    read_result_parts,
    saved_bytes,
    write_mdf,
)
from .result import Result


def read_mdf(path: str | Path, group: int | None = None) -> Result:
    """A :class:`~offhighway.result.Result` from an MDF4 file written by :func:`write_mdf`, or any
    MDF4 file whose channels share one channel group (channel names and units as they are, no
    conversion).  ``group``: the channel group to read from a file with several (its channels
    only); without it such a file is a :class:`~offhighway.errors.FileFormatError` naming the
    groups, since one time base cannot hold them (:func:`offhighway.validation.read_measurement`
    resamples them)."""
    return Result.from_mdf(path, group)


__all__ = [
    "write_mdf",
    "read_mdf",
    "mdf_bytes",
    "MdfFile",
    "MdfChannel",
    "META_ATTACHMENT",
    "MAX_MDF_BYTES",
    "is_mdf",
    "attach_meta",
    "saved_bytes",
    "read_result_parts",
    "GROUP_COMMENT",
    "MDF_SUFFIXES",
]
