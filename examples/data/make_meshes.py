#!/usr/bin/env python3
"""Generate the bundled hnuss control meshes (OBJ with OpenSubdiv-style tags).

Usage:  python3 make_meshes.py [OUTDIR]      (default: the directory of this script)

Format written (see shared design notes, "Input: OBJ with OpenSubdiv-style tags"):
  v x y z                 control points
  f a b c ...             faces, 1-based, counter-clockwise seen from outside
                          (open planar meshes: counter-clockwise seen from +z)
  t interval 2/1/0 i j d  knot interval d on the edge (i, j), 0-based vertex indices;
                          exactly one tag per tagged strip, untagged strips have interval 1

Every mesh is verified before it is written (manifold, consistently oriented, no repeated
vertex in a face, every vertex used, single-fan vertex links, Euler characteristic, vertex
valences, at most one tag per quad strip, outward orientation / positive signed areas).
If any check fails nothing is written for that mesh and the script exits with status 1.
The output is deterministic (no dependence on Python's `random` module or on hash order).
Standard library only.
"""

import math
import os
import sys
from collections import Counter, defaultdict

# ----------------------------------------------------------------------------------------
# helpers


def fmt(x):
    """Compact, exact-enough number formatting (no '-0', integers without a dot)."""
    if abs(x) < 1e-14:
        return "0"
    r = round(x)
    if abs(x - r) < 1e-12:
        return str(int(r))
    return "%.12g" % x


class LCG:
    """64-bit linear congruential generator (Knuth's MMIX constants): fixed, portable."""

    def __init__(self, seed):
        self.state = seed & 0xFFFFFFFFFFFFFFFF

    def next(self):
        self.state = (self.state * 6364136223846793005 + 1442695040888963407) & 0xFFFFFFFFFFFFFFFF
        return self.state >> 33


def quarter_steps(rng, count, lo=0.5, hi=4.0):
    """count pseudo-random values in [lo, hi], multiples of 0.25 (exact in binary)."""
    steps = int(round((hi - lo) / 0.25)) + 1
    return [lo + 0.25 * (rng.next() % steps) for _ in range(count)]


def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def normalize(a):
    n = math.sqrt(dot(a, a))
    return (a[0] / n, a[1] / n, a[2] / n)


def ekey(a, b):
    return (a, b) if a < b else (b, a)


# ----------------------------------------------------------------------------------------
# topology / verification


class Topo:
    def __init__(self, nv, faces):
        self.nv = nv
        self.faces = faces
        self.directed = {}  # (a, b) -> face index
        self.edge_faces = defaultdict(list)  # undirected edge -> faces
        self.errors = []
        for fi, f in enumerate(faces):
            for k in range(len(f)):
                a, b = f[k], f[(k + 1) % len(f)]
                if (a, b) in self.directed:
                    self.errors.append(
                        "directed edge %d->%d used by faces %d and %d (non-manifold or "
                        "inconsistent orientation)" % (a, b, self.directed[(a, b)], fi))
                self.directed[(a, b)] = fi
                self.edge_faces[ekey(a, b)].append(fi)
        self.nbrs = defaultdict(set)
        for (a, b) in self.edge_faces:
            self.nbrs[a].add(b)
            self.nbrs[b].add(a)
        self.boundary_edges = [(a, b) for (a, b) in self.directed if (b, a) not in self.directed]
        self.boundary_verts = set(a for (a, b) in self.boundary_edges)

    def valence(self, v):
        return len(self.nbrs[v])

    def strips(self):
        """Union-find over undirected edges: opposite edges of every quad are joined."""
        parent = {e: e for e in self.edge_faces}

        def find(e):
            while parent[e] != e:
                parent[e] = parent[parent[e]]
                e = parent[e]
            return e

        for f in self.faces:
            if len(f) != 4:
                continue
            a, b, c, d = f
            for e1, e2 in ((ekey(a, b), ekey(c, d)), (ekey(b, c), ekey(d, a))):
                r1, r2 = find(e1), find(e2)
                if r1 != r2:
                    parent[max(r1, r2)] = min(r1, r2)
        return {e: find(e) for e in parent}


def signed_area_xy(pts):
    s = 0.0
    for k in range(len(pts)):
        x0, y0 = pts[k][0], pts[k][1]
        x1, y1 = pts[(k + 1) % len(pts)][0], pts[(k + 1) % len(pts)][1]
        s += x0 * y1 - x1 * y0
    return 0.5 * s


def newell_normal(pts):
    n = [0.0, 0.0, 0.0]
    for k in range(len(pts)):
        p, q = pts[k], pts[(k + 1) % len(pts)]
        n[0] += (p[1] - q[1]) * (p[2] + q[2])
        n[1] += (p[2] - q[2]) * (p[0] + q[0])
        n[2] += (p[0] - q[0]) * (p[1] + q[1])
    return tuple(n)


def verify(mesh):
    """Run all checks on a mesh dict; print a report; return list of errors."""
    name = mesh["name"]
    V, F, tags = mesh["verts"], mesh["faces"], mesh["tags"]
    nv = len(V)
    errors = []
    # indices, face sizes, repeated vertices
    for fi, f in enumerate(F):
        if len(f) < 3:
            errors.append("face %d has %d vertices" % (fi, len(f)))
        if len(set(f)) != len(f):
            errors.append("face %d repeats a vertex: %s" % (fi, f))
        for v in f:
            if not (0 <= v < nv):
                errors.append("face %d index %d out of range" % (fi, v))
    if errors:
        return errors
    topo = Topo(nv, F)
    errors += topo.errors
    for e, fl in topo.edge_faces.items():
        if len(fl) > 2:
            errors.append("edge %s in %d faces" % (e, len(fl)))
        if len(fl) == 2:
            a, b = e
            if not ((a, b) in topo.directed and (b, a) in topo.directed):
                errors.append("edge %s shared with equal directions" % (e,))
    used = set(v for f in F for v in f)
    unused = [v for v in range(nv) if v not in used]
    if unused:
        errors.append("unused vertices: %s" % unused)
    if mesh["closed"] and topo.boundary_edges:
        errors.append("closed mesh has %d boundary edges" % len(topo.boundary_edges))
    if not mesh["closed"] and not topo.boundary_edges:
        errors.append("open mesh has no boundary")
    # vertex links: one fan per vertex (cycle for interior, path for boundary)
    corners = defaultdict(list)  # v -> list of (next, prev) of each face corner
    for f in F:
        for k in range(len(f)):
            corners[f[k]].append((f[(k + 1) % len(f)], f[k - 1]))
    for v in range(nv):
        link = dict(corners[v])  # next -> prev
        if len(link) != len(corners[v]):
            errors.append("vertex %d: non-manifold link" % v)
            continue
        start = next(iter(link))
        if v in topo.boundary_verts:
            starts = [a for a in link if a not in link.values()]
            if len(starts) != 1:
                errors.append("vertex %d: boundary link has %d pieces" % (v, len(starts)))
                continue
            start = starts[0]
        seen, cur = 0, start
        while cur in link and seen <= len(link):
            cur = link[cur]
            seen += 1
            if cur == start:
                break
        if seen != len(link):
            errors.append("vertex %d: link is not a single fan (%d of %d corners)" %
                          (v, seen, len(link)))
    # boundary loops
    nxt = {a: b for (a, b) in topo.boundary_edges}
    loops, seen_b = 0, set()
    for a in nxt:
        if a in seen_b:
            continue
        loops += 1
        cur = a
        while cur not in seen_b:
            seen_b.add(cur)
            cur = nxt[cur]
    ne = len(topo.edge_faces)
    euler = nv - ne + len(F)
    if euler != mesh["euler"]:
        errors.append("Euler characteristic %d, expected %d" % (euler, mesh["euler"]))
    if loops != mesh.get("boundary_loops", 0):
        errors.append("%d boundary loops, expected %d" % (loops, mesh.get("boundary_loops", 0)))
    # valences
    val = [topo.valence(v) for v in range(nv)]
    hist_int = Counter(val[v] for v in range(nv) if v not in topo.boundary_verts)
    hist_bnd = Counter(val[v] for v in range(nv) if v in topo.boundary_verts)
    errors += mesh["valence_rule"](V, val, topo.boundary_verts)
    # strips and tags
    strip_of = topo.strips()
    nstrips = len(set(strip_of.values()))
    tagged = defaultdict(list)
    for (i, j, d) in tags:
        e = ekey(i, j)
        if e not in strip_of:
            errors.append("tag on non-edge (%d, %d)" % (i, j))
            continue
        if d < 0:
            errors.append("negative interval on (%d, %d)" % (i, j))
        tagged[strip_of[e]].append((i, j, d))
    for s, tl in tagged.items():
        if len(tl) > 1:
            errors.append("strip with %d tags: %s" % (len(tl), tl))
    # geometry
    geo = []
    if mesh["planar"]:
        if any(abs(p[2]) > 0 for p in V):
            errors.append("planar mesh with z != 0")
        areas = [signed_area_xy([V[v] for v in f]) for f in F]
        bad = [fi for fi, a in enumerate(areas) if not a > 1e-12]
        if bad:
            errors.append("faces with non-positive signed area: %s" % bad)
        geo.append("signed areas min %.4g, total %.6g" % (min(areas), sum(areas)))
        if "area" in mesh and abs(sum(areas) - mesh["area"]) > 1e-9:
            errors.append("total area %.12g, expected %.12g" % (sum(areas), mesh["area"]))
    if mesh["closed"]:
        vol = 0.0
        for f in F:
            p0 = V[f[0]]
            for k in range(1, len(f) - 1):
                vol += dot(p0, cross(V[f[k]], V[f[k + 1]])) / 6.0
        if not vol > 0:
            errors.append("signed volume %.6g not positive (inward orientation)" % vol)
        geo.append("signed volume %.6g" % vol)
        out = mesh.get("outward")
        if out is not None:
            badf, badc = [], 0
            for fi, f in enumerate(F):
                pts = [V[v] for v in f]
                c = tuple(sum(p[i] for p in pts) / len(pts) for i in range(3))
                n = newell_normal(pts)
                if not dot(n, out(c)) > 0:
                    badf.append(fi)
                for k in range(len(f)):  # every corner convex seen from outside
                    p = pts[k]
                    cn = cross(sub(pts[(k + 1) % len(f)], p), sub(pts[k - 1], p))
                    if not dot(cn, out(p)) > 1e-12:
                        badc += 1
            if badf:
                errors.append("faces not facing outward: %s" % badf)
            if badc:
                errors.append("%d face corners not convex/outward" % badc)
    # report
    print("%-28s V=%-4d F=%-4d E=%-4d chi=%d  boundary loops=%d  face sizes %s" %
          (name, nv, len(F), ne, euler, loops,
           dict(sorted(Counter(len(f) for f in F).items()))))
    print("    valence histogram: interior %s, boundary %s" %
          (dict(sorted(hist_int.items())), dict(sorted(hist_bnd.items()))))
    print("    strips %d, tagged %d: %s" %
          (nstrips, len(tagged), ", ".join("(%d,%d)=%s" % (i, j, fmt(d)) for i, j, d in tags)
           or "none (all intervals 1)"))
    for g in geo:
        print("    " + g)
    mesh["stats"] = dict(V=nv, F=len(F), E=ne, val=val, boundary=topo.boundary_verts)
    return errors


def write_obj(mesh, outdir):
    path = os.path.join(outdir, mesh["name"])
    with open(path, "w", newline="\n") as fh:
        for line in mesh["header"]:
            fh.write(("# " + line).rstrip() + "\n")
        fh.write("# generated by examples/data/make_meshes.py -- edit the script, not this file\n")
        for p in mesh["verts"]:
            fh.write("v %s %s %s\n" % (fmt(p[0]), fmt(p[1]), fmt(p[2])))
        for uv in mesh.get("uvs", []):
            fh.write("vt %s %s\n" % (fmt(uv[0]), fmt(uv[1])))
        for k, f in enumerate(mesh["faces"]):
            if "face_uvs" in mesh:
                fh.write("f " + " ".join("%d/%d" % (v + 1, t + 1) for v, t in zip(f, mesh["face_uvs"][k])) + "\n")
            else:
                fh.write("f " + " ".join(str(v + 1) for v in f) + "\n")
        for (i, j, d) in mesh["tags"]:
            fh.write("t interval 2/1/0 %d %d %s\n" % (i, j, fmt(d)))
    return path


# ----------------------------------------------------------------------------------------
# valence rules


def rule_all(valence):
    def rule(V, val, bnd):
        bad = [v for v in range(len(V)) if val[v] != valence]
        return ["vertices with valence != %d: %s" % (valence, bad)] if bad else []
    return rule


# ----------------------------------------------------------------------------------------
# 1. torus


def make_torus():
    nu, nvv, R, r = 12, 8, 3.0, 1.0
    rng = LCG(20190101)
    du = quarter_steps(rng, nu)
    dv = quarter_steps(rng, nvv)

    def idx(i, j):
        return (j % nvv) * nu + (i % nu)

    V = []
    for j in range(nvv):
        for i in range(nu):
            u, v = 2 * math.pi * i / nu, 2 * math.pi * j / nvv
            V.append(((R + r * math.cos(v)) * math.cos(u), (R + r * math.cos(v)) * math.sin(u),
                      r * math.sin(v)))
    F = [(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1))
         for j in range(nvv) for i in range(nu)]
    tags = [(idx(i, 0), idx(i + 1, 0), du[i]) for i in range(nu)]
    tags += [(idx(0, j), idx(0, j + 1), dv[j]) for j in range(nvv)]

    def outward(p):
        rho = math.hypot(p[0], p[1])
        core = (R * p[0] / rho, R * p[1] / rho, 0.0)
        return sub(p, core)

    header = [
        "torus_nonuniform.obj: closed torus (genus 1), %d x %d quad grid, every vertex valence 4"
        % (nu, nvv),
        "major radius %g, minor radius %g; vertex (i,j) = index j*%d + i (0-based), i around the"
        % (R, r, nu),
        "major circle (u), j around the minor circle (v); faces (i,j),(i+1,j),(i+1,j+1),(i,j+1).",
        "Knot intervals: one tag per strip, pseudo-random multiples of 0.25 in [0.5, 4]",
        "(64-bit LCG, seed 20190101). u-edges (i,j)-(i+1,j), all j, carry du[i]:",
        "  du = [%s]" % ", ".join(fmt(d) for d in du),
        "v-edges (i,j)-(i,j+1), all i, carry dv[j]:",
        "  dv = [%s]" % ", ".join(fmt(d) for d in dv),
    ]
    return dict(name="torus_nonuniform.obj", verts=V, faces=F, tags=tags, closed=True,
                planar=False, euler=0, valence_rule=rule_all(4), outward=outward, header=header)


# ----------------------------------------------------------------------------------------
# 2./3. cube


CUBE_V = [(2 * (i & 1) - 1.0, 2 * ((i >> 1) & 1) - 1.0, 2 * ((i >> 2) & 1) - 1.0)
          for i in range(8)]
CUBE_F = [(0, 2, 3, 1),  # z = -1
          (4, 5, 7, 6),  # z = +1
          (0, 1, 5, 4),  # y = -1
          (2, 6, 7, 3),  # y = +1
          (0, 4, 6, 2),  # x = -1
          (1, 3, 7, 5)]  # x = +1


def make_cube(nonuniform):
    tags = [(0, 1, 1.0), (0, 2, 2.0), (0, 4, 4.0)] if nonuniform else []
    name = "cube_nonuniform.obj" if nonuniform else "cube.obj"
    header = [
        "%s: cube [-1,1]^3, 8 vertices, 6 quads, 8 extraordinary points of valence 3" % name,
        "vertex i = (x,y,z) with x = bit 0, y = bit 1, z = bit 2 of i (0 -> -1, 1 -> +1)",
    ]
    if nonuniform:
        header += ["Knot intervals (each cube strip is a loop of 4 parallel edges, one tag each):",
                   "  edges parallel to x: 1 (tag on edge 0-1)",
                   "  edges parallel to y: 2 (tag on edge 0-2)",
                   "  edges parallel to z: 4 (tag on edge 0-4)"]
    else:
        header += ["Knot intervals: all 1 (no tags)"]
    return dict(name=name, verts=list(CUBE_V), faces=list(CUBE_F), tags=tags, closed=True,
                planar=False, euler=2, valence_rule=rule_all(3), outward=lambda p: p,
                header=header)


def make_cube_uv():
    # Texture coordinates with seams everywhere: face k gets its own square of a 3 x 2 atlas,
    # its corners in face order on the square's corners counter-clockwise from the lower left.
    uvs, face_uvs = [], []
    for k in range(6):
        c, r = k % 3, k // 3
        face_uvs.append([len(uvs) + i for i in range(4)])
        uvs += [((c + a) / 3.0, (r + b) / 2.0) for (a, b) in ((0, 0), (1, 0), (1, 1), (0, 1))]
    header = [
        "cube_uv.obj: cube.obj with texture coordinates (vt): each face its own square of a 3 x 2",
        "atlas (face k at column k % 3, row k // 3), so all 12 edges are seams",
        "Knot intervals: all 1 (no tags)",
    ]
    return dict(name="cube_uv.obj", verts=list(CUBE_V), faces=list(CUBE_F), tags=[], closed=True,
                planar=False, euler=2, valence_rule=rule_all(3), outward=lambda p: p,
                header=header, uvs=uvs, face_uvs=face_uvs)


# ----------------------------------------------------------------------------------------
# 4. closed genus-0 mesh with EPs of valence 5 and 6


def cc_split(V, F):
    """One topological Catmull-Clark split (positions: midpoints / face centroids)."""
    V = list(V)
    epts = {}
    out = []
    for f in F:
        c = tuple(sum(V[v][i] for v in f) / len(f) for i in range(3))
        fp = len(V)
        V.append(c)
        ev = []
        for k in range(len(f)):
            a, b = f[k], f[(k + 1) % len(f)]
            e = ekey(a, b)
            if e not in epts:
                epts[e] = len(V)
                V.append(tuple((V[a][i] + V[b][i]) / 2 for i in range(3)))
            ev.append(epts[e])
        for k in range(len(f)):
            out.append((f[k], ev[k], fp, ev[k - 1]))
    return V, out


def rotate_edge(F, a, b, option):
    """Rotate the edge a-b shared by two quads inside their hexagon. None if invalid."""
    f1 = f2 = None
    for fi, f in enumerate(F):
        for k in range(4):
            if f[k] == a and f[(k + 1) % 4] == b:
                f1 = (fi, f[k:] + f[:k])  # (a, b, p, q)
            if f[k] == b and f[(k + 1) % 4] == a:
                f2 = (fi, f[k:] + f[:k])  # (b, a, r, s)
    if f1 is None or f2 is None:
        return None
    _, _, p, q = f1[1]
    _, _, r, s = f2[1]
    if option == 0:
        n1, n2, diag = (p, q, a, r), (r, s, b, p), ekey(p, r)
    else:
        n1, n2, diag = (q, a, r, s), (s, b, p, q), ekey(q, s)
    if len(set(n1)) != 4 or len(set(n2)) != 4:
        return None
    for f in F:
        for k in range(4):
            if ekey(f[k], f[(k + 1) % 4]) == diag:
                return None  # new diagonal already an edge
    G = list(F)
    G[f1[0]], G[f2[0]] = n1, n2
    return G


def valence_list(nv, F):
    nb = defaultdict(set)
    for f in F:
        for k in range(len(f)):
            nb[f[k]].add(f[(k + 1) % len(f)])
            nb[f[(k + 1) % len(f)]].add(f[k])
    return [len(nb[v]) for v in range(nv)], nb


def make_closed_ep56():
    V0, F0 = cc_split(CUBE_V, CUBE_F)  # 26 vertices, 24 quads
    nv = len(V0)

    def edges_of(F):
        return sorted(set(ekey(f[k], f[(k + 1) % 4]) for f in F for k in range(4)))

    def canon(F):
        return tuple(sorted(min(f[k:] + f[:k] for k in range(4)) for f in F))

    def score(F):
        """None unless exactly one valence-5 and one valence-6 EP, others 3 or 4.
        Smaller is better: EPs not adjacent first, then more quad strips."""
        val, nb = valence_list(nv, F)
        c = Counter(val)
        if min(val) < 3 or max(val) > 6 or c[5] != 1 or c[6] != 1:
            return None
        v5, v6 = val.index(5), val.index(6)
        nstrips = len(set(Topo(nv, F).strips().values()))
        return (v6 in nb[v5], -nstrips)

    # deterministic breadth-first search over edge rotations (depth <= 3, states deduplicated);
    # the best candidate of the shallowest depth that has a non-adjacent pair (else depth 3)
    seen = {canon(F0)}
    frontier = [(F0, [])]
    found = None
    for depth in range(1, 4):
        nxt_frontier, best = [], None
        for F, hist in frontier:
            for (a, b) in edges_of(F):
                for opt in (0, 1):
                    G = rotate_edge(F, a, b, opt)
                    if G is None:
                        continue
                    cg = canon(G)
                    if cg in seen:
                        continue
                    seen.add(cg)
                    if min(valence_list(nv, G)[0]) < 3:
                        continue
                    nxt_frontier.append((G, hist + [(a, b, opt)]))
                    sc = score(G)
                    if sc is not None and (best is None or sc < best[0]):
                        best = (sc, G, hist + [(a, b, opt)])
        if best is not None and (not best[0][0] or depth == 3):
            found = best
            break
        if best is not None:
            found = best
        frontier = nxt_frontier
    if found is None:
        raise RuntimeError("closed_ep56: no rotation sequence found")
    _, F, hist = found
    val, nb = valence_list(nv, F)
    v5, v6 = val.index(5), val.index(6)
    adjacent = v6 in nb[v5]

    # positions: relax on the unit sphere (damped neighbour averaging, re-centred)
    P = [normalize(p) for p in V0]
    for _ in range(60):
        Q = []
        for v in range(nv):
            m = [sum(P[w][i] for w in nb[v]) / len(nb[v]) for i in range(3)]
            Q.append(tuple(0.5 * P[v][i] + 0.5 * m[i] for i in range(3)))
        c = [sum(q[i] for q in Q) / nv for i in range(3)]
        P = [normalize(tuple(q[i] - c[i] for i in range(3))) for q in Q]
    P = [tuple(round(x, 9) for x in p) for p in P]

    # non-uniform intervals on a few strips
    topo = Topo(nv, F)
    strip_of = topo.strips()
    tags, used = [], set()
    wanted = [(v6, 2.0), (v5, 0.5)]
    for (v, d) in wanted:
        for w in sorted(nb[v]):
            s = strip_of[ekey(v, w)]
            if s not in used:
                used.add(s)
                tags.append((v, w, d))
                break
    for e in sorted(strip_of):  # one more strip, away from the EPs if possible
        if strip_of[e] not in used and v5 not in e and v6 not in e:
            used.add(strip_of[e])
            tags.append((e[0], e[1], 3.0))
            break
    nval3 = val.count(3)

    def rule(Vv, vl, bnd):
        c = Counter(vl)
        errs = []
        if c[5] < 1 or c[6] < 1:
            errs.append("need a valence-5 and a valence-6 vertex")
        if min(vl) < 3:
            errs.append("vertex of valence < 3")
        return errs

    header = [
        "closed_ep56.obj: closed genus-0 all-quad mesh, vertices on the unit sphere",
        "%d vertices, %d quads. Extraordinary points: valence 6 at vertex %d, valence 5 at vertex %d"
        % (nv, len(F), v6, v5),
        "(%s), and %d of valence 3 (unavoidable: sum over vertices of (4 - valence) = 8 on a"
        % ("adjacent" if adjacent else "not adjacent", nval3),
        "closed genus-0 quad mesh, so one valence-5 and one valence-6 vertex force 11 valence-3)."
        " 0-based indices.",
        "Construction: cube split once (Catmull-Clark topology, 24 quads), then %d edge rotations"
        % len(hist),
        "(edge shared by two quads re-connected inside their hexagon): %s;" %
        ", ".join("%d-%d" % (a, b) for a, b, _ in hist),
        "positions relaxed on the sphere by damped neighbour averaging.",
        "Knot intervals (one tag per strip, other strips 1): %s" %
        ", ".join("strip of edge %d-%d = %s" % (i, j, fmt(d)) for i, j, d in tags),
    ]
    return dict(name="closed_ep56.obj", verts=P, faces=F, tags=tags, closed=True, planar=False,
                euler=2, valence_rule=rule, outward=lambda p: p, header=header)


# ----------------------------------------------------------------------------------------
# 5. unit square with one interior EP of valence n (quad-sector fan)


def border_point(s):
    """Point of the unit square's border at arc length s in [0, 4), CCW from (0,0)."""
    s = s % 4.0
    if s <= 1:
        return (s, 0.0, 0.0)
    if s <= 2:
        return (1.0, s - 1, 0.0)
    if s <= 3:
        return (3 - s, 1.0, 0.0)
    return (0.0, 4 - s, 0.0)


def square_layout(n):
    """Arc-length positions of the sector outer corners B_i and spoke ends P_i.

    Sector i is the quadrilateral (centre, P_i, B_i, P_{i+1}); its outer sides P_i-B_i and
    B_i-P_{i+1} lie on the border, so the fan covers the square exactly.  Every B_i is a
    vertex with a single face (valence 2); every square corner must be a B_i or a P_i.
    """
    if n == 3:
        bs = [0.0, 1.0, 2.0]  # corner (0,1) becomes a spoke end (2 faces)
    else:
        mids = {5: [0.5], 6: [0.5, 2.5], 7: [0.5, 1.5, 2.5], 8: [0.5, 1.5, 2.5, 3.5]}.get(n, [])
        bs = sorted([0.0, 1.0, 2.0, 3.0] + mids)
    assert len(bs) == n
    ps = []
    for i in range(n):
        s0 = bs[i - 1] if i > 0 else bs[-1] - 4.0
        ps.append(0.5 * (s0 + bs[i]) % 4.0)
    # order: P_0 < B_0 < P_1 < B_1 ...  with P_i just before B_i
    return ps, bs


def make_square(n, k=2, nonuniform=None, clamped=False):
    ps, bs = square_layout(n)
    C = (0.5, 0.5, 0.0)
    P = [border_point(s) for s in ps]
    B = [border_point(s) for s in bs]
    V = [C]
    spoke = []  # spoke[i][t], t = 0..k, from C to P_i
    for i in range(n):
        row = [0]
        for t in range(1, k + 1):
            u = t / k
            V.append(tuple((1 - u) * C[c] + u * P[i][c] for c in range(3)))
            row.append(len(V) - 1)
        spoke.append(row)
    F = []
    for i in range(n):
        c0, p0, b0, p1 = C, P[i], B[i], P[(i + 1) % n]
        own = {}

        def vid(a, b):
            if b == 0:
                return spoke[i][a]
            if a == 0:
                return spoke[(i + 1) % n][b]
            if (a, b) not in own:
                u, v = a / k, b / k
                V.append(tuple((1 - u) * (1 - v) * c0[c] + u * (1 - v) * p0[c] + u * v * b0[c] +
                               (1 - u) * v * p1[c] for c in range(3)))
                own[(a, b)] = len(V) - 1
            return own[(a, b)]

        for b in range(k):
            for a in range(k):
                F.append((vid(a, b), vid(a + 1, b), vid(a + 1, b + 1), vid(a, b + 1)))
    tags = []
    if nonuniform is not None:
        tags = [(0, spoke[0][1], float(nonuniform))]
    if clamped:
        # Interval 0 on the strips that cross the outermost ring of faces: the strip of the outer
        # spoke segment spoke[i][k-1]-spoke[i][k] runs from the border through sector i's faces
        # (k-1, *) and sector i-1's faces (*, k-1) back to the border; these n strips hold every
        # edge from a boundary vertex into the mesh.  None of them reaches the EP (k >= 2).
        assert k >= 2
        tags += [(spoke[i][k - 1], spoke[i][k], 0.0) for i in range(n)]

    corners = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]

    def rule(Vv, val, bnd):
        errs = []
        ep = [v for v in range(len(Vv)) if v not in bnd and val[v] != 4]
        if n != 4:
            if ep != [0] or val[0] != n:
                errs.append("interior EPs %s, expected only vertex 0 of valence %d" % (ep, n))
        elif ep:
            errs.append("interior EPs in regular grid: %s" % ep)
        if (Vv[0][0], Vv[0][1]) != (0.5, 0.5):
            errs.append("EP not at the centre")
        allowed2 = set((round(b[0], 12), round(b[1], 12)) for b in B)  # single-face vertices
        for v in bnd:
            x, y = Vv[v][0], Vv[v][1]
            on = min(abs(x), abs(y), abs(1 - x), abs(1 - y)) < 1e-15
            if not on:
                errs.append("boundary vertex %d not on the border" % v)
            key = (round(x, 12), round(y, 12))
            if (x, y) in corners and val[v] != 2 and not (n == 3 and (x, y) == (0.0, 1.0)):
                errs.append("corner vertex %d has valence %d" % (v, val[v]))
            if val[v] == 2 and key not in allowed2:
                errs.append("unexpected valence-2 boundary vertex %d" % v)
            if val[v] not in (2, 3):
                errs.append("boundary vertex %d has valence %d" % (v, val[v]))
        for c in corners:
            if not any((Vv[v][0], Vv[v][1]) == c for v in bnd):
                errs.append("square corner %s missing" % (c,))
        if clamped:  # every edge into the mesh from the border is in a zero strip, no EP spoke is
            topo = Topo(len(Vv), F)
            strip_of = topo.strips()
            zero = set(strip_of[ekey(i, j)] for (i, j, d) in tags if d == 0)
            for e, s in strip_of.items():
                into = (e[0] in bnd) != (e[1] in bnd)
                if into and s not in zero:
                    errs.append("edge %s into the mesh from the border has interval 1" % (e,))
                if 0 in e and s in zero:
                    errs.append("EP spoke %s has interval 0" % (e,))
        return errs

    nv = len(V)
    if nonuniform is None:
        name = "square_val%d.obj" % n
    else:
        name = "square_val%d_nonuniform.obj" % n
    if clamped:
        name = name.replace(".obj", "_clamped.obj")
    mid2 = [b for b in B if (b[0], b[1]) not in corners]
    header = [
        "%s: open planar mesh covering the unit square [0,1]^2 (z = 0), normals +z" % name,
    ]
    if n == 4:
        header += ["regular %d x %d quad grid (the valence-4 reference of the EP series);" %
                   (2 * k, 2 * k),
                   "built like the others as a fan of 4 sectors of %d x %d quads around (0.5,0.5)"
                   % (k, k)]
    else:
        header += [
            "one interior extraordinary point of valence %d at vertex 0 = (0.5, 0.5);" % n,
            "all other interior vertices valence 4. Built as a fan of %d quad sectors, each %d x %d"
            % (n, k, k),
            "quads: sector i = (centre, P_i, B_i, P_(i+1)), spokes centre-P_i, P_i and B_i on the"
            " border.",
        ]
    header += ["%d vertices, %d quads. Boundary: valence 3 (2 faces) except single-face"
               " vertices (valence 2)" % (nv, len(F)),
               "at the square corners%s%s." % (" (0,0), (1,0), (1,1)" if n == 3 else "",
                   "" if not mid2 else " and, unavoidably, at %d mid-side point(s) %s" %
                   (len(mid2), ", ".join("(%s,%s)" % (fmt(b[0]), fmt(b[1])) for b in mid2)))]
    if n == 3:
        header += ["The corner (0,1) is a spoke end: 2 faces there, valence 3 (unavoidable)."]
    if n != 4:
        header += [
            "(For a quad disk, sum_interior(4 - val) + sum_boundary(3 - val) = 4, so an interior EP of"
            " valence n",
            " needs boundary vertices with sum(3 - val) = n, while 4 corners of valence 2 give 4.)"]
    if clamped:
        header += [
            "Clamped (open knot vector) boundary: interval 0 on the %d strips crossing the outermost"
            " ring of faces" % n,
            "(one tag each, on the outer spoke segments); with the mirrored phantom the boundary then"
            " carries a",
            "triple knot: boundary vertices interpolated, the clamped cubic B-spline basis there, no"
            " natural end",
            "condition. The ring faces have zero parameter area. Same vertices and faces as %s."
            % name.replace("_clamped", ""),
            "Other knot intervals: all 1."]
    elif nonuniform is None:
        header += ["Knot intervals: all 1 (no tags)."]
    else:
        header += [
            "Knot intervals: the strip through the EP containing spoke edge 0-%d (centre towards"
            " (%s,%s))" % (spoke[0][1], fmt(P[0][0]), fmt(P[0][1])),
            "carries %s (tag on that edge: its 2 x %d quads on both sides of the spoke); all others 1."
            % (fmt(nonuniform), k)]
    return dict(name=name, verts=V, faces=F, tags=tags, closed=False, planar=True, euler=1,
                boundary_loops=1, area=1.0, valence_rule=rule, header=header)


# ----------------------------------------------------------------------------------------
# 6. mixed quads / pentagon / triangle


def make_nonquad():
    V = [(0, 0, 0), (1, 0, 0), (2, 0, 0), (3, 0, 0),
         (0, 1, 0), (1, 1, 0), (2, 1, 0), (3, 1, 0),
         (0, 2, 0), (1, 2, 0), (2, 2, 0), (1.5, 2.5, 0)]
    V = [tuple(float(c) for c in p) for p in V]
    F = [(0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6),
         (4, 5, 9, 8),
         (5, 6, 10, 11, 9),  # pentagon
         (6, 7, 10)]  # triangle
    header = [
        "nonquad.obj: small open planar mesh (z = 0, normals +z), 12 vertices, 6 faces:",
        "4 quads, 1 pentagon (f 6 7 11 12 10) and 1 triangle (f 7 8 11); all faces",
        "counter-clockwise, manifold, one boundary loop. Knot intervals: all 1 (no tags).",
    ]

    def rule(Vv, val, bnd):
        return ["vertex %d valence %d < 2" % (v, val[v]) for v in range(len(Vv)) if val[v] < 2]

    return dict(name="nonquad.obj", verts=V, faces=F, tags=[], closed=False, planar=True,
                euler=1, boundary_loops=1, valence_rule=rule, header=header)


# ----------------------------------------------------------------------------------------
# 7. open 6 x 5 grid


def make_grid_open():
    nx, ny = 6, 5
    dx = [1.0, 2.0, 0.5, 1.5, 3.0, 1.0]
    dy = [0.5, 1.0, 2.0, 1.0, 3.0]

    def idx(i, j):
        return j * (nx + 1) + i

    V = [(float(i), float(j), 0.0) for j in range(ny + 1) for i in range(nx + 1)]
    F = [(idx(i, j), idx(i + 1, j), idx(i + 1, j + 1), idx(i, j + 1))
         for j in range(ny) for i in range(nx)]
    tags = [(idx(i, 0), idx(i + 1, 0), dx[i]) for i in range(nx)]
    tags += [(idx(0, j), idx(0, j + 1), dy[j]) for j in range(ny)]

    def rule(Vv, val, bnd):
        errs = []
        for v in range(len(Vv)):
            x, y = Vv[v][0], Vv[v][1]
            cx, cy = x in (0, nx), y in (0, ny)
            want = 2 if (cx and cy) else 3 if (cx or cy) else 4
            if val[v] != want:
                errs.append("vertex %d valence %d, expected %d" % (v, val[v], want))
        return errs

    header = [
        "grid_open_6x5.obj: open planar %d x %d quad grid over [0,%d]x[0,%d] (z = 0, normals +z),"
        % (nx, ny, nx, ny),
        "vertex (i,j) = (i, j, 0) has index j*%d + i (0-based); no extraordinary points." % (nx + 1),
        "Knot intervals, one tag per strip: x-edges (i,j)-(i+1,j), all j, carry dx[i],",
        "  dx = [%s];" % ", ".join(fmt(d) for d in dx),
        "y-edges (i,j)-(i,j+1), all i, carry dy[j],  dy = [%s]." % ", ".join(fmt(d) for d in dy),
    ]
    return dict(name="grid_open_6x5.obj", verts=V, faces=F, tags=tags, closed=False,
                planar=True, euler=1, boundary_loops=1, area=float(nx * ny), valence_rule=rule,
                header=header)


# ----------------------------------------------------------------------------------------


def read_obj(path):
    V, F, T = [], [], []
    with open(path) as fh:
        for line in fh:
            w = line.split()
            if not w or w[0].startswith("#"):
                continue
            if w[0] == "v":
                V.append(tuple(float(x) for x in w[1:4]))
            elif w[0] == "f":
                F.append(tuple(int(x.split("/")[0]) - 1 for x in w[1:]))
            elif w[0] == "t" and w[1] == "interval" and w[2] == "2/1/0":
                T.append((int(w[3]), int(w[4]), float(w[5])))
            elif w[0] == "vt":
                continue  # texture coordinates: checked by hnuss's own reader (tests/test_face_varying.cpp)
            else:
                raise ValueError("unexpected line in %s: %s" % (path, line))
    return V, F, T


def all_meshes():
    ms = [make_torus(), make_cube(False), make_cube(True), make_cube_uv(), make_closed_ep56()]
    ms += [make_square(n) for n in (3, 4, 5, 6, 7, 8)]
    ms += [make_square(5, nonuniform=10), make_square(6, nonuniform=10),
           make_square(7, nonuniform=7)]
    ms += [make_square(n, clamped=True) for n in (3, 4, 5, 6, 7, 8)]
    ms += [make_nonquad(), make_grid_open()]
    return ms


def main(argv):
    outdir = argv[1] if len(argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    failed = 0
    for m in all_meshes():
        errs = verify(m)
        if errs:
            failed += 1
            print("    FAILED, not written:")
            for e in errs:
                print("      - " + e)
        else:
            path = write_obj(m, outdir)
            back = read_obj(path)  # round trip: what was written is what was verified
            if (len(back[0]) != len(m["verts"]) or back[1] != [tuple(f) for f in m["faces"]] or
                    back[2] != [(i, j, float(d)) for i, j, d in m["tags"]] or
                    max(abs(a - b) for p, q in zip(back[0], m["verts"]) for a, b in zip(p, q))
                    > 1e-9):
                print("    FAILED: file does not read back as verified")
                failed += 1
                continue
            print("    ok -> %s" % os.path.relpath(path))
    if failed:
        print("%d mesh(es) failed verification" % failed)
        return 1
    print("all meshes verified and written")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
