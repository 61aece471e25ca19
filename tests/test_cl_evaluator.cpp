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

template <class Real>
void compare(const StencilTable<double>& table64, std::mt19937& rng, double& worstRatio, int& runs) {
    const std::shared_ptr<ClDevice> dev = device();
    ASSERT_TRUE(dev);
    const StencilTable<Real> table = hnuss::far::convertTable<Real>(table64);
    const ClStencilTable<Real> onDevice(dev, table);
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
}
#endif

}  // namespace
