// The Vulkan device (vk_evaluator.h): instance, physical device choice, queue, the pipeline
// layout shared by every evaluation, and the pipelines built from the SPIR-V that glslc compiled
// at build time.
#include <algorithm>
#include <cstddef>
#include <cstring>

#include "../../far/error.h"
#include "hnuss_generated/stencil_eval_spv.h"
#include "internal/vk_device_impl.h"

namespace hnuss::osd {

using far::Error;
using namespace vk;

namespace vk {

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

}  // namespace vk

namespace {

std::string versionText(uint32_t v) {
    return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v));
}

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

}  // namespace

VulkanDevice::Impl::~Impl() {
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
uint32_t VulkanDevice::Impl::memoryType(uint32_t allowed, VkMemoryPropertyFlags required, VkMemoryPropertyFlags preferred) const {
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
void VulkanDevice::Impl::submit(const std::function<void(VkCommandBuffer)>& record) {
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
void VulkanDevice::Impl::memoryBarrier(VkCommandBuffer cb, VkPipelineStageFlags src, VkPipelineStageFlags dst,
                          VkAccessFlags dstAccess) {
    auto b = vkStruct<VkMemoryBarrier>(VK_STRUCTURE_TYPE_MEMORY_BARRIER);
    b.srcAccessMask = VK_ACCESS_MEMORY_WRITE_BIT;
    b.dstAccessMask = dstAccess;
    vkCmdPipelineBarrier(cb, src, dst, 0, 1, &b, 0, nullptr, 0, nullptr);
}

VkShaderModule VulkanDevice::Impl::module(bool isDouble, bool limit) {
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
VkPipeline VulkanDevice::Impl::pipeline(const PipelineKey& key) {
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

}  // namespace hnuss::osd
