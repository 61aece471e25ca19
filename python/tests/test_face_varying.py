"""Texture coordinates through the package: 'all' is bilinear in the corner values (computed here),
a channel without seams whose values are the vertices' x, y has the surface's own limit x, y
(none: edge-only's, corners-only: edge-and-corner's; non-uniform intervals), and refined corners
carry the refined values."""
import numpy as np
import pytest

import hnuss


def test_linear_all_is_the_bilinear_blend(data):
    obj = hnuss.read_obj(data / "cube_uv.obj")
    assert obj.uvs is not None and len(obj.uv_indices) == len(obj.mesh.face_indices)
    uv = hnuss.FaceVaryingRefiner(obj.mesh, obj.uv_indices, len(obj.uvs), "all")
    assert uv.num_values == len(obj.uvs)
    rng = np.random.default_rng(1)
    faces, s, t = rng.integers(0, obj.mesh.num_faces, 20), rng.random(20), rng.random(20)
    got = uv.limit_stencils(faces, s, t).P @ obj.uvs
    corners = obj.uv_indices.reshape(-1, 4)[faces]
    c = obj.uvs[corners]  # (20, 4, 2): the face's corner values
    w = np.stack([(1 - s) * (1 - t), s * (1 - t), s * t, (1 - s) * t], 1)
    assert np.abs(got - (w[:, :, None] * c).sum(1)).max() < 1e-15


@pytest.mark.parametrize("option, boundary", [("none", "edge-only"), ("corners-only", "edge-and-corner")])
def test_a_seamless_channel_of_x_y_is_the_surface(data, option, boundary):
    obj = hnuss.read_obj(data / "square_val5_nonuniform.obj")
    n = obj.mesh.num_vertices
    uv = hnuss.FaceVaryingRefiner(obj.mesh, obj.mesh.face_indices, n, option, boundary=boundary)
    assert len(uv.seam_edges) == 0
    rng = np.random.default_rng(4)
    faces, s, t = rng.integers(0, obj.mesh.num_faces, 30), rng.random(30), rng.random(30)
    got = uv.limit_stencils(faces, s, t).P @ obj.positions[:, :2]
    want = hnuss.LimitStencilFactory(obj.mesh, boundary=boundary).create(faces, s, t).P @ obj.positions[:, :2]
    assert np.abs(got - want).max() < 1e-12


def test_refined_corners_carry_the_refined_values(data):
    obj = hnuss.read_obj(data / "cube_uv.obj")
    r = hnuss.Refiner(obj.mesh)
    r.refine_to(2)
    uv = hnuss.FaceVaryingRefiner(obj.mesh, obj.uv_indices, len(obj.uvs), "corners-only")
    uv.refine_to(2)
    values = uv.factorized_table(2) @ obj.uvs
    corners = hnuss.channel_corners(r, uv, 2)
    assert len(corners) == len(r.mesh(2).face_indices)
    per_corner = values[corners]
    assert np.isfinite(per_corner).all() and per_corner.shape[1] == 2
    # Level 2's tables are affine in the values.
    assert np.abs(uv.factorized_table(2).sum(axis=1) - 1).max() < 1e-12
    with pytest.raises(ValueError, match="unknown face_varying 'smooth'"):
        hnuss.FaceVaryingRefiner(obj.mesh, obj.uv_indices, len(obj.uvs), "smooth")
    with pytest.raises(hnuss.Error, match="face 0 corner 0 has value index"):
        bad = obj.uv_indices.copy()
        bad[0] = len(obj.uvs)
        hnuss.FaceVaryingRefiner(obj.mesh, bad, len(obj.uvs))
