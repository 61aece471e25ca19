// What the Vulkan evaluator's files share about a device: the Vulkan handles behind VulkanDevice,
// the result check, and the constants that mirror shaders/stencil_eval.comp. Private to
// osd_kernels/vulkan (not installed).
#pragma once

#include <vulkan/vulkan.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../vk_evaluator.h"

namespace hnuss::osd {
namespace vk {

constexpr uint32_t kWorkgroupSize = 64;    // local_size_x of shaders/stencil_eval.comp
constexpr uint32_t kMaxBlock = 16;         // elements one pass over a stencil accumulates
constexpr uint32_t kNumBindings = 9;       // bindings 0..8 of shaders/stencil_eval.comp
constexpr uint32_t kNumPushConstants = 10;  // struct Push of shaders/stencil_eval.comp
constexpr VkDeviceSize kMinBufferBytes = 16;  // a zero-size VkBuffer is invalid
constexpr VkDeviceSize kStagingBytes = VkDeviceSize(64) << 20;  // staging copies go in slices of this

// Throws far::Error "Vulkan: <what> failed (<VkResult name>)" unless r is VK_SUCCESS.
void check(VkResult r, const std::string& what);

// A Vulkan info struct, zeroed, with its sType.
template <class T>
T vkStruct(VkStructureType type) {
    T value{};
    value.sType = type;
    return value;
}

// What the validation layer reports, kept for validationMessages() and passed on to onMessage.
struct MessageLog {
    mutable std::mutex mutex;
    std::vector<std::string> messages;
    std::function<void(const std::string&)> onMessage;

    void add(const std::string& m) {
        {
            std::lock_guard<std::mutex> lock(mutex);
            messages.push_back(m);
        }
        if (onMessage) onMessage(m);
    }
};

struct PipelineKey {
    bool isDouble = false, limit = false, withDu = false, withDv = false;
    uint32_t length = 0;
    bool operator<(const PipelineKey& o) const {
        return std::tie(isDouble, limit, withDu, withDv, length) <
               std::tie(o.isDouble, o.limit, o.withDu, o.withDv, o.length);
    }
};

}  // namespace vk

struct VulkanDevice::Impl {
    vk::MessageLog log;  // outlives the instance (the messenger writes into it until vkDestroyInstance)
    VkInstance instance = VK_NULL_HANDLE;
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    PFN_vkDestroyDebugUtilsMessengerEXT destroyMessenger = nullptr;
    VkPhysicalDevice physical = VK_NULL_HANDLE;
    VkDevice device = VK_NULL_HANDLE;
    uint32_t queueFamily = 0;
    VkQueue queue = VK_NULL_HANDLE;
    VkCommandPool commandPool = VK_NULL_HANDLE;
    VkCommandBuffer commands = VK_NULL_HANDLE;
    VkFence fence = VK_NULL_HANDLE;
    VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
    VkPipelineLayout pipelineLayout = VK_NULL_HANDLE;
    std::map<std::pair<bool, bool>, VkShaderModule> modules;  // (double, limit)
    std::map<vk::PipelineKey, VkPipeline> pipelines;
    VkPhysicalDeviceMemoryProperties memory{};
    bool preferMapped = false;  // device memory is host-visible: map it instead of staging
    bool fp64 = false;
    uint32_t maxStorageBuffersPerStage = 0;
    std::string description;
    VulkanLimits limits;
    std::atomic<int64_t> dispatches{0};
    std::mutex queueMutex;     // the command buffer, the fence and the queue
    std::mutex pipelineMutex;  // modules and pipelines

    ~Impl();

    // A memory type among `allowed` with all of `required`, preferring one that also has
    // `preferred`; UINT32_MAX if none.
    uint32_t memoryType(uint32_t allowed, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) const;

    // Records `record` into the device's command buffer between two full memory barriers (so
    // that earlier submissions' writes are visible to it and its writes to the host), submits it
    // and waits for it to complete.
    void submit(const std::function<void(VkCommandBuffer)>& record);

    // Earlier writes (any stage) made visible to `dstAccess` of later commands.
    static void memoryBarrier(VkCommandBuffer cb, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                              VkAccessFlags dstAccess);

    // The SPIR-V of one (element type, table kind) variant, loaded once.
    VkShaderModule module(bool isDouble, bool limit);

    // Built once per key and kept: the vertex length and the derivative outputs are
    // specialization constants of shaders/stencil_eval.comp.
    VkPipeline pipeline(const vk::PipelineKey& key);
};

}  // namespace hnuss::osd
