"""Vessel and lift descriptions: the dataclasses the numerics use (SI units inside).

The human-written TOML formats (``hooksim-vessel/1``, ``hooksim-lift/1``) and their loaders live in
:mod:`hooksim_core.io.toml`; this module only holds the validated, SI-unit objects and derived quantities.

Frames (DESIGN.md section 1): ship frame S has its origin at the ship's centre of gravity, x forward,
y to port, z up.  Positions "in the ship frame" are relative to the CG.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

GRAVITY_M_S2 = 9.80665
SEAWATER_DENSITY_KG_M3 = 1025.0


@dataclass(frozen=True)
class Vessel:
    """A heavy-lift ship in one loading condition, without the suspended load.

    Attributes
    ----------
    name : str
    mass_kg : float
        Ship mass m_s [kg] (displacement without the suspended load).
    kg_m : float
        Height of the centre of gravity above the baseline (keel) [m].
    roll_inertia_kgm2 : float
        I_xx about the CG including the hydrodynamic added roll inertia [kg m^2].
    product_inertia_xy_kgm2, product_inertia_xz_kgm2 : float
        I_xy, I_xz of the ship about the CG [kg m^2] (zero for a symmetric ship).
    gm_m : float
        Transverse metacentric height of the ship alone [m].
    heel_table_rad : np.ndarray, shape (n,)
        Heel angles of the calm-water righting-lever table, ascending, starting at 0 [rad].
    gz_table_m : np.ndarray, shape (n,)
        Righting lever h at those heel angles [m]; the curve is odd in heel (h(-phi) = -h(phi)).
    roll_damping_linear_nms : float
        d_L of Eq. 19 [N m s].
    roll_damping_quadratic_nms2 : float
        d_Q of Eq. 19 [N m s^2].
    length_pp_m, breadth_m, draught_m : float
        Main dimensions [m] (length between perpendiculars, moulded breadth, draught at the CG).
    """

    name: str
    mass_kg: float
    kg_m: float
    roll_inertia_kgm2: float
    product_inertia_xy_kgm2: float
    product_inertia_xz_kgm2: float
    gm_m: float
    heel_table_rad: np.ndarray = field(repr=False)
    gz_table_m: np.ndarray = field(repr=False)
    roll_damping_linear_nms: float
    roll_damping_quadratic_nms2: float
    length_pp_m: float
    breadth_m: float
    draught_m: float

    @property
    def roll_stiffness_nm_per_rad(self) -> float:
        """Linear roll restoring coefficient C = m_s g GM [N m / rad]."""
        return self.mass_kg * GRAVITY_M_S2 * self.gm_m

    @property
    def roll_natural_frequency_rad_s(self) -> float:
        """Natural roll frequency of the ship alone, sqrt(C / I_xx) (Eq. 20) [rad/s]."""
        return float(np.sqrt(self.roll_stiffness_nm_per_rad / self.roll_inertia_kgm2))


@dataclass(frozen=True)
class Lift:
    """One crane configuration with a freely suspended load (held constant during a simulation).

    Attributes
    ----------
    name : str
    crane_tip_ship_m : np.ndarray, shape (3,)
        Crane tip T in the ship frame S, relative to the ship's CG (x_st, y_st, z_st) [m].
    rope_length_m : float
        Suspended length l from the crane tip to the load's centre of mass [m], > 0.
    load_mass_kg : float
        Mass m of the load (a point mass) [kg], >= 0 (0 = no load: Eq. 10 of E4-ROLLS).
    crane_foundation_ship_m : np.ndarray, shape (3,)
        Crane foundation point in the ship frame, relative to the CG [m]; the bending moment is taken there.
    tugger_damping_ratio : float
        Linear tugger-line damping on alpha and beta as a fraction of critical for the pendulum
        (critical = 2 m l^2 sqrt(g/l)) [-]; 0.30 in the paper.
    """

    name: str
    crane_tip_ship_m: np.ndarray = field(repr=False)
    rope_length_m: float
    load_mass_kg: float
    crane_foundation_ship_m: np.ndarray = field(repr=False)
    tugger_damping_ratio: float = 0.30

    @property
    def pendulum_frequency_rad_s(self) -> float:
        """sqrt(g / l) (Eq. 21) [rad/s]."""
        return float(np.sqrt(GRAVITY_M_S2 / self.rope_length_m))

    @property
    def tugger_damping_nms(self) -> float:
        """Tugger damping coefficient c l^2 on the pendulum angles, 2 zeta m l^2 sqrt(g/l) [N m s / rad]."""
        critical = 2.0 * self.load_mass_kg * self.rope_length_m**2 * self.pendulum_frequency_rad_s
        return self.tugger_damping_ratio * critical

    def without_load(self) -> Lift:
        """The same crane with no load hanging (m = 0)."""
        return Lift(
            name=f"{self.name} (no load)",
            crane_tip_ship_m=self.crane_tip_ship_m,
            rope_length_m=self.rope_length_m,
            load_mass_kg=0.0,
            crane_foundation_ship_m=self.crane_foundation_ship_m,
            tugger_damping_ratio=self.tugger_damping_ratio,
        )
