// Device memory for the Vulkan evaluator: a VkBuffer that owns its memory, the host <-> device
// copies, and the chunks a table is cut into at upload. Private to osd_kernels/vulkan.
#pragma once

#include <memory>
#include <vector>

#include "vk_device_impl.h"

namespace hnuss::osd {
namespace vk {

// A VkBuffer with its own memory, mapped when that memory is host-visible and coherent.
class DeviceBuffer {
public:
    enum class Use { Storage, Staging };

    DeviceBuffer() = default;
    DeviceBuffer(VulkanDevice::Impl& dev, VkDeviceSize bytes, Use use);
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
    void destroy();

    VkDevice device_ = VK_NULL_HANDLE;
    VkBuffer buffer_ = VK_NULL_HANDLE;
    VkDeviceMemory memory_ = VK_NULL_HANDLE;
    VkDeviceSize size_ = 0;
    unsigned char* mapped_ = nullptr;
};

// Host -> buffer: directly into mapped memory, else through a staging buffer in slices.
void copyToDevice(VulkanDevice::Impl& dev, const DeviceBuffer& to, VkDeviceSize at, const void* from,
                  VkDeviceSize bytes);

// Buffer -> host, the same way round.
void copyFromDevice(VulkanDevice::Impl& dev, const DeviceBuffer& from, VkDeviceSize at, void* to,
                    VkDeviceSize bytes);

template <class T>
DeviceBuffer uploadArray(VulkanDevice::Impl& dev, const std::vector<T>& host) {
    const VkDeviceSize bytes = static_cast<VkDeviceSize>(host.size()) * sizeof(T);
    DeviceBuffer b(dev, bytes, DeviceBuffer::Use::Storage);
    copyToDevice(dev, b, 0, host.data(), bytes);
    return b;
}

// Throws unless the device has double precision where realSize is 8.
void requireDouble(const VulkanDevice& device, size_t realSize);

// Consecutive stencils [firstRow, firstRow + rows) of a table, with their entries repacked from
// 0: offsets holds rows + 1 uint32 row starts, the weight arrays `entries` values each.
struct TableChunk {
    int firstRow = 0, rows = 0;
    int64_t entries = 0;
    DeviceBuffer offsets, indices, weights, duWeights, dvWeights;  // du, dv: limit tables only
};

}  // namespace vk

template <class Real>
struct VulkanBuffer<Real>::Impl {
    std::shared_ptr<VulkanDevice> device;
    vk::DeviceBuffer buffer;
};

template <class Real>
struct VulkanStencilTable<Real>::Impl {
    std::shared_ptr<VulkanDevice> device;
    bool hasDerivatives = false;
    std::vector<vk::TableChunk> chunks;
};

}  // namespace hnuss::osd
