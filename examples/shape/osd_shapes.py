#!/usr/bin/env python3
"""How many of OpenSubdiv's regression shapes hnuss takes, and why it refuses the others.

Usage:
  osd_shapes.py HNUSS OPENSUBDIV_SOURCE_DIR [--keep DIR]
  osd_shapes.py HNUSS --fetch [--keep DIR]     (apt-get source opensubdiv into a temporary folder;
                                               needs a deb-src line for Debian's main)

For each shape of regression/shapes/all.h (an OBJ text in a C++ string), runs
`HNUSS refine SHAPE.obj --level 2` and, where that works, `HNUSS limit SHAPE.obj --tess 2`, and
prints the counts and the refusals grouped by message (numbers replaced by N). docs/shape.md has
the figures of the last run. Standard library only; the shapes are not kept unless --keep.
"""

import collections
import os
import re
import subprocess
import sys
import tempfile

ESCAPES = {'n': '\n', 't': '\t', 'r': '\r', '"': '"', '\\': '\\', "'": "'", '0': '\0'}


def obj_text(header):
    """The OBJ text of one shapes/*.h: its string literals, concatenated and unescaped."""
    body = "\n".join(l for l in header.splitlines() if not l.lstrip().startswith("//"))
    start = re.search(r'static[^=]*=', body)
    if not start:
        raise ValueError("no 'static ... =' definition")
    rest, pos, pieces = body[start.end():], 0, []
    literal = re.compile(r'\s*"((?:[^"\\\n]|\\.)*)"')
    glue = re.compile(r'\s*(std::string\s*\(|\)|\+)')  # some shapes split the text in pieces
    while True:
        m = literal.match(rest, pos) or glue.match(rest, pos)
        if not m:
            break
        if m.re is literal:
            pieces.append(m.group(1))
        pos = m.end()
    if not rest[pos:].lstrip().startswith(';'):
        raise ValueError("unexpected text after the string")
    return re.sub(r'\\(.)', lambda e: ESCAPES[e.group(1)], "".join(pieces))


def shape_names(shapes_dir):
    with open(os.path.join(shapes_dir, "all.h")) as f:
        return re.findall(r'#include\s+"(\w+)\.h"', f.read())


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    errors = [l for l in r.stderr.splitlines() if l.strip() and not l.startswith("hnuss: warning:")]
    return r.returncode, (errors or [""])[0]


def normalized(message, name):
    m = re.sub(r'^hnuss:\s*', '', message)
    m = re.sub(re.escape(name) + r'\.obj(:\d+)?:?\s*', '', m)
    m = re.sub(r'\(sharpness [0-9.]+\)', '(sharpness S)', m)
    return re.sub(r'\b(vertex|face|edge) \d+(-\d+)?', lambda x: x.group(1) + ' N' + ('-N' if x.group(2) else ''), m)


def study(hnuss, source_dir, work):
    shapes_dir = os.path.join(source_dir, "regression", "shapes")
    names = shape_names(shapes_dir)
    refused = collections.defaultdict(list)
    accepted, limited = [], []
    for name in names:
        path = os.path.join(work, name + ".obj")
        with open(os.path.join(shapes_dir, name + ".h"), encoding="utf-8", errors="surrogateescape") as f:
            text = obj_text(f.read())
        with open(path, "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write(text)
        rc, message = run([hnuss, "refine", path, "--level", "2", "-o", os.path.join(work, "out.obj")])
        if rc != 0:
            refused[normalized(message, name)].append(name)
            continue
        accepted.append(name)
        rc, message = run([hnuss, "limit", path, "--tess", "2", "-o", os.path.join(work, "out.obj")])
        if rc == 0:
            limited.append(name)
        else:
            print("limit refused %s: %s" % (name, message))
    print("%d shapes: refine --level 2 accepts %d, limit --tess 2 evaluates %d of those"
          % (len(names), len(accepted), len(limited)))
    for message, who in sorted(refused.items(), key=lambda kv: -len(kv[1])):
        print("  %3d  %s\n       [%s]" % (len(who), message, ", ".join(who)))


def main(argv):
    if len(argv) < 3:
        sys.exit(__doc__)
    hnuss, keep = argv[1], None
    if "--keep" in argv:
        keep = argv[argv.index("--keep") + 1]
        os.makedirs(keep, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        source = argv[2]
        if source == "--fetch":
            subprocess.run(["apt-get", "source", "-qq", "opensubdiv"], cwd=tmp, check=True)
            source = next(os.path.join(tmp, d) for d in os.listdir(tmp)
                          if d.startswith("opensubdiv-") and os.path.isdir(os.path.join(tmp, d)))
        study(hnuss, source, keep or tmp)


if __name__ == "__main__":
    main(sys.argv)
