#!/usr/bin/env bash
# Installs every Debian 12 package that the build, the tests and the oracles use.
# Idempotent: packages already present are skipped by apt-get; safe to run again.
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config clang clang-format
  # libgeom
  libeigen3-dev libembree-dev libassimp-dev libtbb-dev
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libocct-data-exchange-dev
  # apps
  libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  # libeval
  libpcl-dev libopencv-dev
  # libsense: magnetometer calibration
  libceres-dev
  # libsense: Kinect v1 (live capture; its fakenect library replays dumps in the tests)
  libfreenect-dev
  # independent references in tests: CGAL (Hausdorff)
  libcgal-dev
  # oracles: CloudCompare (headless) and the helpers of ../shared/oracles
  cloudcompare python3-numpy
  # batch evaluation on Slurm: the single-node test cluster of tests/slurm/eval_array.sh
  slurm-wlm munge
  # librl, libclassify: LibTorch on OpenBLAS; PyTorch's Python front end for the LSTM
  # benchmark's reference (apps/bench/bench_lstm_pytorch.py)
  libtorch-dev libopenblas0-pthread python3-torch
  # tests, benchmarks and the independent NURBS oracle (SISL, linked into a test only)
  libgtest-dev libgmock-dev libbenchmark-dev libsisl-dev
  # libsense: ROS 1 bags (rosbag storage, message headers; CMake runs ament_package)
  librosbag-storage-dev libroscpp-core-dev libsensor-msgs-dev libstd-msgs-dev
  python3-ament-package
  # tactile pipeline: YAML configurations; three.js for the report (npm pack at configure
  # time); the report's browser test (headless Chromium)
  libyaml-cpp-dev chromium
)
# npm only when no npm is on PATH: images that ship Node.js from elsewhere (NodeSource)
# conflict with Debian's npm package.
command -v npm >/dev/null 2>&1 || packages+=(npm)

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
