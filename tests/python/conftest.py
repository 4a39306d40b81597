"""Fixtures of the Python suites: the module, the CLI next to it, small meshes and clouds."""
import json
import os
import pathlib
import subprocess

import numpy as np
import pytest

import tactile

TESTDATA = pathlib.Path(
    os.environ.get("TACTILE_TESTDATA", pathlib.Path(__file__).resolve().parents[2] / "testdata")
)


@pytest.fixture(scope="session")
def cli():
    """Runs `tactile ARGS...` (the binary of this build) and returns its stdout."""
    binary = os.environ.get("TACTILE_CLI")
    if not binary or not os.path.exists(binary):
        pytest.skip("TACTILE_CLI (the tactile binary) is not set")

    def run(*args):
        done = subprocess.run([binary, *map(str, args)], capture_output=True, text=True)
        assert done.returncode == 0, done.stderr
        return done.stdout

    return run


def cube_mesh(size=10.0):
    """A closed, outward-oriented cube [0, size]^3 of 12 triangles."""
    v = np.array([[x, y, z] for z in (0, 1) for y in (0, 1) for x in (0, 1)], float) * size
    t = np.array(
        [[0, 2, 1], [1, 2, 3], [4, 5, 6], [5, 7, 6], [0, 1, 4], [1, 5, 4],
         [2, 6, 3], [3, 6, 7], [0, 4, 2], [2, 4, 6], [1, 3, 5], [3, 7, 5]]
    )
    return tactile.geom.Mesh(v, t)


@pytest.fixture
def cube():
    return cube_mesh()


def write_ply_cloud(path, points):
    """ASCII PLY of double x y z (repr: exact round trip) for the CLI."""
    with open(path, "w") as f:
        f.write("ply\nformat ascii 1.0\n")
        f.write(f"element vertex {len(points)}\n")
        f.write("property double x\nproperty double y\nproperty double z\nend_header\n")
        for p in points:
            f.write(f"{p[0]!r} {p[1]!r} {p[2]!r}\n")


def random_points(n, low, high, seed):
    return np.random.default_rng(seed).uniform(low, high, size=(n, 3))


def read_json(path):
    with open(path) as f:
        return json.load(f)
