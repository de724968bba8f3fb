#!/usr/bin/env bash
# Installs what illum's build, tests, benchmarks and gallery need on Debian 12.
# Root runs apt-get as is; any other user gets sudo prepended.
set -euo pipefail
packages=(g++ clang libclang-rt-14-dev cmake make python3
          libglm-dev catch2 libbenchmark-dev libosmesa6-dev libstb-dev libtinyobjloader-dev)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
