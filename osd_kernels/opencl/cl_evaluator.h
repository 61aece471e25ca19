#pragma once
// OpenCL evaluator: the same stencil semantics as CpuEvaluator (stencil r of [start, end) writes
// destination vertex r; interleaved buffers described by BufferDescriptor) on an OpenCL 1.2
// device. A table is copied to the device once (ClStencilTable, its indices checked there once);
// vertex buffers (ClBuffer) are written and read without reallocating; the kernel is compiled once
// per (element type, length, kernel) and cached in the ClDevice. Float everywhere, double where the
// device has cl_khr_fp64. Failures throw far::Error naming what is missing or wrong.
//
// Threads: one device, its tables and buffers may be used from several threads at once (each
// evaluation into its own destination); launches are serialised on the device's kernels, the
// evaluations then run on its one in-order queue (tests/test_concurrency.cpp).
//
// Big tables: a table goes to the device in chunks of consecutive stencils, each of its arrays
// within the device's largest allocation (CL_DEVICE_MAX_MEM_ALLOC_SIZE), one kernel launch per
// chunk; vertex buffers are single allocations, so a ClBuffer larger than that limit is an error
// at creation.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "../../far/limit_stencil_table.h"
#include "../../far/stencil_table.h"
#include "../buffer_descriptor.h"
#include "../non_deduced.h"

namespace hnuss::osd {

class ClDevice {
public:
    // The first GPU of any platform, else the first device of any type. Throws far::Error when no
    // OpenCL platform is installed (no ICD driver) or no platform has a device.
    static std::shared_ptr<ClDevice> create();
    ~ClDevice();
    std::string description() const;  // "platform: device"
    bool supportsDouble() const;
    int64_t maxAllocationBytes() const;  // CL_DEVICE_MAX_MEM_ALLOC_SIZE
    struct Impl;
    Impl& impl() const { return *impl_; }

private:
    ClDevice();
    std::unique_ptr<Impl> impl_;
};

template <class Real>
class ClBuffer {
public:
    ClBuffer(std::shared_ptr<ClDevice> device, int64_t count);  // `count` Real elements
    ~ClBuffer();
    int64_t count() const { return count_; }
    void write(const Real* host, int64_t count, int64_t at = 0);  // blocking
    void read(Real* host, int64_t count, int64_t at = 0) const;   // blocking
    struct Impl;
    Impl& impl() const { return *impl_; }

private:
    int64_t count_ = 0;
    std::unique_ptr<Impl> impl_;
};

// Device copy of a stencil table (or of a limit table, with its du and dv weights). Indices are
// checked against numSources once, here, so the kernels read them unchecked. maxChunkBytes bounds
// the bytes of each array of a chunk; 0 means the device's maxAllocationBytes() (a smaller value
// is for tests of the chunking).
template <class Real>
class ClStencilTable {
public:
    ClStencilTable(std::shared_ptr<ClDevice> device, const far::StencilTable<Real>& table, int64_t maxChunkBytes = 0);
    ~ClStencilTable();
    int numStencils() const { return numStencils_; }
    int numSources() const { return numSources_; }
    int numChunks() const;
    struct Impl;
    Impl& impl() const { return *impl_; }

protected:
    ClStencilTable(std::shared_ptr<ClDevice> device, const far::StencilTable<Real>& table,
                   const std::vector<Real>* duWeights, const std::vector<Real>* dvWeights, int64_t maxChunkBytes);

private:
    int numStencils_ = 0, numSources_ = 0;
    std::unique_ptr<Impl> impl_;
};

template <class Real>
class ClLimitStencilTable : public ClStencilTable<Real> {
public:
    ClLimitStencilTable(std::shared_ptr<ClDevice> device, const far::LimitStencilTable<Real>& table,
                        int64_t maxChunkBytes = 0);
};

struct ClEvaluator {
    // Same checks as CpuEvaluator (range, descriptors, buffer sizes), then one work-item per
    // stencil; returns when the results are in dst.
    template <class Real>
    static void evalStencils(const ClBuffer<Real>& src, const BufferDescriptor& srcDesc, ClBuffer<Real>& dst,
                             const BufferDescriptor& dstDesc, const ClStencilTable<Real>& table,
                             int start = 0, int end = -1);
    // Limit tables: positions into dst, du and dv into their own buffers (null: not computed),
    // as CpuEvaluator::evalLimitStencils.
    template <class Real>
    static void evalLimitStencils(const ClBuffer<Real>& src, const BufferDescriptor& srcDesc, ClBuffer<Real>& dst,
                                  const BufferDescriptor& dstDesc,
                                  typename detail::NonDeduced<ClBuffer<Real>>::type* du,
                                  const BufferDescriptor& duDesc,
                                  typename detail::NonDeduced<ClBuffer<Real>>::type* dv,
                                  const BufferDescriptor& dvDesc, const ClLimitStencilTable<Real>& table,
                                  int start = 0, int end = -1);
};

// Backend traits (cpu_backend.h has the CPU ones): the types and names generic code needs.
struct ClBackend {
    static constexpr const char* kName = "opencl";  // as on command lines
    static constexpr const char* kLabel = "OpenCL";
    static constexpr const char* kEvaluator = "ClEvaluator";  // what its errors start with
    using Device = ClDevice;
    template <class Real>
    using Buffer = ClBuffer<Real>;
    template <class Real>
    using Table = ClStencilTable<Real>;
    template <class Real>
    using LimitTable = ClLimitStencilTable<Real>;
    using Evaluator = ClEvaluator;
    static std::shared_ptr<Device> createDevice() { return ClDevice::create(); }
};

}  // namespace hnuss::osd
