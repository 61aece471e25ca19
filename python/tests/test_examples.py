"""The geometry example runs and its curvature is right on a surface whose answer is known."""
import importlib.util
import pathlib

import numpy as np

import hnuss

EXAMPLES = pathlib.Path(__file__).resolve().parents[1] / "examples"


def load(name):
    spec = importlib.util.spec_from_file_location(name, EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_geometry_example_runs(data, capsys):
    geometry = load("geometry")
    assert geometry.main([str(data / "square_val5_nonuniform.obj"), "--level", "2"]) == 0
    out = capsys.readouterr().out
    assert "level 2:" in out and "mean curvature" in out


def test_a_flat_mesh_has_no_curvature(data):
    geometry = load("geometry")
    obj = hnuss.read_obj(data / "square_val6.obj")  # planar: z = 0
    x, n, H = geometry.sample_limit(obj, per_side=4)
    assert np.abs(x[:, 2]).max() < 1e-14
    assert np.abs(np.abs(n[:, 2]) - 1).max() < 1e-12
    assert np.abs(H).max() < 1e-10
