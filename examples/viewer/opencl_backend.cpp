// The OpenCL backend (osd::ClEvaluator; PoCL on the CPU in CI). See device_backend.h.
#include <memory>

#include "device_backend.h"
#include "osd_kernels/opencl/cl_evaluator.h"

namespace hnuss::viewer {

namespace {

struct OpenCLApi {
    static constexpr const char* name = "opencl";
    static constexpr const char* label = "OpenCL";
    using Device = osd::ClDevice;
    using Buffer = osd::ClBuffer<float>;
    using LimitTable = osd::ClLimitStencilTable<float>;
    using Evaluator = osd::ClEvaluator;
};

}  // namespace

std::unique_ptr<EvaluatorBackend> makeOpenClBackend() { return std::make_unique<DeviceBackend<OpenCLApi>>(); }

}  // namespace hnuss::viewer
