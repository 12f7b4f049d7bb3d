"""The baseline any numba user could write for the seed's batch (`make bench`): a plain
structure-of-arrays loop, one array per state variable across all cases, the time loop outside
and a parallel loop over the cases inside; the exact discretisation of both damping modes, both
computed branch-free and the seed's switching rule selecting one; one road shared by the batch;
the RMS body acceleration streamed. The exact maps come from ``engine.linear`` (set-up, not
timed), so that the baseline and the engine integrate the same discrete system."""

from __future__ import annotations

import numba
import numpy as np

from semiactive.engine.linear import exact_step_matrices


def seed_maps(car, c_min, c_max, dt):
    """(n, 4, 8) exact maps [Phi | G] at c_min and at c_max [N s/m] (arrays of n cases)."""
    def maps(c):
        phi, gain = exact_step_matrices(car.sprung_mass, car.unsprung_mass,
                                        car.spring_stiffness, car.tyre_stiffness,
                                        car.tyre_damping, np.asarray(c, float), dt)
        return np.ascontiguousarray(np.concatenate([phi, gain], axis=-1))
    return maps(c_min), maps(c_max)


@numba.njit(inline="always")
def _row(mp, i, r, x, vx, y, vy, z0, v0, z1, v1):
    return (mp[i, r, 0] * x + mp[i, r, 1] * vx + mp[i, r, 2] * y + mp[i, r, 3] * vy
            + mp[i, r, 4] * z0 + mp[i, r, 5] * v0 + mp[i, r, 6] * z1 + mp[i, r, 7] * v1)


@numba.njit(parallel=True, fastmath={"contract"})
def seed_batch(soft, firm, road_z, road_v, m1, k1, c_min, c_max):
    """RMS body acceleration [m/s^2] of every case, from rest; soft, firm: (n, 4, 8) maps;
    road_z, road_v: the shared road's samples [m], [m/s]; m1 [kg], k1 [N/m]; c_min, c_max:
    (n,) [N s/m]."""
    n = soft.shape[0]
    steps = road_z.shape[0]
    x, vx, y, vy = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)
    squares = np.zeros(n)
    for k in range(steps):
        z0, v0 = road_z[k], road_v[k]
        z1, v1 = road_z[min(k + 1, steps - 1)], road_v[min(k + 1, steps - 1)]
        for i in numba.prange(n):
            xi, vxi, yi, vyi = x[i], vx[i], y[i], vy[i]
            firm_now = (xi - yi) * (vxi - vyi) < 0.0  # seed law: spring and damper oppose
            c = c_max[i] if firm_now else c_min[i]
            acceleration = (k1 * (yi - xi) - c * (vxi - vyi)) / m1
            squares[i] += acceleration * acceleration
            s0 = _row(soft, i, 0, xi, vxi, yi, vyi, z0, v0, z1, v1)
            s1 = _row(soft, i, 1, xi, vxi, yi, vyi, z0, v0, z1, v1)
            s2 = _row(soft, i, 2, xi, vxi, yi, vyi, z0, v0, z1, v1)
            s3 = _row(soft, i, 3, xi, vxi, yi, vyi, z0, v0, z1, v1)
            f0 = _row(firm, i, 0, xi, vxi, yi, vyi, z0, v0, z1, v1)
            f1 = _row(firm, i, 1, xi, vxi, yi, vyi, z0, v0, z1, v1)
            f2 = _row(firm, i, 2, xi, vxi, yi, vyi, z0, v0, z1, v1)
            f3 = _row(firm, i, 3, xi, vxi, yi, vyi, z0, v0, z1, v1)
            x[i] = f0 if firm_now else s0
            vx[i] = f1 if firm_now else s1
            y[i] = f2 if firm_now else s2
            vy[i] = f3 if firm_now else s3
    return np.sqrt(squares / steps)
