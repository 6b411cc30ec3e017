"""Static equilibrium, linearisation and natural modes of the coupled roll-load system; Eq. 22.

The linearisation is taken numerically from the same compiled equations that the integrator solves
(central differences around the static equilibrium in calm water with the ship at rest), so the modes
and the time-domain runs cannot disagree about the model.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from scipy.optimize import fsolve

from hooksim_core.errors import HooksimError
from hooksim_core.model.description import GRAVITY_M_S2, Lift, Vessel
from hooksim_core.model.dynamics import CoupledModel, accelerations_py, build_model, without_damping

DOF_NAMES = ("roll", "load_transverse_alpha", "load_longitudinal_beta")


@dataclass(frozen=True)
class NaturalModes:
    """Undamped natural modes around the static equilibrium.

    Attributes
    ----------
    equilibrium_rad : np.ndarray, shape (3,)
        Static (phi, alpha, beta) [rad] in calm water (the crane tip off the centreline heels the ship).
    frequencies_rad_s : np.ndarray, shape (n_modes,)
        Natural frequencies, ascending [rad/s]; n_modes = 3 with a load, 1 without.
    mode_shapes : np.ndarray, shape (n_modes, 3)
        Amplitudes of (phi, alpha, beta) per mode, scaled to a largest component of 1 [-].
    """

    equilibrium_rad: npt.NDArray[np.float64]
    frequencies_rad_s: npt.NDArray[np.float64]
    mode_shapes: npt.NDArray[np.float64]


def static_equilibrium(model: CoupledModel) -> npt.NDArray[np.float64]:
    """(phi, alpha, beta) [rad] at which the calm-water accelerations vanish, ship at rest."""
    n_dof = 3 if model.has_load else 1

    def residual(q: npt.NDArray[np.float64]) -> npt.NDArray[np.float64]:
        y = np.zeros(6)
        y[:n_dof] = q
        return accelerations_py(model, y)[:n_dof]

    solution, _, _, message = fsolve(residual, np.zeros(n_dof), full_output=True, xtol=1e-13)
    # Judge by the residual, not fsolve's flag: it reports "not making progress" (ier = 5) when it has
    # already reached round-off (residuals of 1e-20) on some GZ tables.
    if not np.all(np.isfinite(solution)) or np.max(np.abs(residual(solution))) > 1e-10:
        raise HooksimError(f"no static equilibrium found near upright: {message}")
    y_st = np.zeros(3)
    y_st[:n_dof] = solution
    return y_st


def stiffness_jacobian(
    model: CoupledModel, y_st: npt.NDArray[np.float64], step_rad: float = 1e-6
) -> npt.NDArray[np.float64]:
    """d(y'')/dy at the equilibrium, velocities zero, shape (n_dof, n_dof) [1/s^2] (= -M^-1 K)."""
    n_dof = 3 if model.has_load else 1
    jac = np.empty((n_dof, n_dof))
    for j in range(n_dof):
        y_plus = np.zeros(6)
        y_plus[:3] = y_st
        y_minus = y_plus.copy()
        y_plus[j] += step_rad
        y_minus[j] -= step_rad
        difference = accelerations_py(model, y_plus) - accelerations_py(model, y_minus)
        jac[:, j] = difference[:n_dof] / (2 * step_rad)
    return jac


def natural_modes(model: CoupledModel) -> NaturalModes:
    """Undamped natural frequencies and mode shapes of the linearised system (with or without load)."""
    undamped = without_damping(model)
    y_st = static_equilibrium(undamped)
    eigenvalues, vectors = np.linalg.eig(-stiffness_jacobian(undamped, y_st))
    complex_pair = np.any(np.abs(eigenvalues.imag) > 1e-9 * np.abs(eigenvalues.real).max())
    if complex_pair or np.any(eigenvalues.real <= 0):
        raise HooksimError(f"the upright equilibrium is not stable: eigenvalues {eigenvalues}")
    order = np.argsort(eigenvalues.real)
    omegas = np.sqrt(eigenvalues.real[order])
    shapes = np.zeros((len(order), 3))
    shapes[:, : vectors.shape[0]] = vectors.real[:, order].T
    shapes /= np.take_along_axis(shapes, np.abs(shapes).argmax(axis=1)[:, None], axis=1)
    return NaturalModes(equilibrium_rad=y_st, frequencies_rad_s=omegas, mode_shapes=shapes)


def eq22_frequencies(vessel: Vessel, lift: Lift) -> npt.NDArray[np.float64]:
    """The two coupled roll/transverse-pendulum frequencies of Eq. 22 [rad/s], ascending.

    For a symmetric ship with the crane tip on the centreline plane (x_st = y_st = 0), linear lever GM:
        I l w^4 - [C l + I g + m g z (z - l)] w^2 + g (C - m g z) = 0,  C = m_s g GM, I = I_xx, z = z_st.
    """
    g = GRAVITY_M_S2
    inertia, c = vessel.roll_inertia_kgm2, vessel.roll_stiffness_nm_per_rad
    m, rope, z = lift.load_mass_kg, lift.rope_length_m, float(lift.crane_tip_ship_m[2])
    a = inertia * rope
    b = -(c * rope + inertia * g + m * g * z * (z - rope))
    cc = g * (c - m * g * z)
    roots = np.roots([a, b, cc])
    if np.any(np.abs(roots.imag) > 0) or np.any(roots.real <= 0):
        raise HooksimError(f"Eq. 22 has no real positive roots for this lift: w^2 = {roots}")
    return np.sqrt(np.sort(roots.real))


def eigen_summary(vessel: Vessel, lift: Lift) -> dict:
    """What ``hooksim eigen --json`` prints: all natural frequencies [rad/s] with and without the load."""
    with_load = natural_modes(build_model(vessel, lift))
    without = natural_modes(build_model(vessel, lift.without_load()))
    return {
        "with_load": with_load.frequencies_rad_s.tolist(),
        "without_load": without.frequencies_rad_s.tolist(),
        "pendulum": lift.pendulum_frequency_rad_s,
        "eq22": eq22_frequencies(vessel, lift).tolist(),
        "static_heel_deg": math.degrees(with_load.equilibrium_rad[0]),
        "mode_shapes_with_load": {
            "dofs": list(DOF_NAMES),
            "shapes": with_load.mode_shapes.tolist(),
        },
    }
