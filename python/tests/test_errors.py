"""Bad input raises hnuss.Error (a ValueError) with hnuss's one-line message naming what and where."""
import numpy as np
import pytest

import hnuss


def test_an_index_out_of_range_names_the_face():
    with pytest.raises(hnuss.Error, match="face 0") as e:
        hnuss.mesh([4], [0, 1, 2, 7], num_vertices=4)
    assert "\n" not in str(e.value)
    assert issubclass(hnuss.Error, ValueError)


def test_a_bad_file_names_its_line(tmp_path):
    p = tmp_path / "bad.obj"
    p.write_text("v 0 0 0\nv 1 0 0\nv 1 1 0\nf 1 2 3\nf 1 2 9\n")
    with pytest.raises(hnuss.Error, match=r"bad\.obj:5"):
        hnuss.read_obj(p)
    with pytest.raises(hnuss.Error, match="missing.obj"):
        hnuss.read_obj(tmp_path / "missing.obj")


def test_options_and_locations(data):
    obj = hnuss.read_obj(data / "square_val5.obj")
    with pytest.raises(ValueError, match="unknown boundary 'sideways'.*edge-and-corner"):
        hnuss.Refiner(obj.mesh, boundary="sideways")
    f = hnuss.LimitStencilFactory(obj.mesh)
    with pytest.raises(hnuss.Error, match="location 1"):
        f.create([0, 99], [0.5, 0.5], [0.5, 0.5])
    with pytest.raises(hnuss.Error, match="differ in length"):
        f.create([0, 1], [0.5], [0.5, 0.5])
    with pytest.raises(ValueError, match="finite"):
        f.create([0], [np.nan], [0.5])
    r = hnuss.Refiner(obj.mesh)
    with pytest.raises(hnuss.Error, match="level 3"):
        r.level_table(3)
    with pytest.raises(hnuss.Error, match="rows for the mesh's"):
        r.refine_points(0, np.zeros((3, 3)))


def test_a_refinement_over_the_budget_is_refused_before_it_is_made(data):
    obj = hnuss.read_obj(data / "square_val5.obj")
    r = hnuss.Refiner(obj.mesh, memory_budget_gib=1e-6)
    with pytest.raises(hnuss.Error, match="memory budget"):
        r.refine_to(6)
