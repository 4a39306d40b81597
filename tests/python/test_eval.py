"""tactile.eval against NumPy brute force on small cases and against `tactile eval`."""
import threading

import numpy as np
import pytest

import tactile
from conftest import cube_mesh, random_points, read_json, write_ply_cloud


def closest_on_triangle(p, a, b, c):
    """Closest points on triangle abc to the rows of p (Ericson, Real-Time Collision
    Detection 5.1.5), vectorised over p."""
    ab, ac = b - a, c - a
    ap = p - a
    d1, d2 = ap @ ab, ap @ ac
    bp = p - b
    d3, d4 = bp @ ab, bp @ ac
    cp = p - c
    d5, d6 = cp @ ab, cp @ ac
    va = d3 * d6 - d5 * d4
    vb = d5 * d2 - d1 * d6
    vc = d1 * d4 - d3 * d2
    with np.errstate(divide="ignore", invalid="ignore"):
        denom = 1.0 / (va + vb + vc)
        v = vb * denom
        w = vc * denom
        out = a + np.outer(v, ab) + np.outer(w, ac)
        # Regions, from the most specific outwards (later assignments win).
        e_bc = (va <= 0) & (d4 - d3 >= 0) & (d5 - d6 >= 0)
        t = (d4 - d3) / ((d4 - d3) + (d5 - d6))
        out[e_bc] = b + np.outer(t[e_bc], c - b)
        e_ac = (vb <= 0) & (d2 >= 0) & (d6 <= 0)
        t = d2 / (d2 - d6)
        out[e_ac] = a + np.outer(t[e_ac], ac)
        e_ab = (vc <= 0) & (d1 >= 0) & (d3 <= 0)
        t = d1 / (d1 - d3)
        out[e_ab] = a + np.outer(t[e_ab], ab)
    out[(d6 >= 0) & (d5 <= d6)] = c
    out[(d3 >= 0) & (d4 <= d3)] = b
    out[(d1 <= 0) & (d2 <= 0)] = a
    return out


def brute_unsigned_c2m(points, vertices, triangles):
    best = np.full(len(points), np.inf)
    for t in triangles:
        q = closest_on_triangle(points, *vertices[t])
        best = np.minimum(best, np.linalg.norm(points - q, axis=1))
    return best


def box_signed_distance(points, low, high):
    centre, half = (low + high) / 2, (high - low) / 2
    d = np.abs(points - centre) - half
    outside = np.linalg.norm(np.maximum(d, 0), axis=1)
    inside = np.minimum(d.max(axis=1), 0)
    return outside + inside


def test_c2m_matches_brute_force_on_a_random_mesh():
    rng = np.random.default_rng(7)
    vertices = rng.uniform(-10, 10, (12, 3))
    triangles = rng.integers(0, 12, (20, 3))
    triangles = triangles[[len(set(t)) == 3 for t in triangles]]
    mesh = tactile.geom.Mesh(vertices, triangles)
    points = rng.uniform(-15, 15, (500, 3))
    d = tactile.eval.c2m(points, mesh)
    np.testing.assert_allclose(np.abs(d), brute_unsigned_c2m(points, vertices, triangles),
                               rtol=0, atol=1e-9)


@pytest.mark.parametrize("sign", ["robust", "cloudcompare"])
def test_c2m_signs_of_a_closed_cube(cube, sign):
    points = random_points(2000, -5.0, 15.0, seed=3)
    d = tactile.eval.c2m(points, cube, sign=sign)
    expected = box_signed_distance(points, np.zeros(3), np.full(3, 10.0))
    if sign == "robust":
        np.testing.assert_allclose(d, expected, rtol=0, atol=1e-9)
    else:  # CloudCompare's rule may flip next to edges; the magnitudes agree everywhere
        np.testing.assert_allclose(np.abs(d), np.abs(expected), rtol=0, atol=1e-9)
        face = np.sum(np.abs(points - 5.0) > 5.0, axis=1) <= 1  # closest point on a face
        np.testing.assert_allclose(d[face], expected[face], rtol=0, atol=1e-9)


def test_c2c_matches_brute_force():
    a = random_points(300, 0, 10, seed=1)
    b = random_points(400, 0, 10, seed=2)
    distances, deltas = tactile.eval.c2c(a, b)
    all_d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    nearest = all_d.argmin(axis=1)
    np.testing.assert_allclose(distances, all_d.min(axis=1), rtol=0, atol=1e-12)
    np.testing.assert_allclose(deltas, a - b[nearest], rtol=0, atol=1e-12)
    assert deltas.shape == (300, 3) and distances.shape == (300,)


def test_hausdorff_matches_brute_force():
    a = random_points(200, 0, 10, seed=4)
    b = random_points(250, 2, 12, seed=5)
    h = tactile.eval.hausdorff(a, b)
    d = np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)
    assert h["a_to_b"] == pytest.approx(d.min(axis=1).max(), abs=1e-12)
    assert h["b_to_a"] == pytest.approx(d.min(axis=0).max(), abs=1e-12)
    assert h["symmetric"] == pytest.approx(max(h["a_to_b"], h["b_to_a"]), abs=0)
    assert h["mean_a_to_b"] == pytest.approx(d.min(axis=1).mean(), abs=1e-12)
    assert h["rms_a_to_b"] == pytest.approx(np.sqrt((d.min(axis=1) ** 2).mean()), abs=1e-12)


def test_hausdorff_to_a_mesh_is_exact_on_the_mesh_side(cube):
    points = random_points(300, -2, 12, seed=6)
    h = tactile.eval.hausdorff(points, cube, samples=5000)
    exact = np.abs(box_signed_distance(points, np.zeros(3), np.full(3, 10.0)))
    assert h["a_to_b"] == pytest.approx(exact.max(), abs=1e-9)


def rotation(rx, ry, rz):
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    x = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return z @ y @ x


@pytest.mark.parametrize("kind", ["point", "plane"])
def test_icp_recovers_a_small_motion(kind):
    u, v = np.meshgrid(np.linspace(-20, 20, 41), np.linspace(-20, 20, 41))
    target = np.column_stack([u.ravel(), v.ravel(), (0.02 * u**2 - 0.015 * v**2 + 0.01 * u * v).ravel()])
    r, t = rotation(0.02, -0.015, 0.03), np.array([0.5, -0.3, 0.2])
    source = (target - t) @ r  # target = r source + t
    result = tactile.eval.icp(source, target, kind=kind, max_iterations=100)
    assert result.matrix.shape == (4, 4)
    np.testing.assert_allclose(result.matrix[:3, :3], r, atol=1e-4)
    np.testing.assert_allclose(result.matrix[:3, 3], t, atol=1e-3)
    assert result.rms < 1e-3


def test_evaluate_points_against_a_mesh_is_c2m_and_c2c(cube):
    points = random_points(1000, -1, 11, seed=8)
    e = tactile.eval.evaluate(cube, points, reference_samples=20000)
    np.testing.assert_array_equal(e.field["c2m_signed"], tactile.eval.c2m(points, cube))
    np.testing.assert_array_equal(e.field["c2m"], np.abs(e.field["c2m_signed"]))
    assert set(e.stats) == {"c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_z"}
    s = e.stats["c2m_signed"]
    values = e.field["c2m_signed"]
    assert s.count == 1000
    assert s.mean == pytest.approx(values.mean(), abs=1e-12)
    assert s.std == pytest.approx(values.std(), abs=1e-12)
    assert s.rms == pytest.approx(np.sqrt((values**2).mean()), abs=1e-12)
    assert (s.min, s.max) == (values.min(), values.max())
    assert s.p95 == pytest.approx(np.percentile(values, 95), abs=1e-12)
    np.testing.assert_array_equal(e.matrix, np.eye(4))
    assert e.hausdorff is None


def test_evaluate_with_icp_finds_the_motion():
    u, v = np.meshgrid(np.linspace(-20, 20, 41), np.linspace(-20, 20, 41))
    reference = np.column_stack([u.ravel(), v.ravel(), (0.02 * u**2 - 0.015 * v**2).ravel()])
    r, t = rotation(0.01, 0.02, -0.02), np.array([0.4, 0.1, -0.2])
    compared = (reference - t) @ r
    e = tactile.eval.evaluate(reference, compared, align="icp", metrics=("c2c",))
    np.testing.assert_allclose(e.matrix[:3, :3], r, atol=1e-4)
    assert e.stats["c2c"].max < 1e-2
    assert "c2m" not in e.stats


# --- the same numbers as the CLI ----------------------------------------------------------


def test_c2m_c2c_and_stats_are_the_clis(cli, cube, tmp_path):
    reference = tmp_path / "cube.ply"
    tactile.geom.write_mesh(str(reference), cube)
    points = random_points(3000, -2, 12, seed=9)
    compared = tmp_path / "points.ply"
    write_ply_cloud(compared, points)
    cli("eval", "--reference", reference, "--compared", compared, "--metrics", "c2m,c2c",
        "--reference-sample", 20000, "--json", tmp_path / "e.json", "--ply", tmp_path / "e.ply", "-q")
    cloud, fields = tactile.read_cloud(str(tmp_path / "e.ply"))
    np.testing.assert_array_equal(cloud, points)
    mesh = tactile.geom.read_mesh(str(reference))
    np.testing.assert_array_equal(tactile.eval.c2m(points, mesh), fields["c2m_signed"])
    e = tactile.eval.evaluate(mesh, points, reference_samples=20000)
    for name in ("c2m", "c2m_signed", "c2c", "c2c_x", "c2c_y", "c2c_z"):
        np.testing.assert_array_equal(e.field[name], fields[name])
    j = read_json(tmp_path / "e.json")
    for name, stats in e.stats.items():
        for key in ("mean", "std", "rms", "min", "max", "p95", "count"):
            assert getattr(stats, key) == j["metrics"][name][key], (name, key)


def test_c2c_against_a_cloud_is_the_clis(cli, tmp_path):
    points = random_points(2000, 0, 10, seed=10)
    reference_points = random_points(3000, 0, 10, seed=11)
    write_ply_cloud(tmp_path / "a.ply", points)
    write_ply_cloud(tmp_path / "b.ply", reference_points)
    cli("eval", "--reference", tmp_path / "b.ply", "--compared", tmp_path / "a.ply",
        "--metrics", "c2c,hausdorff", "--json", tmp_path / "e.json", "--ply", tmp_path / "e.ply", "-q")
    _, fields = tactile.read_cloud(str(tmp_path / "e.ply"))
    distances, deltas = tactile.eval.c2c(points, reference_points)
    np.testing.assert_array_equal(distances, fields["c2c"])
    for axis, name in enumerate(("c2c_x", "c2c_y", "c2c_z")):
        np.testing.assert_array_equal(deltas[:, axis], fields[name])
    h = tactile.eval.hausdorff(points, reference_points)
    j = read_json(tmp_path / "e.json")["metrics"]["hausdorff"]
    assert (h["a_to_b"], h["b_to_a"], h["symmetric"]) == (j["cmp_to_ref"], j["ref_to_cmp"], j["symmetric"])


def test_icp_is_the_clis(cli, tmp_path):
    u, v = np.meshgrid(np.linspace(-20, 20, 31), np.linspace(-20, 20, 31))
    reference = np.column_stack([u.ravel(), v.ravel(), (0.02 * u**2 - 0.01 * v**2).ravel()])
    compared = (reference - [0.3, 0.2, -0.1]) @ rotation(0.01, -0.02, 0.015)
    write_ply_cloud(tmp_path / "r.ply", reference)
    write_ply_cloud(tmp_path / "c.ply", compared)
    cli("eval", "--reference", tmp_path / "r.ply", "--compared", tmp_path / "c.ply", "--align", "icp",
        "--metrics", "c2c", "--json", tmp_path / "e.json", "-q")
    j = read_json(tmp_path / "e.json")["alignment"]
    result = tactile.eval.icp(compared, reference)
    np.testing.assert_array_equal(result.matrix, np.array(j["matrix"]))
    assert result.rms == j["rms_mm"]
    e = tactile.eval.evaluate(reference, compared, align="icp", metrics=["c2c"])
    np.testing.assert_array_equal(e.matrix, np.array(j["matrix"]))


# --- bad input ---------------------------------------------------------------------------


@pytest.mark.parametrize(
    "call",
    [
        lambda m: tactile.eval.c2m(np.zeros((5, 2)), m),
        lambda m: tactile.eval.c2m(np.zeros(3), m),
        lambda m: tactile.eval.c2m(np.array([[0, 0, np.nan]]), m),
        lambda m: tactile.eval.c2m(np.zeros((0, 3)), m),
        lambda m: tactile.eval.c2m([[0, 0, np.inf]], m),
        lambda m: tactile.eval.c2m(np.zeros((4, 3)), m, sign="both"),
    ],
)
def test_bad_points_raise_input_error(cube, call):
    with pytest.raises(tactile.InputError):
        call(cube)


def test_input_error_names_the_argument_and_is_a_value_error(cube):
    assert issubclass(tactile.InputError, ValueError)
    with pytest.raises(tactile.InputError, match=r"^points: expected an array of shape \(N, 3\), got shape \(5, 2\)"):
        tactile.eval.c2m(np.zeros((5, 2)), cube)
    with pytest.raises(tactile.InputError, match="^reference_points: row 1 has a non-finite"):
        tactile.eval.c2c(np.zeros((2, 3)), [[0, 0, 0], [np.nan, 0, 0]])
    with pytest.raises(tactile.InputError, match="^source: no points"):
        tactile.eval.icp(np.empty((0, 3)), np.zeros((5, 3)))
    with pytest.raises(tactile.InputError, match="^b:"):
        tactile.eval.hausdorff(np.zeros((2, 3)), np.zeros((2, 4)))
    with pytest.raises(tactile.InputError, match="^align:"):
        tactile.eval.evaluate(cube, np.zeros((3, 3)), align="pairs")
    with pytest.raises(tactile.InputError, match="^ICP:"):  # the library's own message
        tactile.eval.icp(np.zeros((3, 3)), np.zeros((3, 3)), overlap=2.0)


def test_array_likes_and_other_dtypes_give_the_same_result(cube):
    points = random_points(50, -1, 11, seed=12)
    expected = tactile.eval.c2m(points, cube)
    np.testing.assert_array_equal(tactile.eval.c2m(points.tolist(), cube), expected)
    np.testing.assert_array_equal(tactile.eval.c2m(np.asfortranarray(points), cube), expected)
    as_float32 = points.astype(np.float32)
    np.testing.assert_array_equal(tactile.eval.c2m(as_float32, cube),
                                  tactile.eval.c2m(as_float32.astype(np.float64), cube))


def test_calls_run_in_parallel_threads(cube):
    points = random_points(200000, -1, 11, seed=13)
    expected = tactile.eval.c2m(points, cube)
    results = [None] * 4

    def work(i):
        results[i] = tactile.eval.c2m(points, cube, threads=1)

    threads = [threading.Thread(target=work, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results:
        np.testing.assert_array_equal(r, expected)


def test_help_states_units_and_sign_conventions():
    doc = tactile.eval.c2m.__doc__
    assert "mm" in doc and "Sign convention" in doc and "robust" in doc and "cloudcompare" in doc
    for f in (tactile.eval.c2c, tactile.eval.hausdorff, tactile.eval.icp, tactile.eval.evaluate,
              tactile.geom.read_mesh, tactile.geom.reconstruct, tactile.sense.madgwick, tactile.read_cloud):
        assert f.__doc__ and len(f.__doc__) > 80, f
