// The Vulkan evaluator (vk_evaluator.h): evaluations split into dispatches that each fit the
// device's limits, over the chunks the tables were cut into at upload (vk_buffer.cpp).
#include "vk_evaluator.h"

#include <algorithm>
#include <cstdint>

#include "../../far/error.h"
#include "../internal/call_checks.h"
#include "internal/vk_memory.h"

namespace hnuss::osd {

using far::Error;
using namespace vk;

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