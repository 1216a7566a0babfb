#!/usr/bin/env bash
# Builds the libFuzzer targets with clang (ASan + UBSan) and runs each for a bounded time
# (FUZZ_SECONDS, default 60) from its seed corpus. Any finding fails the run.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds="${FUZZ_SECONDS:-60}"
bash .ci/ensure_packages.sh clang
bash .ci/ensure_packages.sh "libclang-rt-$(clang -dumpversion | cut -d. -f1)-dev"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DLWR_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build-fuzz -j"$(nproc)"
for target in build-fuzz/tests/fuzz/fuzz_*; do
  name=$(basename "$target")
  work=$(mktemp -d)
  echo "fuzz: $name for ${seconds}s"
  # New inputs go to a scratch corpus; the seeds in the repo stay as they are.
  "$target" -max_total_time="$seconds" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/$name-" "$work" "tests/fuzz/corpus/$name" 2>&1 | grep -v "^INFO\|^#\|^\s*$" | tail -n 25
  rm -rf "$work"
done
echo "fuzz: no findings"
