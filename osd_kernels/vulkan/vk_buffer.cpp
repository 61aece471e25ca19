// Vulkan buffers and tables (vk_evaluator.h): vertex buffers with their transfers, and tables cut
// into chunks that each fit one storage-buffer binding at upload.
#include "vk_evaluator.h"

#include <algorithm>
#include <cstdint>

#include "../../far/error.h"
#include "../internal/call_checks.h"
#include "../internal/chunk_plan.h"
#include "internal/vk_memory.h"

namespace hnuss::osd {

using far::Error;
using namespace vk;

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

template class VulkanBuffer<float>;
template class VulkanBuffer<double>;
template class VulkanStencilTable<float>;
template class VulkanStencilTable<double>;
template class VulkanLimitStencilTable<float>;
template class VulkanLimitStencilTable<double>;

}  // namespace hnuss::osd
