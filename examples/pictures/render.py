#!/usr/bin/env python3
"""Render the shape pictures of docs/shape.md from the CSV files of hnuss_pictures.

Usage:  python3 render.py DATA_DIR [OUT_DIR]     (OUT_DIR default: docs/images of this repository)

Needs matplotlib and numpy (Debian: apt-get install python3-matplotlib python3-numpy); not used by
the build or CI. Writes
  blending_n5.png, blending_n6.png, blending_n7.png   the EP's blending function, Section 3 rule
      (left) and Section 4.2 rule (right): surface over the planar limit parameterization (top)
      and contour map with the strict local maxima marked (bottom); one color scale per pair.
  reflection_lines.png   stripes of the reflected view vector on closed_ep56.obj (or the mesh
      given to hnuss_pictures), Section 3 (left) and Section 4.2 (right), same view.
"""

import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import cm  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402
from matplotlib.tri import Triangulation  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402

RULES = [("section3", "Section 3 rule"), ("section42", "Section 4.2 rule")]
CONFIGS = [(5, 10), (6, 10), (7, 7)]


def save(fig, path, colors=255):
    """PNG with an adaptive palette (keeps each picture well under 300 KB)."""
    import io

    from PIL import Image

    buf = io.BytesIO()
    fig.savefig(buf, format="png")
    plt.close(fig)
    buf.seek(0)
    Image.open(buf).convert("RGB").quantize(colors=colors, method=Image.Quantize.FASTOCTREE).save(
        path, optimize=True)


def load(path):
    return np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)


# ----------------------------------------------------------------------------------------------
# Blending functions


def sector_grids(data):
    """(X, Y, B) arrays of shape (n, side, side), indexed [sector, q, p]."""
    n = int(data[:, 0].max()) + 1
    side = int(data[:, 1].max()) + 1
    out = []
    for col in (3, 4, 5):
        a = np.zeros((n, side, side))
        a[data[:, 0].astype(int), data[:, 2].astype(int), data[:, 1].astype(int)] = data[:, col]
        out.append(a)
    return out


def triangulation(X, Y):
    n, side, _ = X.shape
    idx = np.arange(n * side * side).reshape(n, side, side)
    a, b = idx[:, :-1, :-1].ravel(), idx[:, :-1, 1:].ravel()
    c, d = idx[:, 1:, 1:].ravel(), idx[:, 1:, :-1].ravel()
    tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, d], 1)])
    return Triangulation(X.ravel(), Y.ravel(), tris)


def render_blending(data_dir, out_dir, n, big):
    fields = {}
    for rule, _ in RULES:
        stem = os.path.join(data_dir, "blend_n%d_%s" % (n, rule))
        fields[rule] = (sector_grids(load(stem + ".csv")), load(stem + "_maxima.csv"))
    top = max(g[2].max() for g, _ in fields.values())
    norm = Normalize(0.0, top)
    cmap = cm.viridis
    # The region where either function is above 0.2% of the top value, padded.
    box = np.zeros(4)
    for (X, Y, B), _ in fields.values():
        on = B > 2e-3 * top
        box = np.maximum(box, [-X[on].min(), X[on].max(), -Y[on].min(), Y[on].max()])
    half = 1.08 * box.max()
    fig = plt.figure(figsize=(9.0, 8.4), dpi=80)
    for col, (rule, title) in enumerate(RULES):
        (X, Y, B), maxima = fields[rule]
        # Surface: one collection of quads (sorted together), the cells inside the region.
        ax = fig.add_subplot(2, 2, 1 + col, projection="3d")
        quads = np.stack([
            np.stack([X[:, :-1, :-1], Y[:, :-1, :-1], B[:, :-1, :-1]], -1),
            np.stack([X[:, :-1, 1:], Y[:, :-1, 1:], B[:, :-1, 1:]], -1),
            np.stack([X[:, 1:, 1:], Y[:, 1:, 1:], B[:, 1:, 1:]], -1),
            np.stack([X[:, 1:, :-1], Y[:, 1:, :-1], B[:, 1:, :-1]], -1)], -2).reshape(-1, 4, 3)
        quads = quads[(np.abs(quads[:, :, :2]) <= half).all((1, 2))]
        colors = cmap(norm(quads[:, :, 2].mean(1)))
        ax.add_collection3d(Poly3DCollection(quads, facecolors=colors, edgecolors=colors,
                                             linewidths=0.2))
        ax.set_xlim(-half, half)
        ax.set_ylim(-half, half)
        ax.set_zlim(0, top)
        ax.set_box_aspect((1, 1, 0.6))
        ax.view_init(elev=20, azim=-100)
        ax.set_title("%s: %d local maxim%s" % (title, len(maxima), "um" if len(maxima) == 1 else "a"),
                     fontsize=11)
        ax.tick_params(labelsize=6)
        # Contours over the planar limit parameterization, maxima marked.
        ax2 = fig.add_subplot(2, 2, 3 + col)
        tri = triangulation(X, Y)
        levels = np.linspace(0.0, top, 31)
        ax2.tricontourf(tri, B.ravel(), levels=levels, cmap=cmap, norm=norm)
        ax2.tricontour(tri, B.ravel(), levels=levels, colors="k", linewidths=0.3)
        # The fan's spokes (its sector edges) for orientation; spoke 0 carries the big interval.
        for i in range(X.shape[0]):
            ax2.plot(X[i, 0, :], Y[i, 0, :], color="w" if i else "r", lw=0.8 if i else 1.4, alpha=0.8)
        ax2.plot(X[0, 0, 0], Y[0, 0, 0], "o", ms=9, mfc="none", mec="w", mew=1.2)
        ax2.plot(maxima[:, 0], maxima[:, 1], "r^", ms=8, mec="k", mew=0.7)
        ax2.set_facecolor(cmap(0.0))
        ax2.set_xlim(-half, half)
        ax2.set_ylim(-half, half)
        ax2.set_aspect("equal")
        ax2.tick_params(labelsize=6)
        ax2.set_title("max B = %.3f, B(EP) = %.3f  (white circle: EP, red: maxima)"
                      % (B.max(), B[0, 0, 0]), fontsize=9)
    fig.suptitle("Blending function of a valence-%d EP, interval %g on one strip through it "
                 "(spoke 0, red), 1 elsewhere" % (n, big), fontsize=11)
    fig.tight_layout(rect=(0, 0, 1, 0.96))
    path = os.path.join(out_dir, "blending_n%d.png" % n)
    save(fig, path)
    return path


# ----------------------------------------------------------------------------------------------
# Reflection lines: a small orthographic z-buffer rasterizer


def look_rotation(view_dir, up=(0.0, 0.0, 1.0)):
    """Rows: camera x (right), y (up), z (towards the viewer) in world coordinates."""
    z = np.asarray(view_dir, float)
    z /= np.linalg.norm(z)
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    return np.stack([x, np.cross(z, x), z])


def rasterize(P, N, tris, R, size, scale):
    """Per pixel: interpolated unit normal (camera frame) and a coverage mask."""
    Pc = P @ R.T
    Nc = N @ R.T
    px = (Pc[:, 0] * scale + 0.5) * size
    py = (0.5 - Pc[:, 1] * scale) * size
    x0, x1, x2 = px[tris[:, 0]], px[tris[:, 1]], px[tris[:, 2]]
    y0, y1, y2 = py[tris[:, 0]], py[tris[:, 1]], py[tris[:, 2]]
    area = (x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)
    keep = np.abs(area) > 1e-12
    tris, x0, x1, x2, y0, y1, y2, area = (a[keep] for a in (tris, x0, x1, x2, y0, y1, y2, area))
    lo_x = np.floor(np.minimum(np.minimum(x0, x1), x2)).astype(int)
    lo_y = np.floor(np.minimum(np.minimum(y0, y1), y2)).astype(int)
    span = int(np.ceil(max((np.maximum(np.maximum(x0, x1), x2) - lo_x).max(),
                           (np.maximum(np.maximum(y0, y1), y2) - lo_y).max()))) + 1
    zbuf = np.full(size * size, -np.inf)
    nbuf = np.zeros((size * size, 3))
    z = Pc[:, 2]
    for dy in range(span):
        for dx in range(span):
            cx, cy = lo_x + dx, lo_y + dy
            sx, sy = cx + 0.5, cy + 0.5
            w0 = ((x1 - sx) * (y2 - sy) - (x2 - sx) * (y1 - sy)) / area
            w1 = ((x2 - sx) * (y0 - sy) - (x0 - sx) * (y2 - sy)) / area
            w2 = 1.0 - w0 - w1
            inside = (w0 >= 0) & (w1 >= 0) & (w2 >= 0) & (cx >= 0) & (cy >= 0) & (cx < size) & (cy < size)
            if not inside.any():
                continue
            t = tris[inside]
            b0, b1, b2 = w0[inside], w1[inside], w2[inside]
            depth = b0 * z[t[:, 0]] + b1 * z[t[:, 1]] + b2 * z[t[:, 2]]
            pix = cy[inside] * size + cx[inside]
            nrm = b0[:, None] * Nc[t[:, 0]] + b1[:, None] * Nc[t[:, 1]] + b2[:, None] * Nc[t[:, 2]]
            # Nearest per pixel among these, then against the buffer.
            order = np.lexsort((-depth, pix))
            pix, depth, nrm = pix[order], depth[order], nrm[order]
            first = np.ones(len(pix), bool)
            first[1:] = pix[1:] != pix[:-1]
            pix, depth, nrm = pix[first], depth[first], nrm[first]
            closer = depth > zbuf[pix]
            zbuf[pix[closer]] = depth[closer]
            nbuf[pix[closer]] = nrm[closer]
    mask = np.isfinite(zbuf)
    nbuf[mask] /= np.linalg.norm(nbuf[mask], axis=1)[:, None]
    return nbuf.reshape(size, size, 3), mask.reshape(size, size)


def stripes(normals, mask, count=20):
    """Reflection lines: the reflected view vector r = 2 (n.e) n - e (e = (0, 0, 1), towards the
    viewer, camera frame) against an environment of `count` horizontal light bands (stripes of the
    elevation angle of r), with some diffuse shading for the shape."""
    n = normals
    r = 2 * n[..., 2:3] * n - np.array([0.0, 0.0, 1.0])
    elevation = np.arcsin(np.clip(r[..., 1], -1, 1))
    phase = np.sin(elevation * count)
    # Anti-aliased band edges.
    band = np.clip(0.5 + phase / (np.abs(np.gradient(phase)[0]) + np.abs(np.gradient(phase)[1]) + 1e-3), 0, 1)
    diffuse = 0.55 + 0.45 * np.clip(n[..., 2], 0, 1)
    img = np.ones(mask.shape + (3,))
    dark, light = np.array([0.08, 0.09, 0.16]), np.array([0.98, 0.97, 0.92])
    color = (dark + band[..., None] * (light - dark)) * diffuse[..., None]
    img[mask] = color[mask]
    return img


def load_surface(path):
    d = load(path)
    face = d[:, 0].astype(int)
    i, j = d[:, 1].astype(int), d[:, 2].astype(int)
    tess = int(i.max())
    per = (tess + 1) ** 2
    idx = face * per + j * (tess + 1) + i
    order = np.argsort(idx)
    P, N = d[order, 3:6], d[order, 6:9]
    faces = int(face.max()) + 1
    g = np.arange(faces * per).reshape(faces, tess + 1, tess + 1)
    a, b, c, e = g[:, :-1, :-1].ravel(), g[:, :-1, 1:].ravel(), g[:, 1:, 1:].ravel(), g[:, 1:, :-1].ravel()
    tris = np.concatenate([np.stack([a, b, c], 1), np.stack([a, c, e], 1)])
    good = np.linalg.norm(N, axis=1) > 0.5
    tris = tris[good[tris].all(1)]
    return P, N, tris


def render_reflection(data_dir, out_dir, size=360, zoom=2.2):
    """Two views (rows), each looking at one of the two highest-valence EPs, both rules (columns)."""
    surfaces = {rule: load_surface(os.path.join(data_dir, "reflect_%s.csv" % rule)) for rule, _ in RULES}
    eps = {rule: load(os.path.join(data_dir, "reflect_%s_eps.csv" % rule)) for rule, _ in RULES}
    P0 = surfaces["section42"][0]
    centre = 0.5 * (P0.max(0) + P0.min(0))
    radius = np.linalg.norm(P0 - centre, axis=1).max()
    targets = eps["section42"][np.argsort(-eps["section42"][:, 1], kind="stable")[:2]]
    fig, axes = plt.subplots(len(targets), 2, figsize=(2 * size / 80.0, len(targets) * (size / 80.0 + 0.3)),
                             dpi=80, squeeze=False)
    for row, target in enumerate(targets):
        R = look_rotation(target[2:5] - centre)
        for col, (rule, title) in enumerate(RULES):
            P, N, tris = surfaces[rule]
            # Centre the EP of this row in the image.
            shift = centre + R.T @ np.array([*(R @ (target[2:5] - centre))[:2], 0.0])
            scale = 0.48 * zoom / radius
            normals, mask = rasterize(P - shift, N, tris, R, size, scale)
            ax = axes[row][col]
            ax.imshow(stripes(normals, mask), interpolation="bilinear")
            # Mark the EPs in view (on the visible side).
            for e in eps[rule]:
                q = R @ (e[2:5] - shift)
                if np.dot(e[2:5] - centre, R[2]) <= 0.2 * radius:
                    continue
                x, y = (q[0] * scale + 0.5) * size, (0.5 - q[1] * scale) * size
                if 0 <= x < size and 0 <= y < size:
                    big = e[1] > 3
                    ax.plot(x, y, "o", ms=7 if big else 5, mfc="none", mec="r" if big else "orange", mew=1.4)
                    if big:
                        ax.annotate("%d" % e[1], (x, y), xytext=(6, 6), textcoords="offset points",
                                    color="r", fontsize=10, weight="bold")
            ax.set_title("%s, valence-%d EP" % (title, target[1]), fontsize=11)
            ax.set_axis_off()
    fig.tight_layout(pad=0.3)
    path = os.path.join(out_dir, "reflection_lines.png")
    save(fig, path)
    return path


def main(argv):
    if len(argv) < 2 or len(argv) > 3 or argv[1] in ("-h", "--help"):
        print(__doc__.strip().splitlines()[2], file=sys.stderr)
        return 2
    data_dir = argv[1]
    here = os.path.dirname(os.path.abspath(__file__))
    out_dir = argv[2] if len(argv) == 3 else os.path.join(here, "..", "..", "docs", "images")
    os.makedirs(out_dir, exist_ok=True)
    for n, big in CONFIGS:
        print(render_blending(data_dir, out_dir, n, big))
    print(render_reflection(data_dir, out_dir))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
