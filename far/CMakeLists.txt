# hnuss::far -- topology, knot intervals, refinement, stencil tables, OBJ I/O. No GPU code.
hnuss_add_library(hnuss_far far far)
target_link_libraries(hnuss_far ${HNUSS_LIBRARY_SCOPE} Eigen3::Eigen)
