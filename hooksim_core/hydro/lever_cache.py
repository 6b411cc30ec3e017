"""An on-disk cache for the righting-lever table in the equivalent wave (a few seconds to build).

The table depends only on the hull, the loading condition and the grid, so it is computed once per
loading condition and stored under ``$HOOKSIM_CACHE_DIR`` (default ``$XDG_CACHE_HOME/hooksim`` or
``~/.cache/hooksim``), keyed by a hash of everything it depends on, the code of
``hooksim_core.hydro.hydrostatics`` included: a change of the hull, of KG or of the method gives a new key.
"""

from __future__ import annotations

import hashlib
import inspect
import os
from pathlib import Path

import numpy as np

from hooksim_core.hydro import hydrostatics
from hooksim_core.hydro.hull import Hull
from hooksim_core.hydro.hydrostatics import LeverTable, lever_table
from hooksim_core.model.description import Vessel


def cache_dir() -> Path:
    """Where hooksim keeps computed tables."""
    if "HOOKSIM_CACHE_DIR" in os.environ:
        return Path(os.environ["HOOKSIM_CACHE_DIR"])
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "hooksim"


def _key(hull: Hull, vessel: Vessel) -> str:
    digest = hashlib.sha256()
    digest.update(inspect.getsource(hydrostatics).encode())
    digest.update(np.ascontiguousarray(hull.x_m).tobytes())
    for section in hull.sections_yz_m:
        digest.update(np.ascontiguousarray(section).tobytes())
    digest.update(repr((hull.symmetric, vessel.mass_kg, vessel.kg_m, vessel.length_pp_m)).encode())
    return digest.hexdigest()[:24]


def cached_lever_table(hull: Hull, vessel: Vessel) -> LeverTable:
    """``hydrostatics.lever_table(hull, vessel)`` with its default grid, from the cache when it is there."""
    path = cache_dir() / f"lever-table-{_key(hull, vessel)}.npz"
    try:
        with np.load(path) as data:
            return LeverTable(
                table_m=data["table_m"],
                heel_step_rad=float(data["heel_step_rad"]),
                height_step_m=float(data["height_step_m"]),
                crest_step_m=float(data["crest_step_m"]),
                wave_length_m=float(data["wave_length_m"]),
                build_time_s=float(data["build_time_s"]),
                free_trim=bool(data["free_trim"]),
            )
    except (OSError, KeyError, ValueError):
        pass  # not there yet, or unreadable: build it (again)
    table = lever_table(hull, vessel)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        partial = path.with_suffix(f".{os.getpid()}.tmp.npz")
        np.savez(
            partial,
            table_m=table.table_m,
            heel_step_rad=table.heel_step_rad,
            height_step_m=table.height_step_m,
            crest_step_m=table.crest_step_m,
            wave_length_m=table.wave_length_m,
            build_time_s=table.build_time_s,
            free_trim=table.free_trim,
        )
        os.replace(partial, path)  # atomic: concurrent runs never read half a file
    except OSError:
        pass  # a read-only home: the table is rebuilt next time
    return table
