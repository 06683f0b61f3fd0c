"""Mapped CasADi functions called on numpy buffers (kinematics/batched.py) against
CasADi's own call of the same functions."""

import casadi as ca
import numpy as np
import pytest

from suspopt.kinematics.batched import evaluate


def _fn():
    x, s, p = ca.SX.sym("x", 3), ca.SX.sym("s"), ca.SX.sym("p", 2)
    return ca.Function("f", [x, s, p], [ca.vertcat(ca.sin(x) * p[0] + s, ca.dot(x, x) * p[1]),
                                        s * p[1]])


def test_buffers_equal_casadis_own_call():
    rng = np.random.default_rng(1)
    f, n = _fn(), 7
    X, S, P = rng.normal(size=(3, n)), rng.normal(size=n), rng.normal(size=2)
    shared = f.map("shared", "serial", n, [2], [])     # p not repeated
    repeated = f.map(n)                                # p given once, repeated
    for F in (shared, repeated):
        ref = [np.array(r) for r in F(X, S, P)]
        got = evaluate(F, X, S, P)
        assert [g.shape for g in got] == [r.shape for r in ref]
        for g, r in zip(got, ref):
            np.testing.assert_array_equal(g, r)
    # a scalar for every station
    np.testing.assert_array_equal(evaluate(repeated, X, 0.5, P)[0],
                                  np.array(repeated(X, 0.5, P)[0]))


def test_a_wrong_shape_is_refused_not_read_past():
    F = _fn().map(7)
    with pytest.raises(ValueError, match="input 0 is 3x7"):
        evaluate(F, np.zeros((3, 6)), np.zeros(7), np.zeros(2))
    with pytest.raises(TypeError, match="takes 3 inputs"):
        evaluate(F, np.zeros((3, 7)), np.zeros(7))


def test_the_batched_continuation_closes_every_design_on_its_own(minicar):
    """One call solves a batch of designs (the sweeps' fast path, which the corner
    solver runs with one): each column's poses keep that design's link lengths
    (numpy, from the points) with the wheel centre at the asked travel; a design that
    cannot be solved (a NaN point) is flagged alone, the others stay good."""
    from conftest import knuckle_np
    from suspopt.kinematics.model import model_for

    m = model_for(minicar)
    designs = [minicar.replace({"lca_outer": minicar["lca_outer"] + [0, 0, dz]})
               for dz in (-8.0, 0.0, 8.0)]
    P = np.column_stack([m.pack(hp) for hp in designs] + [np.full(len(m.layout), np.nan)])
    corner = m.batched
    b0 = corner.branch_signs(P)
    zs = np.arange(2.0, 20.1, 2.0)             # steps the fast path's two Newton steps close
    U = np.vstack([zs, np.zeros(len(zs))])
    Q, worst, ok = corner.paths(np.zeros((6 + corner.n_inputs, 4)), U, P, b0)
    assert Q.shape == (6, len(zs), 4) and ok.tolist() == [True, True, True, False]
    links = [("lca_front", "lca_outer"), ("lca_rear", "lca_outer"), ("uca_front", "uca_outer"),
             ("uca_rear", "uca_outer"), ("tierod_inner", "tierod_outer")]
    for j, hp in enumerate(designs):
        for k, z in enumerate(zs):
            q = Q[:, k, j]
            wc = knuckle_np(hp, q, hp["wheel_center"])
            assert wc[2] - hp["wheel_center"][2] == pytest.approx(z, abs=1e-9)
            for body, outer in links:
                L0 = np.linalg.norm(hp[outer] - hp[body])
                L = np.linalg.norm(knuckle_np(hp, q, hp[outer]) - hp[body])
                assert L == pytest.approx(L0, abs=1e-8)
        assert worst[j] < 1e-10
