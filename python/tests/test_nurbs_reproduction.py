"""Away from EPs the limit is the tensor-product cubic B-spline of the control net with its knot
intervals: a torus grid (periodic in both directions, non-uniform intervals) against
scipy.interpolate.BSpline built here from the knot vectors."""
import numpy as np
import pytest
from scipy.interpolate import BSpline

import hnuss


def torus(nu, nv, a, b):
    """A nu x nv periodic grid: vertex (i, j) is i + nu j; interval a[i] on the strip of edges
    (i, j)-(i+1, j), b[j] on (i, j)-(i, j+1)."""
    idx = lambda i, j: (i % nu) + nu * (j % nv)
    faces = [[idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1)] for j in range(nv) for i in range(nu)]
    edges = [(idx(i, 0), idx(i + 1, 0)) for i in range(nu)] + [(idx(0, j), idx(0, j + 1)) for j in range(nv)]
    values = list(a) + list(b)
    return hnuss.mesh([4] * len(faces), np.ravel(faces), intervals=(edges, values))


def periodic_basis(intervals):
    """Values and derivatives (with respect to the knot parameter) of the periodic cubic B-spline
    basis: returns f(span, s) -> (N (n,), dN (n,)) at s in [0, 1] of knot span `span`, one entry
    per control point. Control point m's basis is centred at knot T_m, the span m runs T_m to T_m+1."""
    n = len(intervals)
    T = {0: 0.0}
    for m in range(0, n + 5):
        T[m + 1] = T[m] + intervals[m % n]
    for m in range(0, -5, -1):
        T[m - 1] = T[m] - intervals[(m - 1) % n]
    t = np.array([T[m] for m in range(-4, n + 5)])
    nbasis = len(t) - 4
    spline = BSpline(t, np.eye(nbasis), 3)
    deriv = spline.derivative()

    def at(span, s):
        x = T[span] + s * intervals[span]
        N, dN = np.zeros(n), np.zeros(n)
        for j, (w, dw) in enumerate(zip(spline(x), deriv(x))):
            N[(j - 2) % n] += w
            dN[(j - 2) % n] += dw
        return N, dN

    return at


def test_the_limit_is_the_tensor_bspline_with_the_intervals():
    nu, nv = 6, 5
    a = [1.0, 2.0, 0.5, 1.5, 1.0, 3.0]
    b = [0.7, 1.3, 1.0, 2.2, 0.9]
    m = torus(nu, nv, a, b)
    assert m.num_faces == nu * nv
    # Every strip has its tagged interval (the mesh carries them along).
    bu, bv = periodic_basis(a), periodic_basis(b)
    rng = np.random.default_rng(7)
    faces = rng.integers(0, nu * nv, 40)
    u, v = rng.random(40), rng.random(40)
    u[:4], v[:4] = [0, 1, 0, 1], [0, 0, 1, 1]
    L = hnuss.LimitStencilFactory(m).create(faces, u, v)
    worst = 0.0
    for row, (f, s, t) in enumerate(zip(faces, u, v)):
        i, j = f % nu, f // nu
        Nu, dNu = bu(i, s)
        Nv, dNv = bv(j, t)
        # Vertex (p, q) is p + nu q: the weight of (p, q) is Nu[p] Nv[q].
        want = np.outer(Nv, Nu).ravel()
        want_du = np.outer(Nv, dNu).ravel() * a[i]  # d/du = d/dx dx/du, x = T_i + u a_i
        want_dv = np.outer(dNv, Nu).ravel() * b[j]
        for got, ref in ((L.P, want), (L.du, want_du), (L.dv, want_dv)):
            worst = max(worst, np.abs(got[row].toarray().ravel() - ref).max())
    print(f"limit against scipy's tensor B-spline: {worst:.2e}")
    assert worst < 1e-12


def test_refinement_reproduces_the_spline():
    """Level 2's vertices lie on the same spline: the limit of level 2 over its own vertices
    (source_level=2) at the same locations equals the control mesh's."""
    m = torus(5, 5, [1.0, 2.0, 0.5, 1.5, 1.0], [0.7, 1.3, 1.0, 2.2, 0.9])
    f = hnuss.LimitStencilFactory(m)
    L0 = f.create([3, 7, 12], [0.2, 0.5, 0.9], [0.4, 0.1, 0.6])
    L2 = f.create([3, 7, 12], [0.2, 0.5, 0.9], [0.4, 0.1, 0.6], source_level=2)
    r = hnuss.Refiner(m)
    r.refine_to(2)
    S = r.factorized_table(2)
    assert np.abs((L2.P @ S - L0.P).toarray()).max() < 1e-13
