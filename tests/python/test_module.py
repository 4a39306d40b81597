"""The package itself: imports, exceptions, read_cloud."""
import numpy as np
import pytest

import tactile
from conftest import write_ply_cloud


def test_submodules_import_both_ways():
    import tactile.eval
    from tactile.geom import Mesh  # noqa: F401

    assert tactile.eval.c2m is tactile._tactile.eval.c2m


def test_input_error_is_a_value_error():
    assert issubclass(tactile.InputError, ValueError)
    assert issubclass(tactile.Error, RuntimeError)


def test_read_cloud_gives_points_and_scalar_fields(tmp_path):
    path = tmp_path / "c.ply"
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\n"
                "property double z\nproperty double scalar_weight\nend_header\n"
                "1 2 3 0.5\n4 5 6 nan\n")
    points, scalars = tactile.read_cloud(str(path))
    np.testing.assert_array_equal(points, [[1, 2, 3], [4, 5, 6]])
    assert set(scalars) == {"weight"}
    assert scalars["weight"][0] == 0.5 and np.isnan(scalars["weight"][1])
    points, _ = tactile.read_cloud(str(path), scale=1000)
    assert points[1, 2] == 6000


def test_read_cloud_errors(tmp_path):
    with pytest.raises(tactile.InputError, match="file not found"):
        tactile.read_cloud(str(tmp_path / "none.ply"))
    write_ply_cloud(tmp_path / "nan.ply", [[0.0, 0.0, float("nan")]])
    with pytest.raises(tactile.InputError, match="non-finite"):
        tactile.read_cloud(str(tmp_path / "nan.ply"))
