#!/usr/bin/env bash
# Installs exactly the Debian 12 packages cipg needs. Idempotent and non-interactive; needs root
# (or sudo). Nothing else is downloaded, at set-up, build or run time.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # libraries
  libeigen3-dev libbullet-dev libbox2d-dev libosmesa6-dev libpng-dev
  libavcodec-dev libavformat-dev libswscale-dev libavutil-dev
  libcli11-dev nlohmann-json3-dev libtomlplusplus-dev libpcg-cpp-dev
  libopenmpi-dev openmpi-bin
  # tests, benchmarks, figures
  libgtest-dev libgmock-dev libbenchmark-dev gnuplot-nox
  # Python bindings (pybind11), their tests, pip install . offline (docs/python.md), SIMD math,
  # frame text, the gallery check
  python3-dev python3-numpy python3-pytest pybind11-dev python3-pip python3-setuptools python3-wheel
  python3-venv libhwy-dev
  libfreetype-dev fonts-dejavu-core chromium
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages are installed"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO apt-get update -q
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
