"""Linear state-space form of the quarter car and its exact discretisation.

State s = [x, x', y, y'] (body displacement and velocity, wheel displacement and velocity) [m,
m/s]. With the damping coefficient c constant, s' = A(c) s + b w(t), where the road enters
through the wheel as w = k2 z + c2 z' [N] and b = [0, 0, 0, 1/m2].
"""

from __future__ import annotations

import math

import numba
import numpy as np


def state_matrices(m1, m2, k1, k2, c2, c):
    """A(c) [1/s, 1/s^2] and b [1/kg] of the quarter car for arrays of parameters.

    m1, m2 : ndarray - body and wheel mass [kg]; k1, k2 : ndarray - spring, tyre stiffness [N/m]
    c2 : ndarray - tyre damping [N s/m]; c : ndarray - suspension damping [N s/m]
    Returns A with shape (..., 4, 4) and b with shape (..., 4).
    """
    m1, m2, k1, k2, c2, c = np.broadcast_arrays(*(np.asarray(v, float)
                                                   for v in (m1, m2, k1, k2, c2, c)))
    a = np.zeros(m1.shape + (4, 4))
    a[..., 0, 1] = 1.0
    a[..., 1, 0] = -k1 / m1
    a[..., 1, 1] = -c / m1
    a[..., 1, 2] = k1 / m1
    a[..., 1, 3] = c / m1
    a[..., 2, 3] = 1.0
    a[..., 3, 0] = k1 / m2
    a[..., 3, 1] = c / m2
    a[..., 3, 2] = -(k1 + k2) / m2
    a[..., 3, 3] = -(c + c2) / m2
    b = np.zeros(m1.shape + (4,))
    b[..., 3] = 1.0 / m2
    return a, b


def hermite_input_weights(k2, c2, dt):
    """Power-series coefficients of w(s) = k2 z(s) + c2 z'(s) over one step when z is the cubic
    Hermite interpolant of the samples (z0, z0', z1, z1').

    Returns W with shape (..., 4, 4): w_j = sum_m W[j, m] d_m, w(s) = sum_j w_j s^j, for
    d = (z0 [m], z0' [m/s], z1 [m], z1' [m/s]); dt [s] is the step.
    """
    h = dt
    a = np.array([[1.0, 0.0, 0.0, 0.0],
                  [0.0, 1.0, 0.0, 0.0],
                  [-3 / h**2, -2 / h, 3 / h**2, -1 / h],
                  [2 / h**3, 1 / h**2, -2 / h**3, 1 / h**2]])
    k2 = np.asarray(k2, float)[..., None, None]
    c2 = np.asarray(c2, float)[..., None, None]
    rows = [k2 * a[0] + c2 * a[1], k2 * a[1] + 2 * c2 * a[2], k2 * a[2] + 3 * c2 * a[3],
            k2 * a[3] + 0 * c2]
    return np.concatenate(rows, axis=-2)


def exact_step_matrices(m1, m2, k1, k2, c2, c, dt):
    """Exact one-step maps of the linear quarter car: s1 = Phi s0 + G d, d = (z0, z0', z1, z1').

    Exact for a road that is a cubic between samples (fourth-order accurate otherwise). Uses the
    Van Loan block exponential of [[A, b, 0..], [0, N]] with N the nilpotent shift generating
    s^j / j!. Parameters as in ``state_matrices``; dt [s]. Returns Phi, G of shape (..., 4, 4).
    """
    a, b = state_matrices(m1, m2, k1, k2, c2, c)
    block = np.zeros(a.shape[:-2] + (8, 8))
    block[..., :4, :4] = a
    block[..., :4, 4] = b
    for j in range(4, 7):
        block[..., j, j + 1] = 1.0
    flat = np.ascontiguousarray((block * dt).reshape(-1, 8, 8))
    exp = _expm_batch(flat).reshape(block.shape)
    phi = exp[..., :4, :4]
    # column 4 + j holds the integral of e^{A (dt - s)} b s^j / j!
    moments = np.stack([exp[..., :4, 4 + j] * math.factorial(j) for j in range(4)], axis=-1)
    gain = moments @ hermite_input_weights(k2, c2, dt)
    return phi, gain


def eigenvalues(m1, m2, k1, k2, c2, c):
    """Eigenvalues of A(c) for arrays of parameters (shape (..., 4)) [1/s]."""
    a, _ = state_matrices(m1, m2, k1, k2, c2, c)
    return np.linalg.eigvals(a)


def eigenvalue_bound(m1, m2, k1, k2, c2, c):
    """An upper bound on |lambda| of A(c) for arrays of parameters (as ``state_matrices``)
    [1/s]: the largest absolute row sum of D A D^-1 with D = diag(w1, 1, w2, 1), w1 =
    sqrt(k1 / m1), w2 = sqrt((k1 + k2) / m2). A similar matrix has A's eigenvalues and an
    induced norm bounds them; this scaling makes the bound about the wheel-hop frequency plus
    the damping rates, a few times the fastest |lambda| for a car's usual values, for
    microseconds where the eigenvalues of 10,000 cases take tens of milliseconds."""
    m1, m2, k1, k2, c2, c = (np.asarray(v, float) for v in (m1, m2, k1, k2, c2, c))
    w1, w2 = np.sqrt(k1 / m1), np.sqrt((k1 + k2) / m2)
    body_row = w1 + 2.0 * c / m1 + k1 / (m1 * w2)
    wheel_row = k1 / (m2 * w1) + (2.0 * c + c2) / m2 + w2
    return np.maximum(body_row, wheel_row)


@numba.njit(cache=True)
def _matmul_into(a, b, out):
    n = a.shape[0]
    for r in range(n):
        for col in range(n):
            total = 0.0
            for j in range(n):
                total += a[r, j] * b[j, col]
            out[r, col] = total


@numba.njit(cache=True)
def _expm_taylor(matrix):
    """exp(matrix) by scaling and squaring with a 16th-order Taylor series in Horner form
    (double precision for the well-scaled matrices of one simulation step; the tests check it
    against scipy.linalg.expm)."""
    n = matrix.shape[0]
    norm = 0.0
    for r in range(n):
        row = 0.0
        for col in range(n):
            row += abs(matrix[r, col])
        norm = max(norm, row)
    squarings = int(math.ceil(math.log2(norm / 0.25))) if norm > 0.25 else 0
    scaled = matrix / 2.0**squarings
    result = np.eye(n)
    buffer = np.empty((n, n))
    for order in range(16, 0, -1):  # Horner: I + X/1 (I + X/2 (I + ...))
        _matmul_into(scaled, result, buffer)
        for r in range(n):
            for col in range(n):
                result[r, col] = buffer[r, col] / order + (1.0 if r == col else 0.0)
    for _ in range(squarings):
        _matmul_into(result, result, buffer)
        _copy_into(buffer, result)
    return result


@numba.njit(cache=True)
def _copy_into(source, out):
    """out[:, :] = source, as loops: numba compiles a slice assignment's shape check for about
    a second per use."""
    for r in range(source.shape[0]):
        for col in range(source.shape[1]):
            out[r, col] = source[r, col]


@numba.njit(cache=True)
def _expm_batch(blocks):
    """exp of each matrix of ``blocks`` (n, m, m), one after the other: a batch has few distinct
    matrices (one per car and damping level), and a parallel loop cost seconds of compilation
    for microseconds of work."""
    out = np.empty_like(blocks)
    for i in range(blocks.shape[0]):
        _copy_into(_expm_taylor(blocks[i]), out[i])
    return out
