"""sin and cos for the kernel's angles: Taylor polynomials, double precision where the model is valid.

The coupled equations evaluate sin and cos of phi, alpha and beta several times per RK4 step, and libm's
range-reduced sin/cos dominate the cost.  The model is only valid for |angle| < 90 deg (the integrator stops a
realisation at 75 deg of swing or beyond its lever table), and on |x| <= pi/2 the series to degree 21/22 has a
truncation error below 1e-16 relative to 1 (|x|^23/23! < 6e-18), i.e. the same as libm's.
Outside that range the error grows (at |x| = 3 rad it is 1e-9), so these are for the kernel only.  Unlike
libm's calls they are plain arithmetic, which LLVM vectorises across the realisations of a block.
"""

import math

from numba import njit

# Coefficients (-1)^k / (2k+1)! and (-1)^k / (2k)!, k = 0..10 (numba freezes global tuples as constants).
_S = tuple((-1.0) ** k / math.factorial(2 * k + 1) for k in range(11))
_C = tuple((-1.0) ** k / math.factorial(2 * k) for k in range(11))


@njit(cache=True, inline="always", error_model="numpy")
def sin_small(x: float) -> float:
    """sin(x) for |x| <= pi/2 to double precision (Horner in x^2)."""
    z = x * x
    p = _S[10]
    for k in range(9, -1, -1):
        p = p * z + _S[k]
    return x * p


@njit(cache=True, inline="always", error_model="numpy")
def cos_small(x: float) -> float:
    """cos(x) for |x| <= pi/2 to double precision (Horner in x^2)."""
    z = x * x
    p = _C[10]
    for k in range(9, -1, -1):
        p = p * z + _C[k]
    return p
