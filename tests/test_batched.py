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
