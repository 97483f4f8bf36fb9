#!/usr/bin/env bash
# Installs what facsimile needs on Debian 12 (as root; uses sudo otherwise), only
# what is missing, so it is cheap to run every time.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build
  # the sanitized build and the fuzz targets (scripts/sanitize.sh): clang, its
  # sanitizer and libFuzzer runtimes, llvm-symbolizer for the reports' stacks
  clang libclang-rt-14-dev llvm
  # Vulkan: loader, headers, Mesa's lavapipe (Vulkan on the CPU), validation layer, glslc
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers glslc
  # libraries
  libopencv-dev zlib1g-dev libcli11-dev nlohmann-json3-dev libgtest-dev libeigen3-dev
  # the H.264 videos: FFmpeg's libraries (with libx264) and their pkg-config files
  libavformat-dev libavcodec-dev libavutil-dev libswscale-dev pkg-config
  # the 3D face: maths, the viewer's window, glTF export (tinygltf reads PNGs with stb)
  libglm-dev libglfw3-dev libtinygltf-dev libstb-dev
  # the viewer's controls (Dear ImGui with its GLFW and Vulkan backends)
  libimgui-dev
  # the window tests run under a virtual X server
  xvfb xauth
  # the Haar cascades of track --init auto
  opencv-data
  # the 68 facial landmarks of track --init auto: dlib's shape predictor and its model
  # (the BLAS and LAPACK development links dlib's CMake package names)
  libdlib-dev libdlib-data libblas-dev liblapack-dev
  # real test data: the Middlebury pairs and Megamind.avi
  opencv-doc
)
test_data=/usr/share/doc/opencv-doc/examples/data/Megamind.avi

check_test_data() {
  # Minimal images (Docker "slim") drop /usr/share/doc from every package they install.
  if [ ! -f "$test_data" ]; then
    echo "setup: opencv-doc is installed but $test_data is missing (is /usr/share/doc excluded by dpkg's path-exclude?); the tests need it" >&2
    exit 1
  fi
}

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  check_test_data
  exit 0
fi

sudo=""
if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
echo "setup: installing ${missing[*]}"
$sudo apt-get update -qq
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}"
check_test_data
