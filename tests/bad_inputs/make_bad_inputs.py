#!/usr/bin/env python3
"""Write the bad-input catalogue of tests/bad_inputs/: one small file per kind of bad input.

Usage:  python3 make_bad_inputs.py [OUTDIR]      (default: the directory of this script)

What each file must give (exit status and words of the one-line message, for `hnuss info` and
`hnuss refine --level 2`) is in expected.txt, checked by tests/test_bad_inputs.cpp; edit both
together. The output is deterministic (the garbage bytes come from a fixed linear congruential
generator). Standard library only.
"""

import math
import os
import sys

OUT = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))

FILES = {}


def text(name, body):
    FILES[name] = body.encode("ascii")


def grid(nx, ny, z=None):
    """v and f lines of an open nx x ny quad grid (1-based faces), counter-clockwise from +z."""
    lines = []
    for j in range(ny + 1):
        for i in range(nx + 1):
            lines.append("v %g %g %g" % (i, j, 0 if z is None else z(i, j)))
    for j in range(ny):
        for i in range(nx):
            a = j * (nx + 1) + i + 1
            lines.append("f %d %d %d %d" % (a, a + 1, a + nx + 2, a + nx + 1))
    return lines


def fan(n):
    """A disk of n quads around vertex 1 (interior, valence n): quad (c, P_i, B_i, P_i+1)."""
    lines = ["v 0 0 0"]
    for i in range(n):
        a = 2 * math.pi * i / n
        lines.append("v %.6f %.6f 0" % (math.cos(a), math.sin(a)))
    for i in range(n):
        a = 2 * math.pi * (i + 0.5) / n
        lines.append("v %.6f %.6f 0" % (1.3 * math.cos(a), 1.3 * math.sin(a)))
    for i in range(n):
        p, b, q = 2 + i, 2 + n + i, 2 + (i + 1) % n
        lines.append("f 1 %d %d %d" % (p, b, q))
    return lines


def join(lines):
    return "\n".join(lines) + "\n"


SQUARE = ["v 0 0 0", "v 1 0 0", "v 1 1 0", "v 0 1 0"]

# --- syntax: numbers ----------------------------------------------------------------------
text("malformed_number.obj", "# a coordinate that is not a number\n" + join(SQUARE[:1] + ["v 1 abc 0"] + SQUARE[2:] + ["f 1 2 3 4"]))
text("malformed_integer.obj", join(SQUARE + ["f 1 2 3x 4"]))
text("number_out_of_range.obj", join(["v 1e999 0 0"] + SQUARE[1:] + ["f 1 2 3 4"]))
text("nan_coordinate.obj", join(SQUARE[:2] + ["v nan 1 0"] + SQUARE[3:] + ["f 1 2 3 4"]))
text("infinite_coordinate.obj", join(SQUARE[:3] + ["v 0 -inf 0", "f 1 2 3 4"]))
text("vertex_value_count.obj", join(SQUARE[:1] + ["v 1 0"] + SQUARE[2:] + ["f 1 2 3 4"]))
text("bad_weight.obj", join(SQUARE[:3] + ["v 0 1 0 -2", "f 1 2 3 4"]))
text("zero_weight.obj", join(SQUARE[:3] + ["v 0 1 0 0", "f 1 2 3 4"]))
text("rational_overflow.obj", "# w x = 1e310: finite numbers whose homogeneous product is not\n" + join(["v 1e10 0 0 1e300"] + SQUARE[1:] + ["f 1 2 3 4"]))

# --- syntax: indices ----------------------------------------------------------------------
text("missing_vertex.obj", "# the face names a fifth vertex that the file never defines\n" + join(SQUARE + ["f 1 2 3 5"]))
text("vertex_after_face.obj", join(SQUARE[:3] + ["f 1 2 3 4", SQUARE[3]]))
text("index_zero.obj", join(SQUARE + ["f 0 1 2 3"]))
text("relative_index_out_of_range.obj", join(SQUARE + ["f -1 -2 -3 -9"]))
text("index_overflow.obj", join(SQUARE + ["f 1 2 3 99999999999"]))
text("malformed_face_corner.obj", join(SQUARE + ["f 1/ 2 3 4"]))
text("two_vertex_face.obj", join(SQUARE + ["f 1 2 3 4", "f 1 2"]))
text("unknown_statement.obj", join(SQUARE + ["l 1 2", "f 1 2 3 4"]))

# --- syntax: tags -------------------------------------------------------------------------
text("unsupported_tag.obj", join(SQUARE + ["f 1 2 3 4", "t edgeweight 1/0/0 0"]))
text("bad_tag_counts.obj", join(SQUARE + ["f 1 2 3 4", "t interval 1/1/0 0 2"]))
text("tag_counts_extra_part.obj", join(SQUARE + ["f 1 2 3 4", "t interval 2/1/0/garbage 0 1 1"]))
text("tag_same_vertex.obj", join(SQUARE + ["f 1 2 3 4", "t interval 2/1/0 1 1 2"]))
text("tag_vertex_out_of_range.obj", join(SQUARE + ["f 1 2 3 4", "t interval 2/1/0 0 9 2"]))
text("tag_not_an_edge.obj", join(SQUARE + ["f 1 2 3 4", "t interval 2/1/0 0 2 2"]))

# --- OpenSubdiv's boundary mode: 0 none, 1 edge and corner, 2 edge only -----------------------
text("boundary_mode_out_of_range.obj", join(SQUARE + ["f 1 2 3 4", "t interpolateboundary 1/0/0 3"]))
text("boundary_mode_bad_counts.obj", join(SQUARE + ["f 1 2 3 4", "t interpolateboundary 0/0/0"]))
text("boundary_mode_conflict.obj",
     join(SQUARE + ["f 1 2 3 4", "t interpolateboundary 1/0/0 1", "t interpolateboundary 1/0/0 2"]))
text("boundary_mode_edge_and_corner.obj", join(grid(2, 2) + ["t interpolateboundary 1/0/0 1"]))
text("boundary_mode_none_open.obj", join(grid(2, 2) + ["t interpolateboundary 1/0/0 0"]))
text("boundary_mode_edge_only_corner.obj", join(grid(2, 2) + ["t interpolateboundary 1/0/0 2"]))
text("boundary_mode_edge_only_triangles.obj",
     join(["v 0 0 0", "v 1 0 0", "v 1 1 0", "v 0 1 0", "f 1 2 3", "f 1 3 4", "t interpolateboundary 1/0/0 2"]))

# --- holes (t hole N/0/0 f...) -------------------------------------------------------------------
text("hole_out_of_range.obj", join(grid(2, 2) + ["t hole 1/0/0 4"]))
text("hole_negative.obj", join(grid(2, 2) + ["t hole 1/0/0 -1"]))
text("hole_bad_counts.obj", join(grid(2, 2) + ["t hole 2/0/0 1"]))
text("hole_tagged.obj", join(grid(2, 2) + ["t hole 1/0/0 0"]))

# --- corners (t corner N/1/0 v... s) ---------------------------------------------------------------
text("corner_bad_counts.obj", join(grid(2, 2) + ["t corner 1/2/0 4 1 2"]))
text("corner_out_of_range.obj", join(grid(2, 2) + ["t corner 1/1/0 9 1"]))
text("corner_infinite_inside.obj", join(grid(2, 2) + ["t corner 1/1/0 4 10"]))
text("corner_semisharp.obj", join(grid(2, 2) + ["t corner 1/1/0 4 1.5"]))
# Triangles: the NURSS step uses one level of the tag; what is left at an EP (vertex 0: three faces
# on the boundary) has no rule yet.
fan3 = ["v 0 0 0", "v 1 0 0", "v 1 1 0", "v 0.5 1.2 0", "v 0 1 0", "f 1 2 3", "f 1 3 4", "f 1 4 5"]
text("corner_on_triangles.obj", join(fan3 + ["t corner 1/1/0 0 2"]))
text("crease_on_triangles.obj", join(fan3 + ["t crease 2/1/0 0 2 3"]))

# --- creases (t crease N/1/0 v... s) ---------------------------------------------------------------
text("crease_no_edge.obj", join(grid(2, 2) + ["t crease 2/1/0 0 4 1"]))
text("crease_bad_counts.obj", join(grid(2, 2) + ["t crease 3/3/0 1 4 7 1 1 1"]))
text("crease_infinite.obj", join(grid(2, 2) + ["t crease 3/1/0 1 4 7 10"]))
text("crease_infinite_dart.obj", join(grid(2, 2) + ["t crease 2/1/0 1 4 10"]))
text("crease_semisharp.obj", join(grid(2, 2) + ["t crease 3/1/0 1 4 7 2.5"]))

# --- intervals ----------------------------------------------------------------------------
text("negative_interval.obj", join(grid(2, 2) + ["t interval 2/1/0 0 1 -0.5"]))
text("nan_interval.obj", join(grid(2, 2) + ["t interval 2/1/0 0 1 nan"]))
text("infinite_interval.obj", join(grid(2, 2) + ["t interval 2/1/0 0 1 inf"]))
text("huge_interval.obj", join(grid(2, 2) + ["t interval 2/1/0 0 1 1e400"]))
text("huge_finite_interval.obj", "# finite, but products of such intervals overflow: outside [1e-30, 1e30]\n" + join(grid(3, 3) + ["t interval 2/1/0 1 2 1e300"]))
text("tiny_interval.obj", "# positive, but below 1e-30 (products underflow)\n" + join(grid(3, 3) + ["t interval 2/1/0 1 2 1e-40"]))
text("extreme_interval_ratio.obj", "# 1e20 next to the default 1: within range, accepted (limit included)\n" + join(grid(3, 3) + ["t interval 2/1/0 1 2 1e20"]))
text("malformed_interval.obj", join(grid(2, 2) + ["t interval 2/1/0 0 1 2,5"]))
text("conflicting_intervals.obj", "# edges 0-1 and 6-7 are opposite edges of one strip (x from 0 to 1)\n" + join(grid(2, 2) + ["t interval 2/1/0 0 1 2", "t interval 2/1/0 6 7 3"]))
text("zero_spoke_at_ep.obj", "# valence-5 EP (vertex 0) with a zero interval on spoke 0-1\n" + join(fan(5) + ["t interval 2/1/0 0 1 0"]))
# Knots of multiplicity 5 (the control points between them have identically zero basis functions):
# four zero strips in a row inside (x = 1..5 of a 7 x 2 grid; vertex i of row 0 is i), and two
# zero strips at an open boundary (the mirrored phantom repeats them). Three inside, or one at the
# boundary (a clamped end), are fine: zero_strips_allowed.obj.
text("knot_multiplicity5.obj", "# four zero strips in a row: a knot of multiplicity 5\n" + join(grid(7, 2) + ["t interval 2/1/0 %d %d 0" % (i, i + 1) for i in range(1, 5)]))
text("knot_multiplicity5_boundary.obj", "# two zero strips at the open boundary x = 0: with the mirrored phantom a knot of multiplicity 5\n" + join(grid(5, 2) + ["t interval 2/1/0 0 1 0", "t interval 2/1/0 1 2 0"]))
text("zero_strips_allowed.obj", "# three zero strips in a row inside, one at each open boundary of the other direction: multiplicity 4 and clamped ends\n" + join(grid(7, 6) + ["t interval 2/1/0 %d %d 0" % (i, i + 1) for i in range(2, 5)] + ["t interval 2/1/0 0 8 0", "t interval 2/1/0 40 48 0"]))
text("nonquad_zero_interval.obj", join(["v 0 0 0", "v 1 0 0", "v 0.5 1 0", "v 1.5 1 0", "f 1 2 3", "f 2 4 3", "t interval 2/1/0 0 1 0"]))

# --- topology -----------------------------------------------------------------------------
text("non_manifold_edge.obj", "# three quads on edge 0-1\n" + join(SQUARE + ["v 0 -1 0", "v 1 -1 0", "v 0 0 1", "v 1 0 1", "f 1 2 3 4", "f 2 1 5 6", "f 1 2 8 7"]))
text("duplicate_face.obj", join(SQUARE + ["f 1 2 3 4", "f 1 2 3 4"]))
text("non_manifold_vertex.obj", "# two quads touching at vertex 0 only (bow tie)\n" + join(SQUARE + ["v -1 0 0", "v -1 -1 0", "v 0 -1 0", "f 1 2 3 4", "f 1 5 6 7"]))
flipped = grid(2, 1)
flipped[-1] = "f 2 5 6 3"  # the second quad reversed
text("flipped_face.obj", "# the second quad has the opposite orientation\n" + join(flipped))
text("degenerate_face.obj", join(SQUARE + ["f 1 2 2 3"]))
text("unused_vertex.obj", join(SQUARE + ["v 5 5 5", "f 1 2 3 4"]))
text("empty.obj", "")
text("comment_only.obj", "# no vertices, no faces\n\n")
text("vertices_only.obj", join(SQUARE))
text("boundary_ep.obj", "# three quads around vertex 0 on the boundary: boundary valence 4\n" + join(["v 0 0 0", "v 1 0 0", "v 1 1 0", "v 0 1 0", "v -1 1 0", "v -1 0 0", "v -1 -1 0", "v 0 -1 0", "f 1 2 3 4", "f 1 4 5 6", "f 1 6 7 8"]))
text("enormous_valence.obj", "# vertex 0 has valence 100 (a fan of 100 quads)\n" + join(fan(100)))
polygon = ["v %.6f %.6f 0" % (math.cos(2 * math.pi * i / 100), math.sin(2 * math.pi * i / 100)) for i in range(100)]
text("huge_face.obj", "# one face with 100 corners\n" + join(polygon + ["f " + " ".join(str(i + 1) for i in range(100))]))

# --- geometry (accepted) ------------------------------------------------------------------
# Old Mac line endings (a lone CR): read like LF.
text("cr_line_endings.obj", "\r".join(SQUARE + ["f 1 2 3 4", "t interval 2/1/0 0 1 2"]) + "\r")
# The centre quad of a 3 x 3 grid collapsed to a point: zero area is geometry, not topology.
text("zero_area_face.obj", "# the centre quad's four corners coincide\n" + join(grid(3, 3, z=None)).replace("v 1 1 0\nv 2 1 0", "v 1.5 1.5 0\nv 1.5 1.5 0").replace("v 1 2 0\nv 2 2 0", "v 1.5 1.5 0\nv 1.5 1.5 0"))

# --- truncated files ----------------------------------------------------------------------
text("truncated_face.obj", join(SQUARE) + "f 1 2")
text("truncated_vertex.obj", join(SQUARE[:3]) + "v 0 1")
text("truncated_tag.obj", join(SQUARE + ["f 1 2 3 4"]) + "t interval 2/1/0 0 1")
text("truncated_continuation.obj", join(SQUARE) + "f 1 2 \\\n")
# What hnuss refine writes (count line first, end line last) cut after its first tag: without the
# end line the missing strips would read back as interval 1.
GRID2 = grid(2, 1)
text("refined_cut_short.obj", "# hnuss: 6 vertices, 2 faces, 7 interval tags\n" + join(GRID2) + "t interval 2/1/0 0 1 0.5\n")
text("refined_count_mismatch.obj", "# hnuss: 6 vertices, 2 faces, 7 interval tags\n" + join(GRID2) + "t interval 2/1/0 0 1 0.5\n# hnuss: end\n")

# --- binary -------------------------------------------------------------------------------
state = 12345
garbage = bytearray()
for _ in range(1024):
    state = (1103515245 * state + 12345) % (1 << 31)
    garbage.append((state >> 16) & 0xFF)
FILES["binary_garbage.bin"] = bytes(garbage)
FILES["nul_bytes.obj"] = b"v 0 0 0\nv 1 0\x00 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"
FILES["utf16.obj"] = "\ufeffv 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\n".encode("utf-16-le")
FILES["gzip.obj.gz"] = bytes([0x1F, 0x8B, 0x08, 0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x03]) + bytes(garbage[:64])

for name, data in sorted(FILES.items()):
    with open(os.path.join(OUT, name), "wb") as f:
        f.write(data)
print("wrote %d files to %s" % (len(FILES), OUT))
