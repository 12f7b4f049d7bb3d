"""Linear state-space form of the quarter car and its exact discretisation.

State s = [x, x', y, y'] (body displacement and velocity, wheel displacement and velocity) [m,
m/s]. With the damping coefficient c constant, s' = A(c) s + b w(t), where the road enters
through the wheel as w = k2 z + c2 z' [N] and b = [0, 0, 0, 1/m2].
"""

from __future__ import annotations

import math

import numba
import numpy as np

from .build import share_among_threads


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

    Exact for a road that is a cubic between samples (fourth-order accurate otherwise). From the
    top four rows of the Van Loan block exponential of [[A, b, 0..], [0, N]] with N the
    nilpotent shift generating s^j / j! (``_van_loan_top_rows``). Parameters as in
    ``state_matrices``; dt [s]. Returns Phi, G of shape (..., 4, 4).
    """
    a, b = state_matrices(m1, m2, k1, k2, c2, c)
    shape = a.shape[:-2]
    m1, m2, k1, k2 = (np.broadcast_to(np.asarray(v, float), shape) for v in (m1, m2, k1, k2))
    body_rate, wheel_rate = similarity_rates(m1, m2, k1, k2)
    scales = np.stack([np.ones(shape), body_rate, np.ones(shape), wheel_rate, m2 * wheel_rate],
                      axis=-1)
    a = np.ascontiguousarray(a.reshape(-1, 4, 4))
    b = np.ascontiguousarray(b.reshape(-1, 4))
    scales = np.ascontiguousarray(scales.reshape(-1, 5))
    n = a.shape[0]
    phi, moments = np.empty((n, 4, 4)), np.empty((n, 4, 4))
    share_among_threads(lambda part: _van_loan_top_rows(
        a, b, scales, float(dt), phi, moments, part * _CASES_PER_PART,
        min(n, (part + 1) * _CASES_PER_PART)), -(-n // _CASES_PER_PART))
    gain = moments.reshape(shape + (4, 4)) @ hermite_input_weights(k2, c2, dt)
    return phi.reshape(shape + (4, 4)), gain


def eigenvalues(m1, m2, k1, k2, c2, c):
    """Eigenvalues of A(c) for arrays of parameters (shape (..., 4)) [1/s]."""
    a, _ = state_matrices(m1, m2, k1, k2, c2, c)
    return np.linalg.eigvals(a)


def similarity_rates(m1, m2, k1, k2):
    """(w1, w2) = (sqrt(k1 / m1), sqrt((k1 + k2) / m2)) [rad/s], the body's and the wheel's
    natural rates, for arrays of parameters (as ``state_matrices``): the diagonal similarity
    diag(1, w1, 1, w2) takes each displacement-velocity pair of A to one scale, on which
    ``eigenvalue_bound`` bounds |lambda| and ``exact_step_matrices`` takes its exponential."""
    return np.sqrt(k1 / m1), np.sqrt((k1 + k2) / m2)


def eigenvalue_bound(m1, m2, k1, k2, c2, c):
    """An upper bound on |lambda| of A(c) for arrays of parameters (as ``state_matrices``)
    [1/s]: the largest absolute row sum of D A D^-1 with D = diag(w1, 1, w2, 1), w1 =
    sqrt(k1 / m1), w2 = sqrt((k1 + k2) / m2). A similar matrix has A's eigenvalues and an
    induced norm bounds them; this scaling makes the bound about the wheel-hop frequency plus
    the damping rates, a few times the fastest |lambda| for a car's usual values, for
    microseconds where the eigenvalues of 10,000 cases take tens of milliseconds."""
    m1, m2, k1, k2, c2, c = (np.asarray(v, float) for v in (m1, m2, k1, k2, c2, c))
    w1, w2 = similarity_rates(m1, m2, k1, k2)
    body_row = w1 + 2.0 * c / m1 + k1 / (m1 * w2)
    wheel_row = k1 / (m2 * w1) + (2.0 * c + c2) / m2 + w2
    return np.maximum(body_row, wheel_row)


_CASES_PER_PART = 1024
"""Cases of one call of ``_van_loan_top_rows`` among those the threads share [-]."""
_TAYLOR_DEGREE = 12
"""Degree of the Taylor polynomial of the exponential: after scaling to a norm of at most
``_SCALED_NORM``, its remainder is below 0.25^13 / 13! e^0.25 = 3.1e-18 of the result's scale."""
_SCALED_NORM = 0.25


@numba.njit(cache=True, nogil=True)
def _van_loan_top_rows(a, b, scales, dt, phi, moments, first, last):
    """Into phi[i] and moments[i], for each case i from ``first`` to ``last - 1``: Phi =
    exp(A dt) [-] and the moments M[:, j] = int_0^dt e^{A (dt - s)} b s^j ds (j = 0..3) [units
    of b times s^(j + 1)] of A = a[i] (4 x 4) and b = b[i] (4).

    Both are the top four rows of the Van Loan exponential exp(X) of the 8 x 8 block X =
    [[A, B], [0, N]] dt, B = b e_0^T and N the 4 x 4 shift (exp(N dt) carries dt^j / j!), whose
    bottom rows are known: only the top rows are computed, by blocks (X11 = A dt, X12 = B dt,
    X22 = N dt, each 4 x 4). X is first taken to one scale by the diagonal similarity D =
    diag(scales[i, 0..3], scales[i, 4] (four times)), exp(X) = D exp(D^-1 X D) D^-1, where
    that lowers its norm: for a car's A (``similarity_rates``) it leaves a few tenths at a
    millisecond step, no squaring where an unscaled X needs about seven. Then scaling and
    squaring with a Taylor polynomial of degree ``_TAYLOR_DEGREE`` in Horner form. The tests
    check it against scipy.linalg.expm of the whole block."""
    y11, r11, r12, r22 = np.empty((4, 4)), np.empty((4, 4)), np.empty((4, 4)), np.empty((4, 4))
    t11, t12, t22 = np.empty((4, 4)), np.empty((4, 4)), np.empty((4, 4))
    y12 = np.empty(4)  # X12's one column that is not zero
    unit = np.ones(5)
    for i in range(first, last):
        # the similarity where it lowers the norm; none where it would raise it (damping
        # rates far above the natural ones, which it leaves out)
        unit_norm, car_norm = (_scaled_norm(a[i], b[i], unit, dt),
                               _scaled_norm(a[i], b[i], scales[i], dt))
        d, norm = (unit, unit_norm) if unit_norm < car_norm else (scales[i], car_norm)
        input_scale = d[4]
        squarings = int(math.ceil(math.log2(norm / _SCALED_NORM))) if norm > _SCALED_NORM else 0
        shrink = 0.5**squarings
        shift = dt * shrink  # the one entry of each of X22's rows 0..2
        for r in range(4):
            for col in range(4):
                y11[r, col] = a[i, r, col] * dt * d[col] / d[r] * shrink
            y12[r] = b[i, r] * dt * input_scale / d[r] * shrink
        _horner_exponential(y11, y12, shift, r11, r12, r22, t11, t12, t22)
        for _ in range(squarings):  # exp(2 Y) = exp(Y)^2, block by block
            _matmul_into(r11, r11, t11)
            _matmul_into(r11, r12, t12)
            _matmul_into(r12, r22, t22)
            for r in range(4):
                for col in range(4):
                    t12[r, col] += t22[r, col]
            _matmul_into(r22, r22, t22)
            _copy_into(t11, r11)
            _copy_into(t12, r12)
            _copy_into(t22, r22)
        factorial = 1.0
        for col in range(4):
            for r in range(4):
                phi[i, r, col] = r11[r, col] * d[r] / d[col]
                moments[i, r, col] = r12[r, col] * d[r] / input_scale * factorial
            factorial *= col + 1.0


@numba.njit(cache=True)
def _scaled_norm(a, b, d, dt):
    """The largest absolute row sum of the Van Loan block X (``_van_loan_top_rows``) of A = a
    (4 x 4) and b (4) taken by the similarity diag(d[0..3], d[4] four times): its rows of X22
    hold dt each."""
    norm = dt
    for r in range(4):
        row = abs(b[r] * dt * d[4] / d[r])
        for col in range(4):
            row += abs(a[r, col] * dt * d[col] / d[r])
        norm = max(norm, row)
    return norm


@numba.njit(cache=True)
def _horner_exponential(y11, y12, shift, r11, r12, r22, t11, t12, t22):
    """The blocks (r11, r12, r22) of exp(Y), Y = [[y11, y12 e_0^T], [0, shift N]] (y12 the
    one column of that block that is not zero, N the 4 x 4 shift), by the Taylor polynomial
    I + Y/1 (I + Y/2 (I + ...)) in Horner form, block by block; t11, t12, t22 are work space
    (4 x 4)."""
    for r in range(4):
        for col in range(4):
            identity = 1.0 if r == col else 0.0
            r11[r, col] = identity
            r12[r, col] = 0.0
            r22[r, col] = identity
    for order in range(_TAYLOR_DEGREE, 0, -1):
        inverse = 1.0 / order
        _matmul_into(y11, r11, t11)
        _matmul_into(y11, r12, t12)
        for r in range(4):
            for col in range(4):
                t12[r, col] += y12[r] * r22[0, col]
                t22[r, col] = shift * r22[r + 1, col] if r < 3 else 0.0
        for r in range(4):
            for col in range(4):
                identity = 1.0 if r == col else 0.0
                r11[r, col] = t11[r, col] * inverse + identity
                r12[r, col] = t12[r, col] * inverse
                r22[r, col] = t22[r, col] * inverse + identity


@numba.njit(cache=True)
def _matmul_into(a, b, out):
    """out = a b for 4 x 4 matrices."""
    for r in range(4):
        for col in range(4):
            total = 0.0
            for j in range(4):
                total += a[r, j] * b[j, col]
            out[r, col] = total


@numba.njit(cache=True)
def _copy_into(source, out):
    """out[:, :] = source for 4 x 4 matrices, as loops: numba compiles a slice assignment's
    shape check for about a second per use."""
    for r in range(4):
        for col in range(4):
            out[r, col] = source[r, col]
