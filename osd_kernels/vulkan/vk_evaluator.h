#pragma once
// Vulkan evaluator: the same stencil semantics as CpuEvaluator (stencil r of [start, end) writes
// destination vertex r; interleaved buffers described by BufferDescriptor) on a Vulkan 1.1 device
// with a compute queue (lavapipe on the CPU where there is no GPU). A table is copied to the device
// once (VulkanStencilTable, its indices checked there once); vertex buffers (VulkanBuffer) are
// allocated once and written and read without reallocating; the compute pipeline is built once
// per (element type, table kind, length) and cached in the VulkanDevice. Float everywhere, double
// where the device has shaderFloat64. Failures throw far::Error naming what is missing or wrong.
//
// Big tables. One storage-buffer binding spans at most maxStorageBufferRange bytes (128 MiB on
// lavapipe) and one dispatch at most maxComputeWorkGroupCount[0] groups of 64 (65535 there), so:
//  - a table is cut at upload into chunks of consecutive stencils whose weights (du and dv
//    weights), indices and row offsets each fit one binding; every chunk has its own device
//    buffers, its row offsets rebased to the chunk (32-bit in the shader);
//  - at evaluation, each chunk's part of [start, end) is cut again into dispatches whose
//    destination (du, dv) rows fit one binding, bound from an offset aligned to
//    minStorageBufferOffsetAlignment, and whose group count fits the dispatch limit.
//  - The source is read at random indices, so it is bound whole: the span of its numSources
//    vertices (from its descriptor's offset, rounded down to the alignment) must fit one binding;
//    if it does not, evalStencils throws far::Error naming the span and the limit (128 MiB of
//    float xyz is 11 million source vertices).
// Byte counts are 64-bit throughout; a buffer larger than maxMemoryAllocationSize is an error.
//
// Memory: where the device's memory is all host-visible (lavapipe, integrated GPUs) buffers are
// mapped and copied into directly; otherwise they are device-local and copied through a staging
// buffer. Every call is blocking (it returns when the copy or the evaluation is complete). A
// device has one queue and one command buffer; calls from several threads are serialised on it.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "../../far/limit_stencil_table.h"
#include "../../far/stencil_table.h"
#include "../buffer_descriptor.h"
#include "../non_deduced.h"

namespace hnuss::osd {

struct VulkanOptions {
    // Enable VK_LAYER_KHRONOS_validation (with synchronization validation) and a VK_EXT_debug_utils
    // messenger that records every warning and error it reports (validationMessages()). Creating
    // the device fails if the layer is not installed.
    bool validation = false;
    // Enable shaderFloat64 where the device has it; false makes the device behave as one without
    // it (supportsDouble() false, double buffers and tables refused).
    bool enableDouble = true;
    // Copy through staging buffers into device-local memory even where all memory is host-visible
    // (the path a discrete GPU takes; lets it be tested on lavapipe).
    bool forceStaging = false;
    // When > 0, use at most this many bytes per storage-buffer binding and this many workgroups
    // per dispatch instead of the device's limits (tests use it to split small tables).
    int64_t maxBindingBytes = 0;
    uint32_t maxGroupsPerDispatch = 0;
    // Called with every recorded validation message as well (also those at teardown, after the
    // device can no longer be asked); it may be called from any thread that uses the device.
    std::function<void(const std::string&)> onMessage;
};

// The device limits the evaluator works within.
struct VulkanLimits {
    int64_t maxStorageBufferRange = 0;            // bytes one storage-buffer binding may span
    uint32_t maxComputeWorkGroupCountX = 0;       // workgroups per dispatch (x)
    int64_t minStorageBufferOffsetAlignment = 0;  // bytes; binding offsets are multiples of it
    int64_t maxMemoryAllocationSize = 0;          // bytes of one buffer
    int64_t bindingBytes = 0;                     // used: maxStorageBufferRange or the option's
    uint32_t groupsPerDispatch = 0;               // used: maxComputeWorkGroupCountX or the option's
};

class VulkanDevice {
public:
    // A discrete GPU first, then an integrated one, then any device with a compute queue (lavapipe
    // here); Vulkan 1.1 is required. Throws far::Error when the loader, a driver (ICD), a device,
    // a compute queue or the requested validation layer is missing, saying what to install.
    static std::shared_ptr<VulkanDevice> create(const VulkanOptions& options = {});
    ~VulkanDevice();
    VulkanDevice(const VulkanDevice&) = delete;
    VulkanDevice& operator=(const VulkanDevice&) = delete;

    std::string description() const;  // "Vulkan 1.x: <device name> (<driver>)"
    bool supportsDouble() const;      // shaderFloat64 present and enabled
    const VulkanLimits& limits() const;
    // Warnings and errors reported by the validation layer so far (empty without validation).
    std::vector<std::string> validationMessages() const;
    // Compute dispatches recorded since creation (evaluations of big tables need several).
    int64_t dispatchCount() const;

    struct Impl;
    Impl& impl() const { return *impl_; }

private:
    VulkanDevice();
    std::unique_ptr<Impl> impl_;
};

template <class Real>
class VulkanBuffer {
public:
    VulkanBuffer(std::shared_ptr<VulkanDevice> device, int64_t count);  // `count` Real elements
    ~VulkanBuffer();
    int64_t count() const { return count_; }
    void write(const Real* host, int64_t count, int64_t at = 0);  // blocking
    void read(Real* host, int64_t count, int64_t at = 0) const;   // blocking
    struct Impl;
    Impl& impl() const { return *impl_; }

private:
    int64_t count_ = 0;
    std::unique_ptr<Impl> impl_;
};

template <class Real>
class VulkanStencilTable {
public:
    VulkanStencilTable(std::shared_ptr<VulkanDevice> device, const far::StencilTable<Real>& table);
    ~VulkanStencilTable();
    int numStencils() const { return numStencils_; }
    int numSources() const { return numSources_; }
    int numChunks() const;  // parts the table was cut into at upload (see the top of this file)
    struct Impl;
    Impl& impl() const { return *impl_; }

protected:
    // Limit tables: also the du and dv weights (parallel to the table's weights).
    VulkanStencilTable(std::shared_ptr<VulkanDevice> device, const far::StencilTable<Real>& table,
                       const std::vector<Real>* duWeights, const std::vector<Real>* dvWeights);

private:
    int numStencils_ = 0, numSources_ = 0;
    std::unique_ptr<Impl> impl_;
};

// A limit table on the device: positions as VulkanStencilTable (evalStencils accepts it too) plus
// the du and dv weights. Second-derivative weights are not uploaded.
template <class Real>
class VulkanLimitStencilTable : public VulkanStencilTable<Real> {
public:
    VulkanLimitStencilTable(std::shared_ptr<VulkanDevice> device, const far::LimitStencilTable<Real>& table);
};

struct VulkanEvaluator {
    // Same checks as CpuEvaluator (range, descriptors, buffer sizes, lengths), then one invocation
    // per stencil; returns when the results are in dst. src must not be dst.
    template <class Real>
    static void evalStencils(const VulkanBuffer<Real>& src, const BufferDescriptor& srcDesc, VulkanBuffer<Real>& dst,
                             const BufferDescriptor& dstDesc, const VulkanStencilTable<Real>& table,
                             int start = 0, int end = -1);
    // Limit tables: positions into dst, du and dv (each its own buffer and descriptor; null skips
    // it; dst, du and dv may be one buffer with disjoint descriptors) in one pass over the table.
    template <class Real>
    static void evalLimitStencils(const VulkanBuffer<Real>& src, const BufferDescriptor& srcDesc,
                                  VulkanBuffer<Real>& dst, const BufferDescriptor& dstDesc,
                                  typename detail::NonDeduced<VulkanBuffer<Real>>::type* du,
                                  const BufferDescriptor& duDesc,
                                  typename detail::NonDeduced<VulkanBuffer<Real>>::type* dv,
                                  const BufferDescriptor& dvDesc, const VulkanLimitStencilTable<Real>& table,
                                  int start = 0, int end = -1);
};

// Backend traits (cpu_backend.h has the CPU ones): the types and names generic code needs.
struct VulkanBackend {
    static constexpr const char* kName = "vulkan";  // as on command lines
    static constexpr const char* kLabel = "Vulkan";
    static constexpr const char* kEvaluator = "VulkanEvaluator";  // what its errors start with
    using Device = VulkanDevice;
    template <class Real>
    using Buffer = VulkanBuffer<Real>;
    template <class Real>
    using Table = VulkanStencilTable<Real>;
    template <class Real>
    using LimitTable = VulkanLimitStencilTable<Real>;
    using Evaluator = VulkanEvaluator;
    static std::shared_ptr<Device> createDevice() { return VulkanDevice::create(); }
};

}  // namespace hnuss::osd
