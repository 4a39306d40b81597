#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the tests and the oracles use.
# Idempotent: packages already present are skipped by apt-get; safe to run again.
set -euo pipefail

# --core: only what the core build needs (libgeom, libeval, libsense, `tactile`; every
# TACTILE_WITH_* part off): the toolchain, Eigen, Embree, TBB, assimp, libpng, CLI11,
# nlohmann-json. Without it: everything the full build, the tests and the oracles use.
core_only=0
for arg in "$@"; do
  case "$arg" in
    --core) core_only=1 ;;
    *) echo "install-deps: unknown option '$arg' (known: --core)" >&2; exit 2 ;;
  esac
done

core_packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libembree-dev libassimp-dev libtbb-dev libpng-dev libagg-dev liblzf-dev
  libmimalloc-dev
  libcli11-dev nlohmann-json3-dev libgtest-dev libgmock-dev
)
packages=(
  "${core_packages[@]}"
  # toolchain extras: fuzzers (clang), formatting
  clang clang-format
  # CAD part: IGES/STEP
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-data-exchange-dev
  # apps
  libspdlog-dev libfmt-dev
  # PCL part (Kinect cloud filters; PCL also serves as a reference in the tests)
  libpcl-dev
  # libsense: TIFF depth images (PNG through libgeom)
  libtiff-dev
  # libsense: magnetometer calibration
  libceres-dev
  # FREENECT part: Kinect v1 (live capture; its fakenect library replays dumps in the tests)
  libfreenect-dev
  # independent references in tests: CGAL (Hausdorff)
  libcgal-dev
  # oracles: CloudCompare (headless) and the helpers of ../shared/oracles
  cloudcompare python3-numpy
  # batch evaluation on Slurm: the single-node test cluster of tests/slurm/eval_array.sh
  slurm-wlm munge
  # ML part (librl, libclassify): LibTorch on OpenBLAS; PyTorch's Python front end for the
  # LSTM benchmark's reference (apps/bench/bench_lstm_pytorch.py)
  libtorch-dev libopenblas0-pthread python3-torch
  # benchmarks and the independent NURBS oracle (SISL, linked into a test only)
  libbenchmark-dev libsisl-dev
  # ROS part: ROS 1 bags (rosbag storage, message headers; CMake runs ament_package)
  librosbag-storage-dev libroscpp-core-dev libsensor-msgs-dev libstd-msgs-dev
  python3-ament-package
  # ROS part, live nodes (libros): roscpp, the common messages and Debian's rosmaster
  ros-core-dev python3-rosmaster
  # libsense: --salvage decompresses the chunks of a cut bag itself (bz2, lz4)
  libbz2-dev libroslz4-dev
  # tactile pipeline: YAML configurations; three.js for the report (npm pack at configure
  # time); the report's browser test (headless Chromium)
  libyaml-cpp-dev chromium
  # python/: the tactile module (pybind11 against Debian's python3 and NumPy), its pytest
  # suites, and Open3D as the baseline of apps/bench/python_vs_open3d.py
  pybind11-dev python3-dev python3-numpy python3-pytest python3-open3d
)
if [ "$core_only" -eq 1 ]; then
  packages=("${core_packages[@]}")
fi
# npm only when no npm is on PATH: images that ship Node.js from elsewhere (NodeSource)
# conflict with Debian's npm package.
[ "$core_only" -eq 1 ] || command -v npm >/dev/null 2>&1 || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
