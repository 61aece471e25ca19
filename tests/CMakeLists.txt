# GoogleTest suites: every tests/test_*.cpp is its own executable, its tests registered with
# ctest one by one (gtest_discover_tests). Run: ctest --test-dir build --output-on-failure
#
# Each test gets:
#   HNUSS_SOURCE_DIR="<repo root>"  to find tests/data and examples/data
#   HNUSS_BINARY_DIR="<build dir>"
#   HNUSS_CLI="<path of the hnuss tool>"  when the tool is built (and it is built first)
#   HNUSS_HAVE_OPENSUBDIV=1  and OpenSubdiv::osdCPU linked, when OpenSubdiv is found
#   HNUSS_HAVE_OPENCL=1 / HNUSS_HAVE_VULKAN=1  and hnuss::osd_opencl / hnuss::osd_vulkan linked,
#                            when those backends are built
#   test_poisson only: the Poisson example's solver (hnuss_poisson_lib), when the examples are built
# and runs with the repository root as its working directory. test_viewer also gets
#   HNUSS_VIEWER="<path of hnuss_viewer>" and libpng, or HNUSS_VIEWER_MISSING="<packages>" (it fails)
# and is skipped entirely when the examples are off (-DHNUSS_EXAMPLES=OFF).
include(GoogleTest)

file(GLOB _test_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp")
if(NOT _test_sources)
    message(STATUS "hnuss: no tests/test_*.cpp yet")
endif()

# PoCL needs a writable cache dir, else it reports no device (docs/conventions.md §5).
set(_test_env "POCL_CACHE_DIR=${PROJECT_BINARY_DIR}/pocl-cache")
file(MAKE_DIRECTORY "${PROJECT_BINARY_DIR}/pocl-cache")

# The viewer's test needs the examples; libpng reads its screenshots.
if(NOT HNUSS_EXAMPLES)
    list(FILTER _test_sources EXCLUDE REGEX "/test_viewer\\.cpp$")
endif()
find_package(PNG QUIET)
if(NOT PNG_FOUND)
    list(FILTER _test_sources EXCLUDE REGEX "/test_viewer\\.cpp$")
    message(WARNING "hnuss: libpng not found (apt-get install libpng-dev): test_viewer is not built")
endif()

foreach(_src IN LISTS _test_sources)
    get_filename_component(_name "${_src}" NAME_WE)
    # test_poisson runs the Poisson example's solver (examples/poisson): not without the examples.
    if(_name STREQUAL "test_poisson" AND NOT TARGET hnuss_poisson_lib)
        message(STATUS "hnuss: examples off: test_poisson is not built")
        continue()
    endif()
    add_executable(${_name} "${_src}")
    # Eigen: tests check eigenstructures and internal rules (hnuss::far does not export it).
    target_link_libraries(${_name} PRIVATE hnuss::osd hnuss::far GTest::gtest_main Eigen3::Eigen)
    if(_name STREQUAL "test_poisson")
        target_link_libraries(${_name} PRIVATE hnuss_poisson_lib)
    endif()
    target_compile_definitions(${_name} PRIVATE
        HNUSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
        HNUSS_BINARY_DIR="${PROJECT_BINARY_DIR}")
    if(TARGET OpenSubdiv::osdCPU)
        target_link_libraries(${_name} PRIVATE OpenSubdiv::osdCPU)
        target_compile_definitions(${_name} PRIVATE HNUSS_HAVE_OPENSUBDIV=1)
    endif()
    if(TARGET hnuss_osd_opencl)
        target_link_libraries(${_name} PRIVATE hnuss::osd_opencl)
        target_compile_definitions(${_name} PRIVATE HNUSS_HAVE_OPENCL=1)
    endif()
    if(TARGET hnuss_osd_vulkan)
        target_link_libraries(${_name} PRIVATE hnuss::osd_vulkan)
        target_compile_definitions(${_name} PRIVATE HNUSS_HAVE_VULKAN=1)
    endif()
    if(TARGET hnuss)
        target_compile_definitions(${_name} PRIVATE HNUSS_CLI="$<TARGET_FILE:hnuss>")
        add_dependencies(${_name} hnuss)
    endif()
    if(_name STREQUAL "test_boundary_ep" OR _name STREQUAL "test_corners" OR _name STREQUAL "test_creases" OR
       _name STREQUAL "test_smooth_corners" OR _name STREQUAL "test_infinite_creases")
        # OpenSubdiv's Catmull–Clark limit on the same control faces (examples/shape).
        target_sources(${_name} PRIVATE "${PROJECT_SOURCE_DIR}/examples/shape/catmark_samples.cpp")
    endif()
    if(_name STREQUAL "test_fuzz_regressions")
        # The fuzz targets' bodies and oracles (fuzz/fuzz_targets.h), run on the kept inputs.
        target_sources(${_name} PRIVATE "${PROJECT_SOURCE_DIR}/fuzz/fuzz_targets.cpp")
    endif()
    if(_name STREQUAL "test_viewer")
        target_link_libraries(${_name} PRIVATE PNG::PNG)
        if(TARGET hnuss_viewer)
            target_compile_definitions(${_name} PRIVATE HNUSS_VIEWER="$<TARGET_FILE:hnuss_viewer>")
            add_dependencies(${_name} hnuss_viewer)
        else()
            get_property(_viewer_missing GLOBAL PROPERTY HNUSS_VIEWER_MISSING)
            target_compile_definitions(${_name} PRIVATE HNUSS_VIEWER_MISSING="${_viewer_missing}")
        endif()
    endif()
    hnuss_target_warnings(${_name})
    set_target_properties(${_name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/tests")
    gtest_discover_tests(${_name}
        WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
        DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "${_test_env}")
endforeach()

# The embedding example (examples/embedding), built in-tree, runs on a bundled mesh; .ci/run also
# builds it against the installed package.
if(TARGET hnuss_embedding)
    add_test(NAME embedding_example
             COMMAND hnuss_embedding "${PROJECT_SOURCE_DIR}/examples/data/torus_nonuniform.obj")
    set_tests_properties(embedding_example PROPERTIES ENVIRONMENT "${_test_env}"
                         PASS_REGULAR_EXPRESSION "agrees with the CPU|no OpenCL in this build")
endif()

# Every public header compiles on its own, and osd_kernels reaches only far's table types
# (tests/check_headers.cmake). GPU headers are checked where their backend is built.
file(GLOB _public_headers RELATIVE "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/far/*.h"
     "${PROJECT_SOURCE_DIR}/osd_kernels/*.h")
set(_header_includes "${PROJECT_SOURCE_DIR}" "${HNUSS_BUILD_INCLUDE_DIR}")
if(TARGET hnuss_osd_opencl)
    file(GLOB _cl_headers RELATIVE "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/osd_kernels/opencl/*.h")
    list(APPEND _public_headers ${_cl_headers})
    list(APPEND _header_includes ${OpenCL_INCLUDE_DIRS})
endif()
if(TARGET hnuss_osd_vulkan)
    file(GLOB _vk_headers RELATIVE "${PROJECT_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}/osd_kernels/vulkan/*.h")
    list(APPEND _public_headers ${_vk_headers})
    list(APPEND _header_includes ${Vulkan_INCLUDE_DIRS})
endif()
add_test(NAME PublicHeaders.CompileAloneAndKeepTheLayers
         COMMAND "${CMAKE_COMMAND}" "-DCXX=${CMAKE_CXX_COMPILER}" "-DSOURCE_DIR=${PROJECT_SOURCE_DIR}"
                 "-DINCLUDE_DIRS=${_header_includes}" "-DHEADERS=${_public_headers}"
                 -P "${CMAKE_CURRENT_SOURCE_DIR}/check_headers.cmake")

# The README's quick start, on the cube: six faces, one limit point each.
if(TARGET hnuss_quickstart)
    add_test(NAME Quickstart.PrintsTheLimitAtEveryFaceCentre
             COMMAND hnuss_quickstart "${PROJECT_SOURCE_DIR}/examples/data/cube.obj")
    set_tests_properties(Quickstart.PrintsTheLimitAtEveryFaceCentre PROPERTIES
        PASS_REGULAR_EXPRESSION "face 5: [-0-9.]+ [-0-9.]+ [-0-9.]+\n$")
endif()
