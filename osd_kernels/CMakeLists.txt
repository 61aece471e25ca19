# hnuss::osd -- evaluators (CPU serial, CPU threaded with OpenMP) over far's tables; the OpenCL and Vulkan
# evaluators are their own libraries (osd_kernels/opencl, osd_kernels/vulkan).
hnuss_add_library(hnuss_osd osd osd_kernels)
target_link_libraries(hnuss_osd ${HNUSS_LIBRARY_SCOPE} hnuss::far Threads::Threads OpenMP::OpenMP_CXX)
