# The embedding example: how a renderer uses hnuss (tables once, evaluation every frame).
# This file works both ways:
#   - inside the hnuss build (examples/CMakeLists.txt adds it), against the in-tree targets, so
#     that a change of the API breaks the normal build and ctest runs it (tests/CMakeLists.txt);
#   - standalone, against an installed hnuss, as a user's project would (.ci/run does this):
#       cmake --install build --prefix /tmp/hnuss-install
#       cmake -S examples/embedding -B /tmp/hnuss-embedding -DCMAKE_PREFIX_PATH=/tmp/hnuss-install
#       cmake --build /tmp/hnuss-embedding && /tmp/hnuss-embedding/hnuss_embedding examples/data/torus_nonuniform.obj
if(CMAKE_SOURCE_DIR STREQUAL CMAKE_CURRENT_SOURCE_DIR)
    cmake_minimum_required(VERSION 3.25)
    project(hnuss_embedding LANGUAGES CXX)
    set(CMAKE_CXX_STANDARD 17)
    set(CMAKE_CXX_STANDARD_REQUIRED ON)
    find_package(hnuss REQUIRED)  # hnuss::far, hnuss::osd, and hnuss::osd_opencl when built with it
endif()

add_executable(hnuss_embedding embedding.cpp)
target_link_libraries(hnuss_embedding PRIVATE hnuss::far hnuss::osd)
if(TARGET hnuss::osd_opencl)
    target_link_libraries(hnuss_embedding PRIVATE hnuss::osd_opencl)
    target_compile_definitions(hnuss_embedding PRIVATE HNUSS_HAVE_OPENCL=1)
endif()
