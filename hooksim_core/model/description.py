"""Vessel and lift descriptions: the dataclasses the numerics use (SI units inside).

The human-written TOML formats (``hooksim-vessel/1``, ``hooksim-lift/1``) and their loaders live in
:mod:`hooksim_core.io.toml`; this module only holds the validated, SI-unit objects and derived quantities.

Frames (docs/conventions.md): ship frame S has its origin at the ship's centre of gravity, x forward,
y to port, z up.  Positions "in the ship frame" are relative to the CG.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError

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
    hull_file : pathlib.Path or None
        The hull offsets file (``hooksim-offsets/1``) the vessel file names in ``[hull] offsets_file``,
        resolved against the vessel file's folder and not yet read (None: the vessel file names no hull).
    hydro_database_file : pathlib.Path or None
        The hydrodynamic database (``hooksim-hydro/1``) the vessel file names in ``[hydrodynamics]
        database_file``, resolved likewise and not yet read (None: the vessel file names none).
    """

    name: str
    mass_kg: float
    kg_m: float
    roll_inertia_kgm2: float
    product_inertia_xy_kgm2: float
    product_inertia_xz_kgm2: float
    gm_m: float
    heel_table_rad: npt.NDArray[np.float64] = field(repr=False)
    gz_table_m: npt.NDArray[np.float64] = field(repr=False)
    roll_damping_linear_nms: float
    roll_damping_quadratic_nms2: float
    length_pp_m: float
    breadth_m: float
    draught_m: float
    hull_file: Path | None = None
    hydro_database_file: Path | None = None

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
    crane_tip_ship_m: npt.NDArray[np.float64] = field(repr=False)
    rope_length_m: float
    load_mass_kg: float
    crane_foundation_ship_m: npt.NDArray[np.float64] = field(repr=False)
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


@dataclass(frozen=True)
class LiftConfig:
    """The part of a lift that changes during an operation (``hooksim_msgs/LiftConfig``; the ``lift_config``
    of a capability table), SI units, ship frame.  Not checked on construction: a received configuration may
    be invalid (see :meth:`valid`).

    Attributes
    ----------
    crane_tip_ship_m : tuple of 3 floats
        Crane tip in the ship frame, relative to the CG [m].
    rope_length_m : float
        Rope length from the tip to the load [m], > 0.
    load_mass_kg : float
        Load mass [kg], >= 0.
    """

    crane_tip_ship_m: tuple[float, float, float]
    rope_length_m: float
    load_mass_kg: float

    @classmethod
    def of(cls, lift: Lift) -> LiftConfig:
        """The configuration of ``lift``."""
        x, y, z = (float(v) for v in lift.crane_tip_ship_m)
        return cls((x, y, z), float(lift.rope_length_m), float(lift.load_mass_kg))

    def applied_to(self, lift: Lift, name: str | None = None) -> Lift:
        """``lift`` with this configuration (and ``name``, if given)."""
        return replace(
            lift,
            name=lift.name if name is None else name,
            crane_tip_ship_m=np.array(self.crane_tip_ship_m, dtype=float),
            rope_length_m=float(self.rope_length_m),
            load_mass_kg=float(self.load_mass_kg),
        )

    @property
    def valid(self) -> bool:
        """Finite values, rope length > 0 and load mass >= 0."""
        values = (*self.crane_tip_ship_m, self.rope_length_m, self.load_mass_kg)
        return all(math.isfinite(v) for v in values) and self.rope_length_m > 0 and self.load_mass_kg >= 0

    def same_as(self, other: LiftConfig, tol_m: float = 0.05, tol_mass_fraction: float = 0.01) -> bool:
        """Whether ``other`` is the same configuration within ``tol_m`` [m] (tip, rope) and
        ``tol_mass_fraction`` of the load mass."""
        tip = np.abs(np.subtract(self.crane_tip_ship_m, other.crane_tip_ship_m))
        rope = abs(self.rope_length_m - other.rope_length_m)
        ma, mb = self.load_mass_kg, other.load_mass_kg
        mass_ok = abs(ma - mb) <= tol_mass_fraction * max(abs(ma), abs(mb), 1.0)
        return bool(np.all(tip <= tol_m) and rope <= tol_m and mass_ok)

    def describe(self) -> str:
        """``tip (-46.0, 1.0, 50.1) m, rope 31.0 m, load 85.0 t``."""
        tip = ", ".join(f"{v:.1f}" for v in self.crane_tip_ship_m)
        return f"tip ({tip}) m, rope {self.rope_length_m:.1f} m, load {self.load_mass_kg / 1000.0:.1f} t"

    def to_dict(self) -> dict[str, list[float] | float]:
        """``{"crane_tip_ship_m": [x, y, z], "rope_length_m": l, "load_mass_kg": m}`` (JSON files)."""
        return {
            "crane_tip_ship_m": list(self.crane_tip_ship_m),
            "rope_length_m": self.rope_length_m,
            "load_mass_kg": self.load_mass_kg,
        }

    @classmethod
    def from_dict(cls, data: object) -> LiftConfig:
        """The inverse of :meth:`to_dict`; InputError when a field is missing or not numbers."""
        expected = "{crane_tip_ship_m: [x, y, z], rope_length_m: l, load_mass_kg: m} (numbers)"
        if not isinstance(data, dict):
            raise InputError(f"a lift configuration must be {expected}, got {data!r}")
        try:
            x, y, z = (float(v) for v in data["crane_tip_ship_m"])
            return cls((x, y, z), float(data["rope_length_m"]), float(data["load_mass_kg"]))
        except (KeyError, TypeError, ValueError):
            raise InputError(f"a lift configuration must be {expected}, got {data!r}") from None
