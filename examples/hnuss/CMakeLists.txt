# The `hnuss` command-line tool (info, refine, eval, limit, stencils, bench), built as
# ./build/hnuss at the top of the build tree.
file(GLOB _hnuss_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.cpp")
if(NOT _hnuss_sources)
    message(STATUS "hnuss: no examples/hnuss/*.cpp yet: the hnuss tool is not built")
    return()
endif()

add_executable(hnuss ${_hnuss_sources})
target_link_libraries(hnuss PRIVATE hnuss::osd hnuss::far OpenMP::OpenMP_CXX)
# `hnuss bench` compares with OpenSubdiv's evaluators when it is found.
if(TARGET OpenSubdiv::osdCPU)
    target_link_libraries(hnuss PRIVATE OpenSubdiv::osdCPU)
    target_compile_definitions(hnuss PRIVATE HNUSS_HAVE_OPENSUBDIV=1)
endif()
if(TARGET hnuss_osd_opencl)
    target_link_libraries(hnuss PRIVATE hnuss::osd_opencl)
    target_compile_definitions(hnuss PRIVATE HNUSS_HAVE_OPENCL=1)
endif()
target_include_directories(hnuss PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
hnuss_target_warnings(hnuss)
set_target_properties(hnuss PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
install(TARGETS hnuss RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
