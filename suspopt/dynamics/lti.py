"""Linear time-invariant mechanics shared by the ride models.

A ride model is ``M q'' + C q' + K q = Bk r + Bc r'`` (``r`` the road heights under the
tyres). From its matrices this module builds the state space, the frequency response
and an exact discretisation for time-domain runs, so the quarter car and the full car
share one implementation of each.

Complex numbers in CasADi expressions are carried as ``(re, im)`` pairs (CasADi has no
complex type); the helpers below work elementwise on floats, numpy arrays and CasADi
SX/MX/DM alike.
"""

from __future__ import annotations

from functools import lru_cache

import casadi as ca
import numpy as np


# -- complex arithmetic on (re, im) pairs, elementwise ---------------------------------

def c_mul(a, b):
    """(a_re + i a_im)(b_re + i b_im)."""
    return a[0] * b[0] - a[1] * b[1], a[0] * b[1] + a[1] * b[0]


def c_div(a, b):
    """(a_re + i a_im)/(b_re + i b_im)."""
    den = b[0] * b[0] + b[1] * b[1]
    return (a[0] * b[0] + a[1] * b[1]) / den, (a[1] * b[0] - a[0] * b[1]) / den


def c_abs2(a):
    """|a|²."""
    return a[0] * a[0] + a[1] * a[1]


def numeric(x):
    """A CasADi DM as a float (1×1) or a flat numpy array; anything else unchanged."""
    if isinstance(x, ca.DM):
        a = np.array(x, dtype=float)
        return float(a.ravel()[0]) if a.size == 1 else a.ravel()
    return x


# -- state space -----------------------------------------------------------------------

def state_space(M, C, K, Bk, Bc):
    """State matrices of ``M q'' + C q' + K q = Bk r + Bc r'`` with x = [q; q'],
    u = [r; r']: returns (A, B). Works on DM and on CasADi symbols."""
    n = M.shape[0]
    m = Bk.shape[1]
    Minv_K, Minv_C = ca.solve(M, K), ca.solve(M, C)
    Minv_Bk, Minv_Bc = ca.solve(M, Bk), ca.solve(M, Bc)
    A = ca.vertcat(ca.horzcat(ca.DM.zeros(n, n), ca.DM.eye(n)),
                   ca.horzcat(-Minv_K, -Minv_C))
    B = ca.vertcat(ca.DM.zeros(n, 2 * m), ca.horzcat(Minv_Bk, Minv_Bc))
    return A, B


def acceleration_output(M, C, K, Bk, Bc):
    """(Cy, Dy) with q'' = Cy x + Dy u (x, u as in :func:`state_space`)."""
    A, B = state_space(M, C, K, Bk, Bc)
    n = M.shape[0]
    return A[n:, :], B[n:, :]


# -- frequency response ----------------------------------------------------------------

@lru_cache(maxsize=None)
def _frf_solver(n: int, m: int) -> ca.Function:
    """One frequency: the complex solve (K − ω²M + iωC) X = Bk + iω Bc as a real
    2n×2n system. Inputs M, C, K (n×n), Bk, Bc (n×m), ω; outputs X_re, X_im (n×m)."""
    M, C, K = (ca.SX.sym(s, n, n) for s in "MCK")
    Bk, Bc = ca.SX.sym("Bk", n, m), ca.SX.sym("Bc", n, m)
    w = ca.SX.sym("w")
    Dre, Dim = K - w ** 2 * M, w * C
    big = ca.vertcat(ca.horzcat(Dre, -Dim), ca.horzcat(Dim, Dre))
    X = ca.solve(big, ca.vertcat(Bk, w * Bc))
    return ca.Function("frf", [M, C, K, Bk, Bc, w], [X[:n, :], X[n:, :]])


def frf(M, C, K, Bk, Bc, omega):
    """Receptances X(ω) = (K − ω²M + iωC)⁻¹ (Bk + iω Bc): displacement of every DOF
    per unit road height at each input (ω in rad/s, a 1-D grid of N values).

    Returns (X_re, X_im) as n×(m·N) matrices, the block for ω_k in columns
    k·m … k·m + m − 1. Symbolic matrices give CasADi expressions (the solve is mapped
    over the grid), numeric ones DM.
    """
    omega = np.atleast_1d(np.asarray(omega, dtype=float))
    n, m = M.shape[0], Bk.shape[1]
    fn = _frf_solver(n, m).map(len(omega))
    rep = lambda X: ca.repmat(X, 1, len(omega))
    return fn(rep(M), rep(C), rep(K), rep(Bk), rep(Bc), ca.DM(omega).T)


# -- exact discretisation and simulation -----------------------------------------------

def discretise_foh(A, B, dt: float):
    """Exact discretisation for inputs linear between samples (first-order hold).

    x(t_{k+1}) = Φ x(t_k) + G0 u_k + G1 u_{k+1}, exact when u is piecewise linear on
    the grid (the matrix exponential of the system augmented with u and its slope).
    A, B numeric (numpy or DM), dt in s.
    """
    A, B = np.asarray(A, dtype=float), np.asarray(B, dtype=float)
    nx, nu = B.shape
    F = np.zeros((nx + 2 * nu, nx + 2 * nu))
    F[:nx, :nx], F[:nx, nx:nx + nu] = A, B
    F[nx:nx + nu, nx + nu:] = np.eye(nu)
    from scipy.linalg import expm       # on first use (scipy.linalg: ~0.5 s to import)

    E = expm(F * dt)
    Phi, E12, E13 = E[:nx, :nx], E[:nx, nx:nx + nu], E[:nx, nx + nu:]
    return Phi, E12 - E13 / dt, E13 / dt


def simulate(A, B, Cy, Dy, u, dt: float, x0=None):
    """Response of x' = A x + B u, y = Cy x + Dy u to samples u (N×nu) on a uniform
    grid of step dt, the input linear between samples (exact for such inputs).

    Returns (x, y): states N×nx and outputs N×ny at the samples.
    """
    u = np.asarray(u, dtype=float)
    Cy, Dy = np.asarray(Cy, dtype=float), np.asarray(Dy, dtype=float)
    Phi, G0, G1 = discretise_foh(A, B, dt)
    nx = Phi.shape[0]
    start = np.zeros(nx) if x0 is None else np.asarray(x0, dtype=float)
    uu = np.hstack([u[:-1], u[1:]])                  # x_{k+1} = Φ x_k + [G0 G1][u_k; u_{k+1}]
    G = np.hstack([G0, G1])
    out = _recursion_modal(Phi, G, uu, start, np.vstack([np.eye(nx), Cy]))
    if out is None:                                  # near-defective Φ: the plain loop
        forced = _mm(uu, G.T)
        x = np.empty((u.shape[0], nx))
        x[0] = start
        PhiT = Phi.T
        for k in range(u.shape[0] - 1):
            x[k + 1] = x[k] @ PhiT + forced[k]
        out = np.hstack([x, _mm(x, Cy.T)])
    x, y = out[:, :nx], out[:, nx:]
    return x, y + _mm(u, Dy.T)


def _mm(a, b):
    """a @ b for a tall a and a small b without BLAS: multithreaded BLAS on products
    this thin costs more in thread start-up (and on a busy machine, in waiting) than
    the arithmetic; einsum's loop is single-threaded and predictable."""
    return np.einsum("ij,jk->ik", a, b)


def _recursion_modal(Phi, G, uu, x0, out_matrix, max_condition: float = 1e6):
    """out_matrix·x_k for x_{k+1} = Φ x_k + G uu_k, in the eigenbasis of Φ: one
    first-order recursion z_{k+1} = λ z_k + (V⁻¹G uu)_k per mode, run by scipy's
    compiled ``lfilter``; of a complex-conjugate pair only one is run (the state is
    real: the pair adds up to twice the real part). None when Φ's eigenvectors are
    ill-conditioned (near-defective), for the plain loop instead."""
    lam, V = np.linalg.eig(Phi)
    if not np.isfinite(lam).all() or np.linalg.cond(V) > max_condition:
        return None
    tol = 1e-12 * max(1.0, np.abs(lam).max())
    upper, real = lam.imag > tol, np.abs(lam.imag) <= tol
    if 2 * upper.sum() + real.sum() != len(lam):
        return None
    keep = upper | real
    weight = np.where(upper[keep], 2.0, 1.0)
    Vinv = np.linalg.inv(V)[keep]
    m = len(weight)
    VG = Vinv @ G                          # real products only: complex as [re | im]
    f = _mm(uu, np.vstack([VG.real, VG.imag]).T)
    seq = np.vstack([Vinv @ x0, f[:, :m] + 1j * f[:, m:]])  # z_0, then the forcing
    z = np.empty((seq.shape[0], 2 * m))
    from scipy.signal import lfilter    # on first use: scipy.signal takes ~1 s to import
    for j, lj in enumerate(lam[keep]):
        zj = lfilter([1.0], [1.0, -lj], seq[:, j])
        z[:, j], z[:, m + j] = zj.real, zj.imag
    W = out_matrix @ V[:, keep] * weight   # Re(z Wᵀ) = Re z Re Wᵀ − Im z Im Wᵀ
    return _mm(z, np.vstack([W.real.T, -W.imag.T]))


def trapezoid_weights(grid) -> np.ndarray:
    """Weights w with Σ w_k f(x_k) the trapezoidal integral over the (sorted) grid."""
    x = np.asarray(grid, dtype=float)
    if x.ndim != 1 or len(x) < 2 or np.any(np.diff(x) <= 0):
        raise ValueError("the integration grid must be strictly increasing, ≥ 2 points")
    w = np.zeros_like(x)
    d = np.diff(x)
    w[:-1] += d / 2
    w[1:] += d / 2
    return w
