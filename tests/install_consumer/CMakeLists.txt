# A tiny project that uses an installed hnuss, as a user would:
#   cmake --install build --prefix /tmp/hnuss-install
#   cmake -S tests/install_consumer -B /tmp/hnuss-consumer -DCMAKE_PREFIX_PATH=/tmp/hnuss-install
#   cmake --build /tmp/hnuss-consumer && /tmp/hnuss-consumer/hnuss_consumer
# Not part of the main build (tests/CMakeLists.txt does not add it); .ci/run builds and runs it.
cmake_minimum_required(VERSION 3.25)
project(hnuss_install_consumer LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

# Only far and osd: no GPU package is needed for them.
find_package(hnuss REQUIRED COMPONENTS far osd)

add_executable(hnuss_consumer main.cpp)
target_link_libraries(hnuss_consumer PRIVATE hnuss::far hnuss::osd)
