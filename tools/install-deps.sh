#!/usr/bin/env bash
# Installs the Debian 12 packages shearwall needs, and nothing else; packages already present
# are not touched, so a second run is instant and offline. With no flag: what building and the
# main job need (the README's first command). --tests adds what only the test suite needs (the
# README's second command and .ci/run): Xvfb for the window tests, clang-14 and libFuzzer for
# the fuzz targets, VTK's Python bindings for the vtkNrrdReader check of `sw-volume convert`,
# pydicom and nibabel for the DICOM series (and NIfTI twin) the tests write.
# --peers adds the benchmark peers nothing builds against: VTK's Python bindings and Xvfb
# (sw-bench --vtk; without them the VTK column is skipped with a line saying why).
set -euo pipefail

packages=(
  build-essential cmake pkg-config           # toolchain
  libglm-dev libcli11-dev nlohmann-json3-dev # header-only libraries
  libpng-dev zlib1g-dev                      # image and gzip I/O
  libgtest-dev libgmock-dev                  # GoogleTest
  libopenmpi-dev openmpi-bin                 # the parallel compositor
  liblz4-dev libzstd-dev                     # intermediate-image codecs
  libhwy-dev                                 # Google Highway: the SIMD kernels, dispatched at run time
  libtomlplusplus-dev                        # display configurations (config/)
  libegl-dev libgles-dev libegl-mesa0 libgl1-mesa-dri  # headless EGL + GLES 3 (Mesa llvmpipe)
  libglfw3-dev libx11-dev libglx-mesa0       # windowed pipes (src/pipes/window_output.*): GLFW
                                             # windows, GLX through Mesa, XGetImage screenshots
  libimgui-dev                               # sw-view's panels (Dear ImGui 1.86 and backends)
  python3 python3-numpy                      # the independent contract renderer (tests/golden)
  libvolpack1-dev                            # brainsmall.den and VolPack, the benchmark peer
  mricron-data                               # ch2.nii.gz, ch2better.nii.gz
  libgdcm-dev                                # DICOM series (src/volume/dicom_*.cpp)
)

# --tests: what only the test suite and CI need, not the main job.
test_packages=(
  xvfb                                       # the X server the window tests start (tests/window)
  clang-14 libfuzzer-14-dev                  # the libFuzzer targets (tests/fuzz, fuzz preset)
  python3-vtk9                               # vtkNrrdReader reads sw-volume's NRRD (tests/formats)
  python3-pydicom python3-nibabel            # DICOM series and their NIfTI twin the tests write
                                             # (tests/formats)
  python3-matplotlib                         # tools/plot_trade.py (bench_smoke_trade_plot)
  iproute2                                   # ip netns and tc: the multi-host tests (tests/netns)
  iputils-ping                               # ping across the delay line (tests/netns)
)

case "${1:-}" in
  "") ;;
  --tests) packages+=("${test_packages[@]}") ;;
  --peers) packages+=(xvfb python3-vtk9 python3-matplotlib) ;;
  *)
    echo "usage: $0 [--tests | --peers]" >&2
    exit 2
    ;;
esac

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
