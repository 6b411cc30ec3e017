"""Capytaine at the edge: its datasets to and from :class:`~hooksim_core.hydro.database.HydroDatabase`, the
hull mesh, and the BEM solve behind ``hooksim hydro compute``.

Capytaine (https://github.com/capytaine/capytaine, Apache-2.0) and xarray/netCDF4 are the optional
``hydro`` extra (``pip install 'hooksim[hydro]'``); this module imports them only inside the functions
that need them, so ``import hooksim_core`` and the shipped database work without them.

Capytaine's conventions are ours (``e^{-i w t}``, ``wave_direction`` = encounter angle, DOFs Surge ...
Yaw about ``rotation_center``) except for the frame: its origin lies on the free surface and its phases
refer to the incident wave at x = y = 0.  :func:`database_from_dataset` places the ship frame at the CG
(``center_of_mass``), refers the phases to the reference point and shifts everything to the CG.

The mesh (:func:`mesh_hull`) is built from half sections (port side, keel first, as in the offsets format
of :mod:`hooksim_core.hydro.hull`) clipped at the waterline, resampled to a structured grid of quadrilateral
panels (warped ones split into triangles, so that the mirrored half is exactly symmetric), closed by flat
end caps where an end section is immersed (a transom), and a lid of panels on the
inner free surface (z = 0) that removes the irregular frequencies.  Capytaine mirrors the port half
(``ReflectionSymmetricMesh``, plane xOz), which halves the cost of each solve.
"""

from __future__ import annotations

import math
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import HooksimError, InputError
from hooksim_core.hydro.database import (
    HydroDatabase,
    normalise_heading,
    rigid_body_transform,
    shift_reference_point,
    wavenumber,
)

CAPYTAINE_DOFS = ("Surge", "Sway", "Heave", "Roll", "Pitch", "Yaw")
_FREQUENCY_DIMS = ("omega", "freq", "period", "wavenumber", "wavelength")
EXTRA_HINT = "install the optional hydro extra: pip install 'hooksim[hydro]' (capytaine, xarray, netCDF4)"


def require(module: str) -> Any:
    """Import an optional dependency of the hydro extra, or raise HooksimError saying how to install it."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError as exc:
        raise HooksimError(f"{module} is not installed ({exc}): {EXTRA_HINT}") from None


# --------------------------------------------------------------------------------------------------------
# Datasets (NetCDF) <-> database
# --------------------------------------------------------------------------------------------------------


def _merge_complex(ds: Any) -> Any:
    """Capytaine's NetCDF stores complex arrays with a leading 'complex' dimension (re, im)."""
    if "complex" not in ds.dims:
        return ds
    ds = ds.copy()
    for name in list(ds.data_vars):
        da = ds[name]
        if "complex" in da.dims:
            ds[name] = da.sel(complex="re") + 1j * da.sel(complex="im")
    return ds.drop_vars("complex")


def _scalar(ds: Any, name: str, source: str, default: float | None = None) -> float:
    if name not in ds.variables:
        if default is None:
            raise InputError(f"{source}: no {name!r} in the dataset")
        return default
    values = np.atleast_1d(np.asarray(ds[name].values, dtype=float))
    if values.size != 1:
        raise InputError(
            f"{source}: {values.size} values of {name!r} ({values.tolist()}): a database has one; "
            f"select one first, e.g. ds.sel({name}={values[0]!r})"
        )
    return float(values[0])


def _vector(ds: Any, name: str) -> npt.NDArray[np.float64] | None:
    if name not in ds.variables:
        return None
    values = np.asarray(ds[name].values, dtype=float).reshape(-1)
    return values if values.size == 3 else None


def database_from_dataset(
    ds: Any,
    *,
    source: str = "Capytaine dataset",
    cg_m: Sequence[float] | None = None,
    mass_matrix: npt.NDArray[np.float64] | None = None,
    hydrostatic_stiffness: npt.NDArray[np.float64] | None = None,
    provenance: dict[str, Any] | None = None,
) -> HydroDatabase:
    """A database at the CG from a Capytaine dataset (``assemble_dataset`` / ``fill_dataset`` output).

    Parameters
    ----------
    ds : xarray.Dataset
        With ``added_mass``, ``radiation_damping`` (dims frequency, radiating_dof, influenced_dof) and
        ``excitation_force`` or ``Froude_Krylov_force`` + ``diffraction_force`` (frequency,
        wave_direction, influenced_dof), the six rigid-body DOFs, and a ``rotation_center``.
    cg_m : (3,) floats, optional
        The CG in Capytaine's coordinates [m]; default the dataset's ``center_of_mass``.
    mass_matrix : (6, 6) array, optional
        Dry mass matrix about the CG [kg, kg m^2]; default the dataset's ``inertia_matrix`` (about the
        rotation centre).
    hydrostatic_stiffness : (6, 6) array, optional
        About the rotation centre; default the dataset's ``hydrostatic_stiffness``.

    Raises
    ------
    InputError
        A variable, DOF or coordinate is missing, a parameter (rho, g, depth, speed) has several values,
        the forward speed is not zero, values are NaN.
    """
    for name in ("added_mass", "radiation_damping"):
        if name not in ds:
            raise InputError(f"{source}: no {name!r} in the dataset (a radiation problem result)")
    if "excitation_force" in ds:
        exc = ds["excitation_force"]
    elif "Froude_Krylov_force" in ds and "diffraction_force" in ds:
        exc = ds["Froude_Krylov_force"] + ds["diffraction_force"]
    else:
        raise InputError(f"{source}: no 'excitation_force' (or Froude_Krylov_force + diffraction_force)")
    speed = _scalar(ds, "forward_speed", source, default=0.0)
    if speed != 0.0:
        raise InputError(f"{source}: forward_speed = {speed} m/s: the database is for zero speed")
    rho = _scalar(ds, "rho", source)
    g = _scalar(ds, "g", source)
    depth = _scalar(ds, "water_depth", source, default=math.inf)

    freq_dims = [d for d in _FREQUENCY_DIMS if d in ds["added_mass"].dims]
    if len(freq_dims) != 1:
        raise InputError(
            f"{source}: added_mass needs one frequency dimension, has dims {ds['added_mass'].dims}"
        )
    fdim = freq_dims[0]
    if "omega" not in ds.variables:
        raise InputError(f"{source}: no 'omega' coordinate")
    omega = np.asarray(ds["omega"].values, dtype=float).reshape(-1)
    order = np.argsort(omega)

    def dofs_of(da: Any, dim: str) -> None:
        names = [str(v) for v in da[dim].values]
        missing = [d for d in CAPYTAINE_DOFS if d not in names]
        if missing:
            raise InputError(f"{source}: {da.name or 'variable'} lacks {dim} {', '.join(missing)}")

    def radiation(name: str) -> npt.NDArray[np.float64]:
        da = ds[name]
        for extra in [d for d in da.dims if d not in (fdim, "radiating_dof", "influenced_dof")]:
            da = da.isel({extra: 0})  # e.g. a spurious wave_direction (Capytaine issue 574): all equal
        dofs_of(da, "radiating_dof")
        dofs_of(da, "influenced_dof")
        da = da.sel(influenced_dof=list(CAPYTAINE_DOFS), radiating_dof=list(CAPYTAINE_DOFS))
        return np.real(da.transpose(fdim, "influenced_dof", "radiating_dof").values)[order]

    added_mass, damping = radiation("added_mass"), radiation("radiation_damping")
    if "wave_direction" not in exc.dims:
        raise InputError(f"{source}: the excitation has no wave_direction dimension")
    dofs_of(exc, "influenced_dof")
    exc = exc.sel(influenced_dof=list(CAPYTAINE_DOFS)).transpose(fdim, "wave_direction", "influenced_dof")
    excitation = np.asarray(exc.values, dtype=complex)[order]
    beta = np.asarray(exc["wave_direction"].values, dtype=float)
    omega = omega[order]

    # Headings in [0, 2 pi), duplicates (0 and 2 pi) merged when they agree.
    mu = normalise_heading(beta)
    h_order = np.argsort(mu, kind="stable")
    mu, excitation = mu[h_order], excitation[:, h_order]
    keep = np.ones(mu.size, dtype=bool)
    for i in range(1, mu.size):
        if abs(mu[i] - mu[i - 1]) < 1e-9:
            scale = max(np.abs(excitation[:, i]).max(), 1e-300)
            if np.abs(excitation[:, i] - excitation[:, i - 1]).max() > 1e-6 * scale:
                raise InputError(
                    f"{source}: wave directions {math.degrees(mu[i]):.3f} deg given twice (mod 360) with "
                    "different excitation"
                )
            keep[i] = False
    mu, excitation = mu[keep], excitation[:, keep]

    rotation_center = _vector(ds, "rotation_center")
    if rotation_center is None:
        raise InputError(f"{source}: no 'rotation_center' coordinate: the reference point of the moments")
    cg = _vector(ds, "center_of_mass") if cg_m is None else np.asarray(cg_m, dtype=float)
    if cg is None or cg.shape != (3,):
        raise InputError(f"{source}: no 'center_of_mass' in the dataset: give the CG (Capytaine coordinates)")
    reference = rotation_center - cg  # ship frame

    if hydrostatic_stiffness is None:
        if "hydrostatic_stiffness" not in ds:
            raise InputError(f"{source}: no 'hydrostatic_stiffness' in the dataset: give it")
        hs = ds["hydrostatic_stiffness"].sel(
            influenced_dof=list(CAPYTAINE_DOFS), radiating_dof=list(CAPYTAINE_DOFS)
        )
        hydrostatic_stiffness = np.real(hs.transpose("influenced_dof", "radiating_dof").values)
    if mass_matrix is None:
        if "inertia_matrix" not in ds:
            raise InputError(f"{source}: no 'inertia_matrix' in the dataset: give the mass matrix")
        im = ds["inertia_matrix"].sel(influenced_dof=list(CAPYTAINE_DOFS), radiating_dof=list(CAPYTAINE_DOFS))
        mass_at_reference = np.real(im.transpose("influenced_dof", "radiating_dof").values)
    else:
        # given about the CG: refer it to the rotation centre like the other matrices
        t_inv = np.linalg.inv(rigid_body_transform(reference))
        mass_at_reference = t_inv.T @ np.asarray(mass_matrix, dtype=float) @ t_inv

    # Phases: Capytaine refers them to x = y = 0 (its origin); ours to the reference point.
    k = wavenumber(omega, depth, g)
    d = rotation_center[0] * np.cos(mu) + rotation_center[1] * np.sin(mu)
    excitation = excitation * np.exp(-1j * k[:, None] * d[None, :])[:, :, None]

    prov = {"source": source, "reader": "hooksim_core.io.capytaine.database_from_dataset"}
    for key in ("capytaine_version", "start_of_computation", "method", "green_function", "engine"):
        if key in ds.attrs:
            prov[key] = str(ds.attrs[key])
    prov.update(provenance or {})
    prov["capytaine_frame_cg_m"] = cg.tolist()
    db = HydroDatabase(
        omega_rad_s=omega,
        heading_rad=mu,
        added_mass=added_mass,
        radiation_damping=damping,
        excitation=excitation,
        hydrostatic_stiffness=hydrostatic_stiffness,
        mass_matrix=mass_at_reference,
        reference_point_m=reference,
        water_depth_m=depth,
        rho=rho,
        g=g,
        provenance=prov,
    )
    return shift_reference_point(db)


def dataset_from_database(db: HydroDatabase, cg_m: Sequence[float] = (0.0, 0.0, 0.0)) -> Any:
    """The database as a Capytaine-style xarray.Dataset (for Capytaine's exporters, e.g. to WAMIT).

    Coordinates are Capytaine's with the origin placed so that the CG is at ``cg_m``; the rotation centre
    is the database's reference point.  Phases are re-referred to Capytaine's origin.
    """
    xr = require("xarray")
    cg = np.asarray(cg_m, dtype=float)
    rotation_center = db.reference_point_m + cg
    k = wavenumber(db.omega_rad_s, db.water_depth_m, db.g)
    d = rotation_center[0] * np.cos(db.heading_rad) + rotation_center[1] * np.sin(db.heading_rad)
    excitation = db.excitation * np.exp(1j * k[:, None] * d[None, :])[:, :, None]
    dofs = list(CAPYTAINE_DOFS)
    coords = {
        "omega": ("omega", db.omega_rad_s),
        "period": ("omega", 2.0 * math.pi / db.omega_rad_s),
        "wavenumber": ("omega", k),
        "wave_direction": ("wave_direction", db.heading_rad),
        "influenced_dof": ("influenced_dof", dofs),
        "radiating_dof": ("radiating_dof", dofs),
        "rho": db.rho,
        "g": db.g,
        "water_depth": db.water_depth_m,
        "forward_speed": 0.0,
        "space_coordinate": ("space_coordinate", ["x", "y", "z"]),
        "rotation_center": ("space_coordinate", rotation_center),
        "center_of_mass": ("space_coordinate", cg),
    }
    matrix_dims = ("influenced_dof", "radiating_dof")
    return xr.Dataset(
        {
            "added_mass": (("omega", *matrix_dims), db.added_mass),
            "radiation_damping": (("omega", *matrix_dims), db.radiation_damping),
            "excitation_force": (("omega", "wave_direction", "influenced_dof"), excitation),
            "hydrostatic_stiffness": (matrix_dims, db.hydrostatic_stiffness),
            "inertia_matrix": (matrix_dims, db.mass_matrix),
        },
        coords=coords,
        attrs={"source": db.source},
    )


def read_netcdf(
    path: str | os.PathLike[str],
    *,
    cg_m: Sequence[float] | None = None,
    mass_matrix: npt.NDArray[np.float64] | None = None,
    hydrostatic_stiffness: npt.NDArray[np.float64] | None = None,
) -> HydroDatabase:
    """Read a Capytaine NetCDF file (``cpt.export_dataset(path, ds)``) into a database at the CG.

    Needs xarray and a NetCDF engine (netCDF4 or h5netcdf) from the hydro extra.  See
    :func:`database_from_dataset` for the arguments and the checks.
    """
    xr = require("xarray")
    source = str(path)
    if not Path(path).is_file():
        raise InputError(f"{source}: file not found")
    try:
        with xr.open_dataset(path) as raw:
            ds = _merge_complex(raw.load())
    except (OSError, ValueError) as exc:
        raise InputError(
            f"{source}: cannot read as NetCDF ({exc}); {EXTRA_HINT} if an engine is missing"
        ) from None
    return database_from_dataset(
        ds,
        source=source,
        cg_m=cg_m,
        mass_matrix=mass_matrix,
        hydrostatic_stiffness=hydrostatic_stiffness,
        provenance={"file_format": "Capytaine NetCDF"},
    )


# --------------------------------------------------------------------------------------------------------
# The hull and its mesh
# --------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class HullSections:
    """Half sections of a port/starboard symmetric hull (the form of ``hooksim_core.hydro.hull.Hull``).

    Attributes
    ----------
    x_m : np.ndarray, shape (n_st,)
        Station positions, ascending (x forward) [m].
    sections_yz_m : tuple of np.ndarray, each (n_i, 2)
        Port half sections (y >= 0, z up from the baseline), keel on the centreline first [m].
    description : dict
        How the sections were made (for the provenance).
    """

    x_m: npt.NDArray[np.float64]
    sections_yz_m: tuple[npt.NDArray[np.float64], ...]
    description: dict[str, Any] = field(default_factory=dict)


def parametric_hull(
    length_m: float,
    breadth_m: float,
    draught_m: float,
    displaced_volume_m3: float,
    km_m: float | None = None,
    *,
    bilge_radius_m: float = 2.5,
    parallel_midbody_fraction: float = 0.2,
    depth_m: float | None = None,
    n_stations: int = 121,
) -> HullSections:
    """A box-like hull with a bilge radius and fined ends, of a given displacement and (optionally) KM.

    Midship section: a rectangle B x D with circular bilges of radius R, half-breadth y_M(z).  Elsewhere
    the half-breadths are scaled, fore and aft alike (LCB amidships, x = 0 at L/2):

        y(x, z) = y_M(z) w,   w = 1 - xi^p(zeta),   p(zeta) = p_b + (p_t - p_b) zeta,   zeta = min(z / T, 1),

    with w = 1 in the parallel middle body (a fraction f of L about amidships) and xi from 0 at its ends to
    1 at the perpendiculars (the stem and stern are vertical knife edges).  A small p_b gives V-shaped ends
    below a fuller waterplane (p_t).  p_b and p_t are solved so that the hull displaces
    ``displaced_volume_m3`` at T and its KM = KB + BM equals ``km_m`` (for the vessel: KG + GM); without
    ``km_m`` a single exponent (p_b = p_t) is solved from the volume.  An alternative to a vessel's hull
    offsets (``hooksim_core.hydro.hull``) for a vessel that has none.
    """
    from scipy.optimize import brentq

    length, breadth, draught = float(length_m), float(breadth_m), float(draught_m)
    radius, f = float(bilge_radius_m), float(parallel_midbody_fraction)
    depth = 1.5 * draught if depth_m is None else float(depth_m)
    if not (0.0 < radius <= min(breadth / 2.0, draught) and 0.0 <= f < 1.0 and depth > draught):
        raise InputError(
            f"parametric hull: bilge radius {radius} m must be in (0, min(B/2, T)], the middle-body "
            f"fraction {f} in [0, 1) and the depth {depth} m above the draught {draught} m"
        )

    def y_mid(z: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        zz = np.minimum(z, radius)
        arc = breadth / 2.0 - radius + np.sqrt(np.maximum(radius**2 - (radius - zz) ** 2, 0.0))
        return np.where(z < radius, arc, breadth / 2.0)

    def half_breadth(
        x: npt.NDArray[np.float64], z: npt.NDArray[np.float64], p_b: float, p_t: float
    ) -> npt.NDArray[np.float64]:
        xi = np.clip((np.abs(x) - f * length / 2.0) / ((1.0 - f) * length / 2.0), 0.0, 1.0)[:, None]
        p = p_b + (p_t - p_b) * np.clip(z / draught, 0.0, 1.0)[None, :]
        return y_mid(z)[None, :] * (1.0 - xi**p)

    x_q = np.linspace(-length / 2.0, length / 2.0, 241)
    z_q = np.concatenate(
        [radius * (1.0 - np.cos(np.linspace(0.0, math.pi / 2.0, 60))), np.linspace(radius, draught, 121)[1:]]
    )

    def hydrostatics(p_b: float, p_t: float) -> tuple[float, float]:
        y = half_breadth(x_q, z_q, p_b, p_t)
        volume = float(np.trapezoid(np.trapezoid(2.0 * y, z_q, axis=1), x_q))
        kb = float(np.trapezoid(np.trapezoid(2.0 * y * z_q, z_q, axis=1), x_q)) / volume
        inertia = float(np.trapezoid(2.0 / 3.0 * y[:, -1] ** 3, x_q))
        return volume, kb + inertia / volume

    def p_b_for(p_t: float | None) -> float:
        def excess(p_b: float) -> float:
            return hydrostatics(p_b, p_b if p_t is None else p_t)[0] - displaced_volume_m3

        lo, hi = 0.02, 50.0
        if excess(lo) * excess(hi) > 0.0:
            raise InputError(
                f"parametric hull: no section shape of L {length} m, B {breadth} m, T {draught} m displaces "
                f"{displaced_volume_m3:.1f} m^3 with a middle body of {f:.2f} L"
            )
        return float(brentq(excess, lo, hi, xtol=1e-10))

    if km_m is None:
        p_b = p_t = p_b_for(None)
    else:
        p_lo, p_hi = 0.05, 50.0
        grid = [p for p in np.geomspace(p_lo, p_hi, 14) if _feasible(p_b_for, p)]
        if not grid:
            raise InputError("parametric hull: no waterplane fullness gives the displacement")
        kms = [hydrostatics(p_b_for(p), p)[1] for p in grid]
        if not min(kms) <= km_m <= max(kms):
            raise InputError(
                f"parametric hull: KM = {km_m:.3f} m is out of reach; this form gives {min(kms):.2f} to "
                f"{max(kms):.2f} m at {displaced_volume_m3:.0f} m^3"
            )
        i = int(np.nonzero(np.diff(np.sign(np.array(kms) - km_m)))[0][0])
        p_t = float(brentq(lambda p: hydrostatics(p_b_for(p), p)[1] - km_m, grid[i], grid[i + 1], xtol=1e-10))
        p_b = p_b_for(p_t)
    volume, km = hydrostatics(p_b, p_t)

    x = np.linspace(-length / 2.0, length / 2.0, n_stations)
    z_side = np.concatenate([z_q, np.linspace(draught, depth, 9)[1:]])
    y = half_breadth(x, z_side, p_b, p_t)
    sections = []
    for row in y:
        bottom = np.c_[np.linspace(0.0, row[0], 12)[:-1], np.zeros(11)]
        sections.append(np.vstack([bottom, np.c_[row, z_side]]))
    area_mid = breadth * draught - (2.0 - math.pi / 2.0) * radius**2
    return HullSections(
        x_m=x,
        sections_yz_m=tuple(sections),
        description={
            "hull": "parametric (hooksim_core.io.capytaine.parametric_hull)",
            "length_m": length,
            "breadth_m": breadth,
            "draught_m": draught,
            "depth_m": depth,
            "bilge_radius_m": radius,
            "parallel_midbody_fraction": f,
            "end_exponent_bottom": p_b,
            "end_exponent_waterline": p_t,
            "volume_m3": volume,
            "km_m": km,
            "midship_coefficient": area_mid / (breadth * draught),
            "block_coefficient": volume / (length * breadth * draught),
            "waterplane_coefficient": float(
                np.trapezoid(2.0 * half_breadth(x_q, np.array([draught]), p_b, p_t)[:, 0], x_q)
            )
            / (length * breadth),
        },
    )


def _feasible(p_b_for: Callable[[float], float], p_t: float) -> bool:
    try:
        p_b_for(p_t)
    except InputError:
        return False
    return True


def hull_sections_from_hull(hull: Any) -> HullSections:
    """The half sections of a ``hooksim_core.hydro.hull.Hull`` (offsets), which must be symmetric."""
    if not getattr(hull, "symmetric", False):
        raise InputError(
            f"{getattr(hull, 'source', 'hull')}: the BEM mesh needs a port/starboard symmetric hull "
            "(half sections); this one has full contours"
        )
    return HullSections(
        x_m=np.asarray(hull.x_m, dtype=float),
        sections_yz_m=tuple(np.asarray(s, dtype=float) for s in hull.sections_yz_m),
        description={"hull": f"offsets {getattr(hull, 'source', '')}", "name": getattr(hull, "name", "")},
    )


def _wetted(section: npt.NDArray[np.float64], draught: float) -> npt.NDArray[np.float64] | None:
    """The part of a half section below the waterline z = T, ending on it; None if the keel is dry."""
    if section[0, 1] >= draught:
        return None
    points = [section[0]]
    for p, q in zip(section[:-1], section[1:], strict=True):
        if q[1] < draught:
            points.append(q)
            continue
        t = (draught - p[1]) / (q[1] - p[1])
        points.append(p + t * (q - p))
        return np.array(points)
    raise InputError(f"section ends at z = {section[-1, 1]:.3f} m, below the waterline {draught:.3f} m")


def _resample(polyline: npt.NDArray[np.float64], n: int) -> npt.NDArray[np.float64]:
    """n + 1 points evenly spaced in arc length along a polyline (its ends kept)."""
    seg = np.hypot(*np.diff(polyline, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0.0:
        return np.repeat(polyline[:1], n + 1, axis=0)
    t = np.linspace(0.0, s[-1], n + 1)
    return np.c_[np.interp(t, s, polyline[:, 0]), np.interp(t, s, polyline[:, 1])]


@dataclass(frozen=True)
class HullMesh:
    """Port half of the wetted hull and of the lid, in Capytaine's frame (z = 0 on the free surface).

    Attributes
    ----------
    hull_vertices, lid_vertices : np.ndarray, shape (n, 3)
        Vertices (x as the sections, y >= 0, z = z_baseline - T) [m].
    hull_faces, lid_faces : np.ndarray, shape (m, 4), int
        Quadrilaterals (a repeated vertex makes a triangle); hull normals point into the water, lid
        normals down.
    panel_size_m : float
        Target panel edge length [m].
    """

    hull_vertices: npt.NDArray[np.float64]
    hull_faces: npt.NDArray[np.int64]
    lid_vertices: npt.NDArray[np.float64]
    lid_faces: npt.NDArray[np.int64]
    panel_size_m: float

    @property
    def n_hull_panels(self) -> int:
        """Panels of the whole hull (both halves)."""
        return 2 * int(self.hull_faces.shape[0])

    @property
    def n_lid_panels(self) -> int:
        return 2 * int(self.lid_faces.shape[0])


def vector_areas(
    vertices: npt.NDArray[np.float64], faces: npt.NDArray[np.int64]
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """Vector area (1/2 d1 x d2 of the diagonals) and vertex centroid of each quadrilateral face."""
    a, b, c, d = (vertices[faces[:, i]] for i in range(4))
    return 0.5 * np.cross(c - a, d - b), 0.25 * (a + b + c + d)


def half_mesh_volume(mesh: HullMesh) -> float:
    """Displaced volume of the whole closed mesh (both halves; lid as the waterplane) [m^3].

    Divergence theorem with F = (0, 0, z) over the closed surface, normals out of the body (into the water):
    V = sum z_c S_z over the hull faces, times two for the mirrored half; the lid at z = 0 adds nothing.
    """
    s, c = vector_areas(mesh.hull_vertices, mesh.hull_faces)
    return float(2.0 * np.sum(c[:, 2] * s[:, 2]))


def _planar_faces(
    vertices: npt.NDArray[np.float64], faces: npt.NDArray[np.int64], warp_tol: float = 1e-9
) -> npt.NDArray[np.int64]:
    """Quads split into two triangles where they are warped or not convex; faces in the centre plane dropped.

    Capytaine computes a quad's centre and area from a split along one diagonal, and its mirror image
    (vertices reversed) from the other: for a warped or a non-convex quad the two differ (by up to
    centimetres here), and the solution loses its port/starboard symmetry (sway forces of 1e-3 in head
    seas).  Triangles have no such choice.  A non-convex quad is split through its reflex corner.  Faces
    with every vertex on y = 0 (a knife-edge stem, a skeg) would coincide with their mirror images; they are
    dropped, as are faces of zero area.  Triangles are written as quads with the last vertex repeated.
    """
    p = vertices[faces]  # (m, 4, 3)
    a, b, c, d = (p[:, i] for i in range(4))
    normal = np.cross(c - a, d - b)
    size = np.linalg.norm(normal, axis=1)
    unit = normal / np.where(size > 0.0, size, 1.0)[:, None]
    centre = p.mean(axis=1)
    warp = np.abs(np.einsum("mkj,mj->mk", p - centre[:, None], unit)).max(axis=1)
    diagonal = np.maximum(np.linalg.norm(c - a, axis=1), np.linalg.norm(d - b, axis=1))
    edges = np.roll(p, -1, axis=1) - p
    turns = np.einsum("mkj,mj->mk", np.cross(edges, np.roll(edges, -1, axis=1)), unit)
    tiny = 1e-12 * np.maximum(diagonal, 1e-300)[:, None] ** 2
    concave = np.any(turns < -tiny, axis=1)
    split = (warp > warp_tol * np.maximum(diagonal, 1e-300)) | concave
    # split along a-c unless the reflex corner is b or d (then along b-d)
    along_bd = concave & ((turns[:, 0] < -tiny[:, 0]) | (turns[:, 2] < -tiny[:, 0]))
    ac, bd = faces[split & ~along_bd], faces[split & along_bd]
    out = np.concatenate(
        [faces[~split], ac[:, [0, 1, 2, 2]], ac[:, [0, 2, 3, 3]], bd[:, [0, 1, 3, 3]], bd[:, [1, 2, 3, 3]]]
    )
    corners = vertices[out]
    diagonals = np.cross(corners[:, 2] - corners[:, 0], corners[:, 3] - corners[:, 1])
    area = 0.5 * np.linalg.norm(diagonals, axis=1)
    in_plane = np.all(np.abs(corners[:, :, 1]) <= 1e-9, axis=1)
    return out[(area > 1e-12 * max(float(area.max()), 1.0)) & ~in_plane]


def mesh_hull(sections: HullSections, draught_m: float, panel_size_m: float = 2.0) -> HullMesh:
    """Structured quadrilateral mesh of the wetted port half and of the lid (see the module docstring).

    Each wetted half section (clipped at z = T) is resampled to n_g + 1 points evenly spaced along its
    girth (n_g from the longest girth and ``panel_size_m``); the sections are interpolated linearly to
    stations evenly spaced at most ``panel_size_m`` apart between the first and the last wetted station.
    Raises InputError for a hull that is dry inside its length or does not reach the waterline.
    """
    draught, panel = float(draught_m), float(panel_size_m)
    if not panel > 0.0:
        raise InputError(f"panel size {panel} m must be > 0")
    x_in = np.asarray(sections.x_m, dtype=float)
    wet = []
    for i, s in enumerate(sections.sections_yz_m):
        try:
            wet.append(_wetted(np.asarray(s, dtype=float), draught))
        except InputError as exc:
            raise InputError(f"station {i} (x = {x_in[i]:.3f} m): {exc}") from None
    wet_idx = [i for i, s in enumerate(wet) if s is not None]
    if len(wet_idx) < 2 or wet_idx != list(range(wet_idx[0], wet_idx[-1] + 1)):
        raise InputError("the hull needs at least two immersed stations and no dry station between them")
    x_in = x_in[wet_idx]
    wetted = [s for s in wet if s is not None]  # the sections of wet_idx
    girths = [float(np.sum(np.hypot(*np.diff(s, axis=0).T))) for s in wetted]
    n_g = max(2, math.ceil(max(girths) / panel))
    resampled = np.array([_resample(s, n_g) for s in wetted])  # (n_st, n_g + 1, 2)
    length = x_in[-1] - x_in[0]
    n_x = max(1, math.ceil(length / panel))
    x = np.linspace(x_in[0], x_in[-1], n_x + 1)
    yz = np.empty((x.size, n_g + 1, 2))
    for j in range(n_g + 1):
        for c in range(2):
            yz[:, j, c] = np.interp(x, x_in, resampled[:, j, c])
    yz[:, :, 0] = np.maximum(yz[:, :, 0], 0.0)

    vertices = [np.c_[np.repeat(x, n_g + 1), yz[:, :, 0].ravel(), yz[:, :, 1].ravel() - draught]]
    index = np.arange(x.size * (n_g + 1)).reshape(x.size, n_g + 1)
    ix, jg = np.meshgrid(np.arange(n_x), np.arange(n_g), indexing="ij")  # station, girth
    # order (i, j), (i, j+1), (i+1, j+1), (i+1, j): normal towards +y on the port side, -z on the bottom
    faces = [
        np.stack(
            [index[ix, jg], index[ix, jg + 1], index[ix + 1, jg + 1], index[ix + 1, jg]], axis=-1
        ).reshape(-1, 4)
    ]
    n_vertices = vertices[0].shape[0]

    # End caps where an end section is immersed (a transom): quads between the section and the centreline.
    for end, sign in ((0, -1.0), (-1, 1.0)):
        curve = yz[end]
        if float(curve[:, 0].max()) <= 1e-9 * max(1.0, panel):
            continue
        centre = np.c_[np.zeros(n_g + 1), np.linspace(curve[0, 1], curve[-1, 1], n_g + 1)]
        n_c = max(1, math.ceil(float(np.hypot(*(curve - centre).T).max()) / panel))
        t = np.linspace(0.0, 1.0, n_c + 1)
        grid = centre[:, None, :] + t[None, :, None] * (curve - centre)[:, None, :]  # (n_g + 1, n_c + 1, 2)
        cap_v = np.c_[
            np.full(grid.shape[0] * grid.shape[1], x[end]), grid[..., 0].ravel(), grid[..., 1].ravel()
        ]
        cap_v[:, 2] -= draught
        cap_index = n_vertices + np.arange(cap_v.shape[0]).reshape(grid.shape[:2])
        a, b = np.meshgrid(np.arange(n_g), np.arange(n_c), indexing="ij")
        quads = np.stack(
            [cap_index[a, b], cap_index[a, b + 1], cap_index[a + 1, b + 1], cap_index[a + 1, b]], axis=-1
        ).reshape(-1, 4)
        # outward normal of the aft cap is -x, of the fore cap +x
        s, _ = vector_areas(cap_v - np.array([0.0, 0.0, 0.0]), quads - n_vertices)
        if np.sign(s[:, 0].sum()) != sign:
            quads = quads[:, ::-1]
        vertices.append(cap_v)
        faces.append(quads)
        n_vertices += cap_v.shape[0]
    hull_vertices = np.vstack(vertices)
    hull_faces = _planar_faces(hull_vertices, np.vstack(faces))

    # Lid on the inner free surface.
    y_wl = yz[:, -1, 0]
    n_l = max(1, math.ceil(float(y_wl.max()) / panel))
    lid_vertices = np.c_[
        np.repeat(x, n_l + 1),
        (y_wl[:, None] * np.linspace(0.0, 1.0, n_l + 1)[None, :]).ravel(),
        np.zeros(x.size * (n_l + 1)),
    ]
    lid_index = np.arange(lid_vertices.shape[0]).reshape(x.size, n_l + 1)
    ix, jl = np.meshgrid(np.arange(n_x), np.arange(n_l), indexing="ij")  # station, across the lid
    lid_faces = np.stack(
        [lid_index[ix, jl], lid_index[ix, jl + 1], lid_index[ix + 1, jl + 1], lid_index[ix + 1, jl]], axis=-1
    ).reshape(-1, 4)
    lid_faces = _planar_faces(lid_vertices, lid_faces)
    mesh = HullMesh(hull_vertices, hull_faces, lid_vertices, lid_faces, panel)
    if half_mesh_volume(mesh) < 0.0:  # sections given the other way round: flip every hull face
        mesh = HullMesh(hull_vertices, hull_faces[:, ::-1].copy(), lid_vertices, lid_faces, panel)
    return mesh


# --------------------------------------------------------------------------------------------------------
# The BEM solve
# --------------------------------------------------------------------------------------------------------


def parse_headings_deg(text: str) -> npt.NDArray[np.float64]:
    """``start:stop:step`` (stop excluded, as Python's range) or a comma list, in degrees -> [rad], sorted.

    Raises InputError for a malformed spec, a step <= 0 or headings outside [0, 360).
    """
    try:
        if ":" in text:
            parts = [float(p) for p in text.split(":")]
            if len(parts) != 3:
                raise ValueError
            start, stop, step = parts
            if not step > 0.0:
                raise InputError(f"--headings-deg {text!r}: the step must be > 0 [deg]")
            values = np.arange(start, stop - 1e-9 * step, step)
        else:
            values = np.array([float(p) for p in text.split(",") if p.strip()])
    except ValueError:
        raise InputError(f"--headings-deg {text!r}: give start:stop:step or a comma list [deg]") from None
    if values.size == 0 or not np.all(np.isfinite(values)) or np.any(values < 0.0) or np.any(values >= 360.0):
        raise InputError(f"--headings-deg {text!r}: headings must lie in [0, 360) deg")
    return np.radians(np.unique(values))


def compute_database(
    sections: HullSections,
    *,
    draught_m: float,
    mass_kg: float,
    mass_matrix: npt.NDArray[np.float64],
    gm_m: float | None,
    kg_m: float,
    omega_rad_s: npt.NDArray[np.float64],
    heading_rad: npt.NDArray[np.float64],
    panel_size_m: float = 2.0,
    lid: bool = True,
    rho: float = 1025.0,
    g: float = 9.80665,
    water_depth_m: float = math.inf,
    progress: Callable[[int, int, float, float], None] | None = None,
    command: str = "",
) -> HydroDatabase:
    """Radiation and diffraction with Capytaine for every frequency and heading: a database at the CG.

    The hull is meshed (:func:`mesh_hull`) and moved so that its centre of buoyancy is at x = y = 0 (the
    upright ship on even keel: LCG = LCB).  The CG is placed on that vertical at ``kg_m`` above the keel,
    or, when ``gm_m`` is given, at the height where the mesh's roll stiffness about the CG,
    C_44 = rho g (I_T + V (z_B - z_G)), equals m g GM (the mesh's waterplane and volume differ from the
    hull's by the discretisation: this keeps the BEM roll restoring equal to the vessel's).
    ``progress(i, n, omega, seconds)`` is called after each frequency.
    """
    cpt = require("capytaine")
    mesh = mesh_hull(sections, draught_m, panel_size_m)

    def body_for(shift_x: float, z_g: float) -> Any:
        half = cpt.Mesh(mesh.hull_vertices - [shift_x, 0.0, 0.0], mesh.hull_faces, name="hull (port half)")
        hull_mesh = cpt.ReflectionSymmetricMesh(half=half, plane="xOz", name="hull")
        lid_mesh = None
        if lid:
            lid_half = cpt.Mesh(
                mesh.lid_vertices - [shift_x, 0.0, 0.0], mesh.lid_faces, name="lid (port half)"
            )
            lid_mesh = cpt.ReflectionSymmetricMesh(half=lid_half, plane="xOz", name="lid")
        cg = (0.0, 0.0, z_g)
        return cpt.FloatingBody(
            mesh=hull_mesh,
            lid_mesh=lid_mesh,
            dofs=cpt.rigid_body_dofs(rotation_center=cg),
            center_of_mass=cg,
            mass=mass_kg,
            name="hull",
        )

    def roll_stiffness_and_matrix(body: Any) -> npt.NDArray[np.float64]:
        c = body.compute_hydrostatic_stiffness(rho=rho, g=g)
        c = c.sel(influenced_dof=list(CAPYTAINE_DOFS), radiating_dof=list(CAPYTAINE_DOFS))
        return np.real(c.transpose("influenced_dof", "radiating_dof").values)

    z_g = kg_m - draught_m
    x_b = float(body_for(0.0, z_g).center_of_buoyancy[0])
    probe = body_for(x_b, z_g)
    volume = float(probe.volume)
    z_b = float(probe.center_of_buoyancy[2])
    bm = float(probe.transversal_metacentric_radius)
    if gm_m is not None:
        # With the rotation centre at the CG, Capytaine's C_44 = rho g (I_T + V (z_B - z_G)) is linear in z_G
        # with slope -rho g V (the mesh's volume): one step to m g GM.
        c44 = roll_stiffness_and_matrix(probe)[3, 3]
        z_g += (c44 - mass_kg * g * gm_m) / (rho * g * volume)
    body = body_for(x_b, z_g)
    stiffness = roll_stiffness_and_matrix(body)

    solver = cpt.BEMSolver()
    omega = np.asarray(omega_rad_s, dtype=float)
    results = []
    t_start = time.perf_counter()
    for n, w in enumerate(omega, start=1):
        t0 = time.perf_counter()
        problems = [
            cpt.RadiationProblem(
                body=body, omega=float(w), radiating_dof=dof, rho=rho, g=g, water_depth=water_depth_m
            )
            for dof in CAPYTAINE_DOFS
        ] + [
            cpt.DiffractionProblem(
                body=body, omega=float(w), wave_direction=float(b), rho=rho, g=g, water_depth=water_depth_m
            )
            for b in heading_rad
        ]
        results.extend(solver.solve_all(problems, progress_bar=False))
        if progress is not None:
            progress(n, omega.size, float(w), time.perf_counter() - t0)
    wall = time.perf_counter() - t_start
    ds = cpt.assemble_dataset(results, hydrostatics=False)

    import platform

    provenance = {
        "tool": "capytaine",
        "tool_version": str(cpt.__version__),
        "hooksim_function": "hooksim_core.io.capytaine.compute_database",
        "date": datetime.now(UTC).isoformat(timespec="seconds"),
        "command": command,
        "machine": f"{platform.machine()} {platform.system()}, {os.cpu_count()} CPUs",
        "python": sys.version.split()[0],
        "wall_time_s": round(wall, 1),
        "mesh": {
            "panel_size_m": mesh.panel_size_m,
            "hull_panels": mesh.n_hull_panels,
            "hull_triangles": 2 * int(np.sum(mesh.hull_faces[:, 2] == mesh.hull_faces[:, 3])),
            "lid_panels": mesh.n_lid_panels if lid else 0,
            "symmetry": "xOz (port half mirrored)",
            "lid": "z = 0 inside the waterline" if lid else "none",
            "volume_m3": volume,
            "displacement_t_at_rho": volume * rho / 1000.0,
        },
        "hull": sections.description,
        "draught_m": draught_m,
        "mass_kg": mass_kg,
        "kg_used_m": z_g + draught_m,
        "kg_vessel_m": kg_m,
        "cg_from": "GM of the vessel (C44 = m g GM)" if gm_m is not None else "KG of the vessel",
        "gm_target_m": gm_m,
        "lcb_shift_m": x_b,
        "bem_kb_m": z_b + draught_m,
        "bem_bm_m": bm,
        "green_function": str(ds.attrs.get("green_function", "")),
        "method": str(ds.attrs.get("method", "")),
    }
    ds = ds.assign_coords(rotation_center=("space_coordinate", [0.0, 0.0, z_g]))
    return database_from_dataset(
        ds,
        source="hooksim hydro compute",
        cg_m=(0.0, 0.0, z_g),
        mass_matrix=mass_matrix,
        hydrostatic_stiffness=stiffness,
        provenance=provenance,
    )
