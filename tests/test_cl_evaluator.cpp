// OpenCL evaluator against the double-precision serial reference. Tolerance per destination
// element, derived from the stencil: sum_k |w_k| * max |x| * epsilon(Real) * 8 (the kernel's sum of
// products may round differently from the CPU's, by at most a few ulps of the terms' magnitude).
// Built with OpenCL (PoCL is installed in CI): a missing platform or device fails, with the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/stencil_table.h"
#include "osd_kernels/cpu_evaluator.h"
#ifdef HNUSS_HAVE_OPENCL
#include "osd_kernels/opencl/cl_evaluator.h"
#endif

namespace {

using hnuss::far::StencilTable;
using hnuss::osd::BufferDescriptor;

#ifndef HNUSS_HAVE_OPENCL
TEST(ClEvaluator, Available) {
    FAIL() << "hnuss was built without OpenCL (CMake did not find it: install ocl-icd-opencl-dev "
              "opencl-clhpp-headers pocl-opencl-icd, see .ci/install-deps.sh)";
}
#else
using hnuss::osd::ClBuffer;
using hnuss::osd::ClDevice;
using hnuss::osd::ClEvaluator;
using hnuss::osd::ClLimitStencilTable;
using hnuss::osd::ClStencilTable;

std::string dataPath(const std::string& f) { return std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + f; }

std::shared_ptr<ClDevice> device() {
    static std::shared_ptr<ClDevice> d = [] {
        try {
            return ClDevice::create();
        } catch (const hnuss::far::Error& e) {
            ADD_FAILURE() << e.what();
            return std::shared_ptr<ClDevice>();
        }
    }();
    return d;
}

std::vector<StencilTable<double>> tables() {
    std::vector<StencilTable<double>> out;
    for (const char* f : {"closed_ep56.obj", "torus_nonuniform.obj", "square_val5_nonuniform.obj"}) {
        hnuss::far::Refiner r(hnuss::far::Mesh::fromDescriptor(hnuss::far::readObj(dataPath(f)).topology));
        r.refineTo(3);
        out.push_back(r.levelTable(3));
        out.push_back(r.factorizedTable(3));
    }
    return out;
}

// maxChunkBytes > 0 cuts the device copy into chunks of at most that many bytes per array (the
// path big tables take), so chunk boundaries fall inside the random subranges.
template <class Real>
void compare(const StencilTable<double>& table64, std::mt19937& rng, double& worstRatio, int& runs,
             int64_t maxChunkBytes = 0) {
    const std::shared_ptr<ClDevice> dev = device();
    ASSERT_TRUE(dev);
    const StencilTable<Real> table = hnuss::far::convertTable<Real>(table64);
    const ClStencilTable<Real> onDevice(dev, table, maxChunkBytes);
    if (maxChunkBytes > 0) {
        ASSERT_GT(onDevice.numChunks(), 2);
    }
    std::uniform_int_distribution<int> length(1, 16), pad(0, 5), offset(0, 7);
    std::uniform_real_distribution<double> value(-10.0, 10.0);
    for (int trial = 0; trial < 3; ++trial) {
        const int len = length(rng);
        const BufferDescriptor sd(offset(rng), len, len + pad(rng)), dd(offset(rng), len, len + pad(rng));
        const int64_t srcCount = sd.offset + int64_t(table.numSources) * sd.stride;
        std::vector<Real> src(static_cast<size_t>(srcCount));
        for (Real& x : src) x = static_cast<Real>(value(rng));
        std::vector<double> src64(src.begin(), src.end());
        const int n = table.numStencils();
        std::uniform_int_distribution<int> cut(0, n);
        int a = cut(rng), b = cut(rng);
        if (trial == 0) a = 0, b = n;
        if (a > b) std::swap(a, b);
        const int64_t dstCount = dd.offset + int64_t(n) * dd.stride;
        // Reference in double on the same (rounded) inputs.
        std::vector<double> reference(static_cast<size_t>(dstCount), -7.0);
        hnuss::osd::CpuEvaluator::evalStencils(src64.data(), srcCount, sd, reference.data(), dstCount, dd,
                                               table64, a, b);
        ClBuffer<Real> s(dev, srcCount), d(dev, dstCount);
        std::vector<Real> got(static_cast<size_t>(dstCount), Real(-7));
        s.write(src.data(), srcCount);
        d.write(got.data(), dstCount);
        ClEvaluator::evalStencils(s, sd, d, dd, onDevice, a, b);
        d.read(got.data(), dstCount);
        double maxAbs = 0;
        for (double x : src64) maxAbs = std::max(maxAbs, std::abs(x));
        for (int r = 0; r < n; ++r) {
            double sumAbs = 0;
            for (int k = 0; k < table64.sizes[r]; ++k) sumAbs += std::abs(table64.weights[table64.offsets[r] + k]);
            // float tables: the weights themselves were rounded to float
            const double tol = sumAbs * maxAbs * std::numeric_limits<Real>::epsilon() * 8 + 1e-300;
            for (int i = 0; i < len; ++i) {
                const size_t at = static_cast<size_t>(dd.offset + int64_t(r) * dd.stride + i);
                if (r < a || r >= b) {
                    ASSERT_EQ(got[at], Real(-7)) << "stencil " << r << " outside [" << a << ", " << b << ") written";
                    continue;
                }
                const double err = std::abs(double(got[at]) - reference[at]);
                worstRatio = std::max(worstRatio, err / tol);
                ASSERT_LE(err, tol) << "stencil " << r << " element " << i << " length " << len;
            }
        }
        ++runs;
    }
}

TEST(ClEvaluator, MatchesTheDoubleSerialReference) {
    const std::shared_ptr<ClDevice> dev = device();
    ASSERT_TRUE(dev) << "no OpenCL device";
    std::printf("  device: %s (double: %s)\n", dev->description().c_str(), dev->supportsDouble() ? "yes" : "no");
    std::mt19937 rng(11);
    double worst = 0;
    int runs = 0;
    for (const StencilTable<double>& t : tables()) {
        compare<float>(t, rng, worst, runs);
        if (dev->supportsDouble()) compare<double>(t, rng, worst, runs);
    }
    std::printf("  %d evaluations, worst error / tolerance %.3f\n", runs, worst);
}

TEST(ClEvaluator, ChunkedTablesMatchTheReference) {
    const std::shared_ptr<ClDevice> dev = device();
    ASSERT_TRUE(dev);
    std::mt19937 rng(12);
    double worst = 0;
    int runs = 0;
    for (const StencilTable<double>& t : tables()) {
        compare<float>(t, rng, worst, runs, 4096);
        if (dev->supportsDouble()) compare<double>(t, rng, worst, runs, 2048);
    }
    std::printf("  %d chunked evaluations, worst error / tolerance %.3f\n", runs, worst);
}

// Sum of |w| of stencil r over one weight array: the scale of its rounding error.
template <class Real>
double absSum(const StencilTable<double>& t, const std::vector<double>& weights, int r) {
    double s = 0;
    for (int k = 0; k < t.sizes[r]; ++k) s += std::abs(weights[t.offsets[r] + k]);
    return s;
}

// Limit tables: positions, du and dv (each output optional) against CpuEvaluator in double.
template <class Real>
void compareLimit(const hnuss::far::LimitStencilTable<double>& table64, std::mt19937& rng, double& worst,
                  int64_t maxChunkBytes) {
    const std::shared_ptr<ClDevice> dev = device();
    ASSERT_TRUE(dev);
    const hnuss::far::LimitStencilTable<Real> table = hnuss::far::convertLimitTable<Real>(table64);
    const ClLimitStencilTable<Real> onDevice(dev, table, maxChunkBytes);
    if (maxChunkBytes > 0) {
        ASSERT_GT(onDevice.numChunks(), 2);
    }
    const int n = table.numStencils();
    std::uniform_real_distribution<double> value(-10.0, 10.0);
    for (int outputs = 0; outputs < 4; ++outputs) {  // bit 0: du, bit 1: dv
        const int len = 3 + outputs % 2;
        const BufferDescriptor sd(1, len, len + 1), pd(2, len, len), ud(0, len, len + 2), vd(3, len, len + 1);
        const int64_t srcCount = sd.offset + int64_t(table.numSources) * sd.stride;
        std::vector<Real> src(static_cast<size_t>(srcCount));
        for (Real& x : src) x = static_cast<Real>(value(rng));
        const std::vector<double> src64(src.begin(), src.end());
        const int a = n / 7 + outputs, b = n - n / 5;
        auto count = [&](const BufferDescriptor& d) { return d.offset + int64_t(n) * d.stride; };
        std::vector<double> p64(size_t(count(pd)), -7), u64(size_t(count(ud)), -7), v64(size_t(count(vd)), -7);
        hnuss::osd::CpuEvaluator::evalLimitStencils(src64.data(), srcCount, sd, p64.data(), count(pd), pd,
                                                    u64.data(), count(ud), ud, v64.data(), count(vd), vd, table64,
                                                    a, b);
        ClBuffer<Real> s(dev, srcCount), p(dev, count(pd)), u(dev, count(ud)), v(dev, count(vd));
        s.write(src.data(), srcCount);
        std::vector<Real> fill(size_t(std::max({count(pd), count(ud), count(vd)})), Real(-7));
        p.write(fill.data(), count(pd)), u.write(fill.data(), count(ud)), v.write(fill.data(), count(vd));
        const bool hasDu = outputs & 1, hasDv = outputs & 2;
        ClEvaluator::evalLimitStencils(s, sd, p, pd, hasDu ? &u : nullptr, ud, hasDv ? &v : nullptr, vd, onDevice, a,
                                       b);
        double maxAbs = 0;
        for (double x : src64) maxAbs = std::max(maxAbs, std::abs(x));
        struct Output {
            const char* name;
            ClBuffer<Real>* buffer;
            BufferDescriptor desc;
            const std::vector<double>* reference;
            const std::vector<double>* weights;
            bool computed;
        };
        for (const Output& o : {Output{"position", &p, pd, &p64, &table64.weights, true},
                                Output{"du", &u, ud, &u64, &table64.duWeights, hasDu},
                                Output{"dv", &v, vd, &v64, &table64.dvWeights, hasDv}}) {
            std::vector<Real> got(size_t(count(o.desc)));
            o.buffer->read(got.data(), count(o.desc));
            for (int r = 0; r < n; ++r) {
                const double tol = absSum<Real>(table64, *o.weights, r) * maxAbs *
                                   std::numeric_limits<Real>::epsilon() * 8 + 1e-300;
                for (int i = 0; i < len; ++i) {
                    const size_t at = size_t(o.desc.offset + int64_t(r) * o.desc.stride + i);
                    if (!o.computed || r < a || r >= b) {
                        ASSERT_EQ(got[at], Real(-7)) << o.name << " of stencil " << r << " written";
                        continue;
                    }
                    const double err = std::abs(double(got[at]) - (*o.reference)[at]);
                    worst = std::max(worst, err / tol);
                    ASSERT_LE(err, tol) << o.name << " of stencil " << r << " element " << i;
                }
            }
        }
    }
}

TEST(ClEvaluator, LimitTablesMatchTheReference) {
    const std::shared_ptr<ClDevice> dev = device();
    ASSERT_TRUE(dev);
    hnuss::far::LimitStencilFactory factory(
        hnuss::far::Mesh::fromDescriptor(hnuss::far::readObj(dataPath("closed_ep56.obj")).topology));
    std::mt19937 rng(13);
    std::uniform_int_distribution<int> face(0, factory.numFaces() - 1);
    std::uniform_real_distribution<double> uv(0.0, 1.0);
    std::vector<hnuss::far::LimitLocation> locations;
    for (int i = 0; i < 3000; ++i) locations.push_back({face(rng), uv(rng), uv(rng)});
    for (int f = 0; f < factory.numFaces(); ++f) locations.push_back({f, 0.0, 0.0});  // corners, EPs among them
    const hnuss::far::LimitStencilTable<double> table = factory.create(locations);
    double worst = 0;
    for (int64_t chunk : {int64_t(0), int64_t(8192)}) {
        compareLimit<float>(table, rng, worst, chunk);
        if (dev->supportsDouble()) compareLimit<double>(table, rng, worst, chunk);
    }
    std::printf("  %d limit stencils, worst error / tolerance %.3f\n", table.numStencils(), worst);
}

// More than 4.3 million stencils and 128 MiB of weights (the sizes at which lavapipe's dispatch
// and buffer-range limits bite), cut at 128 MiB per array as a device with that allocation limit
// would need: every stencil is checked against the serial double reference.
TEST(ClEvaluator, BigTablesMatchTheReference) {
    const std::shared_ptr<ClDevice> dev = device();
    ASSERT_TRUE(dev);
    const int numStencils = 4'500'000, perStencil = 8, numSources = 100'000;
    StencilTable<float> table;
    table.numSources = numSources;
    table.sizes.assign(numStencils, perStencil);
    table.offsets.resize(numStencils);
    table.indices.resize(size_t(numStencils) * perStencil);
    table.weights.resize(table.indices.size());
    std::mt19937 rng(14);
    std::uniform_int_distribution<int> source(0, numSources - 1);
    std::uniform_real_distribution<float> weight(-1.0f, 1.0f);
    for (int r = 0; r < numStencils; ++r) {
        table.offsets[r] = int64_t(r) * perStencil;
        for (int k = 0; k < perStencil; ++k) {
            table.indices[size_t(table.offsets[r] + k)] = source(rng);
            table.weights[size_t(table.offsets[r] + k)] = weight(rng);
        }
    }
    const int64_t weightBytes = table.numWeights() * int64_t(sizeof(float));
    ASSERT_GT(weightBytes, int64_t(128) << 20);
    const ClStencilTable<float> onDevice(dev, table, int64_t(128) << 20);
    const int len = 3;
    const BufferDescriptor sd(0, len, len), dd(0, len, len);
    std::vector<float> src(size_t(numSources) * len);
    std::uniform_real_distribution<float> value(-10.0f, 10.0f);
    for (float& x : src) x = value(rng);
    ClBuffer<float> s(dev, int64_t(src.size())), d(dev, int64_t(numStencils) * len);
    s.write(src.data(), int64_t(src.size()));
    ClEvaluator::evalStencils(s, sd, d, dd, onDevice);
    std::vector<float> got(size_t(numStencils) * len);
    d.read(got.data(), int64_t(got.size()));
    std::printf("  %d stencils, %.1f MiB of weights, %d chunks\n", numStencils, weightBytes / 1048576.0,
                onDevice.numChunks());
    EXPECT_GE(onDevice.numChunks(), 2);
    double worst = 0;
    for (int r = 0; r < numStencils; ++r) {
        double x[3] = {0, 0, 0}, sumAbs = 0;
        for (int64_t k = table.offsets[r]; k < table.offsets[r] + perStencil; ++k) {
            const double w = table.weights[size_t(k)];
            sumAbs += std::abs(w);
            for (int i = 0; i < len; ++i) x[i] += w * double(src[size_t(table.indices[size_t(k)]) * len + i]);
        }
        const double tol = sumAbs * 10.0 * std::numeric_limits<float>::epsilon() * 8;
        for (int i = 0; i < len; ++i) {
            const double err = std::abs(double(got[size_t(r) * len + i]) - x[i]);
            worst = std::max(worst, err / tol);
            if (err > tol) FAIL() << "stencil " << r << " element " << i << ": " << got[size_t(r) * len + i] << " vs " << x[i];
        }
    }
    std::printf("  worst error / tolerance %.3f\n", worst);
}

TEST(ClEvaluator, BadInputsAreErrorsNamingTheProblem) {
    const std::shared_ptr<ClDevice> dev = device();
    ASSERT_TRUE(dev);
    StencilTable<float> t;
    t.numSources = 2;
    t.sizes = {2};
    t.offsets = {0};
    t.indices = {0, 5};
    t.weights = {0.5f, 0.5f};
    try {
        ClStencilTable<float> bad(dev, t);
        FAIL() << "no error";
    } catch (const hnuss::far::Error& e) {
        EXPECT_NE(std::string(e.what()).find("reads source 5"), std::string::npos) << e.what();
    }
    t.indices = {0, 1};
    const ClStencilTable<float> good(dev, t);
    ClBuffer<float> s(dev, 2), d(dev, 1);
    try {
        ClEvaluator::evalStencils(s, BufferDescriptor(0, 3, 3), d, BufferDescriptor(0, 3, 3), good);
        FAIL() << "no error";
    } catch (const hnuss::far::Error& e) {
        EXPECT_NE(std::string(e.what()).find("source buffer too small"), std::string::npos) << e.what();
    }
    // Checked before allocating: a buffer beyond the device's largest allocation.
    try {
        ClBuffer<float> huge(dev, dev->maxAllocationBytes() / 4 + 1);
        FAIL() << "no error";
    } catch (const hnuss::far::Error& e) {
        EXPECT_NE(std::string(e.what()).find("exceeds"), std::string::npos) << e.what();
    }
}
#endif

}  // namespace
