# hnuss_poisson: Poisson's equation on HNUSS and Catmull-Clark bases (the paper's Section 5), built
# as ./build/hnuss_poisson. The solver is a library so that tests/test_poisson.cpp runs it too.
add_library(hnuss_poisson_lib STATIC discretization.h poisson.h poisson.cpp hnuss_basis.cpp catmark_basis.cpp)
target_link_libraries(hnuss_poisson_lib PUBLIC hnuss::far Eigen3::Eigen)
target_include_directories(hnuss_poisson_lib PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
# The Catmull-Clark basis needs OpenSubdiv (Far and Bfr); without it --scheme catmark is an error.
if(TARGET OpenSubdiv::osdCPU)
    target_link_libraries(hnuss_poisson_lib PUBLIC OpenSubdiv::osdCPU)
    target_compile_definitions(hnuss_poisson_lib PUBLIC HNUSS_HAVE_OPENSUBDIV=1)
endif()
hnuss_target_warnings(hnuss_poisson_lib)

add_executable(hnuss_poisson main.cpp)
target_link_libraries(hnuss_poisson PRIVATE hnuss_poisson_lib hnuss_examples_common)
target_compile_definitions(hnuss_poisson PRIVATE HNUSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hnuss_target_warnings(hnuss_poisson)
set_target_properties(hnuss_poisson PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
install(TARGETS hnuss_poisson RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})  # finds the meshes in ../share/hnuss/data
