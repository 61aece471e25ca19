"""Poisson's equation -Δu = f on the limit basis of refinement level k, in numpy and scipy: the HNUSS
half of the C++ study `hnuss_poisson` (examples/poisson/README.md says what it measures and why).

    python3 python/examples/poisson.py examples/data/square_val6.obj --levels 1-3 --solution sin,exp
    ... --json (machine-readable, the layout of `hnuss_poisson --json`), --plot conv.png (matplotlib)

Each step follows the C++ file named beside it, so that the errors agree to rounding
(python/tests/test_poisson_example.py compares them with `hnuss_poisson --json`).
"""
import argparse
import collections
import json
import math
import sys
import time

import numpy as np
import scipy.sparse
import scipy.sparse.linalg

import hnuss


def bubble_grad(x, y):
    a, b = x * (1 - x), y * (1 - y)
    return 12288 * a * a * (1 - 2 * x) * b ** 3, 12288 * b * b * (1 - 2 * y) * a ** 3


def bubble_f(x, y):
    a, b = x * (1 - x), y * (1 - y)
    return -4096 * (b ** 3 * (6 * a * (1 - 2 * x) ** 2 - 6 * a * a) + a ** 3 * (6 * b * (1 - 2 * y) ** 2 - 6 * b * b))


# name -> (label, u, grad u, f = -Δu), as manufacturedSolutions in examples/poisson/poisson.cpp.
SOLUTIONS = {
    "sin": ("sin(pi x) sin(pi y)", lambda x, y: np.sin(np.pi * x) * np.sin(np.pi * y),
            lambda x, y: (np.pi * np.cos(np.pi * x) * np.sin(np.pi * y), np.pi * np.sin(np.pi * x) * np.cos(np.pi * y)),
            lambda x, y: 2 * np.pi ** 2 * np.sin(np.pi * x) * np.sin(np.pi * y)),
    "exp": ("exp((x + y)/2)", lambda x, y: np.exp((x + y) / 2), lambda x, y: (np.exp((x + y) / 2) / 2,) * 2,
            lambda x, y: -np.exp((x + y) / 2) / 2),
    "linear": ("x + y", lambda x, y: x + y, lambda x, y: (np.ones_like(x),) * 2, lambda x, y: np.zeros_like(x)),
    "bubble": ("(16 x(1-x) y(1-y))^3", lambda x, y: (16 * x * (1 - x) * y * (1 - y)) ** 3, bubble_grad, bubble_f),
}
CORNER_U, CORNER_V = (0, 1, 1, 0), (0, 0, 1, 1)  # a face's corners in its (u, v), docs/conventions.md §2
BATCH_POINTS = 1 << 16  # locations per stencil call, as kBatchPoints in poisson.cpp: bounds the tables' memory


def gauss_legendre01(n):
    x, w = np.polynomial.legendre.leggauss(n)
    return (1 + x) / 2, w / 2


def ep_subcells(u0, v0, size, eps, fine, subdivisions):
    """The cells of one EP element, as elementQuadrature in poisson.cpp: halve towards the EP
    corner; a child named in `fine` (far/limit_elements.h) is bicubic only on its four children."""
    stack, cells = [(u0, v0, size, eps, fine, 0)], []
    while stack:
        u, v, h, e, fn, depth = stack.pop()
        if e == 0 or depth >= subdivisions:
            cells.append((u, v, h))
            continue
        h /= 2
        for j in range(4):
            cu, cv, ej = u + CORNER_U[j] * h, v + CORNER_V[j] * h, e & (1 << j)
            if ej == 0 and fn & (1 << j):
                g = h / 2
                stack += [(cu + CORNER_U[q] * g, cv + CORNER_V[q] * g, g, 0, 0, depth + 1) for q in range(4)]
            else:
                stack.append((cu, cv, h, ej, fn if ej else 0, depth + 1))
    return cells


def quadrature(elements, gauss, subdivisions):
    """(face, u, v, parametric weight) of every quadrature point, element by element."""
    gp, gw = gauss_legendre01(gauss)
    plain = np.flatnonzero(elements["ep_corners"] == 0)
    owner, cells = [plain], [np.stack([elements[k][plain] for k in ("u0", "v0", "size")], 1)]
    for e in np.flatnonzero(elements["ep_corners"]):
        keys = ("u0", "v0", "size", "ep_corners", "fine_children")
        sub = ep_subcells(*(elements[k][e] for k in keys), subdivisions)
        owner.append(np.full(len(sub), e))
        cells.append(np.array(sub))
    order = np.argsort(np.concatenate(owner), kind="stable")
    owner, (cu, cv, cs) = np.concatenate(owner)[order], np.concatenate(cells)[order].T
    # Gauss n x n per cell, v's index outer (as poisson.cpp).
    u = (cu[:, None, None] + cs[:, None, None] * gp[None, None, :]).repeat(gauss, 1)
    v = (cv[:, None, None] + cs[:, None, None] * gp[None, :, None]).repeat(gauss, 2)
    w = cs[:, None, None] ** 2 * gw[None, :, None] * gw[None, None, :]
    return elements["face"][owner].repeat(gauss * gauss), u.ravel(), v.ravel(), w.ravel()


def boundary_sides(mesh):
    """(face, k) of each control side on the boundary: a boundary edge, or beyond quads of zero width
    up to one (a clamped boundary), as sideOnBoundary in examples/poisson/hnuss_basis.cpp."""
    counts, verts = mesh.face_counts, mesh.face_indices
    faces = np.split(verts, np.cumsum(counts)[:-1])
    interval = {frozenset(e): iv for e, iv in zip(mesh.edges.tolist(), mesh.edge_intervals)}
    side_of = {(int(f[k]), int(f[(k + 1) % len(f)])): (g, k) for g, f in enumerate(faces) for k in range(len(f))}
    def on_boundary(a, b):
        for _ in range(len(faces)):
            if (b, a) not in side_of:
                return True
            g, k = side_of[(b, a)]
            f = faces[g]
            if len(f) != 4 or interval[frozenset((f[(k + 1) % 4], f[(k + 2) % 4]))] != 0.0:
                return False
            a, b = int(f[(k + 2) % 4]), int(f[(k + 3) % 4])  # the opposite side of g
        return False
    return [(g, k) for g, f in enumerate(faces)
            if interval[frozenset(f[:2])] != 0.0 and interval[frozenset(f[1:3])] != 0.0  # no area: skipped
            for k in range(4) if on_boundary(int(f[k]), int(f[(k + 1) % 4]))]


def crease_ties(refiner, level):
    """Level vertex -> unknown and per unknown whether it is on the domain's boundary, tying the two
    copies of each point of an infinitely sharp crease, as tieCreaseCopies in hnuss_basis.cpp; None
    where no boundary edges coincide (no such crease). Copies are told apart by generic points."""
    mesh = refiner.mesh(level)
    p = refiner.refine_points(level, np.random.default_rng(20261217).random((refiner.mesh(0).num_vertices, 3)))
    key = [tuple(k) for k in np.rint(p * 1e9).astype(np.int64).tolist()]
    # The sides of every face (its last corner to its first), then those of one face only.
    ends = np.stack([mesh.face_indices, np.roll(mesh.face_indices, -1)], 1)
    start = np.concatenate([[0], np.cumsum(mesh.face_counts)[:-1]])
    ends[start + mesh.face_counts - 1, 1] = mesh.face_indices[start]
    pairs, uses = np.unique(np.sort(ends, 1), axis=0, return_counts=True)
    sides = [tuple(sorted((key[a], key[b]))) for a, b in pairs[uses == 1]]  # the boundary edges
    seen = collections.Counter(sides)  # a crease's two sides are one side twice
    if max(seen.values(), default=1) < 2:
        return None
    on_crease, on_outer = np.zeros(mesh.num_vertices, bool), np.zeros(mesh.num_vertices, bool)
    for (a, b), s in zip(pairs[uses == 1], sides):
        (on_crease if seen[s] == 2 else on_outer)[[a, b]] = True
    dof_of, dof_at, on_boundary = np.empty(mesh.num_vertices, np.int64), {}, []
    for v in range(mesh.num_vertices):
        if on_crease[v] and key[v] in dof_at:
            dof_of[v] = dof_at[key[v]]
            on_boundary[dof_of[v]] |= bool(on_outer[v])
            continue
        dof_of[v] = len(on_boundary)
        if on_crease[v]:
            dof_at[key[v]] = dof_of[v]
        on_boundary.append(mesh.is_boundary_vertex(v) and (bool(on_outer[v]) or not on_crease[v]))
    return dof_of, np.array(on_boundary)


class HnussBasis:
    """The limit basis of the vertices of one level (HnussDiscretization in hnuss_basis.cpp)."""

    def __init__(self, obj, factory, refiner, level, boundary="edge-and-corner"):
        if obj.weights is not None or np.any(obj.positions[:, 2] != 0):
            raise ValueError("the Poisson domain is a planar, non-rational mesh in z = 0 (requirePlanar)")
        self.factory, self.level = factory, level
        refiner.refine_to(level)  # with the factory's options: the level's vertices are its sources
        points, mesh = refiner.refine_points(level, obj.positions), refiner.mesh(level)
        ties = crease_ties(refiner, level)
        if ties is None:
            self.tie = None
            self.boundary = np.array([mesh.is_boundary_vertex(v) for v in range(mesh.num_vertices)], bool)
            self.points = points[:, :2]
        else:  # a crease point's copies are one unknown: their weights summed (far::remapSources)
            dof_of, self.boundary = ties
            self.tie = scipy.sparse.csr_matrix((np.ones(len(dof_of)), (np.arange(len(dof_of)), dof_of)))
            self.points = np.zeros((len(self.boundary), 2))
            self.points[dof_of] = points[:, :2]
        self.elements = hnuss.limit_elements(obj.mesh, level, boundary)
        # Boundary segments: the control faces' boundary sides cut at the level's knots.
        pieces = 1 << level
        self.segments = []  # (face, u0, v0, du, dv): from (u0, v0) to (u0 + du, v0 + dv)
        for f, k in boundary_sides(obj.mesh):
            du, dv = (CORNER_U[(k + 1) % 4] - CORNER_U[k]) / pieces, (CORNER_V[(k + 1) % 4] - CORNER_V[k]) / pieces
            self.segments += [(f, CORNER_U[k] + p * du, CORNER_V[k] + p * dv, du, dv) for p in range(pieces)]

    def evaluate(self, faces, u, v):
        """N_i, dN_i/du, dN_i/dv at the locations (rows) over the unknowns (columns)."""
        L = self.factory.create(faces, u, v, source_level=self.level)
        return tuple(m if self.tie is None else (m @ self.tie).tocsr() for m in (L.P, L.du, L.dv))


def element_data(basis, faces, u, v, weights):
    """Batches of (N, dN/dx, dN/dy, x, y, Gauss weight x |det J|) over all quadrature points, as
    forEachElement in poisson.cpp: isoparametric geometry x = Σ N_i P_i, ∇N = J^-T (N_u, N_v)."""
    orientation = 0  # the sign of det J, fixed by the first point
    for b in range(0, len(faces), BATCH_POINTS):
        s = slice(b, b + BATCH_POINTS)
        N, Nu, Nv = basis.evaluate(faces[s], u[s], v[s])
        (x, y), (xu, yu), (xv, yv) = (N @ basis.points).T, (Nu @ basis.points).T, (Nv @ basis.points).T
        det = xu * yv - xv * yu
        orientation = orientation or np.sign(det[0])
        bad = ~np.isfinite(det) | (det == 0) | (np.sign(det) != orientation)
        if bad.any():
            q = np.flatnonzero(bad)[0] + b
            raise ValueError(f"the geometry folds: det J = {det[q - b]} at face {faces[q]} (u, v) = ({u[q]}, {v[q]}) "
                             f"of level {basis.level}")
        D = lambda a: scipy.sparse.diags(a / det)
        yield N, D(yv) @ Nu - D(yu) @ Nv, D(xu) @ Nv - D(xv) @ Nu, x, y, weights[s] * np.abs(det)


def nested_dissection(A, points, leaf=64):
    """A fill-reducing order of A's unknowns: halve their points across the longer side, order each
    half's own unknowns, then those of the first half that couple to the second (the separator).
    SuperLU's own orderings fill far more on these meshes: minutes instead of seconds at level 6."""
    def order(idx):
        if len(idx) <= leaf:
            return [idx]
        p = points[idx]
        axis = np.argmax(np.ptp(p, 0))
        first = p[:, axis] < np.median(p[:, axis])
        if first.all() or not first.any():
            return [idx]
        a, b = idx[first], idx[~first]
        separator = A[a][:, b].getnnz(axis=1) > 0
        return order(a[~separator]) + order(b) + [a[separator]]
    return np.concatenate(order(np.arange(A.shape[0])))


def solve_level(basis, solution_names, gauss=4, ep_subdivisions=16):
    """One level's Galerkin solution and errors (solvePoisson in examples/poisson/poisson.cpp)."""
    sols = [SOLUTIONS[s] for s in solution_names]
    n, ns = len(basis.points), len(sols)  # unknowns, right-hand sides
    faces, u, v, w = quadrature(basis.elements, gauss, ep_subdivisions)
    out = {"level": basis.level, "h": 2.0 ** -basis.level, "dofs": n, "boundaryDofs": int(basis.boundary.sum()),
           "elements": len(basis.elements["face"]), "quadPoints": len(faces),
           "epElements": int(np.count_nonzero(basis.elements["ep_corners"]))}
    # 1. Stiffness K_ij = ∫ ∇N_i·∇N_j and loads F_is = ∫ f_s N_i.
    t0 = time.perf_counter()
    K, F = scipy.sparse.csr_matrix((n, n)), np.zeros((n, ns))
    for N, Nx, Ny, x, y, wq in element_data(basis, faces, u, v, w):
        W = scipy.sparse.diags(wq)
        K = K + Nx.T @ W @ Nx + Ny.T @ W @ Ny
        F += N.T @ np.stack([wq * f(x, y) for _, _, _, f in sols], 1)
    out["assemblySeconds"] = time.perf_counter() - t0
    # 2. Boundary DOFs: the L2(∂Ω) projection of g = u onto their traces (the others vanish there).
    t0 = time.perf_counter()
    gp, gw = gauss_legendre01(gauss)
    seg = np.array(basis.segments, float).reshape(-1, 5).repeat(gauss, 0)
    tq, dt = np.tile(gp, len(basis.segments)), np.tile(gw, len(basis.segments))
    N, Nu, Nv = basis.evaluate(seg[:, 0].astype(np.int64), seg[:, 1] + tq * seg[:, 3], seg[:, 2] + tq * seg[:, 4])
    x, y = (N @ basis.points).T
    tangent = (scipy.sparse.diags(seg[:, 3]) @ Nu + scipy.sparse.diags(seg[:, 4]) @ Nv) @ basis.points  # dx/dt
    ds = dt * np.hypot(tangent[:, 0], tangent[:, 1])
    fixed, free = np.flatnonzero(basis.boundary), np.flatnonzero(~basis.boundary)
    Nb, Ni = N[:, fixed], N[:, free]
    out["maxInteriorTrace"] = float(abs(Ni).max()) if Ni.nnz else 0.0
    c = np.zeros((n, ns))
    if len(fixed):
        M = (Nb.T @ scipy.sparse.diags(ds) @ Nb).tocsc()
        c[fixed] = scipy.sparse.linalg.splu(M).solve(Nb.T @ np.stack([ds * g(x, y) for _, g, _, _ in sols], 1))
    out["boundarySeconds"] = time.perf_counter() - t0
    # 3. Interior: K_II c_I = F_I - K_IB c_B.
    t0 = time.perf_counter()
    if len(free):
        K = K.tocsr()
        # SuperLU in place of Eigen's LDLT (scipy has no sparse Cholesky): no pivoting (K_II is
        # symmetric positive definite) in a nested-dissection order.
        order = free[nested_dissection(K[free][:, free], basis.points[free])]
        lu = scipy.sparse.linalg.splu(K[order][:, order].tocsc(), permc_spec="NATURAL", diag_pivot_thresh=0.0,
                                      options={"SymmetricMode": True})
        c[order] = lu.solve((F - K @ c)[order])
    out["solveSeconds"] = time.perf_counter() - t0
    # 4. L2 and H1 errors with the same quadrature.
    t0 = time.perf_counter()
    l2, semi = np.zeros(ns), np.zeros(ns)
    for N, Nx, Ny, x, y, wq in element_data(basis, faces, u, v, w):
        uh, gx, gy = N @ c, Nx @ c, Ny @ c
        for s, (_, exact, grad, _) in enumerate(sols):
            ex, ey = grad(x, y)
            l2[s] += wq @ (uh[:, s] - exact(x, y)) ** 2
            semi[s] += wq @ ((gx[:, s] - ex) ** 2 + (gy[:, s] - ey) ** 2)
    out["errorSeconds"] = time.perf_counter() - t0
    out["errors"] = {name: {"l2": math.sqrt(l2[s]), "h1": math.sqrt(l2[s] + semi[s]), "h1Semi": math.sqrt(semi[s])}
                     for s, name in enumerate(solution_names)}
    return out


def solve_poisson(mesh_path, levels, solution_names, gauss=4, ep_subdivisions=16, **options):
    """The study of one mesh: a dict per level (the keys of `hnuss_poisson --json`'s levels).
    options: hnuss.Refiner's (first_level, alpha, boundary); the file's boundary mode by default."""
    obj = hnuss.read_obj(mesh_path)
    if obj.boundary:
        options.setdefault("boundary", obj.boundary)  # as every hnuss command reads the file
    # Reused from level to level, as HnussBasisFamily in hnuss_basis.cpp.
    factory, refiner = hnuss.LimitStencilFactory(obj.mesh, **options), hnuss.Refiner(obj.mesh, **options)
    boundary = options.get("boundary", "edge-and-corner")
    results = []
    for level in levels:
        basis = HnussBasis(obj, factory, refiner, level, boundary)
        results.append(solve_level(basis, solution_names, gauss, ep_subdivisions))
        if len(results) > 1:
            for name, e in results[-1]["errors"].items():
                coarse = results[-2]["errors"][name]
                e["rateL2"], e["rateH1"] = math.log2(coarse["l2"] / e["l2"]), math.log2(coarse["h1"] / e["h1"])
    return results


def print_table(mesh, solution_names, results):
    for name in solution_names:
        print(f"\n{mesh}, u = {SOLUTIONS[name][0]} (HNUSS; H1 = full norm; rate = log2(e(2h) / e(h)))")
        print(f"{'level':>5} {'DOFs':>7} {'L2':>10} {'H1':>10} {'rate L2':>8} {'rate H1':>8}")
        for r in results:
            e = r["errors"][name]
            rates = f" {e['rateL2']:8.2f} {e['rateH1']:8.2f}" if "rateL2" in e else ""
            print(f"{r['level']:5d} {r['dofs']:7d} {e['l2']:10.3e} {e['h1']:10.3e}{rates}")


def pyplot():
    """matplotlib's pyplot, drawing to files; imported for --plot only (this may be a Python without it)."""
    try:
        import matplotlib
    except ImportError:
        sys.exit("poisson.py: --plot needs matplotlib, which this Python lacks")
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def plot(plt, path, mesh, solution_names, results):
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    h = [r["h"] for r in results]
    for ax, norm in zip(axes, ("l2", "h1")):
        for name in solution_names:
            ax.loglog(h, [r["errors"][name][norm] for r in results], "o-", label=name)
        ax.set(xlabel="h", title=f"{mesh}: {norm.upper()} error")
        ax.invert_xaxis()
        ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("mesh")
    p.add_argument("--levels", default="1-3", help="A-B or N (default 1-3)")
    p.add_argument("--solution", default="sin,exp,linear", help="comma list of " + ", ".join(SOLUTIONS))
    p.add_argument("--gauss", type=int, default=4, help="Gauss points per direction (default 4)")
    p.add_argument("--ep-subdivisions", type=int, default=16, help="halvings at an EP (default 16)")
    p.add_argument("--alpha", choices=("corrected", "printed"), default="corrected")
    p.add_argument("--first-level", choices=("section42", "section3"), default="section42")
    p.add_argument("--json", action="store_true", help="JSON on stdout (hnuss_poisson --json's layout)")
    p.add_argument("--plot", metavar="FILE.png", help="a convergence plot (matplotlib)")
    a = p.parse_args(argv)
    first, _, last = a.levels.partition("-")
    if not (first + last).isdigit() or int(last or first) < int(first):
        p.error(f"--levels: '{a.levels}' is not A-B or N")
    levels, names = range(int(first), int(last or first) + 1), list(dict.fromkeys(a.solution.split(",")))
    if not set(names) <= set(SOLUTIONS):
        p.error(f"--solution: '{a.solution}' is not a comma list of {', '.join(SOLUTIONS)}")
    plt = pyplot() if a.plot else None  # before the solves: fail early
    results = solve_poisson(a.mesh, levels, names, a.gauss, a.ep_subdivisions, alpha=a.alpha,
                            first_level=a.first_level)
    mesh = a.mesh.replace("\\", "/").split("/")[-1]
    if a.json:
        json.dump({"gaussPoints": a.gauss, "epSubdivisions": a.ep_subdivisions, "h1": "full norm", "solutions": names,
                   "runs": [{"mesh": mesh, "scheme": "hnuss", "levels": results}]}, sys.stdout, indent=1)
        print()
    else:
        print_table(mesh, names, results)
    if a.plot:
        plot(plt, a.plot, mesh, names, results)
    return 0


if __name__ == "__main__":
    sys.exit(main())
