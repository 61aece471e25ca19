// The Vulkan backend (osd::VulkanEvaluator; lavapipe on the CPU in CI). See device_backend.h.
#include <memory>

#include "device_backend.h"
#include "osd_kernels/vulkan/vk_evaluator.h"

namespace hnuss::viewer {

namespace {

struct VulkanApi {
    static constexpr const char* name = "vulkan";
    static constexpr const char* label = "Vulkan";
    using Device = osd::VulkanDevice;
    using Buffer = osd::VulkanBuffer<float>;
    using LimitTable = osd::VulkanLimitStencilTable<float>;
    using Evaluator = osd::VulkanEvaluator;
};

}  // namespace

std::unique_ptr<EvaluatorBackend> makeVulkanBackend() { return std::make_unique<DeviceBackend<VulkanApi>>(); }

}  // namespace hnuss::viewer
