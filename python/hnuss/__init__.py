"""hnuss: Hybrid Non-Uniform Subdivision Surfaces (Li, Wei, Zhang 2019) over numpy and scipy.

A control mesh with a knot interval on every edge becomes sparse stencil tables: refined levels
and the exact limit surface (with first and second derivatives) are linear in the control points,
so every table here is a ``scipy.sparse.csr_matrix`` whose rows are the refined vertices or the
limit locations and whose columns are the source vertices::

    import hnuss
    obj = hnuss.read_obj("examples/data/square_val5.obj")
    r = hnuss.Refiner(obj.mesh)
    r.refine_to(2)
    S = r.factorized_table(2)           # level-2 vertices from the control vertices
    level2 = S @ obj.positions
    f = hnuss.LimitStencilFactory(obj.mesh)
    L = f.create([0, 1], [0.5, 0.25], [0.5, 0.75])
    points, du = L.P @ obj.positions, L.du @ obj.positions

Errors in the input raise :class:`hnuss.Error` (a ``ValueError``) with hnuss's one-line message,
which names the problem and where (file:line, vertex, edge, face). Option names are those of the
``hnuss`` command line (``docs/scheme.md`` in the repository says what each does).
"""

from dataclasses import dataclass, field
from typing import Optional, Sequence

import numpy as np
import scipy.sparse

from ._hnuss import Error, Mesh
from . import _hnuss

__all__ = ["Error", "Mesh", "ObjFile", "Refiner", "LimitStencils", "LimitStencilFactory", "FaceVaryingRefiner",
           "Evaluator", "mesh", "read_obj", "limit_elements", "channel_corners"]


def _csr(raw):
    indptr, indices, data, shape = raw
    return scipy.sparse.csr_matrix((data, indices, indptr), shape=shape)


def _ints(a, name, ndim=1):
    a = np.ascontiguousarray(a if a is not None else np.zeros((0,) * ndim), dtype=np.int64)
    if a.ndim != ndim and a.size:
        raise ValueError(f"{name} must have {ndim} dimension(s), got shape {a.shape}")
    if a.size and (a.min() < np.iinfo(np.int32).min or a.max() > np.iinfo(np.int32).max):
        raise ValueError(f"{name}: values beyond 32-bit indices")
    return np.ascontiguousarray(a.reshape(-1), dtype=np.int32)


def _doubles(a, name):
    a = np.ascontiguousarray(a if a is not None else np.zeros(0), dtype=np.float64).reshape(-1)
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name}: values must be finite")
    return a


def mesh(face_counts, face_indices, num_vertices=None, intervals=None, corners=None, creases=None,
         holes=None) -> Mesh:
    """A control mesh from arrays.

    face_counts: (F,) corners per face; face_indices: (sum of counts,) 0-based vertex indices,
    counter-clockwise. num_vertices: defaults to max index + 1. intervals: ((a, b), value) pairs
    as ``(edges (K, 2), values (K,))``: a knot interval on edge a-b, carried along its strip
    (untagged strips get 1). corners: ``(vertices (K,), sharpness (K,))``; creases:
    ``(edges (K, 2), sharpness (K,))`` (OpenSubdiv's meaning; 10 is infinite). holes: faces that
    are not part of the limit.
    """
    counts = _ints(face_counts, "face_counts")
    indices = _ints(face_indices, "face_indices")
    if num_vertices is None:
        num_vertices = int(indices.max()) + 1 if indices.size else 0
    def pairs(tag, name):
        if tag is None:
            return _ints(None, name), _doubles(None, name)
        edges, values = tag
        return _ints(np.asarray(edges).reshape(-1, 2) if np.size(edges) else None, name, 2), _doubles(values, name)
    iv_edges, iv_values = pairs(intervals, "intervals")
    cr_edges, cr_values = pairs(creases, "creases")
    if corners is None:
        co_vertices, co_values = _ints(None, "corners"), _doubles(None, "corners")
    else:
        co_vertices, co_values = _ints(corners[0], "corners"), _doubles(corners[1], "corners")
    return _hnuss.mesh_from_arrays(int(num_vertices), counts, indices, iv_edges, iv_values, co_vertices, co_values,
                                   cr_edges, cr_values, _ints(holes, "holes"))


@dataclass
class ObjFile:
    """What :func:`read_obj` returns: the mesh and the file's data."""
    mesh: Mesh
    positions: np.ndarray                 # (N, 3)
    weights: Optional[np.ndarray] = None  # (N,) if the file has rational control points
    uvs: Optional[np.ndarray] = None      # (M, 2) texture coordinates (vt)
    uv_indices: Optional[np.ndarray] = None  # one value index per face corner
    boundary: Optional[str] = None        # the file's t interpolateboundary, by name
    face_varying: Optional[str] = None    # the file's t facevaryinginterpolateboundary, by name
    warnings: Sequence[str] = field(default_factory=list)


def read_obj(path) -> ObjFile:
    """Reads an OBJ file with hnuss's tags (intervals, corners, creases, holes, boundary modes)."""
    d = _hnuss.read_obj(str(path))
    return ObjFile(**d)


class Refiner:
    """Uniform refinement of a control mesh (``far::Refiner``).

    Options: first_level ('section42' or 'section3'), alpha ('corrected' or 'printed'), boundary
    ('edge-and-corner', 'edge-only' or 'none'), memory_budget_gib (refinement whose estimated
    memory is larger is refused before it is allocated), max_vertices.
    """

    def __init__(self, mesh: Mesh, first_level="section42", alpha="corrected", boundary="edge-and-corner",
                 memory_budget_gib=8.0, max_vertices=50_000_000):
        self._r = _hnuss.Refiner(mesh, first_level, alpha, boundary, memory_budget_gib, max_vertices)

    def refine_to(self, level: int) -> None:
        """Refines up to `level` (releases the GIL while it works)."""
        self._r.refine_to(level)

    @property
    def max_level(self) -> int:
        return self._r.max_level

    def mesh(self, level: int) -> Mesh:
        """The topology and intervals of a refined level."""
        return self._r.mesh(level)

    def level_table(self, level: int) -> scipy.sparse.csr_matrix:
        """Level `level`'s vertices from level `level - 1`'s."""
        return _csr(self._r.level_table(level))

    def factorized_table(self, level: int) -> scipy.sparse.csr_matrix:
        """Level `level`'s vertices from the control vertices."""
        return _csr(self._r.factorized_table(level))

    def origins(self, level: int):
        """Where each vertex of `level` comes from: ``(kind, index)`` arrays, kind 0 a vertex
        point, 1 an edge point, 2 a face point of the mesh above it, and index that vertex, edge
        or face. The mesh above level ``hybrid_base_level + 1`` is the hybrid mesh (the first
        level's zero polygons and strips inserted at EPs), whose vertices ``hybrid_parents`` maps
        to the vertices of level ``hybrid_base_level``; every other level's is level - 1."""
        return self._r.origins(level)

    @property
    def hybrid_base_level(self) -> int:
        """0, or 1 when the control mesh has non-quad faces (level 1 is then a NURSS step)."""
        return self._r.hybrid_base_level

    @property
    def hybrid_parents(self) -> np.ndarray:
        """Per vertex of the hybrid mesh: the vertex of level ``hybrid_base_level`` it copies."""
        return self._r.hybrid_parents

    def refine_points(self, level: int, points) -> np.ndarray:
        """Refined points (any number of coordinates per vertex; rational: homogeneous)."""
        p = np.ascontiguousarray(points, dtype=np.float64)
        if p.ndim == 1:
            p = p.reshape(-1, 1)
        return self._r.refine_points(level, p)


@dataclass
class LimitStencils:
    """Limit stencils at locations: rows are the locations, columns the source vertices."""
    P: scipy.sparse.csr_matrix
    du: scipy.sparse.csr_matrix
    dv: scipy.sparse.csr_matrix
    duu: Optional[scipy.sparse.csr_matrix] = None
    duv: Optional[scipy.sparse.csr_matrix] = None
    dvv: Optional[scipy.sparse.csr_matrix] = None


def _limit_stencils(d) -> LimitStencils:
    shape, indptr, indices = d["shape"], d["indptr"], d["indices"]
    # Each matrix owns its index arrays: scipy sorts them in place on some operations.
    mat = lambda k: scipy.sparse.csr_matrix((d[k], indices.copy(), indptr.copy()), shape=shape)
    out = LimitStencils(mat("P"), mat("du"), mat("dv"))
    if "duu" in d:
        out.duu, out.duv, out.dvv = mat("duu"), mat("duv"), mat("dvv")
    return out


def _locations(faces, u, v):
    return _ints(np.atleast_1d(faces), "faces"), _doubles(np.atleast_1d(u), "u"), _doubles(np.atleast_1d(v), "v")


class LimitStencilFactory:
    """Exact limit stencils of a control mesh at (face, u, v) locations (``far::LimitStencilFactory``).

    Faces are the control quads in input order, then the NURSS quads of each non-quad face; (u, v)
    in [0, 1]^2 with (0, 0) at the face's first corner and (1, 0) at its second. Options as
    :class:`Refiner`.
    """

    def __init__(self, mesh: Mesh, first_level="section42", alpha="corrected", boundary="edge-and-corner",
                 memory_budget_gib=8.0, max_vertices=50_000_000):
        self._f = _hnuss.LimitStencilFactory(mesh, first_level, alpha, boundary, memory_budget_gib, max_vertices)

    @property
    def num_faces(self) -> int:
        return self._f.num_faces

    def create(self, faces, u, v, second_derivatives=False, source_level=0) -> LimitStencils:
        """Stencils for P, du, dv (and duu, duv, dvv) at the locations; over the vertices of
        refinement level `source_level` (0: the control vertices). Releases the GIL while it works."""
        faces, u, v = _locations(faces, u, v)
        return _limit_stencils(self._f.create(faces, u, v, bool(second_derivatives), int(source_level)))


class FaceVaryingRefiner:
    """A face-varying channel (texture coordinates with seams) refined on its own topology, with
    OpenSubdiv's interpolation options (``docs/scheme.md`` "Face-varying data").

    value_indices: one value index per face corner (the mesh's face order, as
    ``ObjFile.uv_indices``); num_values: how many values there are. face_varying: 'all'
    (bilinear, OpenSubdiv's default), 'none', 'corners-only', 'corners-plus1', 'corners-plus2' or
    'boundaries'. The tables' columns are the caller's values (any width: ``table @ uvs``).
    """

    def __init__(self, mesh: Mesh, value_indices, num_values: int, face_varying="all", name="uv",
                 first_level="section42", alpha="corrected", boundary="edge-and-corner", memory_budget_gib=8.0,
                 max_vertices=50_000_000):
        self._c = _hnuss.FaceVaryingRefiner(mesh, _ints(value_indices, "value_indices"), int(num_values), name,
                                            face_varying, first_level, alpha, boundary, memory_budget_gib,
                                            max_vertices)

    @property
    def num_values(self) -> int:
        return self._c.num_values

    @property
    def seam_edges(self) -> np.ndarray:
        """The control edges across which the values differ at an end."""
        return self._c.seam_edges

    @property
    def num_channel_vertices(self) -> int:
        """The channel's vertices at level 0: one per control vertex and run of faces between seams."""
        return self._c.num_channel_vertices

    def refine_to(self, level: int) -> None:
        self._c.refine_to(level)

    def mesh(self, level: int) -> Mesh:
        """The channel's own topology at `level` (its faces are the mesh's, corner for corner)."""
        return self._c.mesh(level)

    def level_table(self, level: int) -> scipy.sparse.csr_matrix:
        return _csr(self._c.level_table(level))

    def factorized_table(self, level: int) -> scipy.sparse.csr_matrix:
        """The channel vertices of `level` from the caller's values."""
        return _csr(self._c.factorized_table(level))

    def limit_stencils(self, faces, u, v, second_derivatives=False) -> LimitStencils:
        """The channel's limit at the mesh's locations (as LimitStencilFactory's), over the values."""
        faces, u, v = _locations(faces, u, v)
        return _limit_stencils(self._c.limit_stencils(faces, u, v, bool(second_derivatives)))


def channel_corners(refiner: Refiner, channel: FaceVaryingRefiner, level: int) -> np.ndarray:
    """Per face corner of the mesh's level `level` (face order), the channel vertex of the channel's
    level it carries: ``(channel.factorized_table(level) @ uvs)[channel_corners(...)]`` are the
    level's texture coordinates per corner. Both must be refined to `level`."""
    return _hnuss.channel_corners(refiner._r, channel._c, level)


def limit_elements(mesh: Mesh, level: int, boundary="edge-and-corner") -> dict:
    """The squares of each control quad's (u, v) on which the level-`level` limit basis is bicubic
    (for integration): a dict of arrays face, u0, v0, size, ep_corners, fine_children (bits as
    ``far::LimitElement``)."""
    return _hnuss.limit_elements(mesh, level, boundary)


class Evaluator:
    """A table prepared once for hnuss's CPU evaluators, applied to numpy point buffers.

    `table`: a ``scipy.sparse`` matrix (a refinement table: ``apply`` returns its rows times the
    points) or :class:`LimitStencils` (``apply`` returns P, du, dv, and duu, duv, dvv when it has
    them). `backend`: 'cpu' (the serial reference evaluator) or 'omp' (OpenMP threads; the same
    numbers bit for bit). ``apply`` releases the GIL. The same as ``table @ points`` up to the
    order of the sums; for tables applied every frame or to many point sets.
    """

    def __init__(self, table, backend="cpu"):
        if backend not in ("cpu", "omp"):
            raise ValueError(f"unknown backend '{backend}' (expected cpu or omp)")
        self.backend = backend
        if isinstance(table, LimitStencils):
            mats = [table.P, table.du, table.dv]
            second = table.duu is not None
            if second:
                mats += [table.duu, table.duv, table.dvv]
            mats = [scipy.sparse.csr_matrix(m) for m in mats]
            P = mats[0]
            for m in mats[1:]:
                if m.shape != P.shape or not (np.array_equal(m.indptr, P.indptr) and np.array_equal(m.indices, P.indices)):
                    raise ValueError("LimitStencils: P, du, dv (and second derivatives) must share one sparsity pattern")
            empty = np.zeros(0)
            data = [np.ascontiguousarray(m.data, dtype=np.float64) for m in mats] + [empty] * (6 - len(mats))
            self._t = _hnuss.LimitTable(np.ascontiguousarray(P.indptr, dtype=np.int64),
                                        np.ascontiguousarray(P.indices, dtype=np.int32), *data, P.shape[1])
        else:
            m = scipy.sparse.csr_matrix(table)
            self._t = _hnuss.StencilTable(np.ascontiguousarray(m.indptr, dtype=np.int64),
                                          np.ascontiguousarray(m.indices, dtype=np.int32),
                                          np.ascontiguousarray(m.data, dtype=np.float64), m.shape[1])
        self.shape = (P if isinstance(table, LimitStencils) else m).shape

    def apply(self, points):
        """The table applied to `points` (sources x coordinates, or a 1D array of one coordinate)."""
        p = np.ascontiguousarray(points, dtype=np.float64)
        flat = p.ndim == 1
        out = self._t.apply(p.reshape(-1, 1) if flat else p, self.backend)
        if isinstance(out, tuple):
            return tuple(o[:, 0] for o in out) if flat else out
        return out[:, 0] if flat else out
