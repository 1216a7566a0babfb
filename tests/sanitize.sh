#!/usr/bin/env bash
# The C++ tests and the native module's Python tests under AddressSanitizer + UBSan.
# The sanitized module goes to build-asan/module/, so the Release module is left alone.
set -euo pipefail
cd "$(dirname "$0")/.."
module_dir="$PWD/build-asan/module/livewire_remesh"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLWR_SANITIZE=ON -DLWR_BENCH=OFF \
  -DLWR_MODULE_DIR="$module_dir" -DPython3_EXECUTABLE=/usr/bin/python3 >/dev/null
cmake --build build-asan -j"$(nproc)" --target native_tests _native
cp addon/livewire_remesh/*.py "$module_dir/"

export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ASAN_OPTIONS=detect_leaks=1 ./build-asan/native_tests --gtest_brief=1

# Python itself is not built with ASan: preload the runtime, and ignore the interpreter's leaks.
preload="$(g++ -print-file-name=libasan.so):$(g++ -print-file-name=libubsan.so)"
LD_PRELOAD="$preload" ASAN_OPTIONS=detect_leaks=0 LWR_ADDON_DIR="$PWD/build-asan/module" \
  /usr/bin/python3 -m pytest -q -p no:cacheprovider tests/python
