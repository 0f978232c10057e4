#!/usr/bin/env bash
# setup.sh: installs the Debian packages the project needs (only those missing), then
# configures and builds it in Release. Idempotent; quick when nothing changed.
#   BUILD_DIR   build folder (default: build/ in the source tree)
#   JOBS        parallel build jobs (default: number of cores)
set -euo pipefail
case "${1:-}" in
  -h|--help) sed -n '2,5p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) echo "setup.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
esac

source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${BUILD_DIR:-$source_dir/build}
jobs=${JOBS:-$(nproc)}

packages=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libfcl-dev libccd-dev libyaml-cpp-dev
  libgtest-dev
  iproute2 util-linux procps python3 python3-yaml
  libsqlite3-dev libcpp-httplib-dev librsvg2-bin
  chromium nodejs
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done
# npm comes with some builds of nodejs and as Debian's own package with others.
command -v npm >/dev/null || missing+=(npm)
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [[ $EUID -ne 0 ]]; then
    sudo=sudo
    command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  else
    sudo=
  fi
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get update -qq
  $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  echo "setup: configuring in $build_dir"
  cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
echo "setup: building ($jobs jobs)"
set +e
cmake --build "$build_dir" -j "$jobs" 2>&1 | grep -v -E '^\[ *[0-9]+%\] (Building|Linking|Built|Generating|Scanning)'
build_status=${PIPESTATUS[0]}
set -e
[[ $build_status -eq 0 ]] || { echo "setup: build failed" >&2; exit 1; }
echo "setup: binaries in $build_dir/bin"
