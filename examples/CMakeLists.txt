# Examples: the `hnuss` command-line tool, benchmarks, and any further example folder that
# brings its own CMakeLists.txt (viewer, poisson, ...).

if(HNUSS_EXAMPLES)
    # What the tools share: where the bundled meshes are, outputs that are never written in place,
    # and the progress line of long operations.
    add_library(hnuss_examples_common STATIC common/output_file.cpp common/output_file.h common/progress.cpp
                common/progress.h common/data_directory.h)
    target_link_libraries(hnuss_examples_common PUBLIC hnuss::far)
    target_include_directories(hnuss_examples_common PUBLIC "${PROJECT_SOURCE_DIR}")
    hnuss_target_warnings(hnuss_examples_common)
    add_subdirectory(hnuss)

    # Further examples: every examples/<dir>/CMakeLists.txt (besides hnuss/ and bench/).
    file(GLOB _example_dirs LIST_DIRECTORIES true "${CMAKE_CURRENT_SOURCE_DIR}/*")
    foreach(_dir IN LISTS _example_dirs)
        get_filename_component(_name "${_dir}" NAME)
        if(IS_DIRECTORY "${_dir}" AND EXISTS "${_dir}/CMakeLists.txt"
           AND NOT _name STREQUAL "hnuss" AND NOT _name STREQUAL "bench")
            add_subdirectory(${_name})
        endif()
    endforeach()
endif()

# Benchmarks: one executable per examples/bench/*.cpp (each file has its own BENCHMARK_MAIN()),
# linked with google-benchmark, OpenSubdiv (the baseline) and hnuss.
set(_bench_enabled OFF)
if(HNUSS_BENCHMARKS)
    file(GLOB _bench_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp")
    find_package(benchmark QUIET)
    find_package(TBB QUIET)
    if(NOT _bench_sources)
        message(STATUS "hnuss: no examples/bench/*.cpp yet: no benchmarks")
    elseif(NOT benchmark_FOUND)
        message(WARNING "hnuss: google-benchmark not found (libbenchmark-dev): benchmarks skipped")
    elseif(NOT TARGET OpenSubdiv::osdCPU)
        message(WARNING "hnuss: OpenSubdiv not found (libosd-dev): benchmarks skipped")
    else()
        set(_bench_enabled ON)
        foreach(_src IN LISTS _bench_sources)
            get_filename_component(_stem "${_src}" NAME_WE)
            set(_target "bench_${_stem}")
            string(REGEX REPLACE "^bench_bench_" "bench_" _target "${_target}")
            add_executable(${_target} "${_src}")
            target_link_libraries(${_target} PRIVATE hnuss::osd hnuss::far
                                  benchmark::benchmark OpenSubdiv::osdCPU)
            target_compile_definitions(${_target} PRIVATE HNUSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
            if(TARGET hnuss_osd_opencl)
                target_link_libraries(${_target} PRIVATE hnuss::osd_opencl)
                target_compile_definitions(${_target} PRIVATE HNUSS_HAVE_OPENCL=1)
            endif()
            if(TARGET hnuss_osd_vulkan)
                target_link_libraries(${_target} PRIVATE hnuss::osd_vulkan)
                target_compile_definitions(${_target} PRIVATE HNUSS_HAVE_VULKAN=1)
            endif()
            # TBB: only to compare threading runtimes (bench_evaluators' hnuss_tbb).
            if(TARGET TBB::tbb)
                target_link_libraries(${_target} PRIVATE TBB::tbb)
                target_compile_definitions(${_target} PRIVATE HNUSS_HAVE_TBB=1)
            endif()
            hnuss_target_warnings(${_target})
            set_target_properties(${_target} PROPERTIES
                RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bench")
        endforeach()
    endif()
endif()
set(HNUSS_BUILD_BENCHMARKS ${_bench_enabled} PARENT_SCOPE)
