"""The package and the command-line tool give the same numbers (hnuss refine, hnuss eval)."""
import subprocess

import numpy as np

import hnuss


def read_vertices(path):
    return np.array([[float(x) for x in l.split()[1:4]] for l in open(path) if l.startswith("v ")])


def test_refine_writes_the_factorized_table_times_the_points(cli, data, tmp_path):
    mesh = data / "square_val5_nonuniform.obj"
    out = tmp_path / "level2.obj"
    subprocess.run([cli, "refine", str(mesh), "--level", "2", "-o", str(out)], check=True, capture_output=True)
    obj = hnuss.read_obj(mesh)
    r = hnuss.Refiner(obj.mesh)
    r.refine_to(2)
    ours = r.factorized_table(2) @ obj.positions
    theirs = read_vertices(out)
    assert theirs.shape == ours.shape
    assert np.abs(theirs - ours).max() < 1e-12


def test_eval_prints_the_limit_stencils_times_the_points(cli, data, tmp_path):
    mesh = data / "nonquad.obj"
    obj = hnuss.read_obj(mesh)
    f = hnuss.LimitStencilFactory(obj.mesh)
    rng = np.random.default_rng(11)
    faces, u, v = rng.integers(0, f.num_faces, 20), rng.random(20), rng.random(20)
    locs = tmp_path / "locs.txt"
    locs.write_text("".join(f"{a} {b:.17g} {c:.17g}\n" for a, b, c in zip(faces, u, v)))
    res = tmp_path / "out.txt"
    subprocess.run([cli, "eval", str(mesh), "--at", str(locs), "--derivs", "-o", str(res)], check=True,
                   capture_output=True)
    theirs = np.loadtxt(res)
    L = f.create(faces, u, v)
    ours = np.hstack([L.P @ obj.positions, L.du @ obj.positions, L.dv @ obj.positions])
    assert np.abs(theirs - ours).max() < 1e-12


def test_rational_points_in_homogeneous_coordinates_are_the_tools(cli, tmp_path):
    """Rational control points: the tables are applied to (w x, w y, w z, w) and divided by w (the
    derivatives by the quotient rule), as hnuss eval does for `v x y z w`."""
    n = 4
    rng = np.random.default_rng(2)
    at = lambda i, j: j * (n + 1) + i
    xyz = np.array([[i / n, j / n, 0.1 * np.sin(i + 2 * j)] for j in range(n + 1) for i in range(n + 1)])
    w = rng.uniform(0.5, 2.0, len(xyz))
    faces = [[at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1)] for j in range(n) for i in range(n)]
    mesh = tmp_path / "rational.obj"
    mesh.write_text("".join(f"v {p[0]!r} {p[1]!r} {p[2]!r} {wi!r}\n" for p, wi in zip(xyz.tolist(), w.tolist()))
                    + "".join("f " + " ".join(str(v + 1) for v in f) + "\n" for f in faces))
    obj = hnuss.read_obj(mesh)
    assert np.array_equal(obj.weights, w)
    faces_at, u, v = rng.integers(0, n * n, 15), rng.random(15), rng.random(15)
    L = hnuss.LimitStencilFactory(obj.mesh).create(faces_at, u, v)
    H = np.hstack([obj.positions * w[:, None], w[:, None]])
    p, pu, pv = L.P @ H, L.du @ H, L.dv @ H
    x = p[:, :3] / p[:, 3:]
    xu = (pu[:, :3] - x * pu[:, 3:]) / p[:, 3:]
    xv = (pv[:, :3] - x * pv[:, 3:]) / p[:, 3:]
    locs = tmp_path / "locs.txt"
    locs.write_text("".join(f"{a} {b:.17g} {c:.17g}\n" for a, b, c in zip(faces_at, u, v)))
    out = tmp_path / "out.txt"
    subprocess.run([cli, "eval", str(mesh), "--at", str(locs), "--derivs", "-o", str(out)], check=True, capture_output=True)
    assert np.abs(np.loadtxt(out) - np.hstack([x, xu, xv])).max() < 1e-12
