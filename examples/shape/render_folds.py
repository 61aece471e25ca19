#!/usr/bin/env python3
"""Pictures of folds: shaded orthographic views of `hnuss limit` outputs, side by side, with every
quad whose normal points against the outside of the surface drawn red.

Usage:
  render_folds.py OUT.png --view X,Y,Z [--reference radial|z] [--crop R] A.obj "title A" [B.obj "title B" ...]

--view is the direction the camera looks from (towards the origin); --reference the outside of the
surface (radial: away from the mesh's centroid, for closed star-shaped meshes; z: +z, for caps);
--crop R keeps the quads within distance R of the z axis (to look at an EP on it). The normal of a
quad is the mean of its corners' `vn` normals (du x dv from hnuss limit); the red quads are drawn
last, over what would hide them. numpy and matplotlib only;
nothing in the build or CI runs this (docs/shape.md has the commands that made docs/images/folds_*).
"""

import argparse

import numpy as np
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.collections import PolyCollection


def read_obj(path):
    v, vn, faces = [], [], []
    with open(path) as f:
        for line in f:
            if line.startswith("v "):
                v.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("vn "):
                vn.append([float(x) for x in line.split()[1:4]])
            elif line.startswith("f "):
                corners = [c.split("/") for c in line.split()[1:]]
                faces.append([(int(c[0]) - 1, int(c[-1]) - 1) for c in corners])
    return np.array(v), np.array(vn), faces


def render(ax, path, title, view, reference, crop):
    v, vn, faces = read_obj(path)
    quads = np.array([[c[0] for c in f] for f in faces])
    normals = np.array([[c[1] for c in f] for f in faces])
    n = vn[normals].mean(axis=1)
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    centres = v[quads].mean(axis=1)
    if crop is not None:
        keep = np.hypot(centres[:, 0], centres[:, 1]) < crop
        quads, n, centres = quads[keep], n[keep], centres[keep]
    outside = centres - v.mean(axis=0) if reference == "radial" else np.tile([0.0, 0.0, 1.0], (len(quads), 1))
    inverted = np.einsum("ij,ij->i", n, outside) < 0

    d = np.asarray(view, float)
    d /= np.linalg.norm(d)
    up = np.array([0.0, 0.0, 1.0]) if abs(d[2]) < 0.9 else np.array([0.0, 1.0, 0.0])
    right = np.cross(up, d)
    right /= np.linalg.norm(right)
    up = np.cross(d, right)
    pts = v[quads]
    xy = np.stack([pts @ right, pts @ up], axis=-1)
    depth = (centres @ d)
    order = np.argsort(depth)  # far first (painter's algorithm)
    order = np.concatenate([order[~inverted[order]], order[inverted[order]]])  # red ones on top
    light = d + 0.8 * right + 0.6 * up
    light /= np.linalg.norm(light)
    shade = np.abs(n @ light) ** 2 * 0.8 + 0.2
    colours = np.where(inverted[:, None], np.array([0.85, 0.1, 0.1]), np.array([0.80, 0.62, 0.35]))
    colours = colours * shade[:, None]
    visible = (n @ d) > 0
    colours[~visible & ~inverted] *= 0.55  # back of the surface, seen through a fold or an edge
    ax.add_collection(PolyCollection(xy[order], facecolors=np.clip(colours[order], 0, 1), edgecolors="none", linewidths=0, antialiaseds=False))
    ax.set_xlim(xy[..., 0].min(), xy[..., 0].max())
    ax.set_ylim(xy[..., 1].min(), xy[..., 1].max())
    ax.set_aspect("equal")
    ax.axis("off")
    ax.set_title("%s\n%d of %d quads facing inwards" % (title, inverted.sum(), len(quads)), fontsize=9)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("--view", required=True)
    p.add_argument("--reference", choices=["radial", "z"], default="radial")
    p.add_argument("--crop", type=float)
    p.add_argument("panels", nargs="+")
    a = p.parse_args()
    if len(a.panels) % 2:
        p.error("panels come in pairs: OBJ title")
    pairs = list(zip(a.panels[0::2], a.panels[1::2]))
    view = [float(x) for x in a.view.split(",")]
    fig, axes = plt.subplots(1, len(pairs), figsize=(3.6 * len(pairs), 3.8))
    for ax, (path, title) in zip(np.atleast_1d(axes), pairs):
        render(ax, path, title, view, a.reference, a.crop)
    fig.tight_layout()
    fig.savefig(a.out, dpi=110)


if __name__ == "__main__":
    main()
