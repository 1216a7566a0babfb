#!/usr/bin/env bash
# Checks that the C++ sources follow .clang-format. clang-format's output differs between its
# versions, so the check uses Debian 12's clang-format 14 and is run on the host only.
# --fix formats the files in place.
set -euo pipefail
cd "$(dirname "$0")/.."
bash .ci/ensure_packages.sh clang-format-14
mapfile -t files < <(git ls-files 'native/*.cpp' 'native/*.h' 'tests/*.cpp' 'tests/*.h' 'bench/*.cpp' 'bench/*.h')
if [ "${1:-}" = --fix ]; then
  clang-format-14 -i "${files[@]}"
else
  clang-format-14 --dry-run --Werror "${files[@]}"
  echo "format: ${#files[@]} files follow .clang-format"
fi
