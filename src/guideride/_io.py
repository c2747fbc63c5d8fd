"""Atomic file output: every file the package writes goes through here.

A file is written to a temporary file beside its destination and renamed into
place, so an interrupted or failed write never leaves a half-finished file.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

import numpy as np


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` on success.

    On any exception (KeyboardInterrupt included) the temporary file is
    removed and ``path`` is left as it was.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    try:
        yield Path(tmp)
        # mkstemp makes the file private (0600); give it the permissions an
        # ordinary open() would have given it
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def atomic_write(path: str | os.PathLike, data: str | bytes) -> Path:
    """Write text (UTF-8) or bytes to ``path`` atomically; returns the path."""
    with atomic_path(path) as tmp:
        if isinstance(data, bytes):
            tmp.write_bytes(data)
        else:
            with open(tmp, "w", encoding="utf-8", newline="") as fh:
                fh.write(data)
    return Path(path)


def netcdf_engine() -> str:
    """``h5netcdf`` (NetCDF4; h5py is a dependency) if importable, else
    scipy's NetCDF3 writer."""
    try:
        import h5netcdf  # noqa: F401
        import h5py  # noqa: F401
    except ImportError:  # pragma: no cover - both are dependencies
        return "scipy"
    return "h5netcdf"


def write_netcdf(ds, path: str | os.PathLike, *, engine: str | None = None) -> Path:
    """Save an ``xarray.Dataset`` to NetCDF atomically.

    Object-dtype strings become fixed strings, dict/bool attributes become
    JSON text, and for NetCDF3 (scipy) integers become int32. The engine is
    stored in the ``netcdf_engine`` attribute. Both engines read back with
    ``xarray.open_dataset``.
    """
    engine = engine or netcdf_engine()
    ds = ds.copy()
    for name in list(ds.variables):
        if ds[name].dtype == object:
            ds[name] = ds[name].astype(str)
    if engine == "scipy":
        for name in list(ds.variables):
            if ds[name].dtype.kind in "iu":
                ds[name] = ds[name].astype(np.int32)
    ds.attrs = {k: (json.dumps(v) if isinstance(v, (dict, bool)) else v)
                for k, v in ds.attrs.items()}
    ds.attrs["netcdf_engine"] = engine
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, engine=engine)
    return Path(path)
