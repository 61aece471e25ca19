#!/usr/bin/env python3
"""Convergence plots of hnuss_poisson, like the paper's Figs. 15-18.

Usage:  /usr/bin/python3 plot_convergence.py STUDY.json [OUT_DIR]    (OUT_DIR default: docs/images)

STUDY.json is the output of `hnuss_poisson ... --json`. For every mesh in it, writes
poisson_<mesh>.png: (a) the control mesh (read from examples/data/<mesh>, EPs marked), then one
log-log panel per solution (sin = Eq 14, exp = Eq 15, bubble; the patch test is left out): L2 and
H1 errors against the element size h, HNUSS solid, Catmull-Clark dashed, with the rates of the
last two levels in the legend. Needs matplotlib (Debian: apt-get install python3-matplotlib); not
used by the build or CI.
"""

import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TITLES = {"sin": "u = sin(πx) sin(πy)  (Eq 14)", "exp": "u = exp((x+y)/2)  (Eq 15)",
          "bubble": "u = (16x(1-x)y(1-y))³"}
SCHEMES = [("hnuss", "HNUSS", "-"), ("catmark", "Catmull-Clark", "--")]


def read_obj(path):
    verts, faces = [], []
    with open(path) as fh:
        for line in fh:
            w = line.split()
            if not w:
                continue
            if w[0] == "v":
                verts.append((float(w[1]), float(w[2])))
            elif w[0] == "f":
                faces.append([int(x.split("/")[0]) - 1 for x in w[1:]])
    return verts, faces


def draw_mesh(ax, name):
    path = os.path.join(ROOT, "examples", "data", name)
    ax.set_title("(a) " + name, fontsize=9)
    ax.set_aspect("equal")
    ax.axis("off")
    if not os.path.exists(path):
        return
    verts, faces = read_obj(path)
    valence = {}
    for f in faces:
        for k in range(len(f)):
            e = tuple(sorted((f[k], f[(k + 1) % len(f)])))
            valence.setdefault(e[0], set()).add(e)
            valence.setdefault(e[1], set()).add(e)
    edge_faces = {}
    for f in faces:
        xs = [verts[v][0] for v in f] + [verts[f[0]][0]]
        ys = [verts[v][1] for v in f] + [verts[f[0]][1]]
        ax.plot(xs, ys, color="0.3", lw=0.8)
        for k in range(len(f)):
            e = tuple(sorted((f[k], f[(k + 1) % len(f)])))
            edge_faces[e] = edge_faces.get(e, 0) + 1
    boundary = {v for e, c in edge_faces.items() if c == 1 for v in e}
    eps = [v for v in valence if v not in boundary and len(valence[v]) != 4]
    for v in eps:
        ax.plot(verts[v][0], verts[v][1], "o", color="crimson", ms=5)


def main(argv):
    if len(argv) < 2:
        print(__doc__)
        return 2
    with open(argv[1]) as fh:
        study = json.load(fh)
    out_dir = argv[2] if len(argv) > 2 else os.path.join(ROOT, "docs", "images")
    os.makedirs(out_dir, exist_ok=True)
    runs = {}
    for r in study["runs"]:
        runs.setdefault(r["mesh"], {})[r["scheme"]] = r["levels"]
    solutions = [s for s in study["solutions"] if s != "linear"]
    for mesh, by_scheme in runs.items():
        fig, axes = plt.subplots(1, 1 + len(solutions), figsize=(3.3 * (1 + len(solutions)), 3.4))
        draw_mesh(axes[0], mesh)
        for ax, sol, letter in zip(axes[1:], solutions, "bcdefg"):
            for scheme, label, style in SCHEMES:
                levels = by_scheme.get(scheme)
                if not levels:
                    continue
                h = [L["h"] for L in levels]
                for norm, color in (("l2", "tab:blue"), ("h1", "tab:red")):
                    e = [L["errors"][sol][norm] for L in levels]
                    rate = levels[-1]["errors"][sol].get("rate" + norm.upper())
                    text = "%s %s" % (label, norm.upper())
                    if rate is not None:
                        text += " (%.2f)" % rate
                    ax.loglog(h, e, style, color=color, marker="o" if scheme == "hnuss" else "s",
                              ms=3, lw=1.2, label=text)
            hs = [L["h"] for L in next(iter(by_scheme.values()))]
            ax.set_xscale("log", base=2)
            ax.set_xticks(hs)
            ax.set_xticklabels(["1" if x == 1 else "1/%d" % round(1 / x) for x in hs], fontsize=7)
            ax.minorticks_off()
            ax.invert_xaxis()
            ax.set_xlabel("element size h")
            ax.set_ylabel("error")
            ax.set_title("(%s) %s" % (letter, TITLES.get(sol, sol)), fontsize=9)
            ax.grid(True, which="major", lw=0.3)
            ax.legend(fontsize=6.5, loc="lower left")
        fig.tight_layout()
        stem = os.path.splitext(mesh)[0]
        path = os.path.join(out_dir, "poisson_%s.png" % stem)
        fig.savefig(path, dpi=80)
        plt.close(fig)
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
