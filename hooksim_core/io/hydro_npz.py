"""Our hydrodynamic database file ``hooksim-hydro/1``: a compressed NumPy ``.npz`` of a
:class:`~hooksim_core.hydro.database.HydroDatabase` (one array per field, complex arrays as complex128, the
provenance as a JSON string).

We chose npz over NetCDF because it needs nothing beyond numpy, which is a runtime dependency already:
reading the shipped database must not pull in xarray and a NetCDF library.  NetCDF (Capytaine's format) is
read through the optional ``hydro`` extra only (:mod:`hooksim_core.io.capytaine`).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from hooksim_core.errors import InputError
from hooksim_core.hydro.database import FORMAT, STORED_FIELDS, HydroDatabase


def save_database(db: HydroDatabase, path: str | os.PathLike[str]) -> Path:
    """Write ``db`` as a ``hooksim-hydro/1`` compressed npz file (the suffix ``.npz`` is added if missing)."""
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_name(path.name + ".npz")
    # Any: numpy's stub reads **arrays as if a key could be its allow_pickle flag
    arrays: dict[str, Any] = {name: np.asarray(getattr(db, name)) for name in STORED_FIELDS}
    arrays["format"] = np.array(FORMAT)
    arrays["provenance"] = np.array(json.dumps(db.provenance, allow_nan=False, sort_keys=True))
    with open(path, "wb") as handle:
        np.savez_compressed(handle, **arrays)
    return path


def load_database(path: str | os.PathLike[str], shown_as: str | None = None) -> HydroDatabase:
    """Read a ``hooksim-hydro/1`` npz file (the shipped case-study database:
    :func:`hooksim_core.case_study.hydro_database`).  ``shown_as``: the file's name in messages and
    ``HydroDatabase.source`` (default: ``path`` as given).

    Raises
    ------
    InputError
        File missing or not an npz of this format, a field missing or of the wrong shape, NaN values.
    """
    source = str(path) if shown_as is None else shown_as
    if not Path(path).is_file():
        raise InputError(f"{source}: file not found")
    try:
        with open(path, "rb") as handle, np.load(handle, allow_pickle=False) as data:
            contents = {name: data[name] for name in data.files}
    except (OSError, ValueError, EOFError) as exc:
        raise InputError(f"{source}: not a {FORMAT} npz file ({exc})") from None
    fmt = str(contents.get("format", ""))
    if fmt != FORMAT:
        raise InputError(f"{source}: format {fmt!r}, expected {FORMAT!r}")
    missing = [name for name in (*STORED_FIELDS, "provenance") if name not in contents]
    if missing:
        raise InputError(f"{source}: missing field(s) {', '.join(missing)}")
    try:
        provenance = json.loads(str(contents["provenance"]))
    except json.JSONDecodeError as exc:
        raise InputError(f"{source}: provenance is not JSON: {exc}") from None
    provenance["source"] = source
    kwargs: dict[str, Any] = {name: contents[name] for name in STORED_FIELDS}
    for name in ("water_depth_m", "rho", "g"):
        kwargs[name] = float(kwargs[name])
    kwargs["time_convention"] = str(kwargs["time_convention"])
    return HydroDatabase(**kwargs, provenance=provenance)
