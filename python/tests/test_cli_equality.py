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
