cmake_minimum_required(VERSION 3.25)

# Release flags are -O2 (not CMake's default -O3). Set before project() so that a value given on
# the command line (-DCMAKE_CXX_FLAGS_RELEASE=...) still wins.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG" CACHE STRING "Flags used by the CXX compiler during Release builds.")

project(hnuss
    VERSION 0.1.0
    DESCRIPTION "Hybrid Non-Uniform Subdivision Surfaces"
    LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
    set_property(CACHE CMAKE_BUILD_TYPE PROPERTY STRINGS Debug Release RelWithDebInfo MinSizeRel)
endif()

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(GNUInstallDirs)
# Installed executables find hnuss's shared libraries (BUILD_SHARED_LIBS) beside their bin/.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
include(CMakePackageConfigHelpers)
include(HnussHelpers)

option(HNUSS_OPENCL "Build the OpenCL evaluator (when OpenCL is found)" ON)
option(HNUSS_VULKAN "Build the Vulkan evaluator (when Vulkan and glslc are found)" ON)
option(HNUSS_EXAMPLES "Build the examples (the hnuss command-line tool)" ON)
option(HNUSS_TESTS "Build the GoogleTest suites (when GTest is found)" ON)
option(HNUSS_BENCHMARKS "Build the benchmarks (when google-benchmark and OpenSubdiv are found)" ON)
set(HNUSS_PYTHON AUTO CACHE STRING "Build the Python package (nanobind): AUTO (when its environment can be made: cmake/HnussPython.cmake), ON (required), OFF")
set_property(CACHE HNUSS_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(HNUSS_FUZZ "Build the libFuzzer targets of fuzz/ (clang only; instruments everything with -fsanitize=fuzzer-no-link,address,undefined)" OFF)

# Sanitizers for a whole build (.ci/run: address,undefined for the test suite; thread for
# test_concurrency). UB is fatal, so that UBSan fails a test instead of printing a warning.
set(HNUSS_SANITIZE "" CACHE STRING "Build everything with -fsanitize=<list>, e.g. address,undefined or thread")
if(HNUSS_SANITIZE)
    add_compile_options(-fsanitize=${HNUSS_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
    add_link_options(-fsanitize=${HNUSS_SANITIZE})
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
        # gcc 12 with sanitizers at -O1 warns falsely inside libstdc++ (std::function in
        # std::regex, test_limit / test_viewer); the normal build keeps the warning.
        add_compile_options(-Wno-maybe-uninitialized)
    endif()
    if(HNUSS_SANITIZE MATCHES "thread")
        add_compile_definitions(HNUSS_TSAN=1)  # tests/test_concurrency.cpp: fewer repetitions
    endif()
endif()

# Fuzzing: every target of the build gets coverage instrumentation and ASan + UBSan (UB aborts),
# so that the fuzzer sees the library's branches and its sanitizers catch the library's bugs;
# fuzz/ links the fuzzer's main. Configure a separate build directory for it (.ci/run does).
if(HNUSS_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
        message(FATAL_ERROR "hnuss: HNUSS_FUZZ needs clang++ (libFuzzer is part of clang): "
                            "configure with -DCMAKE_CXX_COMPILER=clang++ (apt-get install clang libclang-rt-14-dev)")
    endif()
    add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                        -fno-omit-frame-pointer -gline-tables-only)
    add_link_options(-fsanitize=address,undefined)
endif()

# ---------------------------------------------------------------------------------------------
# Dependencies
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
# The threaded CPU evaluator (osd_kernels/omp_evaluator.h); libgomp comes with g++.
find_package(OpenMP REQUIRED COMPONENTS CXX)

# GPU backends: OpenCL builds hnuss::osd_opencl (osd_kernels/opencl), Vulkan hnuss::osd_vulkan
# (osd_kernels/vulkan; its shaders are compiled by glslc at build time).
set(HNUSS_HAVE_OPENCL OFF)
if(HNUSS_OPENCL)
    find_package(OpenCL QUIET)
    if(OpenCL_FOUND)
        set(HNUSS_HAVE_OPENCL ON)
    endif()
endif()

set(HNUSS_HAVE_VULKAN OFF)
if(HNUSS_VULKAN)
    find_package(Vulkan QUIET COMPONENTS glslc)
    if(Vulkan_FOUND AND Vulkan_glslc_FOUND)
        set(HNUSS_HAVE_VULKAN ON)
    endif()
endif()

# OpenSubdiv (reference for tests, baseline for benchmarks). Debian's own CMake config is broken,
# so use our find module (cmake/FindOpenSubdivDebian.cmake) -> OpenSubdiv::osdCPU.
find_package(OpenSubdivDebian MODULE QUIET)

# ---------------------------------------------------------------------------------------------
# Build-tree include layout: <hnuss/far/...> and <hnuss/osd_kernels/...> work inside the build
# too (the installed spelling), besides "far/..." from the repository root.
set(HNUSS_BUILD_INCLUDE_DIR "${PROJECT_BINARY_DIR}/include")
file(MAKE_DIRECTORY "${HNUSS_BUILD_INCLUDE_DIR}/hnuss")
foreach(_dir far osd_kernels)
    set(_link "${HNUSS_BUILD_INCLUDE_DIR}/hnuss/${_dir}")
    if(IS_SYMLINK "${_link}")
        file(REMOVE "${_link}")
    endif()
    if(NOT EXISTS "${_link}")
        file(CREATE_LINK "${PROJECT_SOURCE_DIR}/${_dir}" "${_link}" SYMBOLIC COPY_ON_ERROR)
    endif()
endforeach()

add_subdirectory(far)
add_subdirectory(osd_kernels)
if(HNUSS_HAVE_OPENCL)
    add_subdirectory(osd_kernels/opencl)
endif()
if(HNUSS_HAVE_VULKAN)
    add_subdirectory(osd_kernels/vulkan)
endif()
add_subdirectory(osd_kernels/backends)

set(HNUSS_BUILD_BENCHMARKS OFF)
if(HNUSS_EXAMPLES OR HNUSS_BENCHMARKS)
    add_subdirectory(examples)
endif()

if(HNUSS_FUZZ)
    add_subdirectory(fuzz)
endif()

set(HNUSS_BUILD_TESTS OFF)
if(HNUSS_TESTS)
    find_package(GTest QUIET)
    if(GTest_FOUND)
        set(HNUSS_BUILD_TESTS ON)
        enable_testing()
        add_subdirectory(tests)
    else()
        message(WARNING "hnuss: GTest not found (apt-get install libgtest-dev): tests are not built")
    endif()
endif()

if(NOT HNUSS_PYTHON STREQUAL "OFF")
    include(HnussPython)
    hnuss_python_environment()
    if(HNUSS_PYTHON_READY)
        add_subdirectory(python)
    endif()
endif()

# ---------------------------------------------------------------------------------------------
# Install and package config, one component per library:
#   find_package(hnuss [COMPONENTS far osd opencl vulkan backends]) -> hnuss::far, hnuss::osd,
#   hnuss::osd_opencl, hnuss::osd_vulkan, hnuss::osd_backends
# Each component has its own export file, so that far and osd need no GPU package (cmake/
# hnussConfig.cmake.in finds each requested component's dependencies first).
set(HNUSS_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/hnuss")
set(HNUSS_COMPONENTS far osd backends)
set(_component_far hnuss_far)
set(_component_osd hnuss_osd)
set(_component_backends hnuss_osd_backends)
if(TARGET hnuss_osd_opencl)
    list(APPEND HNUSS_COMPONENTS opencl)
    set(_component_opencl hnuss_osd_opencl)
endif()
if(TARGET hnuss_osd_vulkan)
    list(APPEND HNUSS_COMPONENTS vulkan)
    set(_component_vulkan hnuss_osd_vulkan)
endif()
foreach(_component IN LISTS HNUSS_COMPONENTS)
    install(TARGETS ${_component_${_component}}
        EXPORT hnuss_${_component}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(EXPORT hnuss_${_component}
        NAMESPACE hnuss::
        FILE hnuss_${_component}Targets.cmake
        DESTINATION ${HNUSS_INSTALL_CMAKEDIR})
endforeach()

configure_package_config_file(
    "${PROJECT_SOURCE_DIR}/cmake/hnussConfig.cmake.in"
    "${PROJECT_BINARY_DIR}/hnussConfig.cmake"
    INSTALL_DESTINATION ${HNUSS_INSTALL_CMAKEDIR})
write_basic_package_version_file(
    "${PROJECT_BINARY_DIR}/hnussConfigVersion.cmake"
    VERSION ${PROJECT_VERSION}
    COMPATIBILITY SameMajorVersion)
install(FILES
    "${PROJECT_BINARY_DIR}/hnussConfig.cmake"
    "${PROJECT_BINARY_DIR}/hnussConfigVersion.cmake"
    DESTINATION ${HNUSS_INSTALL_CMAKEDIR})
# The bundled meshes, for the installed tools (they look in ../share/hnuss/data beside their bin/).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/examples/data/" DESTINATION "${CMAKE_INSTALL_DATADIR}/hnuss/data"
        FILES_MATCHING PATTERN "*.obj")
install(FILES "${PROJECT_SOURCE_DIR}/LICENSE" DESTINATION "${CMAKE_INSTALL_DOCDIR}")

# ---------------------------------------------------------------------------------------------
# Summary
message(STATUS "hnuss ${PROJECT_VERSION} (${CMAKE_BUILD_TYPE})")
message(STATUS "  OpenCL      : ${HNUSS_HAVE_OPENCL} (option HNUSS_OPENCL=${HNUSS_OPENCL}; hnuss::osd_opencl)")
message(STATUS "  Vulkan      : ${HNUSS_HAVE_VULKAN} (option HNUSS_VULKAN=${HNUSS_VULKAN}; hnuss::osd_vulkan, shaders compiled by glslc)")
message(STATUS "  OpenSubdiv  : ${OpenSubdivDebian_FOUND} ${OpenSubdivDebian_VERSION}")
message(STATUS "  examples    : ${HNUSS_EXAMPLES}")
message(STATUS "  tests       : ${HNUSS_BUILD_TESTS}")
message(STATUS "  benchmarks  : ${HNUSS_BUILD_BENCHMARKS}")
message(STATUS "  fuzzers     : ${HNUSS_FUZZ}")
message(STATUS "  sanitizers  : ${HNUSS_SANITIZE}")
