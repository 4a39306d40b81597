#!/usr/bin/env python3
"""tactile's Python module against Open3D (and trimesh, when installed) on the same data.

C2M: 1,000,000 points vs a 199,712-triangle height field over 200 x 200 mm
  tactile.eval.c2m  vs  open3d.t.geometry.RaycastingScene.compute_distance
  (and trimesh.proximity.signed_distance: python3-trimesh is not packaged in Debian 12).
ICP: 100,000 points of that surface, moved by a small rigid motion, onto 200,000 others
  tactile.eval.icp(kind="plane")  vs  open3d.pipelines.registration.registration_icp
  (point-to-plane; Open3D's target normals estimated by KNN 10, as tactile does inside).

Each timing is the median of --repeat runs, interleaved, preparation included (building
the mesh index / the raycasting scene; normal estimation). The values are checked too:
tactile's unsigned C2M against Open3D's float32 distances (within 1e-3 mm), and against
`tactile eval --metrics c2m --ply` bit for bit when --cli is given.

Run (doc/benchmarks.md, "Python bindings vs Open3D"):
  env -u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE PYTHONPATH=build/python \
      /usr/bin/python3 apps/bench/python_vs_open3d.py --cli build/bin/tactile
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

import tactile


def height(x, y):
    return 12.0 * np.sin(x / 23.0) * np.cos(y / 31.0) + 0.002 * (x - 100.0) * (y - 100.0)


def height_field_mesh(n=317, size=200.0):
    """n x n vertices over [0, size]^2: 2 (n - 1)^2 triangles (199,712 for n = 317)."""
    x, y = np.meshgrid(np.linspace(0, size, n), np.linspace(0, size, n), indexing="ij")
    vertices = np.column_stack([x.ravel(), y.ravel(), height(x, y).ravel()])
    i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
    a = (i * n + j).ravel()
    triangles = np.concatenate(
        [np.column_stack([a, a + n, a + 1]), np.column_stack([a + 1, a + n, a + n + 1])]
    )
    return vertices, triangles.astype(np.int32)


def surface_points(count, seed, noise, size=200.0):
    rng = np.random.default_rng(seed)
    x, y = rng.uniform(0, size, count), rng.uniform(0, size, count)
    return np.column_stack([x, y, height(x, y) + rng.normal(0, noise, count)])


def timed(f):
    """(wall s, CPU s of this process over all its threads, value)."""
    wall, cpu = time.perf_counter(), time.process_time()
    value = f()
    return time.perf_counter() - wall, time.process_time() - cpu, value


def report(name, runs):
    """runs: [(wall, cpu)]; prints medians and returns (median wall, median CPU)."""
    wall = statistics.median(r[0] for r in runs)
    cpu = statistics.median(r[1] for r in runs)
    print(f"  {name:<44} {wall * 1e3:7.0f} ms wall {cpu * 1e3:7.0f} ms CPU   (wall runs: "
          f"{', '.join(f'{r[0] * 1e3:.0f}' for r in runs)})")
    return wall, cpu


def ratio(name, theirs, ours):
    print(f"  {name}: {theirs[0] / ours[0]:.2f}x (wall), {theirs[1] / ours[1]:.2f}x (CPU)")


def write_binary_ply(path, points):
    with open(path, "wb") as f:
        f.write(
            (
                "ply\nformat binary_little_endian 1.0\n"
                f"element vertex {len(points)}\n"
                "property double x\nproperty double y\nproperty double z\nend_header\n"
            ).encode()
        )
        f.write(np.ascontiguousarray(points, dtype="<f8").tobytes())


def rotation(rx, ry, rz):
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    x = np.array([[1, 0, 0], [0, cx, -sx], [0, sx, cx]])
    y = np.array([[cy, 0, sy], [0, 1, 0], [-sy, 0, cy]])
    z = np.array([[cz, -sz, 0], [sz, cz, 0], [0, 0, 1]])
    return z @ y @ x


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--cli", help="the tactile binary, for the bit-for-bit check")
    args = parser.parse_args()

    try:
        import open3d as o3d
    except ImportError:
        sys.exit("open3d is not installed (apt-get install python3-open3d)")
    try:
        import trimesh
    except ImportError:
        trimesh = None

    print(f"tactile (this build), Open3D {o3d.__version__}, NumPy {np.__version__}, "
          f"{os.cpu_count()} CPUs, load average {os.getloadavg()[0]:.1f}")
    vertices, triangles = height_field_mesh()
    points = surface_points(args.points, seed=1, noise=0.5)
    print(f"C2M: {len(points):,} points vs {len(triangles):,} triangles over 200 x 200 mm")

    def run_tactile():
        mesh = tactile.geom.Mesh(vertices, triangles)  # a fresh mesh: index built each run
        return tactile.eval.c2m(points, mesh)

    v32 = o3d.core.Tensor(vertices.astype(np.float32))
    t32 = o3d.core.Tensor(triangles.astype(np.uint32))
    p32 = o3d.core.Tensor(points.astype(np.float32))

    def run_open3d():
        scene = o3d.t.geometry.RaycastingScene()
        scene.add_triangles(v32, t32)
        return scene.compute_distance(p32).numpy()

    scene = o3d.t.geometry.RaycastingScene()
    scene.add_triangles(v32, t32)
    prepared = tactile.geom.Mesh(vertices, triangles)
    tactile.eval.c2m(points[:10], prepared)  # builds and keeps its index
    runs = {k: [] for k in ("tactile", "open3d", "tactile_warm", "open3d_warm")}
    for _ in range(args.repeat):
        wall, cpu, signed = timed(run_tactile)
        runs["tactile"].append((wall, cpu))
        wall, cpu, o3d_distance = timed(run_open3d)
        runs["open3d"].append((wall, cpu))
        wall, cpu, _ = timed(lambda: tactile.eval.c2m(points, prepared))
        runs["tactile_warm"].append((wall, cpu))
        wall, cpu, _ = timed(lambda: scene.compute_distance(p32))
        runs["open3d_warm"].append((wall, cpu))
    deviation = np.abs(np.abs(signed) - o3d_distance)
    print(" index built in each run:")
    ours = report("tactile.eval.c2m (signed, robust)", runs["tactile"])
    theirs = report("Open3D RaycastingScene + compute_distance", runs["open3d"])
    ratio("speed-up", theirs, ours)
    print(" index built once (a Mesh keeps its index; a scene is reused):")
    ours = report("tactile.eval.c2m (signed, robust)", runs["tactile_warm"])
    theirs = report("Open3D compute_distance", runs["open3d_warm"])
    ratio("speed-up", theirs, ours)
    print(f"  |tactile| - Open3D: max {deviation.max():.2e} mm, mean {deviation.mean():.2e} mm "
          f"({'within' if deviation.max() <= 1e-3 else 'NOT within'} 1e-3 mm)")
    if trimesh is None:
        print("  trimesh.proximity.signed_distance: not run (python3-trimesh is not in Debian 12)")
    else:
        tm = trimesh.Trimesh(vertices, triangles, process=False)
        wall, cpu, _ = timed(lambda: trimesh.proximity.signed_distance(tm, points))
        report("trimesh.proximity.signed_distance", [(wall, cpu)])

    if args.cli:
        with tempfile.TemporaryDirectory() as tmp:
            mesh_path, cloud_path = os.path.join(tmp, "m.ply"), os.path.join(tmp, "p.ply")
            tactile.geom.write_mesh(mesh_path, tactile.geom.Mesh(vertices, triangles))
            write_binary_ply(cloud_path, points)
            out = os.path.join(tmp, "e.ply")
            start = time.perf_counter()
            subprocess.run([args.cli, "eval", "--reference", mesh_path, "--compared", cloud_path,
                            "--metrics", "c2m", "--ply", out, "-q"], check=True,
                           stdout=subprocess.DEVNULL)
            wall = time.perf_counter() - start
            _, fields = tactile.read_cloud(out)
            same = np.array_equal(fields["c2m_signed"], signed)
            print(f"  CLI `tactile eval --metrics c2m --ply` (whole command, {wall * 1e3:.0f} ms): "
                  f"{'identical' if same else 'DIFFERENT'} signed distances")

    # ICP
    target = surface_points(200_000, seed=2, noise=0.05)
    r, t_true = rotation(0.02, -0.015, 0.025), np.array([1.5, -1.0, 0.8])
    source = (surface_points(100_000, seed=3, noise=0.05) - t_true) @ r  # target ~ r s + t
    print(f"ICP point-to-plane: {len(source):,} source points onto {len(target):,}, "
          "max 50 iterations, stop at 1e-6 change")

    def run_tactile_icp():
        return tactile.eval.icp(source, target, kind="plane", max_iterations=50, rms_decrease=1e-6)

    src_pcd = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(source))
    tgt_points = o3d.utility.Vector3dVector(target)

    def run_open3d_icp():
        tgt = o3d.geometry.PointCloud(tgt_points)
        tgt.estimate_normals(o3d.geometry.KDTreeSearchParamKNN(knn=10))
        return o3d.pipelines.registration.registration_icp(
            src_pcd, tgt, 10.0, np.eye(4),
            o3d.pipelines.registration.TransformationEstimationPointToPlane(),
            o3d.pipelines.registration.ICPConvergenceCriteria(
                relative_fitness=1e-6, relative_rmse=1e-6, max_iteration=50))

    runs = {"tactile": [], "open3d": []}
    for _ in range(args.repeat):
        wall, cpu, ours = timed(run_tactile_icp)
        runs["tactile"].append((wall, cpu))
        wall, cpu, theirs = timed(run_open3d_icp)
        runs["open3d"].append((wall, cpu))

    def rms_after(matrix):  # the same measure for both: C2C RMS of the moved source
        moved = source @ matrix[:3, :3].T + matrix[:3, 3]
        d, _ = tactile.eval.c2c(moved, target)
        return float(np.sqrt(np.mean(d**2)))

    ours_t = report("tactile.eval.icp (kind='plane')", runs["tactile"])
    theirs_t = report("Open3D estimate_normals + registration_icp", runs["open3d"])
    ratio("speed-up", theirs_t, ours_t)
    for name, matrix, reported in (
        ("tactile", ours.matrix, ours.rms),
        ("Open3D", theirs.transformation, theirs.inlier_rmse),
    ):
        error = np.linalg.norm(matrix[:3, 3] - t_true)
        print(f"  {name:<8} final RMS {rms_after(matrix):.6f} mm (own report {reported:.6f}), "
              f"translation error {error:.4f} mm")
    print(f"  tactile: {ours.iterations} iterations, converged {ours.converged}")


if __name__ == "__main__":
    main()
