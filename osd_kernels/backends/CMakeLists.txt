# hnuss::osd_backends -- the list of this build's evaluation backends and a probe of each
# (osd_kernels/backends/backends.h), for programs that let the user choose one. Links every backend
# library built; HNUSS_OSD_HAVE_OPENCL / _VULKAN tell its header which.
hnuss_add_library(hnuss_osd_backends osd_backends osd_kernels/backends)
target_link_libraries(hnuss_osd_backends ${HNUSS_LIBRARY_SCOPE} hnuss::osd hnuss::far)
if(TARGET hnuss_osd_opencl)
    target_link_libraries(hnuss_osd_backends ${HNUSS_LIBRARY_SCOPE} hnuss::osd_opencl)
    target_compile_definitions(hnuss_osd_backends ${HNUSS_LIBRARY_SCOPE} HNUSS_OSD_HAVE_OPENCL=1)
endif()
if(TARGET hnuss_osd_vulkan)
    target_link_libraries(hnuss_osd_backends ${HNUSS_LIBRARY_SCOPE} hnuss::osd_vulkan)
    target_compile_definitions(hnuss_osd_backends ${HNUSS_LIBRARY_SCOPE} HNUSS_OSD_HAVE_VULKAN=1)
endif()
