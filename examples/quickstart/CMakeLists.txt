# The README's quick start (examples/quickstart/quickstart.cpp); tests/CMakeLists.txt runs it on a
# bundled mesh.
add_executable(hnuss_quickstart quickstart.cpp)
target_link_libraries(hnuss_quickstart PRIVATE hnuss::osd hnuss::far)
hnuss_target_warnings(hnuss_quickstart)
set_target_properties(hnuss_quickstart PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
