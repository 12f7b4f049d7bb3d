"""Compiled building blocks of the batch kernel (``_kernel_template``, ``build``).

Plain numba functions inlined into every generated kernel: the quarter car's accelerations,
the cubic Hermite road and one section of the comfort weighting filter. The constants name
the integrators and the flags the kernel counts.
"""

from __future__ import annotations

import numba
import numpy as np

EXACT = 0
RK4 = 1

N_COMFORT_SECTIONS = 4
N_FLAGS = 1
FLAG_OUT_OF_RANGE = 0  # samples where the damper left the range of its model (its table)


@numba.njit
def accelerations(x, vx, y, vy, z, vz, damper_force, inv_m1, inv_m2, k1, k2, c2):
    """Body and wheel accelerations [m/s^2] (seed Eqs. 2-5) with the damper force on the body
    ``damper_force`` [N]; inv_m1, inv_m2 are 1/m1, 1/m2 [1/kg]."""
    suspension = k1 * (y - x) + damper_force
    return suspension * inv_m1, (k2 * (z - y) + c2 * (vz - vy) - suspension) * inv_m2


@numba.njit
def hermite(z0, v0, z1, v1, theta, dt):
    """Cubic Hermite interpolant and its derivative at the fraction theta of the step."""
    t2 = theta * theta
    t3 = t2 * theta
    z = ((2 * t3 - 3 * t2 + 1) * z0 + (t3 - 2 * t2 + theta) * dt * v0
         + (3 * t2 - 2 * t3) * z1 + (t3 - t2) * dt * v1)
    dz = ((6 * t2 - 6 * theta) * z0 / dt + (3 * t2 - 4 * theta + 1) * v0
          + (6 * theta - 6 * t2) * z1 / dt + (3 * t2 - 2 * theta) * v1)
    return z, dz


@numba.njit
def biquad(section, x, s0, s1):
    """One direct-form-II-transposed section (as scipy's sosfilt): (y, new s0, new s1)."""
    b0, b1, b2, a1, a2 = section
    y = b0 * x + s0
    return y, b1 * x - a1 * y + s1, b2 * x - a2 * y


def pad_sections(sos):
    """Weighting sections padded with pass-through sections to the kernel's fixed four."""
    if sos.shape[0] > N_COMFORT_SECTIONS:
        raise ValueError(f"the kernel runs at most {N_COMFORT_SECTIONS} filter sections")
    padded = np.zeros((N_COMFORT_SECTIONS, 6))
    padded[:, 0] = padded[:, 3] = 1.0
    padded[:sos.shape[0]] = sos
    return padded
