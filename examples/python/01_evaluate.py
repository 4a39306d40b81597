"""Evaluate a measured point cloud against its CAD surface with NumPy arrays only.

The reference is a 100 x 100 mm height field triangulated in NumPy; the "measurement" is
points on that surface with 0.05 mm noise, seen from a slightly moved sensor. We align
the cloud onto the mesh (ICP), then report cloud-to-mesh and cloud-to-cloud statistics
in mm. Run: PYTHONPATH=build/python python3 examples/python/01_evaluate.py
"""
import numpy as np

import tactile


def height(x, y):
    return 5.0 * np.sin(x / 15.0) * np.cos(y / 20.0)


# Reference mesh: a 101 x 101 vertex grid, two triangles per cell, normals up (+z).
n = 101
x, y = np.meshgrid(np.linspace(0, 100, n), np.linspace(0, 100, n), indexing="ij")
vertices = np.column_stack([x.ravel(), y.ravel(), height(x, y).ravel()])
i, j = np.meshgrid(np.arange(n - 1), np.arange(n - 1), indexing="ij")
a = (i * n + j).ravel()
triangles = np.concatenate([np.column_stack([a, a + n, a + 1]),
                            np.column_stack([a + 1, a + n, a + n + 1])])
reference = tactile.geom.Mesh(vertices, triangles)

# Measurement: 20,000 noisy points on the surface, expressed in a sensor frame that is
# rotated by 1 degree about z and shifted by (0.8, -0.5, 0.3) mm.
rng = np.random.default_rng(seed=1)
px, py = rng.uniform(5, 95, 20000), rng.uniform(5, 95, 20000)
surface = np.column_stack([px, py, height(px, py) + rng.normal(0, 0.05, px.size)])
angle = np.radians(1.0)
rotation = np.array([[np.cos(angle), -np.sin(angle), 0], [np.sin(angle), np.cos(angle), 0], [0, 0, 1]])
measured = (surface - [0.8, -0.5, 0.3]) @ rotation  # sensor frame: surface = R m + t

# Before alignment: signed distances to the mesh (+ above, along the normals).
before = tactile.eval.c2m(measured, reference)
print(f"before ICP: mean |C2M| = {np.abs(before).mean():.3f} mm")

# One call: ICP onto the mesh, then C2M and C2C statistics.
result = tactile.eval.evaluate(reference, measured, align="icp", metrics=("c2m", "c2c"))
print("compared -> reference matrix:\n", np.array2string(result.matrix, precision=4, suppress_small=True))
for name in ("c2m_signed", "c2m", "c2c", "c2c_z"):
    s = result.stats[name]
    print(f"{name:>10}: mean {s.mean:+.4f}  std {s.std:.4f}  rms {s.rms:.4f}  "
          f"p95 {s.p95:.4f}  max {s.max:.4f} mm  ({s.count} points)")

# The per-point arrays are NumPy arrays too, e.g. the points more than 0.15 mm off:
outliers = np.count_nonzero(np.abs(result.field["c2m_signed"]) > 0.15)
print(f"{outliers} points farther than 0.15 mm from the surface")
assert result.stats["c2m"].rms < 0.06, "the noise is 0.05 mm: ICP should find the pose"
