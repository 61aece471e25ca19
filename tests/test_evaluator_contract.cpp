// The contract every evaluator keeps, as one typed suite that each backend runs (serial, OpenMP,
// OpenCL, Vulkan; float and double): the same results as the double serial reference within the
// tolerance derived from the stencils' weights, and the same refusals, checked by the one
// validation module (osd_kernels/internal/call_checks.h): ranges, descriptors, buffer sizes with
// offsets near INT64_MAX (no overflow), and buffers that overlap (the source as destination,
// outputs that share elements) -- while disjoint parts of one buffer stay allowed. Backend-specific
// matters (chunking, device limits, threads) have their own suites.
//
// A GPU backend whose device cannot be had fails here with the reason (CI has PoCL and lavapipe).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "osd_kernels/cpu_backend.h"
#ifdef HNUSS_HAVE_OPENCL
#include "osd_kernels/opencl/cl_evaluator.h"
#endif
#ifdef HNUSS_HAVE_VULKAN
#include "osd_kernels/vulkan/vk_evaluator.h"
#endif

using namespace hnuss;
using osd::BufferDescriptor;

namespace {

constexpr double kUntouched = -7.0;

// A backend in a precision; everything else comes from the backend's traits (cpu_backend.h,
// opencl/cl_evaluator.h, vulkan/vk_evaluator.h), as generic code in hnuss uses them.
template <class B, class R>
struct On {
    using Backend = B;
    using RealType = R;
};

template <class B>
std::shared_ptr<typename B::Device> makeDevice() {
    return B::createDevice();
}
#ifdef HNUSS_HAVE_VULKAN
template <>
std::shared_ptr<osd::VulkanDevice> makeDevice<osd::VulkanBackend>() {
    osd::VulkanOptions o;
    o.validation = true;  // and every message fails the test (~Harness)
    return osd::VulkanDevice::create(o);
}
#endif

template <class B, class Real>
struct Harness {
    using Buffer = typename B::template Buffer<Real>;
    using Table = typename B::template Table<Real>;
    using LimitTable = typename B::template LimitTable<Real>;
    std::shared_ptr<typename B::Device> device = makeDevice<B>();
#ifdef HNUSS_HAVE_VULKAN
    ~Harness() {
        if constexpr (std::is_same_v<B, osd::VulkanBackend>)
            for (const std::string& m : device->validationMessages()) ADD_FAILURE() << "validation layer: " << m;
    }
#endif
    std::unique_ptr<Buffer> make(const std::vector<Real>& data) {
        auto b = std::make_unique<Buffer>(device, int64_t(data.size()));
        b->write(data.data(), int64_t(data.size()));
        return b;
    }
    std::vector<Real> read(const Buffer& b) {
        std::vector<Real> out(size_t(b.count()));
        b.read(out.data(), b.count());
        return out;
    }
    std::unique_ptr<Table> table(const far::StencilTable<Real>& t) { return std::make_unique<Table>(device, t); }
    std::unique_ptr<LimitTable> limitTable(const far::LimitStencilTable<Real>& t) {
        return std::make_unique<LimitTable>(device, t);
    }
    void eval(const Buffer& src, const BufferDescriptor& sd, Buffer& dst, const BufferDescriptor& dd,
              const std::unique_ptr<Table>& t, int start, int end) {
        B::Evaluator::evalStencils(src, sd, dst, dd, *t, start, end);
    }
    void evalLimit(const Buffer& src, const BufferDescriptor& sd, Buffer& dst, const BufferDescriptor& dd, Buffer* du,
                   const BufferDescriptor& dud, Buffer* dv, const BufferDescriptor& dvd,
                   const std::unique_ptr<LimitTable>& t) {
        B::Evaluator::evalLimitStencils(src, sd, dst, dd, du, dud, dv, dvd, *t);
    }
    // The source and destination as one buffer.
    void evalInPlace(Buffer& b, const BufferDescriptor& sd, const BufferDescriptor& dd, const std::unique_ptr<Table>& t) {
        B::Evaluator::evalStencils(b, sd, b, dd, *t, 0, -1);
    }
};

// A refinement table and a limit table of a bundled mesh with EPs, double and converted.
struct Tables {
    far::StencilTable<double> refine;
    far::LimitStencilTable<double> limit;
};
const Tables& tables() {
    static const Tables t = [] {
        const far::Mesh mesh = far::Mesh::fromDescriptor(
            far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/closed_ep56.obj").topology);
        Tables out;
        far::Refiner r(mesh);
        r.refineTo(2);
        out.refine = r.factorizedTable(2);
        far::LimitStencilFactory f(mesh);
        std::vector<far::LimitLocation> locs;
        for (int face = 0; face < f.numFaces(); ++face)
            for (double u : {0.0, 0.4, 1.0}) locs.push_back({face, u, 0.7});
        out.limit = f.create(locs);
        return out;
    }();
    return t;
}

// Reference over a strided source: out[r] = sum w src[idx], in double; and the tolerance per row.
void reference(const far::StencilTable<double>& t, const std::vector<double>& weights, const std::vector<double>& src,
               const BufferDescriptor& d, int length, std::vector<double>& value, std::vector<double>& bound,
               double eps) {
    value.assign(size_t(t.numStencils()) * length, 0.0);
    bound.assign(size_t(t.numStencils()), 0.0);
    double maxAbs = 0;
    for (double x : src) maxAbs = std::max(maxAbs, std::abs(x));
    for (int r = 0; r < t.numStencils(); ++r) {
        double abs = 0;
        for (int64_t k = t.offsets[r]; k < t.offsets[r] + t.sizes[r]; ++k) {
            abs += std::abs(weights[k]);
            for (int i = 0; i < length; ++i)
                value[size_t(r) * length + i] += weights[k] * src[d.offset + int64_t(t.indices[k]) * d.stride + i];
        }
        bound[r] = abs * maxAbs * eps * 8;  // README "Evaluation backends": the derived tolerance
    }
}

template <class P>
class EvaluatorContract : public ::testing::Test {
protected:
    using Real = typename P::RealType;
    using B = typename P::Backend;
    Harness<B, Real> backend;
    static constexpr const char* kName = B::kEvaluator;
    static double eps() { return std::numeric_limits<Real>::epsilon(); }
    static std::vector<Real> random(size_t n, unsigned seed) {
        std::mt19937 rng(seed);
        std::uniform_real_distribution<double> u(-1, 1);
        std::vector<Real> v(n);
        for (Real& x : v) x = Real(u(rng));
        return v;
    }
    template <class F>
    void expectRefused(F&& call, const std::vector<std::string>& words) {
        try {
            call();
            ADD_FAILURE() << kName << " accepted it";
        } catch (const far::Error& e) {
            const std::string m = e.what();
            EXPECT_EQ(m.rfind(kName, 0), 0u) << m;
            EXPECT_EQ(m.find('\n'), std::string::npos) << m;
            for (const std::string& w : words) EXPECT_NE(m.find(w), std::string::npos) << "'" << w << "' not in: " << m;
        }
    }
};

using osd::OpenMpBackend;
using osd::SerialBackend;
using Backends = ::testing::Types<On<SerialBackend, float>, On<SerialBackend, double>, On<OpenMpBackend, float>,
                                  On<OpenMpBackend, double>
#ifdef HNUSS_HAVE_OPENCL
                                  , On<osd::ClBackend, float>, On<osd::ClBackend, double>
#endif
#ifdef HNUSS_HAVE_VULKAN
                                  , On<osd::VulkanBackend, float>, On<osd::VulkanBackend, double>
#endif
                                  >;
struct BackendName {
    template <class P>
    static std::string GetName(int) {
        return std::string(P::Backend::kName) + (sizeof(typename P::RealType) == 8 ? "_double" : "_float");
    }
};
TYPED_TEST_SUITE(EvaluatorContract, Backends, BackendName);

TYPED_TEST(EvaluatorContract, MatchesTheDoubleSerialReferenceOnStridedSubranges) {
    using Real = typename TestFixture::Real;
    const far::StencilTable<double>& t64 = tables().refine;
    const auto t = this->backend.table(far::convertTable<Real>(t64));
    const far::StencilTable<Real> rounded = far::convertTable<Real>(t64);
    std::vector<double> rw(rounded.weights.begin(), rounded.weights.end());
    for (int length : {1, 3, 4}) {
        const BufferDescriptor sd(5, length, length + 2), dd(3, length, length + 1);
        const std::vector<Real> src = this->random(size_t(sd.offset + int64_t(t64.numSources) * sd.stride), 11 + length);
        std::vector<double> src64(src.begin(), src.end()), value, bound;
        reference(t64, rw, src64, sd, length, value, bound, this->eps());
        auto s = this->backend.make(src);
        auto d = this->backend.make(std::vector<Real>(size_t(dd.offset + int64_t(t64.numStencils()) * dd.stride), Real(kUntouched)));
        const int start = t64.numStencils() / 5, end = t64.numStencils() - 7;
        this->backend.eval(*s, sd, *d, dd, t, start, end);
        const std::vector<Real> out = this->backend.read(*d);
        for (int r = 0; r < t64.numStencils(); ++r)
            for (int i = 0; i < length; ++i) {
                const double got = out[size_t(dd.offset + int64_t(r) * dd.stride + i)];
                if (r < start || r >= end)
                    ASSERT_EQ(got, kUntouched) << "row " << r << " outside the range was written";
                else
                    ASSERT_LE(std::abs(got - value[size_t(r) * length + i]), bound[r] + 1e-300) << "row " << r;
            }
    }
}

TYPED_TEST(EvaluatorContract, LimitOutputsInterleavedInOneBufferMatchTheReference) {
    using Real = typename TestFixture::Real;
    const far::LimitStencilTable<double>& t64 = tables().limit;
    const auto t = this->backend.limitTable(far::convertLimitTable<Real>(t64));
    const BufferDescriptor sd(0, 3, 3);
    const std::vector<Real> src = this->random(size_t(t64.numSources) * 3, 3);
    std::vector<double> src64(src.begin(), src.end());
    // dst, du and dv share one buffer, 9 elements per stencil: disjoint elements, so allowed.
    const BufferDescriptor pd(0, 3, 9), ud(3, 3, 9), vd(6, 3, 9);
    auto s = this->backend.make(src);
    auto all = this->backend.make(std::vector<Real>(size_t(t64.numStencils()) * 9, Real(kUntouched)));
    this->backend.evalLimit(*s, sd, *all, pd, all.get(), ud, all.get(), vd, t);
    const std::vector<Real> out = this->backend.read(*all);
    const far::LimitStencilTable<Real> rounded = far::convertLimitTable<Real>(t64);
    const std::vector<double>* weights[3] = {nullptr, nullptr, nullptr};
    std::vector<double> w0(rounded.weights.begin(), rounded.weights.end()),
        w1(rounded.duWeights.begin(), rounded.duWeights.end()), w2(rounded.dvWeights.begin(), rounded.dvWeights.end());
    weights[0] = &w0, weights[1] = &w1, weights[2] = &w2;
    for (int q = 0; q < 3; ++q) {
        std::vector<double> value, bound;
        reference(t64, *weights[q], src64, sd, 3, value, bound, this->eps());
        for (int r = 0; r < t64.numStencils(); ++r)
            for (int i = 0; i < 3; ++i)
                ASSERT_LE(std::abs(out[size_t(r) * 9 + 3 * q + i] - value[size_t(r) * 3 + i]), bound[r] + 1e-300)
                    << "quantity " << q << " row " << r;
    }
}

TYPED_TEST(EvaluatorContract, TheSourceAsDestinationIsAnError) {
    using Real = typename TestFixture::Real;
    const far::StencilTable<Real> rt = far::convertTable<Real>(tables().refine);
    const auto t = this->backend.table(rt);
    const int64_t n = std::max(rt.numSources, rt.numStencils());
    auto b = this->backend.make(this->random(size_t(n) * 3, 5));
    const BufferDescriptor d(0, 3, 3);
    this->expectRefused([&] { this->backend.evalInPlace(*b, d, d, t); },
                        {"the destination buffer overlaps the source", "evaluate into a buffer of its own"});
    // Interleaved in one buffer, elements shared: still refused.
    auto c = this->backend.make(this->random(size_t(n) * 6, 6));
    this->expectRefused([&] { this->backend.evalInPlace(*c, BufferDescriptor(0, 3, 6), BufferDescriptor(2, 3, 6), t); },
                        {"overlaps the source"});
    // Disjoint parts of one buffer: the source in the first three elements, the destination in the
    // last three of each vertex's six. Allowed.
    this->backend.evalInPlace(*c, BufferDescriptor(0, 3, 6), BufferDescriptor(3, 3, 6), t);
}

TYPED_TEST(EvaluatorContract, OverlappingLimitOutputsAreErrors) {
    using Real = typename TestFixture::Real;
    const auto t = this->backend.limitTable(far::convertLimitTable<Real>(tables().limit));
    const int n = tables().limit.numStencils();
    auto s = this->backend.make(this->random(size_t(tables().limit.numSources) * 3, 7));
    auto out = this->backend.make(std::vector<Real>(size_t(n) * 6, Real(0)));
    const BufferDescriptor d(0, 3, 3);
    this->expectRefused([&] { this->backend.evalLimit(*s, d, *out, BufferDescriptor(0, 3, 6), out.get(), BufferDescriptor(2, 3, 6), nullptr, d, t); },
                        {"the du buffer overlaps the destination"});
}

TYPED_TEST(EvaluatorContract, OffsetsNearInt64MaxAreErrorsNotOverflows) {
    using Real = typename TestFixture::Real;
    const far::StencilTable<Real> rt = far::convertTable<Real>(tables().refine);
    const auto t = this->backend.table(rt);
    auto s = this->backend.make(this->random(size_t(rt.numSources) * 3, 8));
    auto d = this->backend.make(std::vector<Real>(size_t(rt.numStencils()) * 3, Real(0)));
    const int64_t huge = std::numeric_limits<int64_t>::max() - 2;
    this->expectRefused([&] { this->backend.eval(*s, BufferDescriptor(huge, 3, 3), *d, BufferDescriptor(0, 3, 3), t, 0, -1); },
                        {"source buffer too small", "more than 2^63"});
    this->expectRefused([&] { this->backend.eval(*s, BufferDescriptor(0, 3, 3), *d, BufferDescriptor(huge, 3, 3), t, 0, -1); },
                        {"destination buffer too small"});
    this->expectRefused(
        [&] { this->backend.eval(*s, BufferDescriptor(0, 3, std::numeric_limits<int>::max()), *d, BufferDescriptor(0, 3, 3), t, 0, -1); },
        {"source buffer too small"});
}

TYPED_TEST(EvaluatorContract, BadRangesAndDescriptorsAreErrors) {
    using Real = typename TestFixture::Real;
    const far::StencilTable<Real> rt = far::convertTable<Real>(tables().refine);
    const auto t = this->backend.table(rt);
    auto s = this->backend.make(this->random(size_t(rt.numSources) * 3, 9));
    auto d = this->backend.make(std::vector<Real>(size_t(rt.numStencils()) * 3, Real(0)));
    const BufferDescriptor ok(0, 3, 3);
    const int n = rt.numStencils();
    this->expectRefused([&] { this->backend.eval(*s, ok, *d, ok, t, 5, 4); }, {"stencil range [5, 4)"});
    this->expectRefused([&] { this->backend.eval(*s, ok, *d, ok, t, -1, 4); }, {"stencil range [-1, 4)"});
    this->expectRefused([&] { this->backend.eval(*s, ok, *d, ok, t, 0, n + 1); }, {"is not within [0, " + std::to_string(n) + "]"});
    this->expectRefused([&] { this->backend.eval(*s, BufferDescriptor(0, 0, 3), *d, ok, t, 0, -1); },
                        {"invalid source buffer descriptor"});
    this->expectRefused([&] { this->backend.eval(*s, ok, *d, BufferDescriptor(0, 3, 2), t, 0, -1); },
                        {"invalid destination buffer descriptor", "stride >= length"});
    this->expectRefused([&] { this->backend.eval(*s, ok, *d, BufferDescriptor(-1, 3, 3), t, 0, -1); },
                        {"invalid destination buffer descriptor"});
    this->expectRefused([&] { this->backend.eval(*s, BufferDescriptor(0, 2, 3), *d, ok, t, 0, -1); },
                        {"source length 2 differs from destination length 3"});
    this->expectRefused([&] { this->backend.eval(*s, ok, *d, BufferDescriptor(3, 3, 3), t, 0, -1); },
                        {"destination buffer too small"});
    // An empty range touches nothing and is fine.
    this->backend.eval(*s, ok, *d, ok, t, 4, 4);
}

}  // namespace
