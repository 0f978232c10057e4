#!/usr/bin/env bash
# Every tracked C and C++ file is formatted as .clang-format says (clang-format 14, Debian
# 12's; deploy/setup.sh installs it). On failure: clang-format -i FILE, and commit.
# Exit 77 (ctest: skipped) outside a git checkout, where nothing is tracked.
set -uo pipefail
cd "$(dirname "$0")/../.."
if ! git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  echo "not a git checkout: nothing to check"
  exit 77
fi
command -v clang-format >/dev/null || { echo "FAIL: clang-format is not installed (deploy/setup.sh installs it)" >&2; exit 1; }
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' '*.c')
unformatted=()
for file in "${files[@]}"; do
  clang-format --dry-run -Werror "$file" >/dev/null 2>&1 || unformatted+=("$file")
done
if ((${#unformatted[@]} > 0)); then
  echo "FAIL: ${#unformatted[@]} file(s) not formatted as .clang-format says (clang-format -i FILE):" >&2
  printf '  %s\n' "${unformatted[@]}" >&2
  exit 1
fi
echo "PASS: ${#files[@]} C/C++ files formatted as .clang-format says"
