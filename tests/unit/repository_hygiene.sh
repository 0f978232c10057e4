#!/usr/bin/env bash
# The repository tracks no generated output: ctest's Testing/ folder (left behind by a
# ctest run from the source tree) is neither committed nor committable (.gitignore).
# Exit 77 (ctest: skipped) outside a git checkout, where nothing is tracked.
set -euo pipefail
cd "$(dirname "$0")/../.."
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "not a git checkout: nothing to check"
  exit 77
fi
tracked=$(git ls-files -- Testing '*/Testing/*')
if [[ -n "$tracked" ]]; then
  echo "FAIL: ctest output is committed:" >&2
  echo "$tracked" >&2
  exit 1
fi
for path in Testing/Temporary/LastTest.log build/Testing/Temporary/LastTest.log tests/Testing/x; do
  git check-ignore -q --no-index -- "$path" || { echo "FAIL: $path is not ignored (.gitignore)" >&2; exit 1; }
done
echo "PASS: no Testing/ folder tracked, and .gitignore keeps it out"
