#include "cl_evaluator.h"

#include <CL/opencl.hpp>

#include <algorithm>
#include <map>
#include <mutex>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include "../../far/error.h"
#include "../internal/call_checks.h"
#include "../internal/chunk_plan.h"
#include "hnuss_generated/stencil_eval_cl.h"

namespace hnuss::osd {

using far::Error;

namespace {

[[noreturn]] void fail(const std::string& what, const cl::Error& e) {
    throw Error("OpenCL: " + what + " failed (" + e.what() + ", error " + std::to_string(e.err()) + ")");
}

// A zero-size cl::Buffer is invalid: every buffer holds at least one byte.
size_t bytes(int64_t count, size_t element) { return count > 0 ? static_cast<size_t>(count) * element : 1; }

}  // namespace

struct ClDevice::Impl {
    cl::Platform platform;
    cl::Device device;
    cl::Context context;
    cl::CommandQueue queue;
    bool fp64 = false;
    int64_t maxAlloc = 0;
    // Launch shape (shaders/stencil_eval.cl, ROWS_PER_ITEM): CPU devices 64 rows per work-item,
    // one work-item per group; others 1 row per work-item in groups of 64.
    int rowsPerItem = 1;
    size_t groupSize = 64;
    // (double, length, derivatives): derivatives -1 is evalStencils, 0..3 evalLimitStencils with
    // bit 0 = du, bit 1 = dv.
    std::map<std::tuple<bool, int, int>, cl::Kernel> kernels;
    // Held from the kernel lookup through the last enqueue of an evaluation: the cache is shared,
    // and so is each cl::Kernel, whose arguments (clSetKernelArg, the one OpenCL call that is not
    // thread-safe) are captured by the enqueue. Evaluations from several threads gave wrong
    // results, CL_INVALID_KERNEL_ARGS and crashes without it (tests/test_concurrency.cpp).
    std::mutex launchMutex;

    cl::Kernel& kernel(bool isDouble, int length, int derivatives = -1) {
        const auto key = std::make_tuple(isDouble, length, derivatives);
        auto it = kernels.find(key);
        if (it != kernels.end()) return it->second;
        cl::Program program(context, std::string(kStencilEvalClSource));
        std::string options = std::string("-DREAL=") + (isDouble ? "double -DHNUSS_DOUBLE" : "float") +
                              " -DLENGTH=" + std::to_string(length) + " -DROWS_PER_ITEM=" + std::to_string(rowsPerItem);
        if (derivatives >= 0)
            options += " -DDU=" + std::to_string(derivatives & 1) + " -DDV=" + std::to_string((derivatives >> 1) & 1);
        try {
            program.build(std::vector<cl::Device>{device}, options.c_str());
        } catch (const cl::Error& e) {
            std::string log;
            try {
                log = program.getBuildInfo<CL_PROGRAM_BUILD_LOG>(device);
            } catch (const cl::Error&) {
            }
            throw Error("OpenCL: building the stencil kernel (" + options + ") failed: " + e.what() + " " + log);
        }
        return kernels.emplace(key, cl::Kernel(program, derivatives < 0 ? "evalStencils" : "evalLimitStencils"))
            .first->second;
    }
};

ClDevice::ClDevice() : impl_(new Impl) {}
ClDevice::~ClDevice() = default;

std::shared_ptr<ClDevice> ClDevice::create() {
    std::vector<cl::Platform> platforms;
    try {
        cl::Platform::get(&platforms);
    } catch (const cl::Error& e) {
        if (e.err() != CL_PLATFORM_NOT_FOUND_KHR) fail("listing platforms", e);
    }
    if (platforms.empty())
        throw Error("OpenCL: no platform found (no ICD driver installed? on Debian: pocl-opencl-icd; "
                    "PoCL also needs a writable POCL_CACHE_DIR)");
    std::shared_ptr<ClDevice> d(new ClDevice);
    Impl& m = d->impl();
    bool found = false;
    for (cl_device_type type : {cl_device_type(CL_DEVICE_TYPE_GPU), cl_device_type(CL_DEVICE_TYPE_ALL)}) {
        for (const cl::Platform& p : platforms) {
            std::vector<cl::Device> devices;
            try {
                p.getDevices(type, &devices);
            } catch (const cl::Error&) {
                continue;  // CL_DEVICE_NOT_FOUND
            }
            if (!devices.empty()) {
                m.platform = p;
                m.device = devices.front();
                found = true;
                break;
            }
        }
        if (found) break;
    }
    if (!found)
        throw Error("OpenCL: " + std::to_string(platforms.size()) +
                    " platform(s) but no device (PoCL needs a writable POCL_CACHE_DIR)");
    try {
        m.context = cl::Context(m.device);
        m.queue = cl::CommandQueue(m.context, m.device);
        m.fp64 = m.device.getInfo<CL_DEVICE_EXTENSIONS>().find("cl_khr_fp64") != std::string::npos;
        m.maxAlloc = static_cast<int64_t>(m.device.getInfo<CL_DEVICE_MAX_MEM_ALLOC_SIZE>());
        if (m.device.getInfo<CL_DEVICE_TYPE>() & CL_DEVICE_TYPE_CPU) m.rowsPerItem = 64, m.groupSize = 1;
    } catch (const cl::Error& e) {
        fail("creating a context on " + d->description(), e);
    }
    return d;
}

std::string ClDevice::description() const {
    return impl_->platform.getInfo<CL_PLATFORM_NAME>() + ": " + impl_->device.getInfo<CL_DEVICE_NAME>();
}

bool ClDevice::supportsDouble() const { return impl_->fp64; }

int64_t ClDevice::maxAllocationBytes() const { return impl_->maxAlloc; }

// ---------------------------------------------------------------------------------------------

template <class Real>
struct ClBuffer<Real>::Impl {
    std::shared_ptr<ClDevice> device;
    cl::Buffer buffer;
};

template <class Real>
ClBuffer<Real>::ClBuffer(std::shared_ptr<ClDevice> device, int64_t count) : count_(count), impl_(new Impl) {
    if (count < 0) throw Error("ClBuffer: negative size " + std::to_string(count));
    if (sizeof(Real) == 8 && !device->supportsDouble())
        throw Error("OpenCL: " + device->description() + " has no double precision (cl_khr_fp64)");
    if (count > device->maxAllocationBytes() / static_cast<int64_t>(sizeof(Real)))
        // No byte count in the message: count * sizeof(Real) can exceed INT64_MAX here.
        throw Error("OpenCL: a buffer of " + std::to_string(count) + " elements of " +
                    std::to_string(sizeof(Real)) + " bytes exceeds " +
                    device->description() + "'s largest allocation of " +
                    std::to_string(device->maxAllocationBytes()) + " bytes");
    impl_->device = std::move(device);
    try {
        impl_->buffer = cl::Buffer(impl_->device->impl().context, CL_MEM_READ_WRITE, bytes(count, sizeof(Real)));
    } catch (const cl::Error& e) {
        fail("allocating a buffer of " + std::to_string(count) + " elements", e);
    }
}

template <class Real>
ClBuffer<Real>::~ClBuffer() = default;

template <class Real>
void ClBuffer<Real>::write(const Real* host, int64_t count, int64_t at) {
    if (count < 0 || at < 0 || at > count_ || count > count_ - at)
        throw Error("ClBuffer::write: " + std::to_string(count) + " elements at " + std::to_string(at) +
                    " do not fit a buffer of " + std::to_string(count_));
    if (count == 0) return;
    try {
        impl_->device->impl().queue.enqueueWriteBuffer(impl_->buffer, CL_TRUE, static_cast<size_t>(at) * sizeof(Real),
                                                       static_cast<size_t>(count) * sizeof(Real), host);
    } catch (const cl::Error& e) {
        fail("writing a buffer", e);
    }
}

template <class Real>
void ClBuffer<Real>::read(Real* host, int64_t count, int64_t at) const {
    if (count < 0 || at < 0 || at > count_ || count > count_ - at)
        throw Error("ClBuffer::read: " + std::to_string(count) + " elements at " + std::to_string(at) +
                    " do not fit a buffer of " + std::to_string(count_));
    if (count == 0) return;
    try {
        impl_->device->impl().queue.enqueueReadBuffer(impl_->buffer, CL_TRUE, static_cast<size_t>(at) * sizeof(Real),
                                                      static_cast<size_t>(count) * sizeof(Real), host);
    } catch (const cl::Error& e) {
        fail("reading a buffer", e);
    }
}

// ---------------------------------------------------------------------------------------------

// One chunk: stencils [first, end) with their offsets rebased to the chunk's first weight.
struct ClChunk {
    int first = 0, end = 0;
    cl::Buffer sizes, offsets, indices, weights, duWeights, dvWeights;
};

template <class Real>
struct ClStencilTable<Real>::Impl {
    std::shared_ptr<ClDevice> device;
    std::vector<ClChunk> chunks;
    bool limit = false;
};

template <class Real>
ClStencilTable<Real>::ClStencilTable(std::shared_ptr<ClDevice> device, const far::StencilTable<Real>& t,
                                     int64_t maxChunkBytes)
    : ClStencilTable(std::move(device), t, nullptr, nullptr, maxChunkBytes) {}

template <class Real>
ClStencilTable<Real>::ClStencilTable(std::shared_ptr<ClDevice> device, const far::StencilTable<Real>& t,
                                     const std::vector<Real>* duWeights, const std::vector<Real>* dvWeights,
                                     int64_t maxChunkBytes)
    : numStencils_(t.numStencils()), numSources_(t.numSources), impl_(new Impl) {
    checks::checkTable<Real>(duWeights ? "ClLimitStencilTable" : "ClStencilTable", t, duWeights, dvWeights);
    if (sizeof(Real) == 8 && !device->supportsDouble())
        throw Error("OpenCL: " + device->description() + " has no double precision (cl_khr_fp64)");
    const int64_t nw = t.numWeights();
    const Real* du = duWeights ? duWeights->data() : nullptr;
    const Real* dv = dvWeights ? dvWeights->data() : nullptr;
    if (maxChunkBytes <= 0) maxChunkBytes = device->maxAllocationBytes();
    impl_->device = std::move(device);
    impl_->limit = duWeights != nullptr;
    const cl::Context& c = impl_->device->impl().context;
    auto upload = [&](const void* data, int64_t n) {
        return n == 0 ? cl::Buffer(c, CL_MEM_READ_ONLY, 1)
                      : cl::Buffer(c, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, static_cast<size_t>(n),
                                   const_cast<void*>(data));
    };
    // Each array of a chunk (offsets: 8 bytes per stencil; indices and weights per entry) within
    // maxChunkBytes (osd_kernels/internal/chunk_plan.h). Stencils need not be stored in order, so
    // each chunk copies its entries contiguously.
    const chunks::Limits limits{maxChunkBytes / int64_t(sizeof(int64_t)),
                                maxChunkBytes / std::max<int64_t>(sizeof(int), sizeof(Real))};
    std::vector<chunks::Chunk> plan;
    int tooBig = -1;
    if (!chunks::plan(t.sizes, limits, plan, &tooBig))
        throw Error("ClStencilTable: stencil " + std::to_string(tooBig) + " has " + std::to_string(t.sizes[tooBig]) +
                    " weights, more than one allocation of " + std::to_string(maxChunkBytes) + " bytes holds");
    if (plan.empty()) plan.push_back({});  // an empty table is one empty chunk
    std::vector<int64_t> offsets;
    std::vector<int> indices;
    std::vector<Real> w0, w1, w2;
    try {
        for (const chunks::Chunk& p : plan) {
            const int first = p.first, end = p.end;
            offsets.assign(static_cast<size_t>(end - first), 0);
            indices.clear(), w0.clear(), w1.clear(), w2.clear();
            for (int r = first; r < end; ++r) {
                offsets[r - first] = static_cast<int64_t>(indices.size());
                const auto b = t.indices.begin() + t.offsets[r], e = b + t.sizes[r];
                indices.insert(indices.end(), b, e);
                w0.insert(w0.end(), t.weights.begin() + t.offsets[r], t.weights.begin() + t.offsets[r] + t.sizes[r]);
                if (impl_->limit) w1.insert(w1.end(), du + t.offsets[r], du + t.offsets[r] + t.sizes[r]);
                if (impl_->limit) w2.insert(w2.end(), dv + t.offsets[r], dv + t.offsets[r] + t.sizes[r]);
            }
            ClChunk chunk;
            chunk.first = first, chunk.end = end;
            chunk.sizes = upload(t.sizes.data() + first, int64_t(end - first) * int64_t(sizeof(int)));
            chunk.offsets = upload(offsets.data(), int64_t(offsets.size()) * int64_t(sizeof(int64_t)));
            chunk.indices = upload(indices.data(), int64_t(indices.size()) * int64_t(sizeof(int)));
            chunk.weights = upload(w0.data(), int64_t(w0.size()) * int64_t(sizeof(Real)));
            if (impl_->limit) chunk.duWeights = upload(w1.data(), int64_t(w1.size()) * int64_t(sizeof(Real)));
            if (impl_->limit) chunk.dvWeights = upload(w2.data(), int64_t(w2.size()) * int64_t(sizeof(Real)));
            impl_->chunks.push_back(std::move(chunk));
        }
    } catch (const cl::Error& e) {
        fail("copying a table of " + std::to_string(nw) + " weights to the device", e);
    }
}

template <class Real>
ClStencilTable<Real>::~ClStencilTable() = default;

template <class Real>
int ClStencilTable<Real>::numChunks() const {
    return static_cast<int>(impl_->chunks.size());
}

template <class Real>
ClLimitStencilTable<Real>::ClLimitStencilTable(std::shared_ptr<ClDevice> device,
                                               const far::LimitStencilTable<Real>& t, int64_t maxChunkBytes)
    : ClStencilTable<Real>(std::move(device), t, &t.duWeights, &t.dvWeights, maxChunkBytes) {}

// ---------------------------------------------------------------------------------------------

namespace {

// The checks every evaluation makes (osd_kernels/internal/call_checks.h); returns the resolved end.
template <class Real>
checks::Access access(const char* name, const ClBuffer<Real>* b, const BufferDescriptor& d, int64_t first,
                      int64_t vertices) {
    return checks::deviceAccess(name, b ? reinterpret_cast<uintptr_t>(b->impl().buffer()) : 0,
                                static_cast<int>(sizeof(Real)), b ? b->count() : 0, d, first, vertices, b != nullptr);
}

template <class Real>
int checkCall(const ClBuffer<Real>& src, const BufferDescriptor& srcDesc, const ClBuffer<Real>& dst,
              const BufferDescriptor& dstDesc, const ClBuffer<Real>* du, const BufferDescriptor& duDesc,
              const ClBuffer<Real>* dv, const BufferDescriptor& dvDesc, const ClStencilTable<Real>& table, int start,
              int end) {
    constexpr const char* who = "ClEvaluator";
    end = checks::checkRange(who, start, end, table.numStencils());
    const checks::Access source = access("source", &src, srcDesc, 0, table.numSources());
    checks::checkBuffer(who, source, table.numSources());
    std::vector<checks::Access> outputs = {access("destination", &dst, dstDesc, start, end - start),
                                           access("du", du, duDesc, start, end - start),
                                           access("dv", dv, dvDesc, start, end - start)};
    for (const checks::Access& out : outputs) {
        if (!out.present) continue;
        checks::checkBuffer(who, out, table.numStencils());
        // "source length S differs from destination length D", "du length U differs from source ..."
        if (&out == &outputs[0]) checks::checkLength(who, source, out);
        else checks::checkLength(who, out, source);
    }
    checks::checkNoOverlap(who, source, outputs);
    return end;
}

}  // namespace

namespace {

// Enqueues one kernel per chunk that meets [start, end) (the caller holds launchMutex and then
// waits for the queue); `setChunkArgs(kernel, chunk)` sets the table arguments that differ per
// chunk, the last three arguments are (first, start, end).
template <class SetChunkArgs>
void launchChunks(ClDevice::Impl& dev, cl::Kernel& k, const std::vector<ClChunk>& chunks, int start, int end,
                  SetChunkArgs setChunkArgs) {
    const cl_uint last = k.getInfo<CL_KERNEL_NUM_ARGS>() - 1;
    for (const ClChunk& c : chunks) {
        const int a = std::max(start, c.first), b = std::min(end, c.end);
        if (a >= b) continue;
        setChunkArgs(k, c);
        k.setArg(last - 2, static_cast<cl_int>(c.first));
        k.setArg(last - 1, static_cast<cl_int>(a));
        k.setArg(last, static_cast<cl_int>(b));
        const size_t group = dev.groupSize, rows = static_cast<size_t>(dev.rowsPerItem);
        const size_t items = (static_cast<size_t>(b - a) + rows - 1) / rows;
        dev.queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange((items + group - 1) / group * group),
                                       cl::NDRange(group));
    }
}

}  // namespace

template <class Real>
void ClEvaluator::evalStencils(const ClBuffer<Real>& src, const BufferDescriptor& srcDesc, ClBuffer<Real>& dst,
                               const BufferDescriptor& dstDesc, const ClStencilTable<Real>& table, int start,
                               int end) {
    end = checkCall<Real>(src, srcDesc, dst, dstDesc, nullptr, dstDesc, nullptr, dstDesc, table, start, end);
    if (start == end) return;
    ClDevice::Impl& dev = table.impl().device->impl();
    try {
        std::unique_lock<std::mutex> lock(dev.launchMutex);
        cl::Kernel& k = dev.kernel(sizeof(Real) == 8, srcDesc.length);
        k.setArg(0, src.impl().buffer);
        k.setArg(1, static_cast<cl_long>(srcDesc.offset));
        k.setArg(2, static_cast<cl_int>(srcDesc.stride));
        k.setArg(3, dst.impl().buffer);
        k.setArg(4, static_cast<cl_long>(dstDesc.offset));
        k.setArg(5, static_cast<cl_int>(dstDesc.stride));
        launchChunks(dev, k, table.impl().chunks, start, end, [](cl::Kernel& kk, const ClChunk& c) {
            kk.setArg(6, c.sizes);
            kk.setArg(7, c.offsets);
            kk.setArg(8, c.indices);
            kk.setArg(9, c.weights);
        });
        lock.unlock();
        dev.queue.finish();
    } catch (const cl::Error& e) {
        fail("evaluating " + std::to_string(end - start) + " stencils", e);
    }
}

template <class Real>
void ClEvaluator::evalLimitStencils(const ClBuffer<Real>& src, const BufferDescriptor& srcDesc, ClBuffer<Real>& dst,
                                    const BufferDescriptor& dstDesc,
                                    typename detail::NonDeduced<ClBuffer<Real>>::type* du,
                                    const BufferDescriptor& duDesc,
                                    typename detail::NonDeduced<ClBuffer<Real>>::type* dv,
                                    const BufferDescriptor& dvDesc, const ClLimitStencilTable<Real>& table,
                                    int start, int end) {
    end = checkCall<Real>(src, srcDesc, dst, dstDesc, du, duDesc, dv, dvDesc, table, start, end);
    if (start == end) return;
    ClDevice::Impl& dev = table.impl().device->impl();
    try {
        std::unique_lock<std::mutex> lock(dev.launchMutex);
        cl::Kernel& k = dev.kernel(sizeof(Real) == 8, srcDesc.length, (du ? 1 : 0) | (dv ? 2 : 0));
        // An output that is not computed is never touched: dst stands in for its buffer argument.
        k.setArg(0, src.impl().buffer);
        k.setArg(1, static_cast<cl_long>(srcDesc.offset));
        k.setArg(2, static_cast<cl_int>(srcDesc.stride));
        int arg = 3;
        for (auto [buffer, desc] : {std::make_pair(&dst, &dstDesc), std::make_pair(du, &duDesc),
                                    std::make_pair(dv, &dvDesc)}) {
            k.setArg(arg++, (buffer ? buffer : &dst)->impl().buffer);
            k.setArg(arg++, static_cast<cl_long>(buffer ? desc->offset : 0));
            k.setArg(arg++, static_cast<cl_int>(buffer ? desc->stride : 0));
        }
        launchChunks(dev, k, table.impl().chunks, start, end, [](cl::Kernel& kk, const ClChunk& c) {
            kk.setArg(12, c.sizes);
            kk.setArg(13, c.offsets);
            kk.setArg(14, c.indices);
            kk.setArg(15, c.weights);
            kk.setArg(16, c.duWeights);
            kk.setArg(17, c.dvWeights);
        });
        lock.unlock();
        dev.queue.finish();
    } catch (const cl::Error& e) {
        fail("evaluating " + std::to_string(end - start) + " limit stencils", e);
    }
}

template class ClBuffer<float>;
template class ClBuffer<double>;
template class ClStencilTable<float>;
template class ClStencilTable<double>;
template class ClLimitStencilTable<float>;
template class ClLimitStencilTable<double>;
template void ClEvaluator::evalLimitStencils<float>(const ClBuffer<float>&, const BufferDescriptor&,
                                                    ClBuffer<float>&, const BufferDescriptor&, ClBuffer<float>*,
                                                    const BufferDescriptor&, ClBuffer<float>*,
                                                    const BufferDescriptor&, const ClLimitStencilTable<float>&, int,
                                                    int);
template void ClEvaluator::evalLimitStencils<double>(const ClBuffer<double>&, const BufferDescriptor&,
                                                     ClBuffer<double>&, const BufferDescriptor&, ClBuffer<double>*,
                                                     const BufferDescriptor&, ClBuffer<double>*,
                                                     const BufferDescriptor&, const ClLimitStencilTable<double>&,
                                                     int, int);
template void ClEvaluator::evalStencils<float>(const ClBuffer<float>&, const BufferDescriptor&, ClBuffer<float>&,
                                               const BufferDescriptor&, const ClStencilTable<float>&, int, int);
template void ClEvaluator::evalStencils<double>(const ClBuffer<double>&, const BufferDescriptor&, ClBuffer<double>&,
                                                const BufferDescriptor&, const ClStencilTable<double>&, int, int);

}  // namespace hnuss::osd
