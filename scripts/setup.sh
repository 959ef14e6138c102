#!/usr/bin/env bash
# Installs the Debian 12 packages the build needs — only those missing, so a warm machine pays
# nothing. Usage: scripts/setup.sh [--test]   (--test adds the test/fuzz toolchain: clang, libFuzzer)
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config ccache git
  libeigen3-dev nlohmann-json3-dev libassimp-dev libcli11-dev
  libopencv-dev libegl-dev libgl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri
  libfcl-dev libembree-dev libimgui-dev liburdfdom-dev libtinyxml2-dev
  libnlopt-cxx-dev libqhull-dev libxxhash-dev fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev
)
if [ "${1:-}" = "--test" ]; then
  packages+=(clang libclang-rt-14-dev chromium)
  command -v node >/dev/null 2>&1 || packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then
    echo "setup: must run as root to install packages (missing: ${missing[*]})" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# The browser tests' npm packages (playwright-core drives Debian's chromium; ajv checks the JSON
# Schemas), pinned by tests/browser/package-lock.json; reinstalled only when the lock file changed.
if [ "${1:-}" = "--test" ]; then
  root=$(cd "$(dirname "$0")/.." && pwd)
  browser="$root/tests/browser"
  stamp="$browser/node_modules/.pbd-lock-stamp"
  if ! cmp -s "$browser/package-lock.json" "$stamp" 2>/dev/null; then
    echo "setup: npm ci in tests/browser" >&2
    (cd "$browser" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
    cp "$browser/package-lock.json" "$stamp"
  fi
fi
