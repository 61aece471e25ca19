"""Geometry with hnuss in numpy, notebook style: load a mesh, refine it, sample its exact limit
surface with normals and curvature, and (with --plot) draw it.

    python3 python/examples/geometry.py examples/data/square_val5_nonuniform.obj [--plot out.png]

Run by the tests without --plot (python/tests/test_examples.py).
"""
import argparse
import sys

import numpy as np

import hnuss


def sample_limit(obj, per_side=8):
    """Points, unit normals and mean curvature of the limit surface on a per_side x per_side grid
    of (u, v) in every location face."""
    factory = hnuss.LimitStencilFactory(obj.mesh)
    t = (np.arange(per_side) + 0.5) / per_side
    u, v = np.meshgrid(t, t)
    faces = np.repeat(np.arange(factory.num_faces), u.size)
    L = factory.create(faces, np.tile(u.ravel(), factory.num_faces), np.tile(v.ravel(), factory.num_faces),
                       second_derivatives=True)
    X = obj.positions
    x, xu, xv = L.P @ X, L.du @ X, L.dv @ X
    xuu, xuv, xvv = L.duu @ X, L.duv @ X, L.dvv @ X
    n = np.cross(xu, xv)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    # First and second fundamental forms: H = (e G - 2 f F + g E) / (2 (E G - F^2)).
    E, F, G = (xu * xu).sum(1), (xu * xv).sum(1), (xv * xv).sum(1)
    e, f, g = (xuu * n).sum(1), (xuv * n).sum(1), (xvv * n).sum(1)
    H = (e * G - 2 * f * F + g * E) / (2 * (E * G - F * F))
    return x, n, H


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("mesh")
    p.add_argument("--level", type=int, default=2, help="refinement level to report (default 2)")
    p.add_argument("--plot", help="write a picture of the limit points coloured by mean curvature (matplotlib)")
    a = p.parse_args(argv)
    obj = hnuss.read_obj(a.mesh)
    for w in obj.warnings:
        print(w, file=sys.stderr)
    r = hnuss.Refiner(obj.mesh)
    r.refine_to(a.level)
    S = r.factorized_table(a.level)
    level = S @ obj.positions
    print(f"{a.mesh}: {obj.mesh.num_vertices} control vertices, {obj.mesh.num_faces} faces")
    print(f"level {a.level}: {S.shape[0]} vertices, table of {S.nnz} weights "
          f"({S.nnz / S.shape[0]:.1f} per vertex)")
    x, n, H = sample_limit(obj)
    lo, hi = x.min(0), x.max(0)
    print(f"limit: {len(x)} samples, bounding box {np.round(lo, 4)} .. {np.round(hi, 4)}, "
          f"mean curvature in [{H.min():.4g}, {H.max():.4g}]")
    # The refined vertices approach the limit surface: their distance to the nearest sample.
    d = np.sqrt(((level[:, None, :] - x[None, :, :]) ** 2).sum(-1)).min(1) if len(level) * len(x) < 4e7 else None
    if d is not None:
        print(f"level-{a.level} vertices to the nearest limit sample: max {d.max():.3g}")
    if a.plot:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        fig = plt.figure(figsize=(6, 5))
        ax = fig.add_subplot(projection="3d")
        s = ax.scatter(x[:, 0], x[:, 1], x[:, 2], c=H, s=4, cmap="coolwarm")
        fig.colorbar(s, label="mean curvature")
        ax.set_title(a.mesh.split("/")[-1])
        fig.savefig(a.plot, dpi=120)
        print(f"wrote {a.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
