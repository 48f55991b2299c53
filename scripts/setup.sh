#!/usr/bin/env bash
# Installs every Debian package flexfold needs (idempotent, non-interactive),
# then configures and builds the project into build/.
#   usage: scripts/setup.sh            (as root, or with sudo available)
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
PACKAGES=(
  build-essential cmake pkg-config git ca-certificates
  libsimbody-dev libeigen3-dev
  libosmesa6-dev libpng-dev
  googletest libgtest-dev libgmock-dev libbenchmark-dev
  libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  gnuplot-nox ffmpeg calculix-ccx
  clang libclang-rt-14-dev
  xvfb xauth x11-apps
)
SUDO=""
if [ "$(id -u)" != 0 ]; then SUDO="sudo"; fi
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "[setup] installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "[setup] all Debian packages present"
fi
BUILD_DIR=${FLEXFOLD_BUILD_DIR:-$here/build}
JOBS=${FLEXFOLD_JOBS:-$(nproc)}
cmake -S "$here" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release ${FLEXFOLD_CMAKE_ARGS:-}
cmake --build "$BUILD_DIR" -j "$JOBS"
echo "[setup] built in $BUILD_DIR"
