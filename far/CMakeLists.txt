# hnuss::far -- topology, knot intervals, refinement, stencil and limit tables, OBJ I/O. No GPU code.
# far/*.h are the public headers (installed); far/internal/ holds the rules and helpers the public
# classes are built from (compiled in, not installed).
hnuss_add_library(hnuss_far far far)
file(GLOB _far_internal CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp"
                                          "${CMAKE_CURRENT_SOURCE_DIR}/internal/*.h")
target_sources(hnuss_far PRIVATE ${_far_internal})
# Eigen is used inside far only: no public header includes it, so users of hnuss::far need none.
target_link_libraries(hnuss_far PRIVATE $<BUILD_INTERFACE:Eigen3::Eigen>)
