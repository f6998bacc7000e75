#!/usr/bin/env bash
# Installs the Debian 12 packages shearwall needs to build, test and compare, and nothing
# else; packages already present are not touched, so a second run is instant and offline.
# --peers also installs the optional benchmark peers that nothing builds against: VTK's
# Python bindings (sw-bench --vtk, under the Xvfb the main list installs; without them the VTK
# column is skipped with a line saying why; the vtkNrrdReader check of `sw-volume convert`,
# tests/formats, is skipped the same way).
set -euo pipefail

packages=(
  build-essential cmake pkg-config           # toolchain
  libglm-dev libcli11-dev nlohmann-json3-dev # header-only libraries
  libpng-dev zlib1g-dev                      # image and gzip I/O
  libgtest-dev libgmock-dev                  # GoogleTest
  libopenmpi-dev openmpi-bin                 # the parallel compositor
  liblz4-dev libzstd-dev                     # intermediate-image codecs
  libtomlplusplus-dev                        # display configurations (config/)
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri  # headless EGL + GLES 3 (Mesa llvmpipe)
  libglfw3-dev libx11-dev libglx-mesa0       # windowed pipes (src/pipes/window_output.*): GLFW
                                             # windows, GLX through Mesa, XGetImage screenshots
  xvfb                                       # the X server the window tests start (tests/window)
  python3 python3-numpy                      # the independent contract renderer (tests/golden)
  libvolpack1-dev                            # brainsmall.den and VolPack, the benchmark peer
  mricron-data                               # ch2.nii.gz, ch2better.nii.gz
  clang-14 libfuzzer-14-dev                  # the libFuzzer targets (tests/fuzz, fuzz preset)
)

if [ "${1:-}" = "--peers" ]; then
  packages+=(python3-vtk9)
elif [ $# -gt 0 ]; then
  echo "usage: $0 [--peers]" >&2
  exit 2
fi

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
echo "installing: ${missing[*]}"
$sudo apt-get update -q
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
