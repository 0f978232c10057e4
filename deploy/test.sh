#!/usr/bin/env bash
# test.sh: sets up (packages, build), then runs the whole test suite: unit and component
# tests in parallel, then the system tests (real processes) one at a time. Every test
# that starts DDS participants runs in its own loopback-only namespace (isolated.sh).
#   BUILD_DIR  build folder (default build/);  CTEST_ARGS  extra arguments for ctest
set -euo pipefail
deploy_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
source_dir=$(dirname "$deploy_dir")
build_dir=${BUILD_DIR:-$source_dir/build}
case "${1:-}" in
  -h|--help) sed -n '2,5p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
esac

"$deploy_dir/setup.sh"
# The browser test's npm packages (playwright-core), before the tests go offline into
# their namespaces.
"$source_dir/tests/browser/setup.sh"
cd "$build_dir"
status=0
ctest -L 'unit|component' -j "$(nproc)" --output-on-failure ${CTEST_ARGS:-} || status=$?
ctest -L system --output-on-failure ${CTEST_ARGS:-} || status=$?
exit $status
