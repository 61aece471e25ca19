#pragma once
// OpenCL evaluator: the same stencil semantics as CpuEvaluator (stencil r of [start, end) writes
// destination vertex r; interleaved buffers described by BufferDescriptor) on an OpenCL 1.2
// device. A table is copied to the device once (ClStencilTable, its indices checked there once);
// vertex buffers (ClBuffer) are written and read without reallocating; the kernel is compiled once
// per (element type, length) and cached in the ClDevice. Float everywhere, double where the
// device has cl_khr_fp64. Failures throw far::Error naming what is missing or wrong.
#include <cstdint>
#include <memory>
#include <string>

#include "../../far/stencil_table.h"
#include "../buffer_descriptor.h"

namespace hnuss::osd {

class ClDevice {
public:
    // The first GPU of any platform, else the first device of any type. Throws far::Error when no
    // OpenCL platform is installed (no ICD driver) or no platform has a device.
    static std::shared_ptr<ClDevice> create();
    ~ClDevice();
    std::string description() const;  // "platform: device"
    bool supportsDouble() const;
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

template <class Real>
class ClStencilTable {
public:
    ClStencilTable(std::shared_ptr<ClDevice> device, const far::StencilTable<Real>& table);
    ~ClStencilTable();
    int numStencils() const { return numStencils_; }
    int numSources() const { return numSources_; }
    struct Impl;
    Impl& impl() const { return *impl_; }

private:
    int numStencils_ = 0, numSources_ = 0;
    std::unique_ptr<Impl> impl_;
};

struct ClEvaluator {
    // Same checks as CpuEvaluator (range, descriptors, buffer sizes), then one work-item per
    // stencil; returns when the results are in dst.
    template <class Real>
    static void evalStencils(const ClBuffer<Real>& src, const BufferDescriptor& srcDesc, ClBuffer<Real>& dst,
                             const BufferDescriptor& dstDesc, const ClStencilTable<Real>& table,
                             int start = 0, int end = -1);
};

}  // namespace hnuss::osd
