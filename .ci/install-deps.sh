#!/usr/bin/env bash
# Installs everything hnuss needs to build, test and run on Debian 12 (bookworm).
# Usage: sudo bash .ci/install-deps.sh   (as root, sudo is not needed)
#
# Every package below was checked with `apt-cache policy` on Debian 12 (after apt-get update):
# all of them exist there, none had to be dropped.
set -euo pipefail

# Installed with --no-install-recommends: what they need at build and run time are dependencies.
PACKAGES=(
    # toolchain (g++ brings gcc's ASan, UBSan, LSan and TSan runtimes, used by .ci/run)
    cmake g++ make ninja-build python3
    # far: linear algebra
    libeigen3-dev
    # tests, benchmarks, reference implementation (OpenSubdiv)
    libgtest-dev libbenchmark-dev libosd-dev
    # benchmarks only: TBB, to compare with the OpenMP threading of the CPU evaluator
    libtbb-dev
    # OpenCL backend (PoCL on the CPU)
    pocl-opencl-icd ocl-icd-opencl-dev opencl-headers opencl-clhpp-headers clinfo
    # Vulkan backend (lavapipe on the CPU) and shader tools
    mesa-vulkan-drivers libvulkan-dev vulkan-validationlayers glslang-tools glslc spirv-tools
    # fuzzing (fuzz/, .ci/run): clang with libFuzzer and the sanitizer runtimes (libclang-rt,
    # only recommended by clang), and LLVM's OpenMP runtime, which clang's -fopenmp links
    clang libclang-rt-14-dev libomp-dev
    # Python package (python/, docs/python.md): headers, venv, and Debian's numpy, scipy and
    # pytest (cmake/HnussPython.cmake takes nanobind from PyPI into a venv in the build tree)
    python3-dev python3-venv python3-numpy python3-scipy python3-pytest
    # viewer (examples/viewer): GL entry points without a generated loader (libepoxy); the panel
    # (Dear ImGui 1.86: a static libimgui.a with its GLFW and OpenGL 3 backends, needs libstb);
    # PNG screenshots, read back by tests/test_viewer.cpp (libpng)
    libepoxy-dev libimgui-dev libstb-dev libpng-dev
)

# Installed with their recommends: GLFW opens several X11 extension libraries at run time
# (Xrandr, Xinerama, Xcursor, Xi) that libglfw3-dev only recommends.
DISPLAY_PACKAGES=(
    libglfw3-dev libgl-dev libegl-dev xvfb xauth
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    SUDO="sudo"
fi

export DEBIAN_FRONTEND=noninteractive
# A few tries: a mirror hiccup should not fail a CI run.
for attempt in 1 2 3; do
    if $SUDO apt-get update -q; then
        break
    fi
    if [ "$attempt" -eq 3 ]; then
        echo "install-deps: apt-get update failed" >&2
        exit 1
    fi
    sleep 10
done
$SUDO apt-get install -y -q --no-install-recommends "${PACKAGES[@]}"
$SUDO apt-get install -y -q "${DISPLAY_PACKAGES[@]}"
