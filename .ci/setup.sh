#!/usr/bin/env bash
# Installs what a fresh Debian machine (12, 13 or unstable) lacks and builds the project (Release)
# into build/ (with --packages-only, just the packages). Safe to run again: installs only missing
# packages, rebuilds only what changed.
set -euo pipefail
cd "$(dirname "$0")/.."

# LWR_BENCH=OFF (the matrix's roots) leaves out the benchmarks and so their CGAL peer.
bench="${LWR_BENCH:-ON}"
# xvfb, xauth and Mesa's software GL: the UI tests (tests/ui) run Blender in a real window;
# x11-apps for xwd, their screenshots where Blender reads back a black screen.
bash .ci/ensure_packages.sh blender cmake g++ make pybind11-dev python3-pybind11 python3-dev \
  libeigen3-dev libgtest-dev python3-numpy python3-pytest xvfb xauth libgl1-mesa-dri x11-apps \
  $([ "$bench" = OFF ] || echo libcgal-dev)
# Blender 5.x's extension system imports cattrs and requests (its HTTP downloader), which Debian's
# blender package does not depend on: without them every add-on enable prints a traceback.
if grep -qs "^import cattrs" /usr/share/blender/scripts/modules/_bpy_internal/http/downloader.py; then
  bash .ci/ensure_packages.sh python3-cattr python3-requests
fi
[ "${1:-}" != --packages-only ] || exit 0

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DPython3_EXECUTABLE=/usr/bin/python3 \
  -DLWR_BENCH="$bench" >/dev/null
cmake --build build -j"$(nproc)"
