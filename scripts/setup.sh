#!/usr/bin/env bash
# Installs what facsimile needs on Debian 12 (as root; uses sudo otherwise), only
# what is missing, so it is cheap to run every time.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config
  # Vulkan: loader, headers, Mesa's lavapipe (Vulkan on the CPU), validation layer, glslc
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools glslc
  # libraries
  libopencv-dev libcli11-dev nlohmann-json3-dev libeigen3-dev libglm-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  # real test data: Middlebury pairs and Megamind.avi (opencv-doc), cascades (opencv-data)
  opencv-doc opencv-data
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
