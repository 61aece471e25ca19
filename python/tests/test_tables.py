"""Stencil tables as scipy.sparse matrices: shapes (rows the level's vertices or the locations,
columns the sources), affine rows (partition of unity), derivative rows summing to 0, the
per-level tables composing to the factorized one."""
import numpy as np
import pytest
import scipy.sparse

import hnuss

MESHES = ["square_val5.obj", "square_val6_nonuniform.obj", "nonquad.obj", "cube_nonuniform.obj"]


@pytest.mark.parametrize("name", MESHES)
def test_tables_are_affine_and_compose(data, name):
    obj = hnuss.read_obj(data / name)
    r = hnuss.Refiner(obj.mesh)
    r.refine_to(2)
    composed = None
    for level in (1, 2):
        T = r.level_table(level)
        assert isinstance(T, scipy.sparse.csr_matrix)
        assert T.shape == (r.mesh(level).num_vertices, r.mesh(level - 1).num_vertices)
        assert np.abs(T.sum(axis=1) - 1).max() < 1e-12
        composed = T if composed is None else T @ composed
    F = r.factorized_table(2)
    assert F.shape == (r.mesh(2).num_vertices, obj.mesh.num_vertices)
    assert np.abs((F - composed).toarray()).max() < 1e-13
    assert np.abs(F @ obj.positions - r.refine_points(2, obj.positions)).max() < 1e-13


@pytest.mark.parametrize("name", MESHES)
def test_limit_rows(data, name):
    obj = hnuss.read_obj(data / name)
    f = hnuss.LimitStencilFactory(obj.mesh)
    rng = np.random.default_rng(3)
    n = 50
    faces = rng.integers(0, f.num_faces, n)
    L = f.create(faces, rng.random(n), rng.random(n), second_derivatives=True)
    for M in (L.P, L.du, L.dv, L.duu, L.duv, L.dvv):
        assert M.shape == (n, obj.mesh.num_vertices)
    assert np.abs(L.P.sum(axis=1) - 1).max() < 1e-12
    for M in (L.du, L.dv, L.duu, L.duv, L.dvv):
        size = abs(M).sum(axis=1)
        assert (np.abs(M.sum(axis=1)) <= 1e-9 * (1 + size)).all()
    # Each matrix owns its index arrays: sorting one leaves the others as they were.
    before = L.du.toarray()
    L.P.sort_indices()
    assert np.array_equal(L.du.toarray(), before)


def test_mesh_from_arrays_matches_the_obj(data):
    obj = hnuss.read_obj(data / "square_val5.obj")
    m = hnuss.mesh(obj.mesh.face_counts, obj.mesh.face_indices)
    assert m.num_vertices == obj.mesh.num_vertices and m.num_edges == obj.mesh.num_edges
    a = hnuss.Refiner(m)
    b = hnuss.Refiner(obj.mesh)
    a.refine_to(1)
    b.refine_to(1)
    assert (a.factorized_table(1) != b.factorized_table(1)).nnz == 0


def test_limit_elements_cover_every_quad(data):
    obj = hnuss.read_obj(data / "square_val5.obj")
    e = hnuss.limit_elements(obj.mesh, 1)
    area = np.zeros(obj.mesh.num_faces)
    np.add.at(area, e["face"], e["size"] ** 2)
    assert np.allclose(area, 1.0)
    assert (e["ep_corners"] != 0).sum() == 5  # one square at the EP per face around it


@pytest.mark.parametrize("backend", ["cpu", "omp"])
def test_the_evaluators_apply_the_tables_as_scipy_does(data, backend):
    obj = hnuss.read_obj(data / "square_val6_nonuniform.obj")
    r = hnuss.Refiner(obj.mesh)
    r.refine_to(2)
    S = r.factorized_table(2)
    e = hnuss.Evaluator(S, backend)
    assert np.abs(e.apply(obj.positions) - S @ obj.positions).max() < 1e-13
    assert np.abs(e.apply(obj.positions[:, 0]) - S @ obj.positions[:, 0]).max() < 1e-13
    f = hnuss.LimitStencilFactory(obj.mesh)
    rng = np.random.default_rng(5)
    L = f.create(rng.integers(0, f.num_faces, 30), rng.random(30), rng.random(30), second_derivatives=True)
    got = hnuss.Evaluator(L, backend).apply(obj.positions)
    want = [M @ obj.positions for M in (L.P, L.du, L.dv, L.duu, L.duv, L.dvv)]
    assert len(got) == 6
    for g, w in zip(got, want):
        assert np.abs(g - w).max() <= 1e-12 * (1 + np.abs(w).max())
    with pytest.raises(hnuss.Error, match="rows for the table's"):
        e.apply(obj.positions[:-1])


def test_the_serial_and_threaded_evaluators_agree_bit_for_bit(data):
    obj = hnuss.read_obj(data / "square_val5.obj")
    r = hnuss.Refiner(obj.mesh)
    r.refine_to(3)
    S = r.factorized_table(3)
    assert np.array_equal(hnuss.Evaluator(S, "cpu").apply(obj.positions), hnuss.Evaluator(S, "omp").apply(obj.positions))


def test_origins_name_the_points_each_vertex_comes_from(data):
    """On a mesh without EPs the hybrid step changes nothing: level 1's vertex points sit on their
    vertices' rows of the level table, edge points read the edge's two ends and more."""
    obj = hnuss.read_obj(data / "grid_open_6x5.obj")
    r = hnuss.Refiner(obj.mesh)
    r.refine_to(1)
    kind, index = r.origins(1)
    T = r.level_table(1)
    assert len(kind) == T.shape[0]
    assert (kind == 0).sum() == obj.mesh.num_vertices and (kind == 2).sum() == obj.mesh.num_faces
    edges = obj.mesh.edges
    for row in np.flatnonzero(kind == 1):
        a, b = edges[index[row]]
        weights = T[row].toarray().ravel()
        assert weights[a] > 0 and weights[b] > 0
    for row in np.flatnonzero(kind == 0):
        assert T[row].toarray().ravel()[index[row]] == T[row].toarray().max()
