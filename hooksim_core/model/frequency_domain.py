"""Frequency-domain response of the coupled roll-load system, linearised about its static equilibrium.

The linearisation is taken from the same compiled equations the integrator solves (central differences
of y'' with respect to the state and to every input channel), so the RAO and the time-domain runs share
one model.  For harmonic inputs u = Re{U e^{-i w t}} (Capytaine's time convention):

    y'' = A_y (y - y_st) + A_v y' + B_u u   =>   Y = (-w^2 I + i w A_v - A_y)^-1 B_u U

Roll damping: d_L only (the quadratic part has no amplitude-free linear equivalent; it is what the
time-domain simulation adds), and the tugger damping on the load.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hooksim_core.model.dynamics import I_ROLL_MOMENT, N_INPUTS, P_DQ, CoupledModel, accelerations_py
from hooksim_core.model.linear import static_equilibrium


@dataclass(frozen=True)
class Linearisation:
    """y'' = A_y (y - y_st) + A_v y' + B_u u about the calm-water equilibrium.

    n_dof = 3 with a load, 1 without.

    Attributes
    ----------
    equilibrium_rad : np.ndarray, shape (3,)
    stiffness : np.ndarray, shape (n_dof, n_dof)
        A_y = d(y'')/dy [1/s^2].
    damping : np.ndarray, shape (n_dof, n_dof)
        A_v = d(y'')/dy' [1/s].
    input_gain : np.ndarray, shape (n_dof, N_INPUTS)
        B_u = d(y'')/du per input channel (``dynamics.INPUT_CHANNELS``) [rad/s^2 per unit].
    """

    equilibrium_rad: npt.NDArray[np.float64]
    stiffness: npt.NDArray[np.float64]
    damping: npt.NDArray[np.float64]
    input_gain: npt.NDArray[np.float64]


def linearise(model: CoupledModel, step: float = 1e-6, moment_step_nm: float = 1e4) -> Linearisation:
    """Central-difference linearisation of y'' about the static equilibrium, quadratic roll damping off."""
    params = model.params.copy()
    params[P_DQ] = 0.0  # its slope at rest is zero anyway; keeps the differences clean
    model = CoupledModel(
        params=params, lever_table_m=model.lever_table_m, vessel=model.vessel, lift=model.lift
    )
    n_dof = 3 if model.has_load else 1
    y_st = static_equilibrium(model)
    base = np.zeros(6)
    base[:3] = y_st

    def derivative(vary_state: int | None, vary_input: int | None) -> npt.NDArray[np.float64]:
        plus, minus = base.copy(), base.copy()
        u_plus, u_minus = np.zeros(N_INPUTS), np.zeros(N_INPUTS)
        h = step
        if vary_state is not None:
            plus[vary_state] += h
            minus[vary_state] -= h
        else:
            h = moment_step_nm if vary_input == I_ROLL_MOMENT else step  # N m versus m and rad
            u_plus[vary_input] += h
            u_minus[vary_input] -= h
        diff = accelerations_py(model, plus, u_plus) - accelerations_py(model, minus, u_minus)
        return diff[:n_dof] / (2 * h)

    stiffness = np.column_stack([derivative(j, None) for j in range(n_dof)])
    damping = np.column_stack([derivative(3 + j, None) for j in range(n_dof)])
    gains = np.column_stack([derivative(None, c) for c in range(N_INPUTS)])
    return Linearisation(y_st, stiffness, damping, gains)


def coupled_response(
    lin: Linearisation, omega_rad_s: npt.NDArray[np.float64], input_transfer: npt.NDArray[np.complex128]
) -> npt.NDArray[np.complex128]:
    """Complex amplitudes of (phi, alpha, beta) for harmonic inputs.

    Parameters
    ----------
    omega_rad_s : np.ndarray, shape (n_w,)
    input_transfer : np.ndarray, shape (N_INPUTS, n_w), complex
        Complex amplitude of every input channel per unit wave amplitude (e^{-i w t} convention).

    Returns
    -------
    np.ndarray, shape (n_dof, n_w), complex [rad per unit wave amplitude]
    """
    omega = np.asarray(omega_rad_s, dtype=float)
    n_dof = lin.stiffness.shape[0]
    eye = np.eye(n_dof)
    forcing = lin.input_gain @ input_transfer  # (n_dof, n_w)
    out = np.empty((n_dof, omega.size), dtype=complex)
    for i, w in enumerate(omega):
        system = -(w**2) * eye + 1j * w * lin.damping - lin.stiffness
        out[:, i] = np.linalg.solve(system, forcing[:, i])
    return out
