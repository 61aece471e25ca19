// The Vulkan evaluator (vk_evaluator.h): instance and device setup, buffers and their transfers,
// tables cut into chunks at upload, compute pipelines built from the SPIR-V that glslc compiled
// at build time, and evaluations split into dispatches that each fit the device's limits.
#include "vk_evaluator.h"

#include <vulkan/vulkan.h>

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <cstring>
#include <map>
#include <mutex>
#include <tuple>
#include <utility>

#include "../../far/error.h"
#include "../internal/call_checks.h"
#include "../internal/chunk_plan.h"
#include "hnuss_generated/stencil_eval_spv.h"

namespace hnuss::osd {

using far::Error;

namespace {

constexpr uint32_t kWorkgroupSize = 64;    // local_size_x of shaders/stencil_eval.comp
constexpr uint32_t kMaxBlock = 16;         // elements one pass over a stencil accumulates
constexpr uint32_t kNumBindings = 9;       // bindings 0..8 of shaders/stencil_eval.comp
constexpr uint32_t kNumPushConstants = 10;  // struct Push of shaders/stencil_eval.comp
constexpr VkDeviceSize kMinBufferBytes = 16;  // a zero-size VkBuffer is invalid
constexpr VkDeviceSize kStagingBytes = VkDeviceSize(64) << 20;  // staging copies go in slices of this

std::string resultName(VkResult r) {
    switch (r) {
        case VK_NOT_READY: return "VK_NOT_READY";
        case VK_TIMEOUT: return "VK_TIMEOUT";
        case VK_ERROR_OUT_OF_HOST_MEMORY: return "VK_ERROR_OUT_OF_HOST_MEMORY";
        case VK_ERROR_OUT_OF_DEVICE_MEMORY: return "VK_ERROR_OUT_OF_DEVICE_MEMORY";
        case VK_ERROR_INITIALIZATION_FAILED: return "VK_ERROR_INITIALIZATION_FAILED";
        case VK_ERROR_DEVICE_LOST: return "VK_ERROR_DEVICE_LOST";
        case VK_ERROR_MEMORY_MAP_FAILED: return "VK_ERROR_MEMORY_MAP_FAILED";
        case VK_ERROR_LAYER_NOT_PRESENT: return "VK_ERROR_LAYER_NOT_PRESENT";
        case VK_ERROR_EXTENSION_NOT_PRESENT: return "VK_ERROR_EXTENSION_NOT_PRESENT";
        case VK_ERROR_FEATURE_NOT_PRESENT: return "VK_ERROR_FEATURE_NOT_PRESENT";
        case VK_ERROR_INCOMPATIBLE_DRIVER: return "VK_ERROR_INCOMPATIBLE_DRIVER";
        case VK_ERROR_TOO_MANY_OBJECTS: return "VK_ERROR_TOO_MANY_OBJECTS";
        case VK_ERROR_FRAGMENTED_POOL: return "VK_ERROR_FRAGMENTED_POOL";
        case VK_ERROR_OUT_OF_POOL_MEMORY: return "VK_ERROR_OUT_OF_POOL_MEMORY";
        default: return "VkResult " + std::to_string(static_cast<int>(r));
    }
}

void check(VkResult r, const std::string& what) {
    if (r != VK_SUCCESS) throw Error("Vulkan: " + what + " failed (" + resultName(r) + ")");
}

// A Vulkan info struct, zeroed, with its sType.
template <class T>
T vkStruct(VkStructureType type) {
    T value{};
    value.sType = type;
    return value;
}

std::string versionText(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v));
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

VKAPI_ATTR VkBool32 VKAPI_CALL recordMessage(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                             VkDebugUtilsMessageTypeFlagsEXT types,
                                             const VkDebugUtilsMessengerCallbackDataEXT* data, void* log) {
    std::string m = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning";
    if (types & VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT) m += " (validation)";
    if (types & VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT) m += " (performance)";
    m += ": ";
    m += data && data->pMessage ? data->pMessage : "(no message)";
    static_cast<MessageLog*>(log)->add(m);
    return VK_FALSE;  // never abort the call that triggered it
}

bool hasLayer(const char* name) {
    uint32_t n = 0;
    if (vkEnumerateInstanceLayerProperties(&n, nullptr) != VK_SUCCESS) return false;
    std::vector<VkLayerProperties> layers(n);
    if (vkEnumerateInstanceLayerProperties(&n, layers.data()) != VK_SUCCESS) return false;
    for (const VkLayerProperties& l : layers)
        if (std::strcmp(l.layerName, name) == 0) return true;
    return false;
}

bool hasInstanceExtension(const char* layer, const char* name) {
    uint32_t n = 0;
    if (vkEnumerateInstanceExtensionProperties(layer, &n, nullptr) != VK_SUCCESS) return false;
    std::vector<VkExtensionProperties> extensions(n);
    if (vkEnumerateInstanceExtensionProperties(layer, &n, extensions.data()) != VK_SUCCESS) return false;
    for (const VkExtensionProperties& e : extensions)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

bool hasDeviceExtension(VkPhysicalDevice device, const char* name) {
    uint32_t n = 0;
    if (vkEnumerateDeviceExtensionProperties(device, nullptr, &n, nullptr) != VK_SUCCESS) return false;
    std::vector<VkExtensionProperties> extensions(n);
    if (vkEnumerateDeviceExtensionProperties(device, nullptr, &n, extensions.data()) != VK_SUCCESS) return false;
    for (const VkExtensionProperties& e : extensions)
        if (std::strcmp(e.extensionName, name) == 0) return true;
    return false;
}

// Lower is preferred: GPUs first, then the rest (lavapipe is a CPU device).
int typeRank(VkPhysicalDeviceType t) {
    switch (t) {
        case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 0;
        case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 1;
        case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
        case VK_PHYSICAL_DEVICE_TYPE_CPU: return 3;
        default: return 4;
    }
}

struct PipelineKey {
    bool isDouble = false, limit = false, withDu = false, withDv = false;
    uint32_t length = 0;
    bool operator<(const PipelineKey& o) const {
        return std::tie(isDouble, limit, withDu, withDv, length) <
               std::tie(o.isDouble, o.limit, o.withDu, o.withDv, o.length);
    }
};

}  // namespace

// ---------------------------------------------------------------------------------------------

struct VulkanDevice::Impl {
    MessageLog log;  // outlives the instance (the messenger writes into it until vkDestroyInstance)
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
    std::map<PipelineKey, VkPipeline> pipelines;
    VkPhysicalDeviceMemoryProperties memory{};
    bool preferMapped = false;  // device memory is host-visible: map it instead of staging
    bool fp64 = false;
    uint32_t maxStorageBuffersPerStage = 0;
    std::string description;
    VulkanLimits limits;
    std::atomic<int64_t> dispatches{0};
    std::mutex queueMutex;     // the command buffer, the fence and the queue
    std::mutex pipelineMutex;  // modules and pipelines

    ~Impl() {
        if (device) {
            vkDeviceWaitIdle(device);
            for (auto& p : pipelines) vkDestroyPipeline(device, p.second, nullptr);
            for (auto& m : modules) vkDestroyShaderModule(device, m.second, nullptr);
            if (pipelineLayout) vkDestroyPipelineLayout(device, pipelineLayout, nullptr);
            if (setLayout) vkDestroyDescriptorSetLayout(device, setLayout, nullptr);
            if (fence) vkDestroyFence(device, fence, nullptr);
            if (commandPool) vkDestroyCommandPool(device, commandPool, nullptr);  // frees `commands`
            vkDestroyDevice(device, nullptr);
        }
        if (messenger && destroyMessenger) destroyMessenger(instance, messenger, nullptr);
        if (instance) vkDestroyInstance(instance, nullptr);
    }

    // A memory type among `allowed` with all of `required`, preferring one that also has
    // `preferred`; UINT32_MAX if none.
    uint32_t memoryType(uint32_t allowed, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) const {
        uint32_t fallback = UINT32_MAX;
        for (uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
            if (!(allowed & (1u << i))) continue;
            const VkMemoryPropertyFlags f = memory.memoryTypes[i].propertyFlags;
            if ((f & required) != required) continue;
            if ((f & preferred) == preferred) return i;
            if (fallback == UINT32_MAX) fallback = i;
        }
        return fallback;
    }

    // Records `record` into the device's command buffer between two full memory barriers (so
    // that earlier submissions' writes are visible to it and its writes to the host), submits it
    // and waits for it to complete.
    void submit(const std::function<void(VkCommandBuffer)>& record) {
        std::lock_guard<std::mutex> lock(queueMutex);
        check(vkResetCommandBuffer(commands, 0), "resetting the command buffer");
        auto begin = vkStruct<VkCommandBufferBeginInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO);
        begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
        check(vkBeginCommandBuffer(commands, &begin), "beginning a command buffer");
        memoryBarrier(commands, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT,
                      VK_ACCESS_MEMORY_READ_BIT | VK_ACCESS_MEMORY_WRITE_BIT);
        record(commands);
        auto toHost = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        toHost.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
        toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
        vkCmdPipelineBarrier(commands, VK_PIPELINE_STAGE_ALL_COMMANDS_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost,
                             0, nullptr, 0, nullptr);
        check(vkEndCommandBuffer(commands), "recording a command buffer");
        check(vkResetFences(device, 1, &fence), "resetting a fence");
        auto info = vkStruct<VkSubmitInfo>(VK_STRUCTURE_TYPE_SUBMIT_INFO);
        info.commandBufferCount = 1;
        info.pCommandBuffers = &commands;
        check(vkQueueSubmit(queue, 1, &info, fence), "submitting to the queue");
        check(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX), "waiting for the queue");
    }

    // Earlier writes (any stage) made visible to `dstAccess` of later commands.
    static void memoryBarrier(VkCommandBuffer cb, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                              VkAccessFlags dstAccess) {
        auto b = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
        b.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
        b.dstAccessMask = dstAccess;
        vkCmdPipelineBarrier(cb, src, dst, 0, 1, &b, 0, nullptr, 0, nullptr);
    }

    VkShaderModule module(bool isDouble, bool limit) {
        auto it = modules.find({isDouble, limit});
        if (it != modules.end()) return it->second;
        const uint32_t* code = nullptr;
        size_t bytes = 0;
        if (isDouble) {
            code = limit ? kStencilEvalSpv_double_limit : kStencilEvalSpv_double_stencil;
            bytes = limit ? sizeof(kStencilEvalSpv_double_limit) : sizeof(kStencilEvalSpv_double_stencil);
        } else {
            code = limit ? kStencilEvalSpv_float_limit : kStencilEvalSpv_float_stencil;
            bytes = limit ? sizeof(kStencilEvalSpv_float_limit) : sizeof(kStencilEvalSpv_float_stencil);
        }
        auto info = vkStruct<VkShaderModuleCreateInfo>(VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO);
        info.codeSize = bytes;
        info.pCode = code;
        VkShaderModule m = VK_NULL_HANDLE;
        check(vkCreateShaderModule(device, &info, nullptr, &m), "creating the stencil shader module");
        modules.emplace(std::make_pair(isDouble, limit), m);
        return m;
    }

    // Built once per key and kept: the vertex length and the derivative outputs are
    // specialization constants of shaders/stencil_eval.comp.
    VkPipeline pipeline(const PipelineKey& key) {
        std::lock_guard<std::mutex> lock(pipelineMutex);
        auto it = pipelines.find(key);
        if (it != pipelines.end()) return it->second;
        struct Constants {
            uint32_t length, block;
            VkBool32 withDu, withDv;
        } constants{key.length, std::min(key.length, kMaxBlock), key.withDu, key.withDv};
        const VkSpecializationMapEntry entries[] = {
            {0, offsetof(Constants, length), sizeof(uint32_t)},
            {1, offsetof(Constants, block), sizeof(uint32_t)},
            {2, offsetof(Constants, withDu), sizeof(VkBool32)},
            {3, offsetof(Constants, withDv), sizeof(VkBool32)},
        };
        VkSpecializationInfo spec{};
        spec.mapEntryCount = key.limit ? 4 : 2;
        spec.pMapEntries = entries;
        spec.dataSize = sizeof(Constants);
        spec.pData = &constants;
        auto info = vkStruct<VkComputePipelineCreateInfo>(VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO);
        info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
        info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
        info.stage.module = module(key.isDouble, key.limit);
        info.stage.pName = "main";
        info.stage.pSpecializationInfo = &spec;
        info.layout = pipelineLayout;
        VkPipeline p = VK_NULL_HANDLE;
        check(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &info, nullptr, &p),
              "building the stencil pipeline (" + std::string(key.isDouble ? "double" : "float") + ", length " +
                  std::to_string(key.length) + ")");
        pipelines.emplace(key, p);
        return p;
    }
};

namespace {

// A VkBuffer with its own memory, mapped when that memory is host-visible and coherent.
class DeviceBuffer {
public:
    enum class Use { Storage, Staging };

    DeviceBuffer() = default;
    DeviceBuffer(VulkanDevice::Impl& dev, VkDeviceSize bytes, Use use) : device_(dev.device) {
        bytes = std::max(bytes, kMinBufferBytes);
        if (bytes > static_cast<VkDeviceSize>(dev.limits.maxMemoryAllocationSize))
            throw Error("Vulkan: a buffer of " + std::to_string(bytes) + " bytes exceeds maxMemoryAllocationSize (" +
                        std::to_string(dev.limits.maxMemoryAllocationSize) + " bytes) of " + dev.description);
        auto info = vkStruct<VkBufferCreateInfo>(VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO);
        info.size = bytes;
        info.usage = use == Use::Storage ? VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT |
                                               VK_BUFFER_USAGE_TRANSFER_DST_BIT
                                         : VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
        info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
        check(vkCreateBuffer(device_, &info, nullptr, &buffer_), "creating a buffer of " + std::to_string(bytes) + " bytes");
        VkMemoryRequirements req{};
        vkGetBufferMemoryRequirements(device_, buffer_, &req);
        constexpr VkMemoryPropertyFlags mappable = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
        uint32_t type = UINT32_MAX;
        if (use == Use::Staging)
            type = dev.memoryType(req.memoryTypeBits, mappable, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
        else if (dev.preferMapped)
            type = dev.memoryType(req.memoryTypeBits, mappable | VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, 0);
        if (type == UINT32_MAX && use == Use::Storage)
            type = dev.memoryType(req.memoryTypeBits, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
        if (type == UINT32_MAX) {
            destroy();
            throw Error("Vulkan: no memory type for a " + std::string(use == Use::Staging ? "staging" : "storage") +
                        " buffer on " + dev.description);
        }
        auto alloc = vkStruct<VkMemoryAllocateInfo>(VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO);
        alloc.allocationSize = req.size;
        alloc.memoryTypeIndex = type;
        const VkResult r = vkAllocateMemory(device_, &alloc, nullptr, &memory_);
        if (r != VK_SUCCESS) {
            destroy();
            check(r, "allocating " + std::to_string(req.size) + " bytes of device memory");
        }
        size_ = bytes;
        try {
            check(vkBindBufferMemory(device_, buffer_, memory_, 0), "binding buffer memory");
            // Staging buffers are always mapped; storage buffers only where the device prefers it
            // (not with VulkanOptions::forceStaging).
            const bool isMappable = (dev.memory.memoryTypes[type].propertyFlags & mappable) == mappable;
            if (isMappable && (use == Use::Staging || dev.preferMapped)) {
                void* p = nullptr;
                check(vkMapMemory(device_, memory_, 0, VK_WHOLE_SIZE, 0, &p), "mapping device memory");
                mapped_ = static_cast<unsigned char*>(p);
            }
        } catch (...) {
            destroy();
            throw;
        }
    }
    ~DeviceBuffer() { destroy(); }
    DeviceBuffer(const DeviceBuffer&) = delete;
    DeviceBuffer& operator=(const DeviceBuffer&) = delete;
    DeviceBuffer(DeviceBuffer&& o) noexcept { *this = std::move(o); }
    DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
        if (this != &o) {
            destroy();
            std::swap(device_, o.device_);
            std::swap(buffer_, o.buffer_);
            std::swap(memory_, o.memory_);
            std::swap(size_, o.size_);
            std::swap(mapped_, o.mapped_);
        }
        return *this;
    }

    VkBuffer buffer() const { return buffer_; }
    VkDeviceSize size() const { return size_; }
    unsigned char* mapped() const { return mapped_; }

private:
    void destroy() {
        if (!device_) return;
        if (mapped_) vkUnmapMemory(device_, memory_);
        if (buffer_) vkDestroyBuffer(device_, buffer_, nullptr);
        if (memory_) vkFreeMemory(device_, memory_, nullptr);
        buffer_ = VK_NULL_HANDLE;
        memory_ = VK_NULL_HANDLE;
        mapped_ = nullptr;
        size_ = 0;
    }

    VkDevice device_ = VK_NULL_HANDLE;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    unsigned char* mapped_ = nullptr;
};

// Host -> buffer: directly into mapped memory, else through a staging buffer in slices.
void copyToDevice(VulkanDevice::Impl& dev, const DeviceBuffer& to, VkDeviceSize at, const void* from,
                  VkDeviceSize bytes) {
    if (bytes == 0) return;
    if (to.mapped()) {
        std::memcpy(to.mapped() + at, from, bytes);
        return;
    }
    DeviceBuffer staging(dev, std::min(bytes, kStagingBytes), DeviceBuffer::Use::Staging);
    for (VkDeviceSize done = 0; done < bytes;) {
        const VkDeviceSize n = std::min(bytes - done, kStagingBytes);
        std::memcpy(staging.mapped(), static_cast<const unsigned char*>(from) + done, n);
        dev.submit([&](VkCommandBuffer cb) {
            const VkBufferCopy region{0, at + done, n};
            vkCmdCopyBuffer(cb, staging.buffer(), to.buffer(), 1, &region);
        });
        done += n;
    }
}

// Buffer -> host, the same way round.
void copyFromDevice(VulkanDevice::Impl& dev, const DeviceBuffer& from, VkDeviceSize at, void* to,
                    VkDeviceSize bytes) {
    if (bytes == 0) return;
    if (from.mapped()) {
        std::memcpy(to, from.mapped() + at, bytes);
        return;
    }
    DeviceBuffer staging(dev, std::min(bytes, kStagingBytes), DeviceBuffer::Use::Staging);
    for (VkDeviceSize done = 0; done < bytes;) {
        const VkDeviceSize n = std::min(bytes - done, kStagingBytes);
        dev.submit([&](VkCommandBuffer cb) {
            const VkBufferCopy region{at + done, 0, n};
            vkCmdCopyBuffer(cb, from.buffer(), staging.buffer(), 1, &region);
        });
        std::memcpy(static_cast<unsigned char*>(to) + done, staging.mapped(), n);
        done += n;
    }
}

template <class T>
DeviceBuffer uploadArray(VulkanDevice::Impl& dev, const std::vector<T>& host) {
    const VkDeviceSize bytes = static_cast<VkDeviceSize>(host.size()) * sizeof(T);
    DeviceBuffer b(dev, bytes, DeviceBuffer::Use::Storage);
    copyToDevice(dev, b, 0, host.data(), bytes);
    return b;
}

void requireDouble(const VulkanDevice& device, size_t realSize) {
    if (realSize == 8 && !device.supportsDouble())
        throw Error("Vulkan: " + device.description() + " has no double precision (shaderFloat64)");
}

}  // namespace

// ---------------------------------------------------------------------------------------------

VulkanDevice::VulkanDevice() : impl_(new Impl) {}
VulkanDevice::~VulkanDevice() = default;

std::shared_ptr<VulkanDevice> VulkanDevice::create(const VulkanOptions& options) {
    if (options.maxBindingBytes < 0 || (options.maxBindingBytes > 0 && options.maxBindingBytes < 256))
        throw Error("VulkanOptions: maxBindingBytes " + std::to_string(options.maxBindingBytes) +
                    " must be 0 (the device's limit) or at least 256");
    // Through vkGetInstanceProcAddr: a 1.0 loader does not have vkEnumerateInstanceVersion.
    uint32_t loaderVersion = VK_API_VERSION_1_0;
    auto enumerateVersion = reinterpret_cast<PFN_vkEnumerateInstanceVersion>(
        vkGetInstanceProcAddr(VK_NULL_HANDLE, "vkEnumerateInstanceVersion"));
    if (enumerateVersion) enumerateVersion(&loaderVersion);
    if (loaderVersion < VK_API_VERSION_1_1)
        throw Error("Vulkan: the loader supports Vulkan " + versionText(loaderVersion) +
                    " only, hnuss needs 1.1 (on Debian: libvulkan1)");

    std::shared_ptr<VulkanDevice> d(new VulkanDevice);
    Impl& m = d->impl();
    m.log.onMessage = options.onMessage;

    const char* const kValidationLayer = "VK_LAYER_KHRONOS_validation";
    std::vector<const char*> layers, extensions;
    bool validationFeatures = false;
    if (options.validation) {
        if (!hasLayer(kValidationLayer))
            throw Error("Vulkan: validation layer VK_LAYER_KHRONOS_validation not found (on Debian: "
                        "vulkan-validationlayers)");
        layers.push_back(kValidationLayer);
        if (!hasInstanceExtension(nullptr, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) &&
            !hasInstanceExtension(kValidationLayer, VK_EXT_DEBUG_UTILS_EXTENSION_NAME))
            throw Error("Vulkan: validation requested but VK_EXT_debug_utils is missing (on Debian: "
                        "vulkan-validationlayers)");
        extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
        validationFeatures = hasInstanceExtension(kValidationLayer, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
        if (validationFeatures) extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
    }

    auto app = vkStruct<VkApplicationInfo>(VK_STRUCTURE_TYPE_APPLICATION_INFO);
    app.pApplicationName = "hnuss";
    app.pEngineName = "hnuss";
    app.apiVersion = loaderVersion >= VK_API_VERSION_1_2 ? VK_API_VERSION_1_2 : VK_API_VERSION_1_1;
    auto instanceInfo = vkStruct<VkInstanceCreateInfo>(VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO);
    instanceInfo.pApplicationInfo = &app;
    instanceInfo.enabledLayerCount = static_cast<uint32_t>(layers.size());
    instanceInfo.ppEnabledLayerNames = layers.data();
    instanceInfo.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
    instanceInfo.ppEnabledExtensionNames = extensions.data();
    // Chained into the instance info too, so that vkCreateInstance and vkDestroyInstance report.
    auto messengerInfo = vkStruct<VkDebugUtilsMessengerCreateInfoEXT>(VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT);
    messengerInfo.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messengerInfo.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                                VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messengerInfo.pfnUserCallback = &recordMessage;
    messengerInfo.pUserData = &m.log;
    const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    auto features = vkStruct<VkValidationFeaturesEXT>(VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT);
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    if (options.validation) {
        instanceInfo.pNext = &messengerInfo;
        if (validationFeatures) messengerInfo.pNext = &features;
    }
    const VkResult created = vkCreateInstance(&instanceInfo, nullptr, &m.instance);
    if (created == VK_ERROR_INCOMPATIBLE_DRIVER)
        throw Error("Vulkan: no driver (vkCreateInstance: VK_ERROR_INCOMPATIBLE_DRIVER; no ICD installed? on Debian: "
                    "mesa-vulkan-drivers)");
    check(created, "creating an instance");
    if (options.validation) {
        auto createMessenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m.instance, "vkCreateDebugUtilsMessengerEXT"));
        m.destroyMessenger = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
            vkGetInstanceProcAddr(m.instance, "vkDestroyDebugUtilsMessengerEXT"));
        if (!createMessenger || !m.destroyMessenger)
            throw Error("Vulkan: VK_EXT_debug_utils enabled but its functions are missing");
        messengerInfo.pNext = nullptr;
        check(createMessenger(m.instance, &messengerInfo, nullptr, &m.messenger), "creating a debug messenger");
    }

    // The device: Vulkan 1.1 and a compute queue; the best-ranked type first.
    uint32_t count = 0;
    check(vkEnumeratePhysicalDevices(m.instance, &count, nullptr), "listing physical devices");
    if (count == 0)
        throw Error("Vulkan: no physical device (no ICD installed? on Debian: mesa-vulkan-drivers)");
    std::vector<VkPhysicalDevice> devices(count);
    check(vkEnumeratePhysicalDevices(m.instance, &count, devices.data()), "listing physical devices");
    devices.resize(count);
    int bestRank = 1 << 30, tooOld = 0, noCompute = 0;
    for (VkPhysicalDevice p : devices) {
        VkPhysicalDeviceProperties props{};
        vkGetPhysicalDeviceProperties(p, &props);
        if (props.apiVersion < VK_API_VERSION_1_1) {
            ++tooOld;
            continue;
        }
        uint32_t nf = 0;
        vkGetPhysicalDeviceQueueFamilyProperties(p, &nf, nullptr);
        std::vector<VkQueueFamilyProperties> families(nf);
        vkGetPhysicalDeviceQueueFamilyProperties(p, &nf, families.data());
        int family = -1;
        for (uint32_t i = 0; i < nf && family < 0; ++i)
            if ((families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) && families[i].queueCount > 0) family = int(i);
        if (family < 0) {
            ++noCompute;
            continue;
        }
        if (typeRank(props.deviceType) < bestRank) {
            bestRank = typeRank(props.deviceType);
            m.physical = p;
            m.queueFamily = static_cast<uint32_t>(family);
        }
    }
    if (!m.physical)
        throw Error("Vulkan: " + std::to_string(count) + " physical device(s) but none usable (" +
                    std::to_string(tooOld) + " below Vulkan 1.1, " + std::to_string(noCompute) +
                    " without a compute queue)");

    auto maintenance3 = vkStruct<VkPhysicalDeviceMaintenance3Properties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_MAINTENANCE_3_PROPERTIES);
    auto driver = vkStruct<VkPhysicalDeviceDriverProperties>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES);
    auto props2 = vkStruct<VkPhysicalDeviceProperties2>(VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2);
    props2.pNext = &maintenance3;
    VkPhysicalDeviceProperties basic{};
    vkGetPhysicalDeviceProperties(m.physical, &basic);
    const uint32_t usedVersion = std::min(basic.apiVersion, app.apiVersion);
    const bool hasDriverProperties = usedVersion >= VK_API_VERSION_1_2 ||
                                     hasDeviceExtension(m.physical, VK_KHR_DRIVER_PROPERTIES_EXTENSION_NAME);
    if (hasDriverProperties) maintenance3.pNext = &driver;
    vkGetPhysicalDeviceProperties2(m.physical, &props2);
    const VkPhysicalDeviceProperties& props = props2.properties;
    std::string driverText = hasDriverProperties ? std::string(driver.driverName) + " " + driver.driverInfo
                                                 : "driver version " + std::to_string(props.driverVersion);
    m.description = "Vulkan " + versionText(props.apiVersion) + ": " + props.deviceName + " (" + driverText + ")";
    m.limits.maxStorageBufferRange = props.limits.maxStorageBufferRange;
    m.limits.maxComputeWorkGroupCountX = props.limits.maxComputeWorkGroupCount[0];
    m.limits.minStorageBufferOffsetAlignment = static_cast<int64_t>(props.limits.minStorageBufferOffsetAlignment);
    m.limits.maxMemoryAllocationSize = static_cast<int64_t>(maintenance3.maxMemoryAllocationSize);
    m.limits.bindingBytes = options.maxBindingBytes > 0
                                ? std::min(options.maxBindingBytes, m.limits.maxStorageBufferRange)
                                : m.limits.maxStorageBufferRange;
    m.limits.groupsPerDispatch = options.maxGroupsPerDispatch > 0
                                     ? std::min(options.maxGroupsPerDispatch, m.limits.maxComputeWorkGroupCountX)
                                     : m.limits.maxComputeWorkGroupCountX;
    m.maxStorageBuffersPerStage = props.limits.maxPerStageDescriptorStorageBuffers;
    if (m.maxStorageBuffersPerStage < 5)
        throw Error("Vulkan: " + m.description + " allows " + std::to_string(m.maxStorageBuffersPerStage) +
                    " storage buffers per shader stage, the stencil shader needs 5");

    vkGetPhysicalDeviceMemoryProperties(m.physical, &m.memory);
    // Map device memory where it is host-visible and not a separate (discrete) memory.
    bool anyMappableDeviceLocal = false, allDeviceLocalMappable = true;
    for (uint32_t i = 0; i < m.memory.memoryTypeCount; ++i) {
        const VkMemoryPropertyFlags f = m.memory.memoryTypes[i].propertyFlags;
        if (!(f & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) continue;
        const bool mappable = (f & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) && (f & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT);
        anyMappableDeviceLocal = anyMappableDeviceLocal || mappable;
        allDeviceLocalMappable = allDeviceLocalMappable && mappable;
    }
    const bool unified = props.deviceType == VK_PHYSICAL_DEVICE_TYPE_CPU ||
                         props.deviceType == VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU || allDeviceLocalMappable;
    m.preferMapped = !options.forceStaging && anyMappableDeviceLocal && unified;

    VkPhysicalDeviceFeatures supported{};
    vkGetPhysicalDeviceFeatures(m.physical, &supported);
    VkPhysicalDeviceFeatures enabled{};
    m.fp64 = options.enableDouble && supported.shaderFloat64;
    enabled.shaderFloat64 = m.fp64 ? VK_TRUE : VK_FALSE;
    const float priority = 1.0f;
    auto queueInfo = vkStruct<VkDeviceQueueCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO);
    queueInfo.queueFamilyIndex = m.queueFamily;
    queueInfo.queueCount = 1;
    queueInfo.pQueuePriorities = &priority;
    auto deviceInfo = vkStruct<VkDeviceCreateInfo>(VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO);
    deviceInfo.queueCreateInfoCount = 1;
    deviceInfo.pQueueCreateInfos = &queueInfo;
    deviceInfo.pEnabledFeatures = &enabled;
    check(vkCreateDevice(m.physical, &deviceInfo, nullptr, &m.device), "creating a logical device on " + m.description);
    vkGetDeviceQueue(m.device, m.queueFamily, 0, &m.queue);

    auto poolInfo = vkStruct<VkCommandPoolCreateInfo>(VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO);
    poolInfo.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    poolInfo.queueFamilyIndex = m.queueFamily;
    check(vkCreateCommandPool(m.device, &poolInfo, nullptr, &m.commandPool), "creating a command pool");
    auto cbInfo = vkStruct<VkCommandBufferAllocateInfo>(VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO);
    cbInfo.commandPool = m.commandPool;
    cbInfo.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cbInfo.commandBufferCount = 1;
    check(vkAllocateCommandBuffers(m.device, &cbInfo, &m.commands), "allocating a command buffer");
    auto fenceInfo = vkStruct<VkFenceCreateInfo>(VK_STRUCTURE_TYPE_FENCE_CREATE_INFO);
    check(vkCreateFence(m.device, &fenceInfo, nullptr, &m.fence), "creating a fence");

    // One layout for both shader variants: bindings 0..4 (stencils), 5..8 (limit tables only).
    std::vector<VkDescriptorSetLayoutBinding> bindings(kNumBindings);
    for (uint32_t i = 0; i < kNumBindings; ++i) {
        bindings[i].binding = i;
        bindings[i].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
        bindings[i].descriptorCount = 1;
        bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    auto layoutInfo = vkStruct<VkDescriptorSetLayoutCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO);
    layoutInfo.bindingCount = kNumBindings;
    layoutInfo.pBindings = bindings.data();
    // A layout may declare more bindings than a stage may use at once; only the limit variant uses
    // all nine (checked when a limit table is evaluated).
    check(vkCreateDescriptorSetLayout(m.device, &layoutInfo, nullptr, &m.setLayout), "creating a descriptor set layout");
    VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, kNumPushConstants * sizeof(uint32_t)};
    auto pipelineLayoutInfo = vkStruct<VkPipelineLayoutCreateInfo>(VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO);
    pipelineLayoutInfo.setLayoutCount = 1;
    pipelineLayoutInfo.pSetLayouts = &m.setLayout;
    pipelineLayoutInfo.pushConstantRangeCount = 1;
    pipelineLayoutInfo.pPushConstantRanges = &push;
    check(vkCreatePipelineLayout(m.device, &pipelineLayoutInfo, nullptr, &m.pipelineLayout), "creating a pipeline layout");
    return d;
}

std::string VulkanDevice::description() const { return impl_->description; }
bool VulkanDevice::supportsDouble() const { return impl_->fp64; }
const VulkanLimits& VulkanDevice::limits() const { return impl_->limits; }
int64_t VulkanDevice::dispatchCount() const { return impl_->dispatches.load(); }

std::vector<std::string> VulkanDevice::validationMessages() const {
    std::lock_guard<std::mutex> lock(impl_->log.mutex);
    return impl_->log.messages;
}

// ---------------------------------------------------------------------------------------------

template <class Real>
struct VulkanBuffer<Real>::Impl {
    std::shared_ptr<VulkanDevice> device;
    DeviceBuffer buffer;
};

template <class Real>
VulkanBuffer<Real>::VulkanBuffer(std::shared_ptr<VulkanDevice> device, int64_t count) : count_(count), impl_(new Impl) {
    if (count < 0) throw Error("VulkanBuffer: negative size " + std::to_string(count));
    // The byte count below is 64-bit unsigned: 2^62 + 1 floats wrapped to 4 bytes, a tiny buffer
    // that claimed 2^62 + 1 elements to every size check.
    if (count > INT64_MAX / static_cast<int64_t>(sizeof(Real)))
        throw Error("VulkanBuffer: " + std::to_string(count) + " elements of " + std::to_string(sizeof(Real)) +
                    " bytes are more bytes than a 64-bit size holds");
    requireDouble(*device, sizeof(Real));
    impl_->device = std::move(device);
    impl_->buffer = DeviceBuffer(impl_->device->impl(), static_cast<VkDeviceSize>(count) * sizeof(Real),
                                 DeviceBuffer::Use::Storage);
}

template <class Real>
VulkanBuffer<Real>::~VulkanBuffer() = default;

template <class Real>
void VulkanBuffer<Real>::write(const Real* host, int64_t count, int64_t at) {
    if (count < 0 || at < 0 || at > count_ || count > count_ - at)
        throw Error("VulkanBuffer::write: " + std::to_string(count) + " elements at " + std::to_string(at) +
                    " do not fit a buffer of " + std::to_string(count_));
    copyToDevice(impl_->device->impl(), impl_->buffer, static_cast<VkDeviceSize>(at) * sizeof(Real), host,
                 static_cast<VkDeviceSize>(count) * sizeof(Real));
}

template <class Real>
void VulkanBuffer<Real>::read(Real* host, int64_t count, int64_t at) const {
    if (count < 0 || at < 0 || at > count_ || count > count_ - at)
        throw Error("VulkanBuffer::read: " + std::to_string(count) + " elements at " + std::to_string(at) +
                    " do not fit a buffer of " + std::to_string(count_));
    copyFromDevice(impl_->device->impl(), impl_->buffer, static_cast<VkDeviceSize>(at) * sizeof(Real), host,
                   static_cast<VkDeviceSize>(count) * sizeof(Real));
}

// ---------------------------------------------------------------------------------------------

namespace {

// Consecutive stencils [firstRow, firstRow + rows) of a table, with their entries repacked from
// 0: offsets holds rows + 1 uint32 row starts, the weight arrays `entries` values each.
struct TableChunk {
    int firstRow = 0, rows = 0;
    int64_t entries = 0;
    DeviceBuffer offsets, indices, weights, duWeights, dvWeights;  // du, dv: limit tables only
};

}  // namespace

template <class Real>
struct VulkanStencilTable<Real>::Impl {
    std::shared_ptr<VulkanDevice> device;
    bool hasDerivatives = false;
    std::vector<TableChunk> chunks;
};

template <class Real>
VulkanStencilTable<Real>::VulkanStencilTable(std::shared_ptr<VulkanDevice> device, const far::StencilTable<Real>& table)
    : VulkanStencilTable(std::move(device), table, nullptr, nullptr) {}

template <class Real>
VulkanStencilTable<Real>::VulkanStencilTable(std::shared_ptr<VulkanDevice> device, const far::StencilTable<Real>& t,
                                             const std::vector<Real>* duWeights, const std::vector<Real>* dvWeights)
    : numStencils_(t.numStencils()), numSources_(t.numSources), impl_(new Impl) {
    const std::string who = duWeights ? "VulkanLimitStencilTable" : "VulkanStencilTable";
    checks::checkTable(who, t, duWeights, dvWeights);  // once here: the shader reads indices unchecked
    requireDouble(*device, sizeof(Real));
    impl_->device = std::move(device);
    impl_->hasDerivatives = duWeights != nullptr;
    VulkanDevice::Impl& dev = impl_->device->impl();

    // Chunks: as many consecutive stencils as keep each array within one binding (offsets: rows + 1
    // uint32; indices and weights per entry; osd_kernels/internal/chunk_plan.h).
    const int64_t binding = dev.limits.bindingBytes;
    const chunks::Limits limits{binding / static_cast<int64_t>(sizeof(uint32_t)) - 1,
                                binding / static_cast<int64_t>(std::max(sizeof(Real), sizeof(uint32_t)))};
    std::vector<chunks::Chunk> plan;
    int tooBig = -1;
    if (!chunks::plan(t.sizes, limits, plan, &tooBig))
        throw Error(who + ": stencil " + std::to_string(tooBig) + " has " + std::to_string(t.sizes[tooBig]) +
                    " weights, more than one storage-buffer binding of " + std::to_string(binding) +
                    " bytes holds on " + dev.description);
    std::vector<std::pair<int, int>> cuts;  // [first, end) rows
    for (const chunks::Chunk& p : plan) cuts.emplace_back(p.first, p.end);

    for (const auto& [begin, end] : cuts) {
        TableChunk c;
        c.firstRow = begin;
        c.rows = end - begin;
        std::vector<uint32_t> offsets(static_cast<size_t>(c.rows) + 1);
        for (int r = begin; r < end; ++r) {
            offsets[static_cast<size_t>(r - begin)] = static_cast<uint32_t>(c.entries);
            c.entries += t.sizes[r];
        }
        offsets.back() = static_cast<uint32_t>(c.entries);
        c.offsets = uploadArray(dev, offsets);
        {
            std::vector<uint32_t> indices;
            indices.reserve(static_cast<size_t>(c.entries));
            for (int r = begin; r < end; ++r)
                indices.insert(indices.end(), t.indices.begin() + t.offsets[r], t.indices.begin() + t.offsets[r] + t.sizes[r]);
            c.indices = uploadArray(dev, indices);
        }
        auto weights = [&](const std::vector<Real>& from) {
            std::vector<Real> w;
            w.reserve(static_cast<size_t>(c.entries));
            for (int r = begin; r < end; ++r)
                w.insert(w.end(), from.begin() + t.offsets[r], from.begin() + t.offsets[r] + t.sizes[r]);
            return uploadArray(dev, w);
        };
        c.weights = weights(t.weights);
        if (duWeights) c.duWeights = weights(*duWeights);
        if (dvWeights) c.dvWeights = weights(*dvWeights);
        impl_->chunks.push_back(std::move(c));
    }
}

template <class Real>
VulkanStencilTable<Real>::~VulkanStencilTable() = default;

template <class Real>
int VulkanStencilTable<Real>::numChunks() const {
    return static_cast<int>(impl_->chunks.size());
}

template <class Real>
VulkanLimitStencilTable<Real>::VulkanLimitStencilTable(std::shared_ptr<VulkanDevice> device,
                                                       const far::LimitStencilTable<Real>& table)
    : VulkanStencilTable<Real>(std::move(device), table, &table.duWeights, &table.dvWeights) {}

// ---------------------------------------------------------------------------------------------

namespace {

std::string describe(const BufferDescriptor& d) {
    return "offset " + std::to_string(d.offset) + ", length " + std::to_string(d.length) + ", stride " +
           std::to_string(d.stride);
}

// The checks every evaluation makes (osd_kernels/internal/call_checks.h); returns the resolved end.
template <class Real>
checks::Access access(const char* name, const VulkanBuffer<Real>* b, const BufferDescriptor& d, int64_t first,
                      int64_t vertices) {
    return checks::deviceAccess(name, b ? reinterpret_cast<uintptr_t>(b->impl().buffer.buffer()) : 0,
                                static_cast<int>(sizeof(Real)), b ? b->count() : 0, d, first, vertices, b != nullptr);
}

template <class Real>
int checkCall(const VulkanBuffer<Real>& src, const BufferDescriptor& srcDesc, const VulkanBuffer<Real>& dst,
              const BufferDescriptor& dstDesc, const VulkanBuffer<Real>* du, const BufferDescriptor& duDesc,
              const VulkanBuffer<Real>* dv, const BufferDescriptor& dvDesc, int numStencils, int numSources,
              int start, int end) {
    constexpr const char* who = "VulkanEvaluator";
    end = checks::checkRange(who, start, end, numStencils);
    const checks::Access source = access("source", &src, srcDesc, 0, numSources);
    checks::checkBuffer(who, source, numSources);
    std::vector<checks::Access> outputs = {access("destination", &dst, dstDesc, start, end - start),
                                           access("du", du, duDesc, start, end - start),
                                           access("dv", dv, dvDesc, start, end - start)};
    for (const checks::Access& out : outputs) {
        if (!out.present) continue;
        checks::checkBuffer(who, out, numStencils);
        // "source length S differs from destination length D", "du length U differs from source ..."
        if (&out == &outputs[0]) checks::checkLength(who, source, out);
        else checks::checkLength(who, out, source);
    }
    checks::checkNoOverlap(who, source, outputs);
    return end;
}

// A vertex buffer as the evaluation binds it.
struct VertexBinding {
    const DeviceBuffer* buffer = nullptr;  // null: output skipped
    BufferDescriptor desc;
};

struct Range {
    VkBuffer buffer = VK_NULL_HANDLE;
    VkDeviceSize offset = 0, range = 0;
};

// Vertices [first, first + count) of `b`, bound from the aligned offset at or below the first
// element; `shift` is that element's index from there.
Range bindVertices(const VertexBinding& b, int64_t first, int64_t count, int64_t elementBytes, int64_t alignment,
                   uint32_t& shift) {
    const int64_t firstByte = (b.desc.offset + first * b.desc.stride) * elementBytes;
    const int64_t base = firstByte / alignment * alignment;
    const int64_t endByte = (b.desc.offset + (first + count - 1) * b.desc.stride + b.desc.length) * elementBytes;
    shift = static_cast<uint32_t>((firstByte - base) / elementBytes);
    return {b.buffer->buffer(), static_cast<VkDeviceSize>(base), static_cast<VkDeviceSize>(endByte - base)};
}

// How many vertices from `first` on fit one binding of `bindingBytes`.
int64_t verticesFitting(const VertexBinding& b, int64_t first, int64_t elementBytes, int64_t alignment,
                        int64_t bindingBytes) {
    const int64_t firstByte = (b.desc.offset + first * b.desc.stride) * elementBytes;
    const int64_t shift = (firstByte - firstByte / alignment * alignment) / elementBytes;
    const int64_t room = bindingBytes / elementBytes - shift - b.desc.length;
    if (room < 0)
        throw Error("VulkanEvaluator: one vertex of " + std::to_string(b.desc.length) +
                    " elements does not fit a storage-buffer binding of " + std::to_string(bindingBytes) + " bytes");
    return room / b.desc.stride + 1;
}

// One dispatch: a part of one chunk whose outputs each fit one binding.
struct Dispatch {
    const TableChunk* chunk = nullptr;
    uint32_t push[kNumPushConstants] = {};
    Range outputs[3];  // dst, du, dv
    uint32_t groups = 0;
};

// Evaluates stencils [start, end) of `chunks` (see vk_evaluator.h for how they are cut).
// outputs: dst, du, dv (du and dv skipped where their buffer is null; both always skipped for
// stencil tables, limit = false).
void evaluate(VulkanDevice::Impl& dev, const DeviceBuffer& src, const BufferDescriptor& srcDesc, int numSources,
              const VertexBinding (&outputs)[3], const std::vector<TableChunk>& chunks, int start, int end,
              bool isDouble, bool limit) {
    const int64_t elem = isDouble ? 8 : 4;
    const int64_t align = std::max<int64_t>(dev.limits.minStorageBufferOffsetAlignment, elem);
    const int64_t binding = dev.limits.bindingBytes;
    if (limit && dev.maxStorageBuffersPerStage < kNumBindings)
        throw Error("Vulkan: " + dev.description + " allows " + std::to_string(dev.maxStorageBuffersPerStage) +
                    " storage buffers per shader stage, limit tables need " + std::to_string(kNumBindings));

    // The source, bound whole (it is read at random indices).
    Range source;
    uint32_t srcShift = 0;
    if (numSources > 0) {
        source = bindVertices(VertexBinding{&src, srcDesc}, 0, numSources, elem, align, srcShift);
        if (static_cast<int64_t>(source.range) > binding)
            throw Error("VulkanEvaluator: the source's " + std::to_string(numSources) + " vertices (" +
                        describe(srcDesc) + ") span " + std::to_string(source.range) +
                        " bytes, more than one storage-buffer binding holds (" + std::to_string(binding) +
                        " bytes, maxStorageBufferRange of " + dev.description + ")");
    } else {
        source = {src.buffer(), 0, std::min<VkDeviceSize>(src.size(), static_cast<VkDeviceSize>(binding))};
    }

    std::vector<Dispatch> plan;
    const int64_t maxRowsPerDispatch = static_cast<int64_t>(dev.limits.groupsPerDispatch) * kWorkgroupSize;
    for (const TableChunk& c : chunks) {
        int64_t a = std::max(start, c.firstRow);
        const int64_t b = std::min(end, c.firstRow + c.rows);
        while (a < b) {
            int64_t rows = std::min(b - a, maxRowsPerDispatch);
            for (const VertexBinding& o : outputs)
                if (o.buffer) rows = std::min(rows, verticesFitting(o, a, elem, align, binding));
            Dispatch d;
            d.chunk = &c;
            d.push[0] = srcShift;
            d.push[1] = static_cast<uint32_t>(srcDesc.stride);
            for (int i = 0; i < 3; ++i) {
                if (!outputs[i].buffer) continue;
                d.outputs[i] = bindVertices(outputs[i], a, rows, elem, align, d.push[2 + 2 * i]);
                d.push[3 + 2 * i] = static_cast<uint32_t>(outputs[i].desc.stride);
            }
            for (int i = 1; i < 3; ++i)  // a skipped output is bound to dst's range, never written
                if (!outputs[i].buffer) d.outputs[i] = d.outputs[0];
            d.push[8] = static_cast<uint32_t>(a - c.firstRow);
            d.push[9] = static_cast<uint32_t>(rows);
            d.groups = static_cast<uint32_t>((rows + kWorkgroupSize - 1) / kWorkgroupSize);
            plan.push_back(d);
            a += rows;
        }
    }
    if (plan.empty()) return;

    PipelineKey key;
    key.isDouble = isDouble;
    key.limit = limit;
    key.withDu = limit && outputs[1].buffer;
    key.withDv = limit && outputs[2].buffer;
    key.length = static_cast<uint32_t>(srcDesc.length);
    const VkPipeline pipeline = dev.pipeline(key);

    // One descriptor set per dispatch, from a pool made for this call.
    const uint32_t perSet = limit ? kNumBindings : 5;
    const uint32_t numSets = static_cast<uint32_t>(plan.size());
    VkDescriptorPoolSize size{VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, perSet * numSets};
    auto poolInfo = vkStruct<VkDescriptorPoolCreateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO);
    poolInfo.maxSets = numSets;
    poolInfo.poolSizeCount = 1;
    poolInfo.pPoolSizes = &size;
    struct Pool {
        VkDevice device;
        VkDescriptorPool pool = VK_NULL_HANDLE;
        ~Pool() {
            if (pool) vkDestroyDescriptorPool(device, pool, nullptr);
        }
    } pool{dev.device};
    check(vkCreateDescriptorPool(dev.device, &poolInfo, nullptr, &pool.pool), "creating a descriptor pool");
    std::vector<VkDescriptorSetLayout> layouts(numSets, dev.setLayout);
    std::vector<VkDescriptorSet> sets(numSets);
    auto allocInfo = vkStruct<VkDescriptorSetAllocateInfo>(VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO);
    allocInfo.descriptorPool = pool.pool;
    allocInfo.descriptorSetCount = numSets;
    allocInfo.pSetLayouts = layouts.data();
    check(vkAllocateDescriptorSets(dev.device, &allocInfo, sets.data()), "allocating descriptor sets");
    std::vector<VkDescriptorBufferInfo> infos(static_cast<size_t>(numSets) * perSet);
    std::vector<VkWriteDescriptorSet> writes(infos.size());
    for (uint32_t s = 0; s < numSets; ++s) {
        const Dispatch& d = plan[s];
        const TableChunk& c = *d.chunk;
        auto whole = [](const DeviceBuffer& b) { return Range{b.buffer(), 0, b.size()}; };
        const Range ranges[kNumBindings] = {source,
                                            d.outputs[0],
                                            whole(c.offsets),
                                            whole(c.indices),
                                            whole(c.weights),
                                            d.outputs[1],
                                            d.outputs[2],
                                            limit ? whole(c.duWeights) : Range{},
                                            limit ? whole(c.dvWeights) : Range{}};
        for (uint32_t i = 0; i < perSet; ++i) {
            VkDescriptorBufferInfo& info = infos[s * perSet + i];
            info.buffer = ranges[i].buffer;
            info.offset = ranges[i].offset;
            info.range = ranges[i].range;
            VkWriteDescriptorSet& w = writes[s * perSet + i];
            w.sType = VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET;
            w.dstSet = sets[s];
            w.dstBinding = i;
            w.descriptorCount = 1;
            w.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
            w.pBufferInfo = &info;
        }
    }
    vkUpdateDescriptorSets(dev.device, static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);

    dev.submit([&](VkCommandBuffer cb) {
        vkCmdBindPipeline(cb, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
        for (uint32_t s = 0; s < numSets; ++s) {
            // Consecutive dispatches write disjoint vertices, but their bound ranges may share the
            // bytes of an alignment step: order them.
            if (s > 0)
                VulkanDevice::Impl::memoryBarrier(cb, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                                                  VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                                                  VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
            vkCmdBindDescriptorSets(cb, VK_PIPELINE_BIND_POINT_COMPUTE, dev.pipelineLayout, 0, 1, &sets[s], 0, nullptr);
            vkCmdPushConstants(cb, dev.pipelineLayout, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(plan[s].push),
                               plan[s].push);
            vkCmdDispatch(cb, plan[s].groups, 1, 1);
        }
    });
    dev.dispatches += numSets;
}

template <class Real>
void sameDevice(const VulkanStencilTable<Real>& table, const std::shared_ptr<VulkanDevice>& buffer, const char* which) {
    if (table.impl().device != buffer)
        throw Error(std::string("VulkanEvaluator: the ") + which + " buffer belongs to another VulkanDevice than the table");
}

}  // namespace

template <class Real>
void VulkanEvaluator::evalStencils(const VulkanBuffer<Real>& src, const BufferDescriptor& srcDesc,
                                   VulkanBuffer<Real>& dst, const BufferDescriptor& dstDesc,
                                   const VulkanStencilTable<Real>& table, int start, int end) {
    end = checkCall<Real>(src, srcDesc, dst, dstDesc, nullptr, dstDesc, nullptr, dstDesc, table.numStencils(),
                          table.numSources(), start, end);
    sameDevice(table, src.impl().device, "source");
    sameDevice(table, dst.impl().device, "destination");
    if (start == end) return;
    const VertexBinding outputs[3] = {{&dst.impl().buffer, dstDesc}, {}, {}};
    evaluate(table.impl().device->impl(), src.impl().buffer, srcDesc, table.numSources(), outputs, table.impl().chunks,
             start, end, sizeof(Real) == 8, false);
}

template <class Real>
void VulkanEvaluator::evalLimitStencils(const VulkanBuffer<Real>& src, const BufferDescriptor& srcDesc,
                                        VulkanBuffer<Real>& dst, const BufferDescriptor& dstDesc,
                                        typename detail::NonDeduced<VulkanBuffer<Real>>::type* du,
                                        const BufferDescriptor& duDesc,
                                        typename detail::NonDeduced<VulkanBuffer<Real>>::type* dv,
                                        const BufferDescriptor& dvDesc, const VulkanLimitStencilTable<Real>& table,
                                        int start, int end) {
    end = checkCall<Real>(src, srcDesc, dst, dstDesc, du, duDesc, dv, dvDesc, table.numStencils(), table.numSources(),
                          start, end);
    for (auto [which, buffer] : {std::make_pair("du", du), std::make_pair("dv", dv)}) {
        if (!buffer) continue;
        sameDevice(table, buffer->impl().device, which);
    }
    sameDevice(table, src.impl().device, "source");
    sameDevice(table, dst.impl().device, "destination");
    if (start == end) return;
    const VertexBinding outputs[3] = {{&dst.impl().buffer, dstDesc},
                                      {du ? &du->impl().buffer : nullptr, duDesc},
                                      {dv ? &dv->impl().buffer : nullptr, dvDesc}};
    evaluate(table.impl().device->impl(), src.impl().buffer, srcDesc, table.numSources(), outputs, table.impl().chunks,
             start, end, sizeof(Real) == 8, true);
}

template class VulkanBuffer<float>;
template class VulkanBuffer<double>;
template class VulkanStencilTable<float>;
template class VulkanStencilTable<double>;
template class VulkanLimitStencilTable<float>;
template class VulkanLimitStencilTable<double>;
template void VulkanEvaluator::evalStencils<float>(const VulkanBuffer<float>&, const BufferDescriptor&,
                                                   VulkanBuffer<float>&, const BufferDescriptor&,
                                                   const VulkanStencilTable<float>&, int, int);
template void VulkanEvaluator::evalStencils<double>(const VulkanBuffer<double>&, const BufferDescriptor&,
                                                    VulkanBuffer<double>&, const BufferDescriptor&,
                                                    const VulkanStencilTable<double>&, int, int);
template void VulkanEvaluator::evalLimitStencils<float>(const VulkanBuffer<float>&, const BufferDescriptor&,
                                                        VulkanBuffer<float>&, const BufferDescriptor&,
                                                        VulkanBuffer<float>*, const BufferDescriptor&,
                                                        VulkanBuffer<float>*, const BufferDescriptor&,
                                                        const VulkanLimitStencilTable<float>&, int, int);
template void VulkanEvaluator::evalLimitStencils<double>(const VulkanBuffer<double>&, const BufferDescriptor&,
                                                         VulkanBuffer<double>&, const BufferDescriptor&,
                                                         VulkanBuffer<double>*, const BufferDescriptor&,
                                                         VulkanBuffer<double>*, const BufferDescriptor&,
                                                         const VulkanLimitStencilTable<double>&, int, int);

}  // namespace hnuss::osd
