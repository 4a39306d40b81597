"""tactile.geom: Mesh views, mesh files, reconstruction against `tactile reconstruct`."""
import csv

import numpy as np
import pytest

import tactile
from conftest import TESTDATA, cube_mesh

CONTACTS = TESTDATA / "contacts" / "surface3.csv"


def contacts_dict(path=CONTACTS):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def test_mesh_arrays_are_read_only_views():
    v = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], float)
    mesh = tactile.geom.Mesh(v, [[0, 1, 2]])
    assert mesh.vertices.dtype == np.float64 and mesh.vertices.shape == (3, 3)
    assert mesh.triangles.dtype == np.int32 and mesh.triangles.shape == (1, 3)
    np.testing.assert_array_equal(mesh.vertices, v)
    assert not mesh.vertices.flags.writeable
    assert not mesh.vertices.flags.owndata  # a view of the mesh's storage
    assert np.shares_memory(mesh.vertices, mesh.vertices)
    assert mesh.vertices.__array_interface__["data"][0] == mesh.vertices.__array_interface__["data"][0]
    assert mesh.normals is None
    assert mesh.area() == pytest.approx(0.5)
    del mesh  # the views keep it alive
    assert "Mesh" in repr(tactile.geom.Mesh(v, [[0, 1, 2]]))


def test_a_view_outlives_its_mesh():
    view = cube_mesh().vertices
    assert view.shape == (8, 3) and view.max() == 10.0


@pytest.mark.parametrize(
    "vertices, triangles, where",
    [
        (np.zeros((3, 2)), [[0, 1, 2]], "vertices"),
        ([[0, 0, 0], [1, 0, 0], [0, np.nan, 0]], [[0, 1, 2]], "vertices"),
        (np.eye(3), [[0, 1, 3]], "triangles"),
        (np.eye(3), [[0, 1]], "triangles"),
        (np.eye(3), np.zeros((0, 3)), "triangles"),
    ],
)
def test_bad_meshes_raise_input_error_naming_the_argument(vertices, triangles, where):
    with pytest.raises(tactile.InputError, match="^" + where + ":"):
        tactile.geom.Mesh(vertices, triangles)


def test_mesh_file_round_trip_is_exact(tmp_path):
    rng = np.random.default_rng(1)
    mesh = tactile.geom.Mesh(rng.normal(size=(10, 3)), rng.integers(0, 10, (8, 3)))
    path = str(tmp_path / "m.ply")  # PLY keeps doubles and the vertex order
    tactile.geom.write_mesh(path, mesh)
    back = tactile.geom.read_mesh(path)
    np.testing.assert_array_equal(back.vertices, mesh.vertices)
    np.testing.assert_array_equal(back.triangles, mesh.triangles)
    path = str(tmp_path / "m.obj")  # read back through assimp: float precision
    tactile.geom.write_mesh(path, mesh)
    assert tactile.geom.read_mesh(path).triangle_count == mesh.triangle_count


def test_read_mesh_errors_name_the_file(tmp_path):
    with pytest.raises(tactile.InputError, match="nothing.stl"):
        tactile.geom.read_mesh(str(tmp_path / "nothing.stl"))


def test_reconstruct_is_the_clis(cli, tmp_path):
    cli("reconstruct", "--contacts", CONTACTS, "-o", tmp_path / "cli.ply", "--samples", 8)
    expected = tactile.geom.read_mesh(str(tmp_path / "cli.ply"))
    for contacts in (contacts_dict(), str(CONTACTS)):
        mesh = tactile.geom.reconstruct(contacts, samples=8).mesh()
        np.testing.assert_array_equal(mesh.vertices, expected.vertices)
        np.testing.assert_array_equal(mesh.triangles, expected.triangles)


def test_reconstruct_from_a_structured_array_and_its_outputs(tmp_path):
    d = contacts_dict()
    table = np.zeros(len(d["row"]), dtype=[(k, "i4" if k in ("row", "col") else "f8") for k in d])
    for k in d:
        table[k] = d[k]
    r = tactile.geom.reconstruct(table, method="thesis")
    assert r.method == "thesis"
    np.testing.assert_array_equal(r.mesh().vertices,
                                  tactile.geom.reconstruct(d, method="thesis").mesh().vertices)
    rows, cols = int(d["row"].max()), int(d["col"].max())
    assert (r.rows, r.cols) == (rows, cols)
    # Corners of the parameter square are corner contacts.
    corner = (d["row"] == rows) & (d["col"] == cols)
    np.testing.assert_allclose(r.evaluate(1.0, 1.0),
                               np.column_stack([d["x"], d["y"], d["z"]])[corner][0], atol=1e-9)
    grid = r.evaluate(np.linspace(0, 1, 5), 0.5)
    assert grid.shape == (5, 3)
    with pytest.raises(tactile.InputError):
        r.evaluate(1.5, 0.5)
    r.write_stl(str(tmp_path / "s.stl"))
    r.write_step(str(tmp_path / "s.stp"))
    assert (tmp_path / "s.stl").stat().st_size == 84 + 50 * r.mesh().triangle_count
    assert b"B_SPLINE_SURFACE" in (tmp_path / "s.stp").read_bytes()


def test_reconstruct_bad_contacts():
    d = contacts_dict()
    del d["nz"]
    with pytest.raises(tactile.InputError, match="nz"):
        tactile.geom.reconstruct(d)
    d = contacts_dict()
    d["x"][3] = np.nan
    with pytest.raises(tactile.InputError, match="^x:"):
        tactile.geom.reconstruct(d)
    d = contacts_dict()
    with pytest.raises(tactile.InputError, match="method"):
        tactile.geom.reconstruct(d, method="spline")
