#!/usr/bin/env bash
# setup.sh: installs the Debian packages the project needs (only those missing), then
# configures and builds it in Release. Idempotent; quick when nothing changed (one
# dpkg-query call, no build when no source file is newer than the last build).
#   BUILD_DIR   build folder (default: build/ in the source tree)
#   JOBS        parallel build jobs (default: number of cores)
set -euo pipefail
case "${1:-}" in
  -h|--help) sed -n '2,6p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; exit 0 ;;
  "") ;;
  *) echo "setup.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
esac

source_dir=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=$(realpath -m "${BUILD_DIR:-$source_dir/build}")
jobs=${JOBS:-$(nproc)}

packages=(
  build-essential cmake pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libfcl-dev libccd-dev libyaml-cpp-dev
  libgtest-dev
  iproute2 util-linux procps python3 python3-yaml nftables
  libsqlite3-dev libcpp-httplib-dev librsvg2-bin
  chromium nodejs
  openssl tcpdump
  libgeographiclib-dev geographiclib-tools nlohmann-json3-dev
  gpsd gpsd-clients libgps-dev
  cyclonedds-dev cyclonedds-tools
  clang-format
)

# One dpkg-query call for the whole list: a package it does not know is left out of its
# output, one not fully installed has another status; both are missing.
missing=()
declare -A installed=()
while read -r name status; do
  [[ "$status" == "install ok installed" ]] && installed[$name]=1
done < <(dpkg-query -W -f='${Package} ${Status}\n' "${packages[@]}" 2>/dev/null || true)
for p in "${packages[@]}"; do
  [[ -n "${installed[$p]:-}" ]] || missing+=("$p")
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

# The build is skipped when no file of the source tree changed since the last successful
# build from this script (the stamp) and no package was installed now. find stops at the
# first newer file; .git, build folders, runs and npm's packages are not sources.
stamp=$build_dir/.setup-build-stamp
if [[ -f "$stamp" && -f "$build_dir/CMakeCache.txt" && ${#missing[@]} -eq 0 ]]; then
  newer=$(find "$source_dir" \( -path "$source_dir/.git" -o -path "$source_dir/build" -o -path "$source_dir/build-*" \
            -o -path "$build_dir" -o -path "$source_dir/runs" -o -name node_modules -o -name Testing \) -prune \
            -o -newer "$stamp" -print -quit)
  if [[ -z "$newer" ]]; then
    echo "setup: packages installed, build up to date (nothing changed since $(date -r "$stamp" '+%F %T')): binaries in $build_dir/bin"
    exit 0
  fi
  echo "setup: $newer changed since the last build"
fi

if [[ ! -f "$build_dir/CMakeCache.txt" ]]; then
  echo "setup: configuring in $build_dir"
  cmake -S "$source_dir" -B "$build_dir" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
echo "setup: building ($jobs jobs)"
# The stamp's time is taken before the build: a file edited during it is seen next time.
started=$(mktemp "$build_dir/.setup-build-started.XXXXXX")
set +e
cmake --build "$build_dir" -j "$jobs" 2>&1 | grep -v -E '^\[ *[0-9]+%\] (Building|Linking|Built|Generating|Scanning)'
build_status=${PIPESTATUS[0]}
set -e
if [[ $build_status -ne 0 ]]; then
  rm -f "$started"
  echo "setup: build failed" >&2
  exit 1
fi
mv -f "$started" "$stamp"
echo "setup: binaries in $build_dir/bin"
