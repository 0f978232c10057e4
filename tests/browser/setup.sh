#!/usr/bin/env bash
# setup.sh: installs the browser tests' npm packages (playwright-core only, from the npm
# registry, as pinned in package-lock.json) into tests/browser/node_modules. The browser
# itself is Debian's chromium (deploy/setup.sh); nothing is downloaded by playwright.
set -euo pipefail
case "${1:-}" in
  -h|--help) sed -n '2,4p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) echo "tests/browser/setup.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
esac
cd "$(dirname "${BASH_SOURCE[0]}")"
if [[ -f node_modules/playwright-core/package.json ]] && cmp -s package-lock.json node_modules/.package-lock.json; then
  exit 0  # already installed as locked
fi
command -v npm >/dev/null || { echo "tests/browser/setup.sh: npm not found (deploy/setup.sh installs it)" >&2; exit 1; }
PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --ignore-scripts
