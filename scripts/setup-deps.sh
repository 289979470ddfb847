#!/usr/bin/env bash
# Installs the Debian 12 packages Clearway builds against (DESIGN.md §7), only those that are missing.
# As root it runs apt-get directly; otherwise through sudo if that works without a password;
# otherwise it prints the exact apt-get line and stops.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libglfw3-dev libglm-dev libopenmesh-dev libtinygltf-dev libhidapi-dev
  libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libgl-dev
  libimgui-dev libstb-dev nlohmann-json3-dev libpugixml-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev
  xvfb xauth
  gnuplot-nox
  sumo sumo-tools
  clang-14 libclang-rt-14-dev
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${#missing[@]} missing package(s): ${missing[*]}"
if [[ $(id -u) -eq 0 ]]; then
  run=()
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
  run=(sudo -n)
else
  echo "setup: error: installing packages needs root. Run this, then repeat the make command:" >&2
  echo "  sudo apt-get update && sudo apt-get install -y --no-install-recommends ${missing[*]}" >&2
  exit 1
fi

export DEBIAN_FRONTEND=noninteractive
"${run[@]}" apt-get update -qq
"${run[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
