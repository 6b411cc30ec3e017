"""Hydrostatics of a hull given by sections: upright properties, calm-water GZ, the lever table in waves.

Everything is computed from the closed section polygons of a :class:`~hooksim_core.hydro.hull.Hull` (closed at
the deck, so the GZ curve goes on past deck-edge immersion) by one vectorised routine: the area and first
moments of each section polygon below a line, i.e. clipped by a half-plane.  In the heeled section plane the
earth vertical coordinate is ``v = y sin(phi) + z cos(phi)`` and the earth horizontal one ``u = y cos(phi) - z
sin(phi)`` (heel phi > 0 = starboard down, a right-hand rotation about +x; y to port, z up from the baseline).
The water fills ``v <= w`` with the waterline level w of the section.  By Green's theorem with integrands that
vanish on the waterline, the clipped polygon's area and moments are sums over the submerged parts of its edges
only (shoelace formulas), so no clipped polygon has to be built:

    A = -sum  du (a0 + a1) / 2,     int u dA = -sum du [u0 a0 + (u0 da + a0 du) / 2 + du da / 3],
    int (v - w) dA = -sum du (a0^2 + a0 a1 + a1^2) / 6,       with a = v - w on each submerged edge part,

and the waterline breadth (dA/dw) is the sum of the signed crossing points.  Sections are integrated along x
with composite Simpson weights on the (possibly uneven) stations.

The ship floats freely in heave and, by default, in pitch ("free trim"): at every heel (and in every wave)
the waterline level w(x) = s + tau x + zeta(x) is found by Newton's method such that the displaced volume is
m_s / rho and the centre of buoyancy lies on the vertical through the CG in the longitudinal direction.  The
CG is at height KG (the vessel's ``kg_m``) on the centre plane, above the centre of buoyancy of the upright
ship floating at the vessel's mass (the vessel file gives no LCG: the upright ship is taken to float on even
keel).  The righting lever is the horizontal distance of the centre of buoyancy from the CG,

    h = GZ = u_G - u_B     (> 0 restores; the roll equation's moment is -m_s (g + zeta'') h, Eq. 18).

Densities: seawater 1025 kg/m^3 (``SEAWATER_DENSITY_KG_M3``); the load's mass is not added to the
displacement (Vessel.mass_kg is the ship alone, as the roll equation's m_s).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import TypedDict

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import HooksimError, InputError
from hooksim_core.hydro.hull import Hull
from hooksim_core.model.description import SEAWATER_DENSITY_KG_M3, Vessel

# Elements per vectorised block (conditions x stations x edges); about 15 arrays of this size are alive.
# A block that fits the CPU caches is faster than one large array (1.5 s against 3 s for the case study).
_BLOCK_ELEMENTS = 250_000
_MAX_NEWTON = 60
_VOLUME_RTOL = 1.0e-10
_MOMENT_RTOL = 1.0e-10


# --------------------------------------------------------------------------------------------------------
# Integration along the ship and the clipped-section integrals
# --------------------------------------------------------------------------------------------------------


def station_weights(x_m: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
    """Quadrature weights q (n_st,) with sum(q f(x)) = integral of f over [x_0, x_n] [m].

    Composite Simpson rule on uneven stations (exact for quadratics on every pair of intervals); an odd last
    interval is integrated with the quadratic through the last three stations; two stations: trapezoid.
    """
    x = np.asarray(x_m, dtype=float)
    n = x.size
    q = np.zeros(n)
    if n == 2:
        q[:] = 0.5 * (x[1] - x[0])
        return q
    h = np.diff(x)
    n_pairs = (n - 1) // 2
    for k in range(n_pairs):
        h0, h1 = h[2 * k], h[2 * k + 1]
        s = h0 + h1
        q[2 * k] += s / 6.0 * (2.0 - h1 / h0)
        q[2 * k + 1] += s**3 / (6.0 * h0 * h1)
        q[2 * k + 2] += s / 6.0 * (2.0 - h0 / h1)
    if (n - 1) % 2:
        h0, h1 = h[-2], h[-1]
        q[-3] += -(h1**3) / (6.0 * h0 * (h0 + h1))
        q[-2] += h1 * (h1 + 3.0 * h0) / (6.0 * h0)
        q[-1] += h1 * (2.0 * h1 + 3.0 * h0) / (6.0 * (h0 + h1))
    return q


def _edges(hull: Hull) -> tuple[npt.NDArray[np.float64], ...]:
    """Edge end points y0, z0, y1, z1, each (n_st, n_edges) [m]."""
    p = hull.polygons_yz_m
    return p[:, :-1, 0], p[:, :-1, 1], p[:, 1:, 0], p[:, 1:, 1]


def _rotate(
    y: npt.NDArray[np.float64],
    z: npt.NDArray[np.float64],
    cos: npt.NDArray[np.float64],
    sin: npt.NDArray[np.float64],
) -> tuple[npt.NDArray[np.float64], npt.NDArray[np.float64]]:
    """(u, v) = earth horizontal (to port when upright) and earth vertical in the heeled section plane."""
    return y * cos - z * sin, y * sin + z * cos


def _clipped_integrals(
    u0: npt.NDArray[np.float64],
    v0: npt.NDArray[np.float64],
    u1: npt.NDArray[np.float64],
    v1: npt.NDArray[np.float64],
    w: npt.NDArray[np.float64],
    moments: tuple[str, ...] = ("mu", "mv"),
    waterline_moments: bool = False,
) -> dict[str, npt.NDArray[np.float64]]:
    """Integrals over each section polygon below the line v = w (the last axis runs over the edges).

    Parameters
    ----------
    u0, v0, u1, v1 : arrays (..., n_edges)
        Edge end points in the heeled plane [m]; the polygon is counter-clockwise.
    w : array (..., 1)
        Waterline level v of each section [m].
    moments : tuple of str
        Which first moments to compute: ``"mu"`` = int u dA, ``"mv"`` = int v dA [m^3].
    waterline_moments : bool
        Also the first and second moments of the waterline (intersection segments) about u = 0.

    Returns
    -------
    dict with arrays (...,): ``area`` [m^2], ``breadth`` = length of the waterline inside the section [m]
    (= d area / d w), the requested ``mu``, ``mv`` [m^3]; optionally ``wl_mu`` = int u dl [m^2] and
    ``wl_muu`` = int u^2 dl [m^3].
    """
    a0 = v0 - w
    a1 = v1 - w
    in0 = a0 <= 0.0
    in1 = a1 <= 0.0
    # +1: the edge leaves the water upwards, -1: it enters it, 0: no crossing
    sign = np.subtract(in0, in1, dtype=float)
    cross = sign != 0.0
    denom = a0 - a1
    denom[~cross] = 1.0
    t = a0 / denom
    t[~cross] = 0.0
    uc = u0 + t * (u1 - u0)
    U0 = np.where(in0, u0, uc)
    du = np.where(in1, u1, uc) - U0
    A0 = np.minimum(a0, 0.0)
    A1 = np.minimum(a1, 0.0)
    out = {"area": -0.5 * (du * (A0 + A1)).sum(axis=-1)}
    # CCW polygon: an edge leaving the water upwards bounds the waterline on its port (+u) end
    out["breadth"] = (sign * uc).sum(axis=-1)
    if "mu" in moments:
        da = A1 - A0
        out["mu"] = -(du * (U0 * A0 + 0.5 * (U0 * da + A0 * du) + du * da / 3.0)).sum(axis=-1)
    if "mv" in moments:
        ma = -(du * (A0 * A0 + A0 * A1 + A1 * A1)).sum(axis=-1) / 6.0
        out["mv"] = ma + w[..., 0] * out["area"]
    if waterline_moments:
        out["wl_mu"] = (sign * uc * uc).sum(axis=-1) / 2.0
        out["wl_muu"] = (sign * uc**3).sum(axis=-1) / 3.0
    return out


# --------------------------------------------------------------------------------------------------------
# Upright hydrostatics
# --------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class UprightHydrostatics:
    """Hydrostatic properties of the upright hull at one draught and trim (ship axes, seawater).

    Attributes
    ----------
    draught_m : float
        Draught at the middle of the station range (x_mid) [m].
    trim_m : float
        Draught aft minus draught forward over the station range (positive = by the stern) [m].
    volume_m3 : float
        Displaced volume [m^3].
    displacement_t : float
        Mass of the displaced seawater [t].
    lcb_m : float
        Longitudinal centre of buoyancy, hull x (from the hull's origin, forward) [m].
    tcb_m : float
        Transverse centre of buoyancy, y (to port) [m].
    kb_m : float
        Centre of buoyancy above the baseline [m].
    waterplane_area_m2, lcf_m : float
        Waterplane area [m^2] and its centre (hull x) [m].
    inertia_transverse_m4, inertia_longitudinal_m4 : float
        Second moments of the waterplane about its own centroid axes along x and along y [m^4].
    bm_m, bml_m : float
        Transverse and longitudinal metacentric radius I / V [m].
    km_m : float
        Transverse metacentre above the baseline, KB + BM [m].
    block_coefficient : float
        V / (L B T) with L the station range, B the greatest waterline breadth, T the draught [-].
    """

    draught_m: float
    trim_m: float
    volume_m3: float
    displacement_t: float
    lcb_m: float
    tcb_m: float
    kb_m: float
    waterplane_area_m2: float
    lcf_m: float
    inertia_transverse_m4: float
    inertia_longitudinal_m4: float
    bm_m: float
    bml_m: float
    km_m: float
    block_coefficient: float

    def gm_m(self, kg_m: float) -> float:
        """Transverse metacentric height for a CG at KG above the baseline [m]."""
        return self.km_m - kg_m


def upright_hydrostatics(
    hull: Hull, draught_m: float, trim_m: float = 0.0, density_kg_m3: float = SEAWATER_DENSITY_KG_M3
) -> UprightHydrostatics:
    """Displacement, centre of buoyancy, waterplane, BM and KM of the upright hull.

    Parameters
    ----------
    hull : Hull
    draught_m : float
        Draught above the baseline at the middle of the station range [m].
    trim_m : float
        Draught aft minus draught forward over the station range [m] (positive = by the stern).
    density_kg_m3 : float
        Water density [kg/m^3].
    """
    x = hull.x_m
    x_mid = 0.5 * (x[0] + x[-1])
    w = draught_m - trim_m * (x - x_mid) / hull.length_m
    y0, z0, y1, z1 = _edges(hull)
    s = _clipped_integrals(y0, z0, y1, z1, w[:, None], waterline_moments=True)
    q = station_weights(x)
    volume = float(q @ s["area"])
    if not volume > 0.0:
        raise InputError(
            f"{hull.source}: no displacement at draught {draught_m} m: the hull is above the water"
        )
    awp = float(q @ s["breadth"])
    lcf = float(q @ (x * s["breadth"])) / awp
    tcf = float(q @ s["wl_mu"]) / awp
    i_t = float(q @ s["wl_muu"]) - awp * tcf**2
    i_l = float(q @ ((x - lcf) ** 2 * s["breadth"]))
    kb = float(q @ s["mv"]) / volume
    bm = i_t / volume
    breadth = float(s["breadth"].max())
    return UprightHydrostatics(
        draught_m=float(draught_m),
        trim_m=float(trim_m),
        volume_m3=volume,
        displacement_t=volume * density_kg_m3 / 1000.0,
        lcb_m=float(q @ (x * s["area"])) / volume,
        tcb_m=float(q @ s["mu"]) / volume,
        kb_m=kb,
        waterplane_area_m2=awp,
        lcf_m=lcf,
        inertia_transverse_m4=i_t,
        inertia_longitudinal_m4=i_l,
        bm_m=bm,
        bml_m=i_l / volume,
        km_m=kb + bm,
        block_coefficient=volume / (hull.length_m * breadth * draught_m),
    )


def draught_for_mass(hull: Hull, mass_kg: float, density_kg_m3: float = SEAWATER_DENSITY_KG_M3) -> float:
    """Even-keel draught at which the hull displaces ``mass_kg`` [m] (Newton on the waterplane area)."""
    target = mass_kg / density_kg_m3
    y0, z0, y1, z1 = _edges(hull)
    q = station_weights(hull.x_m)
    top = hull.depth_m
    full = float(q @ _clipped_integrals(y0, z0, y1, z1, np.full((hull.n_stations, 1), top))["area"])
    if not 0.0 < target < full:
        raise InputError(
            f"{hull.source}: the hull cannot float at {mass_kg / 1000.0:.1f} t: it displaces "
            f"{full * density_kg_m3 / 1000.0:.1f} t when immersed to its deck ({top:.3f} m)"
        )
    lo, hi = 0.0, top
    t = 0.5 * top
    for _ in range(100):
        s = _clipped_integrals(y0, z0, y1, z1, np.full((hull.n_stations, 1), t))
        f = float(q @ s["area"]) - target
        if abs(f) <= 1e-13 * target:
            return t
        lo, hi = (t, hi) if f < 0.0 else (lo, t)
        b = float(q @ s["breadth"])
        step = t - f / b if b > 0.0 else 0.5 * (lo + hi)
        t = step if lo < step < hi else 0.5 * (lo + hi)
    return t


@dataclass(frozen=True)
class FloatingCondition:
    """The vessel's upright floating position on its hull.

    Attributes
    ----------
    upright : UprightHydrostatics
        At the even-keel draught where the hull displaces the vessel's mass.
    kg_m : float
        The vessel's KG [m].
    lcg_m : float
        Longitudinal position of the CG in hull x (= the upright LCB: even keel) [m].
    gm_m : float
        KM - KG from the hull [m] (compare with the vessel file's ``gm_m``).
    """

    upright: UprightHydrostatics
    kg_m: float
    lcg_m: float
    gm_m: float


def floating_condition(
    hull: Hull, vessel: Vessel, density_kg_m3: float = SEAWATER_DENSITY_KG_M3
) -> FloatingCondition:
    """Where the vessel floats upright on the hull: draught for its mass, LCG = LCB, GM = KM - KG."""
    upright = upright_hydrostatics(
        hull, draught_for_mass(hull, vessel.mass_kg, density_kg_m3), 0.0, density_kg_m3
    )
    return FloatingCondition(
        upright=upright, kg_m=vessel.kg_m, lcg_m=upright.lcb_m, gm_m=upright.km_m - vessel.kg_m
    )


# --------------------------------------------------------------------------------------------------------
# Balancing displacement at heel, in calm water or in a static wave
# --------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Balanced:
    lever_m: npt.NDArray[np.float64]  # (C,) righting lever h about the CG [m]
    level_m: npt.NDArray[np.float64]  # (C,) waterline level s at the CG's station in the heeled plane [m]
    trim: npt.NDArray[np.float64]  # (C,) waterline slope tau = tan(theta) (positive = bow down) [-]
    waterline_m: npt.NDArray[np.float64]  # (C, n_st) waterline level w at each station [m]


def _balance(
    hull: Hull,
    condition: FloatingCondition,
    heel_rad: npt.NDArray[np.float64],
    zeta_m: npt.NDArray[np.float64],
    free_trim: bool,
    density_kg_m3: float,
) -> _Balanced:
    """Float the hull at the vessel's mass at each heel phi_c in the surface elevation zeta_c(x_i).

    heel_rad (C,), zeta_m (C, n_st) -> lever, waterline level, trim per condition (vectorised in blocks).
    """
    x = hull.x_m - condition.lcg_m  # ship x, from the CG
    q = station_weights(hull.x_m)
    y0, z0, y1, z1 = _edges(hull)
    n_st, n_e = y0.shape
    volume = condition.upright.volume_m3
    kg = condition.kg_m
    length = hull.length_m
    n_c = heel_rad.size
    lever = np.empty(n_c)
    level = np.empty(n_c)
    trim = np.zeros(n_c)
    block = max(1, _BLOCK_ELEMENTS // (n_st * n_e))
    t_upright = condition.upright.draught_m
    for start in range(0, n_c, block):
        sl = slice(start, min(start + block, n_c))
        phi = heel_rad[sl]
        zeta = zeta_m[sl]
        cos, sin = np.cos(phi)[:, None, None], np.sin(phi)[:, None, None]
        u0, v0 = _rotate(y0, z0, cos, sin)
        u1, v1 = _rotate(y1, z1, cos, sin)
        v_g = kg * np.cos(phi)
        s = t_upright * np.cos(phi)  # the upright waterline through the centreline point at the draught
        tau = np.zeros_like(s)
        vol = np.empty_like(s)
        act = np.arange(s.size)  # conditions not yet converged
        limit = 0.25 * hull.depth_m
        for _ in range(_MAX_NEWTON):
            w = s[act, None] + tau[act, None] * x + zeta[act]
            r = _clipped_integrals(
                u0[act], v0[act], u1[act], v1[act], w[:, :, None], moments=("mv",) if free_trim else ()
            )
            vol[act] = r["area"] @ q
            f1 = vol[act] - volume
            awp = r["breadth"] @ q
            if free_trim:
                # F2 = x-moment of buoyancy about the CG's vertical: sum q x A + tau (M_v - v_G V)
                lever_v = r["mv"] @ q - v_g[act] * vol[act]
                f2 = r["area"] @ (q * x) + tau[act] * lever_v
                j12 = r["breadth"] @ (q * x)
                j22 = r["breadth"] @ (q * x * x) + lever_v
                det = awp * j22 - j12 * j12
                ok = (abs(f1) <= _VOLUME_RTOL * volume) & (abs(f2) <= _MOMENT_RTOL * volume * length)
                good = det > 0.0
                safe = np.where(good, det, 1.0)
                ds = np.where(good, (j22 * f1 - j12 * f2) / safe, f1 / np.where(awp > 0.0, awp, np.inf))
                dt = np.where(good, (awp * f2 - j12 * f1) / safe, 0.0)
            else:
                ok = abs(f1) <= _VOLUME_RTOL * volume
                ds = f1 / np.where(awp > 0.0, awp, np.inf)
                dt = np.zeros_like(ds)
            step = act[~ok]
            s[step] -= np.clip(ds[~ok], -limit, limit)
            tau[step] -= np.clip(dt[~ok], -0.05, 0.05)
            act = step
            if act.size == 0:
                break
        if act.size:
            i = int(act[0])
            raise HooksimError(
                f"{hull.source}: no floating position found at heel {math.degrees(phi[i]):.2f} deg in the "
                f"wave max|zeta| = {np.abs(zeta[i]).max():.3f} m (is the hull submerged or out of the water?)"
            )
        w = s[:, None] + tau[:, None] * x + zeta
        mu = _clipped_integrals(u0, v0, u1, v1, w[:, :, None], moments=("mu",))["mu"]
        lever[sl] = -kg * np.sin(phi) - (mu @ q) / vol
        level[sl] = s
        trim[sl] = tau
    waterline = level[:, None] + trim[:, None] * x + zeta_m
    return _Balanced(lever_m=lever, level_m=level, trim=trim, waterline_m=waterline)


@dataclass(frozen=True, eq=False)
class GZCurve:
    """The calm-water righting-lever curve about the CG.

    Attributes
    ----------
    heel_rad : np.ndarray, shape (n,)
        Heel angles, ascending from 0 [rad] (positive = starboard down).
    gz_m : np.ndarray, shape (n,)
        Righting lever GZ = h about the CG at each heel [m].
    sinkage_m : np.ndarray, shape (n,)
        Vertical sinkage of the CG relative to the upright floating position (positive = deeper) [m].
    trim_rad : np.ndarray, shape (n,)
        Trim angle at each heel (positive = bow down; zero without free trim) [rad].
    deck_edge_immersion_rad : float
        Smallest heel at which a deck edge reaches the water (nan if it does not within the curve) [rad].
    free_trim : bool
    condition : FloatingCondition
    """

    heel_rad: npt.NDArray[np.float64] = field(repr=False)
    gz_m: npt.NDArray[np.float64] = field(repr=False)
    sinkage_m: npt.NDArray[np.float64] = field(repr=False)
    trim_rad: npt.NDArray[np.float64] = field(repr=False)
    deck_edge_immersion_rad: float
    free_trim: bool
    condition: FloatingCondition

    @property
    def heel_deg(self) -> npt.NDArray[np.float64]:
        return np.rad2deg(self.heel_rad)

    def maximum(self) -> tuple[float, float]:
        """(GZ_max [m], heel at GZ_max [rad]), refined by a parabola through the largest sample."""
        i = int(np.argmax(self.gz_m))
        if 0 < i < self.gz_m.size - 1:
            g0, g1, g2 = self.gz_m[i - 1 : i + 2]
            denom = g0 - 2.0 * g1 + g2
            if denom < 0.0:
                d = 0.5 * (g0 - g2) / denom
                step = self.heel_rad[i + 1] - self.heel_rad[i]
                return float(g1 - 0.25 * (g0 - g2) * d), float(self.heel_rad[i] + d * step)
        return float(self.gz_m[i]), float(self.heel_rad[i])


def _heel_grid(heel_max_deg: float, heel_step_deg: float) -> npt.NDArray[np.float64]:
    if not (heel_step_deg > 0.0 and heel_max_deg > 0.0):
        raise InputError(f"heel step {heel_step_deg} and maximum {heel_max_deg} must be > 0 [deg]")
    n = int(round(heel_max_deg / heel_step_deg))
    if abs(n * heel_step_deg - heel_max_deg) > 1e-9 * heel_max_deg:
        raise InputError(
            f"the heel maximum {heel_max_deg} deg is not a multiple of the step {heel_step_deg} deg"
        )
    if heel_max_deg > 89.0:
        raise InputError(
            f"heel maximum {heel_max_deg} deg: at most 89 [deg] (the table is in heel, not capsize)"
        )
    return np.deg2rad(np.arange(n + 1) * heel_step_deg)


def _deck_edge_freeboard(
    hull: Hull, heel_rad: npt.NDArray[np.float64], waterline_m: npt.NDArray[np.float64]
) -> npt.NDArray[np.float64]:
    """Least height of the immersing (starboard) deck edges above the water, over the stations [m] (C,)."""
    y, z = hull.deck_edges_yz_m[:, 0, 0], hull.deck_edges_yz_m[:, 0, 1]
    v = y * np.sin(heel_rad)[:, None] + z * np.cos(heel_rad)[:, None]
    return (v - waterline_m).min(axis=1)


def gz_curve(
    hull: Hull,
    vessel: Vessel,
    heel_max_deg: float = 60.0,
    heel_step_deg: float = 2.5,
    free_trim: bool = True,
    density_kg_m3: float = SEAWATER_DENSITY_KG_M3,
) -> GZCurve:
    """Calm-water GZ curve about the vessel's CG (KG = ``vessel.kg_m``), displacement balanced at every heel.

    Parameters
    ----------
    hull, vessel : the geometry and the loading condition (mass m_s, KG).
    heel_max_deg, heel_step_deg : float
        Heel grid 0, step, ..., max [deg] (max a multiple of the step, at most 89 deg).
    free_trim : bool
        Balance the trim moment too (True) or keep the ship on even keel (False).
    density_kg_m3 : float
        Water density [kg/m^3].
    """
    condition = floating_condition(hull, vessel, density_kg_m3)
    heel = _heel_grid(heel_max_deg, heel_step_deg)
    zeta = np.zeros((heel.size, hull.n_stations))
    bal = _balance(hull, condition, heel, zeta, free_trim, density_kg_m3)
    # deck-edge immersion: bracketed on the curve's own heels, then located on a fine grid in that interval
    freeboard = _deck_edge_freeboard(hull, heel, bal.waterline_m)
    below = np.flatnonzero(freeboard <= 0.0)
    if below.size == 0:
        deck_edge = math.nan
    elif below[0] == 0:
        deck_edge = 0.0
    else:
        i = int(below[0])
        fine = np.linspace(heel[i - 1], heel[i], 33)
        fine_bal = _balance(
            hull, condition, fine, np.zeros((fine.size, hull.n_stations)), free_trim, density_kg_m3
        )
        fine_freeboard = _deck_edge_freeboard(hull, fine, fine_bal.waterline_m)
        j = int(np.flatnonzero(fine_freeboard <= 0.0)[0])
        f0, f1 = fine_freeboard[j - 1], fine_freeboard[j]
        deck_edge = float(fine[j - 1] + (fine[j] - fine[j - 1]) * f0 / (f0 - f1))
    upright_height = condition.kg_m - condition.upright.draught_m  # CG above the water, upright
    cg_height = condition.kg_m * np.cos(heel) - bal.level_m  # v_G - s (CG above the water at its station)
    return GZCurve(
        heel_rad=heel,
        gz_m=bal.lever_m,
        sinkage_m=upright_height - cg_height,
        trim_rad=np.arctan(bal.trim),
        deck_edge_immersion_rad=deck_edge,
        free_trim=free_trim,
        condition=condition,
    )


# --------------------------------------------------------------------------------------------------------
# The lever table in the equivalent wave
# --------------------------------------------------------------------------------------------------------


def equivalent_wave_elevation(
    x_ship_m: npt.NDArray[np.float64], height_m: npt.ArrayLike, crest_m: npt.ArrayLike, length_m: float
) -> npt.NDArray[np.float64]:
    """zeta(x) = (H / 2) cos(2 pi (x - x_c) / L) [m]: the static equivalent wave along the ship.

    x_ship_m (n_st,) from the CG forward; height_m, crest_m broadcastable arrays (crest-to-trough height and
    crest position from the CG [m]); returns shape broadcast(height, crest) + (n_st,).  This is the
    parametrisation of ``hooksim_core.waves.equivalent_wave.fit_equivalent_wave`` (mean level c = 0 here: the
    ship balances its displacement in the wave).
    """
    h = np.asarray(height_m, dtype=float)[..., None]
    c = np.asarray(crest_m, dtype=float)[..., None]
    return 0.5 * h * np.cos(2.0 * math.pi * (x_ship_m - c) / length_m)


class ModelKwargs(TypedDict):
    """A lever table's arguments of :func:`hooksim_core.model.dynamics.build_model`."""

    lever_table_m: npt.NDArray[np.float64]
    heel_step_rad: float
    wave_height_step_m: float
    wave_crest_step_m: float


@dataclass(frozen=True, eq=False)
class LeverTable:
    """Righting lever h(phi, H, x_c) in the static equivalent wave, on the uniform grids of the kernel.

    The equivalent wave (Grim's effective wave, extended; Hatecke et al. 2014, "External Forces") is one
    harmonic wave of length L = L_pp along the ship, zeta(x) = (H / 2) cos(2 pi (x - x_c) / L), x from the CG
    forward, H crest to trough, x_c the crest position.  At each (phi, H, x_c) the ship is balanced in the
    static wave (displacement = m_s, and with free trim the centre of buoyancy under the CG longitudinally)
    and h = GZ about the CG.  The zero-height slice ``table_m[:, 0, :]`` is the calm-water GZ curve.

    No double counting with the linear exciting moment n_e,sy: the equivalent wave is uniform across the ship
    (zeta depends on x only), so for a symmetric hull it gives no roll moment at zero heel
    (h(0, H, x_c) = 0) and nothing at first order in the wave amplitude; it only changes the restoring lever
    with heel (the Froude-Krylov part due to the longitudinal waves, in h, Eq. 16-18).  The linear
    Froude-Krylov and diffraction roll moment, which for a symmetric hull comes from the transverse wave
    slope alone, is in n_e,sy from the frequency-domain strip method.  The two meet only in the product heel x
    wave height, which only the table contains.

    Attributes
    ----------
    table_m : np.ndarray, shape (n_heel, n_height, n_crest)
        h [m]: heel i * heel_step_rad, height j * height_step_m, crest k * crest_step_m (periodic).
    heel_step_rad : float
    height_step_m : float
        Step of the wave height grid [m] (1.0 for a calm-water table with a single height: unused).
    crest_step_m : float
        L / n_crest [m].
    wave_length_m : float
        L [m].
    build_time_s : float
        Wall time to compute the table [s].
    free_trim : bool
    """

    table_m: npt.NDArray[np.float64] = field(repr=False)
    heel_step_rad: float
    height_step_m: float
    crest_step_m: float
    wave_length_m: float
    build_time_s: float
    free_trim: bool

    @property
    def heel_rad(self) -> npt.NDArray[np.float64]:
        return np.arange(self.table_m.shape[0], dtype=np.float64) * self.heel_step_rad

    @property
    def height_m(self) -> npt.NDArray[np.float64]:
        return np.arange(self.table_m.shape[1], dtype=np.float64) * self.height_step_m

    @property
    def crest_m(self) -> npt.NDArray[np.float64]:
        return np.arange(self.table_m.shape[2], dtype=np.float64) * self.crest_step_m

    def model_kwargs(self) -> ModelKwargs:
        """The table as keyword arguments of :func:`hooksim_core.model.dynamics.build_model`."""
        return {
            "lever_table_m": self.table_m,
            "heel_step_rad": self.heel_step_rad,
            "wave_height_step_m": self.height_step_m,
            "wave_crest_step_m": self.crest_step_m,
        }


def lever_table(
    hull: Hull,
    vessel: Vessel,
    heel_max_deg: float = 60.0,
    heel_step_deg: float = 2.5,
    height_max_m: float = 13.5,
    height_step_m: float = 1.5,
    n_crest: int = 16,
    free_trim: bool = True,
    density_kg_m3: float = SEAWATER_DENSITY_KG_M3,
) -> LeverTable:
    """The lever table h(phi, H, x_c) for a static wave of length L = ``vessel.length_pp_m`` along the ship.

    Parameters
    ----------
    hull, vessel : geometry and loading condition (m_s, KG, L_pp).
    heel_max_deg, heel_step_deg : float
        Heel grid 0 .. max [deg].
    height_max_m, height_step_m : float
        Wave height grid 0 .. max [m] (crest to trough); ``height_max_m = 0`` gives a calm-water table of
        shape (n_heel, 1, 1).
    n_crest : int
        Crest positions 0, L / n_crest, ..., periodic over L (x from the CG forward).
    free_trim : bool
        Balance trim as well as sinkage (True) or sinkage only.
    density_kg_m3 : float

    All (phi, H, x_c) are solved together (vectorised in blocks); ``build_time_s`` reports the wall time.
    """
    start = time.perf_counter()
    heel = _heel_grid(heel_max_deg, heel_step_deg)
    if height_max_m < 0.0 or (height_max_m > 0.0 and not height_step_m > 0.0):
        raise InputError(
            f"wave height maximum {height_max_m} and step {height_step_m} [m]: need max >= 0, step > 0"
        )
    n_height = int(round(height_max_m / height_step_m)) + 1 if height_max_m > 0.0 else 1
    if n_height > 1 and abs((n_height - 1) * height_step_m - height_max_m) > 1e-9 * height_max_m:
        raise InputError(
            f"the wave height maximum {height_max_m} m is not a multiple of the step {height_step_m} m"
        )
    if n_height == 1:
        n_crest = 1
    if n_crest < 1:
        raise InputError(f"n_crest = {n_crest}: need at least 1 crest position")
    length = vessel.length_pp_m
    condition = floating_condition(hull, vessel, density_kg_m3)
    x = hull.x_m - condition.lcg_m
    heights = np.arange(n_height) * height_step_m
    crests = np.arange(n_crest) * (length / n_crest)
    zeta = equivalent_wave_elevation(x, heights[:, None], crests[None, :], length)  # (n_h, n_c, n_st)
    phi = np.repeat(heel, n_height * n_crest)
    zeta_all = np.broadcast_to(zeta, (heel.size,) + zeta.shape).reshape(-1, hull.n_stations)
    bal = _balance(hull, condition, phi, zeta_all, free_trim, density_kg_m3)
    table = bal.lever_m.reshape(heel.size, n_height, n_crest)
    table.setflags(write=False)
    return LeverTable(
        table_m=table,
        heel_step_rad=float(heel[1] - heel[0]),
        height_step_m=float(height_step_m) if n_height > 1 else 1.0,
        crest_step_m=length / n_crest,
        wave_length_m=length,
        build_time_s=time.perf_counter() - start,
        free_trim=free_trim,
    )


def lever_in_wave(
    hull: Hull,
    vessel: Vessel,
    heel_rad: npt.ArrayLike,
    height_m: npt.ArrayLike,
    crest_m: npt.ArrayLike,
    free_trim: bool = True,
    density_kg_m3: float = SEAWATER_DENSITY_KG_M3,
) -> npt.NDArray[np.float64]:
    """h(phi, H, x_c) [m] computed directly (no table) at arbitrary points (broadcast arrays).

    heel [rad], wave height [m] (crest to trough), crest position from the CG forward [m]; wave length
    L = ``vessel.length_pp_m``.
    """
    phi, h, c = np.broadcast_arrays(
        np.asarray(heel_rad, float), np.asarray(height_m, float), np.asarray(crest_m, float)
    )
    condition = floating_condition(hull, vessel, density_kg_m3)
    x = hull.x_m - condition.lcg_m
    zeta = equivalent_wave_elevation(x, h.ravel(), c.ravel(), vessel.length_pp_m)
    sign = np.where(phi.ravel() < 0.0, -1.0, 1.0) if hull.symmetric else np.ones(phi.size)
    bal = _balance(
        hull,
        condition,
        np.abs(phi.ravel()) if hull.symmetric else phi.ravel(),
        zeta,
        free_trim,
        density_kg_m3,
    )
    return (sign * bal.lever_m).reshape(phi.shape)
