#!/usr/bin/env bash
# Runs every test suite (gtest, rostest, pytest), takes the verdict from the junit results
# and ends with one line "N passed, N failed".
set -uo pipefail
cd "$(dirname "$0")/.."
export PATH=/usr/bin:$PATH
set +u
source devel/setup.bash
set -u
results=build/test_results
rm -rf "$results"
mkdir -p "$results/pytest"
status=0
echo "== gtest + rostest (catkin_make run_tests)"
# Build the test binaries in parallel first; the suites then run one at a time.
catkin_make tests -j2 -DPYTHON_EXECUTABLE=/usr/bin/python3 > build/build_tests.log 2>&1 || { status=1; tail -40 build/build_tests.log; }
catkin_make run_tests -j1 -DPYTHON_EXECUTABLE=/usr/bin/python3 > build/run_tests.log 2>&1 || status=1
grep -E '^\[ +(FAILED|PASSED) +\]|FAILURE|ERROR:' build/run_tests.log | head -40 || true
echo "== pytest"
# Per-package lists (src/*/test/pytest.list) and the system tests under tests/.
mapfile -t lists < <(ls src/*/test/pytest.list 2>/dev/null)
for l in "${lists[@]}"; do
  pkgdir=$(dirname "$(dirname "$l")")
  while read -r f; do
    [[ -z "$f" || "$f" == \#* ]] && continue
    name=$(basename "$pkgdir")_$(basename "$f" .py)
    /usr/bin/python3 -m pytest -q -p no:cacheprovider --junitxml="$results/pytest/$name.xml" "$pkgdir/test/$f" || status=1
  done < "$l"
done
shopt -s nullglob
for f in tests/test_*.py tests/*/test_*.py; do
  name=system_$(basename "$f" .py)
  /usr/bin/python3 -m pytest -q -p no:cacheprovider --junitxml="$results/pytest/$name.xml" "$f" || status=1
done
shopt -u nullglob
echo "== verdict"
catkin_test_results "$results" || status=1
/usr/bin/python3 scripts/test_summary.py "$results" || status=1
exit $status
