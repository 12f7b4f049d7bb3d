"""Compiled building blocks of the batch kernel (``_kernel_template``, ``build``).

Plain numba functions inlined into every generated kernel: the quarter car's accelerations,
the cubic Hermite road and one section of the comfort weighting filter. The constants name
the integrators and the flags the kernel counts.
"""

from __future__ import annotations

import llvmlite.ir
import numba
import numpy as np
from numba.core import types
from numba.extending import intrinsic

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


@numba.njit(error_model="numpy")  # no ZeroDivisionError path, which stops a lane loop's vectors
def hermite(z0, v0, z1, v1, theta, dt):
    """Cubic Hermite interpolant [m] and its derivative [m/s] at the fraction theta [-] of the
    step dt [s] from (z0, v0) to (z1, v1) [m, m/s]. The slope terms multiply by 1 / dt, which
    a lane loop computes once, where a division per lane would queue on the shared divider."""
    t2 = theta * theta
    t3 = t2 * theta
    inverse_dt = 1.0 / dt
    z = ((2 * t3 - 3 * t2 + 1) * z0 + (t3 - 2 * t2 + theta) * dt * v0
         + (3 * t2 - 2 * t3) * z1 + (t3 - t2) * dt * v1)
    dz = ((6 * t2 - 6 * theta) * inverse_dt * z0 + (3 * t2 - 4 * theta + 1) * v0
          + (6 * theta - 6 * t2) * inverse_dt * z1 + (3 * t2 - 2 * theta) * v1)
    return z, dz


@numba.njit
def biquad(section, x, s0, s1):
    """One direct-form-II-transposed section (as scipy's sosfilt): (y, new s0, new s1)."""
    b0, b1, b2, a1, a2 = section
    y = b0 * x + s0
    return y, b1 * x - a1 * y + s1, b2 * x - a2 * y


@intrinsic
def running_max(typing_context, value, term):
    """The larger of two floats [their unit], a NaN ignored as ``np.fmax`` ignores it (LLVM's
    ``maxnum``): how a kernel keeps a running maximum. The same result as ``np.fmax``, in
    three vector instructions where numba's ``np.fmax`` takes about twice as many; a plain
    select of the kept value becomes a masked store instead (a peak then cost 2.6 sums)."""
    if not (isinstance(value, types.Float) and isinstance(term, types.Float)):
        return None

    def codegen(context, builder, signature, arguments):
        double = llvmlite.ir.DoubleType()
        maxnum = builder.module.declare_intrinsic(
            "llvm.maxnum", [double], llvmlite.ir.FunctionType(double, [double, double]))
        return builder.call(maxnum, [context.cast(builder, a, t, types.float64) for a, t in
                                     zip(arguments, signature.args)])
    return types.float64(value, term), codegen


def pad_sections(sos):
    """Weighting sections padded with pass-through sections to the kernel's fixed four."""
    if sos.shape[0] > N_COMFORT_SECTIONS:
        raise ValueError(f"the kernel runs at most {N_COMFORT_SECTIONS} filter sections")
    padded = np.zeros((N_COMFORT_SECTIONS, 6))
    padded[:, 0] = padded[:, 3] = 1.0
    padded[:sos.shape[0]] = sos
    return padded
