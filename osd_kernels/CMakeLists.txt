# hnuss::osd -- evaluators (CPU serial, CPU threaded with OpenMP) over far's tables; the OpenCL and Vulkan
# evaluators are their own libraries (osd_kernels/opencl, osd_kernels/vulkan). osd_kernels/internal/
# holds what every backend shares and users do not need (compiled in, not installed).
hnuss_add_library(hnuss_osd osd osd_kernels)
file(GLOB _osd_internal CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/internal/*.cpp"
                                          "${CMAKE_CURRENT_SOURCE_DIR}/internal/*.h")
target_sources(hnuss_osd PRIVATE ${_osd_internal})
target_link_libraries(hnuss_osd ${HNUSS_LIBRARY_SCOPE} hnuss::far Threads::Threads OpenMP::OpenMP_CXX)
