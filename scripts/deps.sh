#!/usr/bin/env bash
# Installs what the demo and the tests need, only when missing.
#   scripts/deps.sh demo   -> the Rust toolchain check only
#   scripts/deps.sh test   -> + cmake, g++, pkg-config, valgrind, Open CASCADE, OpenSubdiv,
#                             OpenMesh (Debian packages) and numpy, pytest (pip)
set -euo pipefail
mode="${1:-test}"

if ! command -v cargo >/dev/null 2>&1; then
  echo "error: cargo not found. Install a stable Rust toolchain (https://rustup.rs) and retry." >&2
  exit 1
fi
[ "$mode" = demo ] && exit 0

apt_packages=(cmake g++ make pkg-config valgrind
  libocct-foundation-dev libocct-modeling-data-dev libocct-modeling-algorithms-dev
  libosd-dev libopenmesh-dev)
missing=()
for p in "${apt_packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  echo "installing Debian packages: ${missing[*]}"
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  "${sudo_cmd[@]}" apt-get update -q
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -q "${missing[@]}"
fi

if ! python3 -c "import numpy, pytest" >/dev/null 2>&1; then
  echo "installing Python packages: numpy pytest"
  python3 -m pip install --quiet numpy pytest
fi
