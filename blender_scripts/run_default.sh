#!/usr/bin/env bash
# The main job: set-up if needed, then the whole pipeline headless on the embedded default
# (Suzanne with a curve around one ear). Results and report go to out/ (or $1).
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/setup.sh
out="${1:-out}"
blender -b --factory-startup --python-exit-code 1 --python blender_scripts/remesh.py -- \
  --output-dir "$out"
