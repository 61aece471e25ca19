"""python/examples/poisson.py (numpy/scipy over the hnuss package) gives the errors of the C++ study
`hnuss_poisson --scheme hnuss --json` (examples/poisson): the same algorithm, so they agree to
rounding."""
import importlib.util
import json
import os
import pathlib
import subprocess

import pytest

EXAMPLE = pathlib.Path(__file__).resolve().parents[1] / "examples" / "poisson.py"
SOLUTIONS = ["sin", "exp", "linear"]


def load_example():
    spec = importlib.util.spec_from_file_location("poisson_example", EXAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture
def poisson_cli(cli):
    """hnuss_poisson of the same build, beside the hnuss tool."""
    path = os.path.join(os.path.dirname(cli), "hnuss_poisson")
    if not os.path.exists(path):
        pytest.fail(f"{path} does not exist: build the target hnuss_poisson (examples/poisson) "
                    "in the build that HNUSS_CLI comes from")
    return path


def creased_square(path, n=4, column=2):
    """An n x n grid of the unit square with an infinitely sharp crease down grid column `column`
    (tests/test_poisson.cpp creasedSquare): its copies of each crease point are one unknown."""
    at = lambda i, j: j * (n + 1) + i
    lines = [f"v {i / n} {j / n} 0" for j in range(n + 1) for i in range(n + 1)]
    lines += [f"f {at(i, j) + 1} {at(i + 1, j) + 1} {at(i + 1, j + 1) + 1} {at(i, j + 1) + 1}"
              for j in range(n) for i in range(n)]
    lines += [f"t crease 2/1/0 {at(column, j)} {at(column, j + 1)} 10" for j in range(n)]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("mesh", ["square_val6.obj", "square_val6_clamped.obj", "creased"])
def test_errors_equal_the_cpp_study(mesh, data, poisson_cli, tmp_path):
    path = creased_square(tmp_path / "creased.obj") if mesh == "creased" else data / mesh
    levels = [1, 2] if mesh == "square_val6.obj" else [1]
    command = [poisson_cli, str(path), "--levels", f"{levels[0]}-{levels[-1]}", "--solution", ",".join(SOLUTIONS),
               "--scheme", "hnuss", "--json"]
    run = subprocess.run(command, check=True, capture_output=True, text=True)
    theirs = json.loads(run.stdout)["runs"][0]["levels"]
    ours = load_example().solve_poisson(path, levels, SOLUTIONS)
    assert [r["level"] for r in theirs] == levels
    for o, t in zip(ours, theirs):
        for key in ("dofs", "boundaryDofs", "elements", "epElements", "quadPoints"):
            assert o[key] == t[key], f"{mesh} level {t['level']}: {key}"
        assert o["maxInteriorTrace"] < 1e-12
        for name in SOLUTIONS:
            for norm in ("l2", "h1", "h1Semi"):
                a, b = o["errors"][name][norm], t["errors"][name][norm]
                # The patch test's errors are rounding (1e-13): compare them absolutely.
                tolerance = 1e-9 if name == "linear" else 1e-8 * b
                assert abs(a - b) <= tolerance, f"{mesh} level {t['level']} {name} {norm}: {a} against {b}"


def test_command_line_prints_json(data, capsys):
    example = load_example()
    assert example.main([str(data / "square_val4.obj"), "--levels", "0-1", "--solution", "sin,linear", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    levels = out["runs"][0]["levels"]
    assert out["solutions"] == ["sin", "linear"] and [r["level"] for r in levels] == [0, 1]
    assert levels[1]["errors"]["sin"]["l2"] < levels[0]["errors"]["sin"]["l2"]
    assert "rateL2" in levels[1]["errors"]["sin"] and levels[1]["errors"]["linear"]["h1"] < 1e-10
