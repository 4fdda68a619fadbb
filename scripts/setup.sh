#!/usr/bin/env bash
# Installs the Debian 12 packages the project needs (only those missing), then configures and
# builds into build/: everything, or with --main only the airpilot command and the Python package
# (what scripts/main.sh runs); with --sanitize also build-asan/ (AddressSanitizer + UBSan).
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config git clang-format
  libmujoco-dev libqhull-dev libmujoco-samples
  libeigen3-dev libosmesa6-dev libgl-dev libpng-dev libhdf5-dev
  libspdlog-dev libfmt-dev libtomlplusplus-dev libcli11-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  ffmpeg python3 python3-h5py python3-numpy python3-matplotlib python3-pandas python3-pytest
  pybind11-dev python3-dev python3-torch python3-cloudpickle python3-typing-extensions
  slurmctld slurmd slurm-client munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js and npm, for the MAVLink codec's check against node-mavlink (tests/mavlink/node; not
# for --main, which builds no tests): Debian's packages, unless a node and an npm are there
# already (NodeSource's nodejs brings its own npm, which Debian's npm package would conflict with).
if [[ "${1:-}" != "--main" ]]; then
  command -v node >/dev/null || missing+=(nodejs)
  command -v npm >/dev/null || missing+=(npm)
fi
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  sudo=""
  if [ "$(id -u)" != 0 ]; then sudo="sudo"; fi
  $sudo apt-get update -q
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

# node-mavlink at the version package-lock.json pins, into that folder (never globally); again
# only when the lock is newer than what was installed. Without the registry (offline) the rest
# of the set-up goes on, and ctest's mavlink_node fails, naming this script.
node_dir=tests/mavlink/node
if [[ "${1:-}" != "--main" ]] && [[ ! -f $node_dir/node_modules/.package-lock.json ||
      $node_dir/package-lock.json -nt $node_dir/node_modules/.package-lock.json ]]; then
  echo "setup: npm ci in $node_dir"
  (cd "$node_dir" && npm ci --no-audit --no-fund --loglevel=error) ||
    echo "setup: npm ci failed in $node_dir (no registry?): ctest mavlink_node will fail until it runs" >&2
fi

jobs=$(nproc)
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
if [[ "${1:-}" == "--main" ]]; then
  cmake --build build -j "$jobs" --target airpilot airpilot_python
else
  cmake --build build -j "$jobs"
fi
if [[ "${1:-}" == "--sanitize" ]]; then
  # -g1 (line tables: sanitizer reports keep function names and lines) compiles much faster
  # than full debug information, which only a debugger would use; -O1, the level the sanitizers'
  # own documentation suggests, compiles about 30 % faster than -O2 for tests that run a little
  # slower (the test command's time is tight: docs/performance.md).
  cmake -S . -B build-asan -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAIRPILOT_SANITIZE=ON \
    -DAIRPILOT_BUILD_BENCHMARKS=OFF -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1 -DNDEBUG" >/dev/null
  cmake --build build-asan -j "$jobs"
fi
