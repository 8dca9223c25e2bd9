#!/usr/bin/env bash
# Installs every Debian package the FLIP runtime needs (Debian 12, root, apt-get), and the report
# page's chart library from npm (uPlot, pinned by tools/report/web/package-lock.json).
# Idempotent: when everything is present it only checks and returns in about a second.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools default-jre-headless libssl-dev openssl
  cyclonedds-dev cyclonedds-tools
  libeigen3-dev liboctomap-dev libdynamicedt3d-dev libfcl-dev
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev clang-format clang-tidy
  iproute2 openssh-client python3
  chromium libjs-three fonts-dejavu-core
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# The machine image has Node.js and npm; a Debian without them gets Debian's.
if ! command -v npm >/dev/null 2>&1; then
  missing+=(nodejs npm)
fi

if ((${#missing[@]} > 0)); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "setup: missing packages (${missing[*]}); run as root or install them with apt-get" >&2
    exit 1
  fi
  echo "setup: installing ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

# npm ci installs exactly the lock file's versions (integrity-checked); a copy of the lock in
# node_modules says that this lock is the one installed.
WEB="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)/report/web"
if ! cmp -s "$WEB/package-lock.json" "$WEB/node_modules/.flip-installed-lock.json"; then
  echo "setup: npm ci in $WEB" >&2
  (cd "$WEB" && npm ci --no-audit --no-fund --loglevel=error >/dev/null)
  cp "$WEB/package-lock.json" "$WEB/node_modules/.flip-installed-lock.json"
fi
