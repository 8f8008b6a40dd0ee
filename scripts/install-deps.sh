#!/usr/bin/env bash
# Installs Kestrel's build and test dependencies from Debian packages, only
# those that are missing. Runs apt-get as root (directly, or through sudo).
set -euo pipefail
packages=(
  build-essential cmake pkg-config
  libeigen3-dev libceres-dev libyaml-cpp-dev
  libboost-dev libboost-filesystem-dev
  libcli11-dev libspdlog-dev libfmt-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev binutils
  libgeographiclib-dev    # geodetic fixes to a local frame (plugins/gnss_position)
  libmatio-dev            # MATLAB .mat files (plugins/mat_source)
  libbenchmark-dev time   # micro-benchmarks (bench/) and peak memory in scripts/bench.sh
  python3 python3-yaml python3-jsonschema
  python3-matplotlib python3-numpy   # scripts/kestrel_figures.py (tests/sdk/figures_smoke.sh)
  python3-scipy           # tests/experiment: the Wilcoxon test against scipy.stats.wilcoxon
  pybind11-dev python3-dev   # the Python module (python/, docs/python.md)
  slurm-wlm munge         # the Slurm backend's test on a single-node cluster (tests/slurm)
  libsqlite3-dev libzstd-dev liblz4-dev zlib1g-dev   # ROS 2 bags: SQLite and MCAP storage (plugins/rosbag2_source)
  nodejs                  # tests/rosbag2/interop: an independent ROS 2 bag writer (npm packages, test time only)
  # optional rosbag data source (plugins/rosbag_source): librosbag_storage and ROS1 message headers
  librosbag-storage-dev libroscpp-core-dev libconsole-bridge-dev
  libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libnav-msgs-dev
)
# npm comes with NodeSource's nodejs; Debian packages it apart.
command -v npm >/dev/null 2>&1 || packages+=(npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
