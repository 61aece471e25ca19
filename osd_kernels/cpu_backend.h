#pragma once
// The CPU evaluators in the shape of the device ones: a device, buffers that own their elements,
// tables made once from far's, an evaluator over those. Code written once against that shape runs
// on every backend (the backends' traits structs: SerialBackend, OpenMpBackend here, ClBackend in
// opencl/cl_evaluator.h, VulkanBackend in vulkan/vk_evaluator.h; osd_kernels/backends/ lists
// them). The pointer API of CpuEvaluator and OmpEvaluator stays the way to evaluate in place of
// an application's own arrays.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "../far/limit_stencil_table.h"
#include "../far/stencil_table.h"
#include "buffer_descriptor.h"
#include "cpu_evaluator.h"
#include "non_deduced.h"
#include "omp_evaluator.h"

namespace hnuss::osd {

class CpuDevice {
public:
    explicit CpuDevice(std::string description) : description_(std::move(description)) {}
    std::string description() const { return description_; }
    bool supportsDouble() const { return true; }

private:
    std::string description_;
};

template <class Real>
class CpuBuffer {
public:
    CpuBuffer(std::shared_ptr<CpuDevice>, int64_t count);  // `count` Real elements, zeroed
    int64_t count() const { return static_cast<int64_t>(data_.size()); }
    void write(const Real* host, int64_t count, int64_t at = 0);
    void read(Real* host, int64_t count, int64_t at = 0) const;
    Real* data() { return data_.data(); }
    const Real* data() const { return data_.data(); }

private:
    std::vector<Real> data_;
};

// A copy of far's table (as a device backend uploads one).
template <class Real>
class CpuStencilTable {
public:
    CpuStencilTable(std::shared_ptr<CpuDevice>, const far::StencilTable<Real>& table) : table_(table) {}
    int numStencils() const { return table_.numStencils(); }
    int numSources() const { return table_.numSources; }
    const far::StencilTable<Real>& table() const { return table_; }

private:
    far::StencilTable<Real> table_;
};

template <class Real>
class CpuLimitStencilTable {
public:
    CpuLimitStencilTable(std::shared_ptr<CpuDevice>, const far::LimitStencilTable<Real>& table) : table_(table) {}
    int numStencils() const { return table_.numStencils(); }
    int numSources() const { return table_.numSources; }
    const far::LimitStencilTable<Real>& table() const { return table_; }

private:
    far::LimitStencilTable<Real> table_;
};

// CpuEvaluator or OmpEvaluator over CpuBuffers, with the device evaluators' signatures.
template <class Evaluator>
struct CpuBufferEvaluator {
    template <class Real>
    static void evalStencils(const CpuBuffer<Real>& src, const BufferDescriptor& srcDesc, CpuBuffer<Real>& dst,
                             const BufferDescriptor& dstDesc, const CpuStencilTable<Real>& table, int start = 0,
                             int end = -1) {
        Evaluator::evalStencils(src.data(), src.count(), srcDesc, dst.data(), dst.count(), dstDesc, table.table(),
                                start, end);
    }
    template <class Real>
    static void evalLimitStencils(const CpuBuffer<Real>& src, const BufferDescriptor& srcDesc, CpuBuffer<Real>& dst,
                                  const BufferDescriptor& dstDesc,
                                  typename detail::NonDeduced<CpuBuffer<Real>>::type* du, const BufferDescriptor& duDesc,
                                  typename detail::NonDeduced<CpuBuffer<Real>>::type* dv, const BufferDescriptor& dvDesc,
                                  const CpuLimitStencilTable<Real>& table, int start = 0, int end = -1) {
        Evaluator::evalLimitStencils(src.data(), src.count(), srcDesc, dst.data(), dst.count(), dstDesc,
                                     du ? du->data() : nullptr, du ? du->count() : 0, duDesc,
                                     dv ? dv->data() : nullptr, dv ? dv->count() : 0, dvDesc, table.table(), start,
                                     end);
    }
};

// Backend traits: the types and names generic code needs (osd_kernels/backends/backends.h).
struct SerialBackend {
    static constexpr const char* kName = "serial";  // as on command lines
    static constexpr const char* kLabel = "serial CPU";  // for people
    static constexpr const char* kEvaluator = "CpuEvaluator";  // what its errors start with
    using Device = CpuDevice;
    template <class Real>
    using Buffer = CpuBuffer<Real>;
    template <class Real>
    using Table = CpuStencilTable<Real>;
    template <class Real>
    using LimitTable = CpuLimitStencilTable<Real>;
    using Evaluator = CpuBufferEvaluator<CpuEvaluator>;
    static std::shared_ptr<Device> createDevice() { return std::make_shared<CpuDevice>("the reference"); }
};

struct OpenMpBackend {
    static constexpr const char* kName = "openmp";
    static constexpr const char* kLabel = "threaded CPU";
    static constexpr const char* kEvaluator = "OmpEvaluator";
    using Device = CpuDevice;
    template <class Real>
    using Buffer = CpuBuffer<Real>;
    template <class Real>
    using Table = CpuStencilTable<Real>;
    template <class Real>
    using LimitTable = CpuLimitStencilTable<Real>;
    using Evaluator = CpuBufferEvaluator<OmpEvaluator>;
    static std::shared_ptr<Device> createDevice() {
        return std::make_shared<CpuDevice>("OpenMP, " + std::to_string(OmpEvaluator::numThreads()) + " threads");
    }
};

}  // namespace hnuss::osd
