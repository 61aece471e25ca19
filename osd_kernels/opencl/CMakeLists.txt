# hnuss::osd_opencl -- the OpenCL evaluator (OpenCL 1.2 C++ bindings; PoCL on the CPU here).
# The kernel source shaders/stencil_eval.cl is embedded as a string at configure time.
file(READ "${PROJECT_SOURCE_DIR}/shaders/stencil_eval.cl" HNUSS_STENCIL_EVAL_CL)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/shaders/stencil_eval.cl")
file(WRITE "${HNUSS_BUILD_INCLUDE_DIR}/hnuss_generated/stencil_eval_cl.h"
     "#pragma once\n// Generated from shaders/stencil_eval.cl by osd_kernels/opencl/CMakeLists.txt.\n"
     "static const char* const kStencilEvalClSource = R\"HNUSSCL(${HNUSS_STENCIL_EVAL_CL})HNUSSCL\";\n")
hnuss_add_library(hnuss_osd_opencl osd_opencl osd_kernels/opencl)
target_link_libraries(hnuss_osd_opencl ${HNUSS_LIBRARY_SCOPE} hnuss::osd hnuss::far OpenCL::OpenCL)
target_compile_definitions(hnuss_osd_opencl PRIVATE CL_HPP_TARGET_OPENCL_VERSION=120
                           CL_HPP_MINIMUM_OPENCL_VERSION=120 CL_HPP_ENABLE_EXCEPTIONS)
