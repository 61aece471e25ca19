#include "cl_evaluator.h"

#include <CL/opencl.hpp>

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "../../far/error.h"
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
    std::map<std::pair<bool, int>, cl::Kernel> kernels;  // (double, length)

    cl::Kernel& kernel(bool isDouble, int length) {
        auto it = kernels.find({isDouble, length});
        if (it != kernels.end()) return it->second;
        cl::Program program(context, std::string(kStencilEvalClSource));
        const std::string options = std::string("-DREAL=") + (isDouble ? "double -DHNUSS_DOUBLE" : "float") +
                                    " -DLENGTH=" + std::to_string(length);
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
        return kernels.emplace(std::make_pair(isDouble, length), cl::Kernel(program, "evalStencils")).first->second;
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
    } catch (const cl::Error& e) {
        fail("creating a context on " + d->description(), e);
    }
    return d;
}

std::string ClDevice::description() const {
    return impl_->platform.getInfo<CL_PLATFORM_NAME>() + ": " + impl_->device.getInfo<CL_DEVICE_NAME>();
}

bool ClDevice::supportsDouble() const { return impl_->fp64; }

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

template <class Real>
struct ClStencilTable<Real>::Impl {
    std::shared_ptr<ClDevice> device;
    cl::Buffer sizes, offsets, indices, weights;
};

template <class Real>
ClStencilTable<Real>::ClStencilTable(std::shared_ptr<ClDevice> device, const far::StencilTable<Real>& t)
    : numStencils_(t.numStencils()), numSources_(t.numSources), impl_(new Impl) {
    // Checked once here, so the kernel reads indices unchecked.
    if (t.offsets.size() != t.sizes.size() || t.indices.size() != t.weights.size() || t.numSources < 0)
        throw Error("ClStencilTable: malformed stencil table");
    const int64_t nw = t.numWeights();
    for (int r = 0; r < t.numStencils(); ++r) {
        if (t.sizes[r] < 0 || t.offsets[r] < 0 || t.offsets[r] > nw - t.sizes[r])
            throw Error("ClStencilTable: stencil " + std::to_string(r) + " lies outside the table's " +
                        std::to_string(nw) + " weights");
        for (int64_t k = t.offsets[r]; k < t.offsets[r] + t.sizes[r]; ++k)
            if (t.indices[k] < 0 || t.indices[k] >= t.numSources)
                throw Error("ClStencilTable: stencil " + std::to_string(r) + " reads source " +
                            std::to_string(t.indices[k]) + " but the table has " +
                            std::to_string(t.numSources) + " sources");
    }
    if (sizeof(Real) == 8 && !device->supportsDouble())
        throw Error("OpenCL: " + device->description() + " has no double precision (cl_khr_fp64)");
    impl_->device = std::move(device);
    const cl::Context& c = impl_->device->impl().context;
    auto upload = [&](const void* data, size_t n) {
        return n == 0 ? cl::Buffer(c, CL_MEM_READ_ONLY, 1)
                      : cl::Buffer(c, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR, n, const_cast<void*>(data));
    };
    try {
        impl_->sizes = upload(t.sizes.data(), t.sizes.size() * sizeof(int));
        impl_->offsets = upload(t.offsets.data(), t.offsets.size() * sizeof(int64_t));
        impl_->indices = upload(t.indices.data(), t.indices.size() * sizeof(int));
        impl_->weights = upload(t.weights.data(), t.weights.size() * sizeof(Real));
    } catch (const cl::Error& e) {
        fail("copying a table of " + std::to_string(nw) + " weights to the device", e);
    }
}

template <class Real>
ClStencilTable<Real>::~ClStencilTable() = default;

// ---------------------------------------------------------------------------------------------

namespace {

std::string describe(const BufferDescriptor& d) {
    return "offset " + std::to_string(d.offset) + ", length " + std::to_string(d.length) + ", stride " +
           std::to_string(d.stride);
}

void checkBuffer(const char* which, int64_t count, const BufferDescriptor& d, int64_t vertices) {
    if (!d.isValid())
        throw Error(std::string("ClEvaluator: invalid ") + which + " buffer descriptor (" + describe(d) + ")");
    if (vertices <= 0) return;
    const int64_t span = (vertices - 1) * static_cast<int64_t>(d.stride) + d.length;
    if (d.offset > count || span > count - d.offset)
        throw Error(std::string("ClEvaluator: ") + which + " buffer too small: " + std::to_string(vertices) +
                    " vertices (" + describe(d) + ") need " + std::to_string(d.offset + span) +
                    " elements but it has " + std::to_string(count));
}

}  // namespace

template <class Real>
void ClEvaluator::evalStencils(const ClBuffer<Real>& src, const BufferDescriptor& srcDesc, ClBuffer<Real>& dst,
                               const BufferDescriptor& dstDesc, const ClStencilTable<Real>& table, int start,
                               int end) {
    const int n = table.numStencils();
    if (end == -1) end = n;
    if (start < 0 || start > end || end > n)
        throw Error("ClEvaluator: stencil range [" + std::to_string(start) + ", " + std::to_string(end) +
                    ") is not within [0, " + std::to_string(n) + "]");
    checkBuffer("source", src.count(), srcDesc, table.numSources());
    checkBuffer("destination", dst.count(), dstDesc, n);
    if (srcDesc.length != dstDesc.length)
        throw Error("ClEvaluator: source length " + std::to_string(srcDesc.length) +
                    " differs from destination length " + std::to_string(dstDesc.length));
    if (start == end) return;
    ClDevice::Impl& dev = table.impl().device->impl();
    try {
        cl::Kernel& k = dev.kernel(sizeof(Real) == 8, srcDesc.length);
        const auto& t = table.impl();
        k.setArg(0, src.impl().buffer);
        k.setArg(1, static_cast<cl_long>(srcDesc.offset));
        k.setArg(2, static_cast<cl_int>(srcDesc.stride));
        k.setArg(3, dst.impl().buffer);
        k.setArg(4, static_cast<cl_long>(dstDesc.offset));
        k.setArg(5, static_cast<cl_int>(dstDesc.stride));
        k.setArg(6, t.sizes);
        k.setArg(7, t.offsets);
        k.setArg(8, t.indices);
        k.setArg(9, t.weights);
        k.setArg(10, static_cast<cl_int>(start));
        k.setArg(11, static_cast<cl_int>(end));
        const size_t group = 64, count = static_cast<size_t>(end - start);
        dev.queue.enqueueNDRangeKernel(k, cl::NullRange, cl::NDRange((count + group - 1) / group * group),
                                       cl::NDRange(group));
        dev.queue.finish();
    } catch (const cl::Error& e) {
        fail("evaluating " + std::to_string(end - start) + " stencils", e);
    }
}

template class ClBuffer<float>;
template class ClBuffer<double>;
template class ClStencilTable<float>;
template class ClStencilTable<double>;
template void ClEvaluator::evalStencils<float>(const ClBuffer<float>&, const BufferDescriptor&, ClBuffer<float>&,
                                               const BufferDescriptor&, const ClStencilTable<float>&, int, int);
template void ClEvaluator::evalStencils<double>(const ClBuffer<double>&, const BufferDescriptor&, ClBuffer<double>&,
                                                const BufferDescriptor&, const ClStencilTable<double>&, int, int);

}  // namespace hnuss::osd
