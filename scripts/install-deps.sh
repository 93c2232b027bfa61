#!/usr/bin/env bash
# Installs everything rotorlab needs on a fresh Debian 12 machine: the C++ toolchain and
# libraries, Emscripten for the WebAssembly build, Chromium for the browser tests, the
# Arm toolchain and QEMU for the firmware checks, Slurm and MUNGE for the sweep tests
# (which start a single-node cluster on localhost), clang with libFuzzer for the
# sanitizer build and the fuzz targets, and the npm packages. Idempotent:
# apt-get only runs when a package is missing.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev
  emscripten chromium
  gcc-arm-none-eabi libnewlib-arm-none-eabi qemu-system-arm
  slurm-wlm munge
  clang libclang-rt-14-dev
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# Node.js may come from Debian or elsewhere (the machine image ships one with npm);
# ask Debian for it only when there is none.
command -v node >/dev/null && command -v npm >/dev/null || missing+=(nodejs npm)
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO=sudo
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q "${missing[@]}"
fi

if [ -f package-lock.json ]; then
  npm ci --no-audit --no-fund
fi
