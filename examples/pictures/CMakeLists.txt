# hnuss_pictures: writes the sample data (CSV) of the shape pictures of docs/shape.md; render.py
# (matplotlib, not needed by the build or CI) turns it into docs/images/*.png. See README.md here.
add_executable(hnuss_pictures hnuss_pictures.cpp)
target_link_libraries(hnuss_pictures PRIVATE hnuss::far)
target_compile_definitions(hnuss_pictures PRIVATE HNUSS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
hnuss_target_warnings(hnuss_pictures)
set_target_properties(hnuss_pictures PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}")
