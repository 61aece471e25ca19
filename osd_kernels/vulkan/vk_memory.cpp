// Device buffers and host <-> device copies of the Vulkan evaluator (internal/vk_memory.h).
#include "internal/vk_memory.h"

#include <algorithm>
#include <cstring>

#include "../../far/error.h"

namespace hnuss::osd::vk {

using far::Error;

DeviceBuffer::DeviceBuffer(VulkanDevice::Impl& dev, VkDeviceSize bytes, Use use) : device_(dev.device) {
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

void DeviceBuffer::destroy() {
    if (!device_) return;
    if (mapped_) vkUnmapMemory(device_, memory_);
    if (buffer_) vkDestroyBuffer(device_, buffer_, nullptr);
    if (memory_) vkFreeMemory(device_, memory_, nullptr);
    buffer_ = VK_NULL_HANDLE;
    memory_ = VK_NULL_HANDLE;
    mapped_ = nullptr;
    size_ = 0;
}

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

void requireDouble(const VulkanDevice& device, size_t realSize) {
    if (realSize == 8 && !device.supportsDouble())
        throw Error("Vulkan: " + device.description() + " has no double precision (shaderFloat64)");
}

}  // namespace hnuss::osd::vk
