#!/usr/bin/env bash
# The test command: set-up if needed, then the C++ tests (CTest) and the Python tests (pytest
# under Blender's Python: the native module's tests and the add-on's tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh

ctest --test-dir build --output-on-failure -j"$(nproc)"

# Blender ignores PYTHONPATH; the runner puts addon/ on sys.path itself. pytest's exit code 5
# ("no tests ran") is a failure here: the suite must never be empty.
blender -b --factory-startup --python-exit-code 1 --python tests/blender_pytest.py -- \
  tests/python tests/addon -q -p no:cacheprovider

# The UI tests: Blender in a real window on a virtual X server, driven by simulated events.
bash tests/ui/run.sh
