#!/usr/bin/env bash
# The UI tests: each tests/ui/test_*.py (or those given) in its own Blender, in a real window on a
# virtual X server (Xvfb, Mesa's software GL). A test passes only when its pass line is printed
# and Blender exits 0; screenshots go to build/ui/.
set -euo pipefail
cd "$(dirname "$0")/../.."
out="$PWD/build/ui"
mkdir -p "$out"
tests=("$@")
[ ${#tests[@]} -gt 0 ] || tests=(tests/ui/test_*.py)
[ -f "${tests[0]}" ] || { echo "ui: no tests in tests/ui"; exit 1; }
failed=()
for t in "${tests[@]}"; do
  name=$(basename "$t" .py)
  start=$SECONDS
  rc=0
  # A hung test (an event never handled) ends by the timeout, as a failure; a shared, busy
  # machine may take 4 minutes for a test that takes 1 alone.
  timeout -k 10 "${UI_TEST_TIMEOUT:-600}" xvfb-run -a -s "-screen 0 1600x1000x24" \
    blender --factory-startup --enable-event-simulate --window-geometry 0 0 1600 1000 \
    --python-exit-code 1 --python "$t" -- --out "$out" >"$out/$name.log" 2>&1 || rc=$?
  if [ $rc -eq 0 ] && grep -q "^ui-test passed: $name\$" "$out/$name.log"; then
    echo "ui: $name passed in $((SECONDS - start)) s"
  else
    echo "ui: $name FAILED (exit $rc) after $((SECONDS - start)) s; its log:"
    tail -n 60 "$out/$name.log"
    failed+=("$name")
  fi
done
[ ${#failed[@]} -eq 0 ] || { echo "ui: ${#failed[@]} failed: ${failed[*]}"; exit 1; }
echo "ui: ${#tests[@]} passed"
