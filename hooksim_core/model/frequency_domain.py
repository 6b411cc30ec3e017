"""Frequency-domain response of the coupled roll-load system, linearised about its static equilibrium.

The linearisation is taken from the same compiled equations the integrator solves (central differences
of y'' with respect to the state and to every input channel), so the RAO and the time-domain runs share
one model.  For harmonic inputs u = Re{U e^{-i w t}} (Capytaine's time convention):

    y'' = A_y (y - y_st) + A_v y' + B_u u   =>   Y = (-w^2 I + i w A_v - A_y)^-1 B_u U

Roll damping: d_L, and the tugger damping on the load.  The quadratic part d_Q |phi'| phi' has no
amplitude-free linear equivalent (it is what the time-domain simulation adds); given the standard deviation
of the roll rate, :func:`linearise` adds its stochastic (Gaussian) equivalent, d_Q sqrt(8/pi) sigma_phi'
(Borgman 1967), the usual linearisation for irregular seas.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from hooksim_core.errors import InputError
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


def linearise(
    model: CoupledModel, step: float = 1e-6, moment_step_nm: float = 1e4, roll_rate_std_rad_s: float = 0.0
) -> Linearisation:
    """Central-difference linearisation of y'' about the static equilibrium.

    ``roll_rate_std_rad_s``: standard deviation of the roll rate [rad/s] at which the quadratic roll damping
    is replaced by its stochastic equivalent (module docstring); 0: quadratic damping off.
    """
    quadratic = model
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
    sigma = float(roll_rate_std_rad_s)
    if not (math.isfinite(sigma) and sigma >= 0.0):
        raise InputError(f"roll rate standard deviation = {sigma!r} rad/s: must be finite and >= 0")
    if sigma > 0.0:
        # The secant of d_Q |v| v over +-sigma is d_Q sigma (odd terms only, so the velocity-squared terms
        # of the pendulum cancel); the difference with d_Q off isolates it, through the same equations.
        plus, minus = base.copy(), base.copy()
        plus[3], minus[3] = sigma, -sigma
        secant = (accelerations_py(quadratic, plus) - accelerations_py(quadratic, minus)) - (
            accelerations_py(model, plus) - accelerations_py(model, minus)
        )
        damping[:, 0] += math.sqrt(8.0 / math.pi) * secant[:n_dof] / (2.0 * sigma)
    return Linearisation(y_st, stiffness, damping, gains)


def coupled_response(
    lin: Linearisation, omega_rad_s: npt.NDArray[np.float64], input_transfer: npt.NDArray[np.complex128]
) -> npt.NDArray[np.complex128]:
    """Complex amplitudes of (phi, alpha, beta) for harmonic inputs.

    Parameters
    ----------
    omega_rad_s : np.ndarray, shape (n_w,)
    input_transfer : np.ndarray, shape (N_INPUTS, n_w, ...), complex
        Complex amplitude of every input channel per unit wave amplitude (e^{-i w t} convention); trailing
        axes (e.g. encounter angles) are solved together.

    Returns
    -------
    np.ndarray, shape (n_dof, n_w, ...), complex [rad per unit wave amplitude]
    """
    omega = np.asarray(omega_rad_s, dtype=float)
    n_dof = lin.stiffness.shape[0]
    transfer = np.asarray(input_transfer)
    forcing = np.tensordot(lin.input_gain, transfer, axes=(1, 0))  # (n_dof, n_w, ...)
    rhs = np.moveaxis(forcing.reshape(n_dof, omega.size, -1), 0, 1)  # (n_w, n_dof, n_rest)
    system = (
        -(omega[:, None, None] ** 2) * np.eye(n_dof) + 1j * omega[:, None, None] * lin.damping - lin.stiffness
    )
    out = np.linalg.solve(system, rhs)  # (n_w, n_dof, n_rest)
    return np.asarray(np.moveaxis(out, 1, 0).reshape(forcing.shape), dtype=np.complex128)
