#!/usr/bin/env bash
# Installs what pbvr needs to build and test on Debian 12. The CUDA toolkit is
# optional: when /usr/local/cuda/bin/nvcc exists, the CUDA backend is built too.
# GLFW, Dear ImGui and Mesa build pbvr-view (gui/); Xvfb, xdotool, Mesa's
# software OpenGL (libgl1-mesa-dri) and python3 run its window test.
set -euo pipefail
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends \
  cmake ninja-build g++ make libgtest-dev libbenchmark-dev librandom123-dev zlib1g-dev libvtk9-dev \
  libcli11-dev nlohmann-json3-dev gfortran libeigen3-dev libgmsh-dev libopenmpi-dev openmpi-bin libmetis-dev \
  libglfw3-dev libimgui-dev libstb-dev libgl-dev libgl1-mesa-dri xvfb xdotool python3 \
  clang-format >/dev/null
