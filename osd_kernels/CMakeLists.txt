# hnuss::osd -- evaluators (CPU serial, CPU threaded with OpenMP; OpenCL and Vulkan later) over far's tables.
hnuss_add_library(hnuss_osd osd osd_kernels)
target_link_libraries(hnuss_osd ${HNUSS_LIBRARY_SCOPE} hnuss::far Threads::Threads OpenMP::OpenMP_CXX)
