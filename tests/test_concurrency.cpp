// One table evaluated from several threads at once, each into its own destination buffers, must
// give exactly (bit for bit) what a single-threaded evaluation gives: the evaluators are stateless
// (CpuEvaluator, OmpEvaluator) or serialise what they share (the OpenCL device's kernels and
// queue, the Vulkan device's queue and pipelines). Eight std::threads, started together, each
// evaluate a factorized table and a limit table (float and double) several times over; the whole
// round is repeated. .ci/run also runs this test under ThreadSanitizer (CPU evaluators).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/stencil_table.h"
#include "osd_kernels/cpu_evaluator.h"
#include "osd_kernels/omp_evaluator.h"
#ifdef HNUSS_HAVE_OPENCL
#include "osd_kernels/opencl/cl_evaluator.h"
#endif
#ifdef HNUSS_HAVE_VULKAN
#include "osd_kernels/vulkan/vk_evaluator.h"
#endif

namespace {

using namespace hnuss;
using far::LimitStencilTable;
using far::StencilTable;
using osd::BufferDescriptor;

constexpr int kThreads = 8;
// Under ThreadSanitizer (HNUSS_TSAN) every access is instrumented: fewer repetitions.
#ifdef HNUSS_TSAN
constexpr int kRounds = 2, kRepeats = 2;
#else
constexpr int kRounds = 4, kRepeats = 3;
#endif

struct Data {
    std::vector<double> points;  // xyz of the control vertices
    StencilTable<double> table;  // factorized, level 3
    LimitStencilTable<double> limit;
};

// closed_ep56 (EPs of valence 5 and 6, non-uniform intervals): a factorized table of level 5
// (26136 stencils) and limit stencils at a 25 x 25 grid on every face (15000): above the 2 x 4096
// rows from which OmpEvaluator uses more than one thread.
const Data& data() {
    static const Data d = [] {
        Data out;
        const far::ObjData obj = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/closed_ep56.obj");
        const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
        far::Refiner refiner(mesh);
        refiner.refineTo(5);
        out.table = refiner.factorizedTable(5);
        out.points = obj.positions;
        far::LimitStencilFactory factory(mesh);
        std::vector<far::LimitLocation> locations;
        for (int f = 0; f < factory.numFaces(); ++f)
            for (int j = 0; j <= 24; ++j)
                for (int i = 0; i <= 24; ++i) locations.push_back({f, i / 24.0, j / 24.0});
        out.limit = factory.create(locations);
        return out;
    }();
    return d;
}

template <class Real>
std::vector<Real> points() {
    return std::vector<Real>(data().points.begin(), data().points.end());
}

// What one evaluation produces: positions, then du and dv for limit tables.
template <class Real>
using Output = std::vector<Real>;

// Runs `evaluate(out)` once on this thread (the reference), then on kThreads threads started
// together, kRepeats times each, every result compared bit for bit with the reference; kRounds
// rounds. `evaluate` must only write `out`.
template <class Real>
void expectIdenticalFromThreads(const std::function<void(Output<Real>&)>& evaluate) {
    Output<Real> reference;
    evaluate(reference);
    ASSERT_FALSE(reference.empty());
    for (int round = 0; round < kRounds; ++round) {
        std::atomic<int> waiting{kThreads};
        std::vector<int> mismatches(kThreads, 0);
        std::vector<std::string> errors(kThreads);
        std::vector<std::thread> threads;
        for (int t = 0; t < kThreads; ++t)
            threads.emplace_back([&, t] {
                // Start together, so that the evaluations overlap.
                waiting.fetch_sub(1);
                while (waiting.load() > 0) std::this_thread::yield();
                try {
                    for (int k = 0; k < kRepeats; ++k) {
                        Output<Real> out(reference.size(), std::numeric_limits<Real>::quiet_NaN());
                        evaluate(out);
                        if (out.size() != reference.size() ||
                            std::memcmp(out.data(), reference.data(), out.size() * sizeof(Real)) != 0)
                            ++mismatches[t];
                    }
                } catch (const std::exception& e) {
                    errors[t] = e.what();
                }
            });
        for (auto& th : threads) th.join();
        for (int t = 0; t < kThreads; ++t) {
            EXPECT_EQ(errors[t], "") << "round " << round << ", thread " << t;
            EXPECT_EQ(mismatches[t], 0) << "round " << round << ", thread " << t << ": results differ from "
                                        << "the single-threaded evaluation";
        }
    }
}

// CpuEvaluator and OmpEvaluator have the same interface.
template <class Real, class Evaluator>
void stencilsFromThreads() {
    const StencilTable<Real> table = far::convertTable<Real>(data().table);
    ASSERT_GE(table.numStencils(), 2 * 4096);
    const std::vector<Real> src = points<Real>();
    const BufferDescriptor desc(0, 3, 3);
    expectIdenticalFromThreads<Real>([&](Output<Real>& out) {
        out.resize(static_cast<size_t>(table.numStencils()) * 3);
        Evaluator::evalStencils(src.data(), int64_t(src.size()), desc, out.data(), int64_t(out.size()), desc,
                                table);
    });
}

template <class Real, class Evaluator>
void limitStencilsFromThreads() {
    const LimitStencilTable<Real> table = far::convertLimitTable<Real>(data().limit);
    ASSERT_GE(table.numStencils(), 2 * 4096);
    const std::vector<Real> src = points<Real>();
    const int64_t n = int64_t(table.numStencils()) * 3;
    // Positions, du and dv interleaved in one buffer per thread (stride 9): disjoint descriptors.
    const BufferDescriptor in(0, 3, 3), pos(0, 3, 9), du(3, 3, 9), dv(6, 3, 9);
    expectIdenticalFromThreads<Real>([&](Output<Real>& out) {
        out.resize(static_cast<size_t>(3 * n));
        Evaluator::evalLimitStencils(src.data(), int64_t(src.size()), in, out.data(), 3 * n, pos, out.data(),
                                     3 * n, du, out.data(), 3 * n, dv, table);
    });
}

TEST(Concurrency, CpuEvaluatorStencils) {
    stencilsFromThreads<float, osd::CpuEvaluator>();
    stencilsFromThreads<double, osd::CpuEvaluator>();
}

TEST(Concurrency, CpuEvaluatorLimitStencils) {
    limitStencilsFromThreads<float, osd::CpuEvaluator>();
    limitStencilsFromThreads<double, osd::CpuEvaluator>();
}

// libgomp is not built with ThreadSanitizer: its barriers look like races to it, so the TSan
// build skips the OpenMP evaluator (the normal and ASan builds run it).
#ifndef HNUSS_TSAN
TEST(Concurrency, OmpEvaluatorStencils) {
    stencilsFromThreads<float, osd::OmpEvaluator>();
    stencilsFromThreads<double, osd::OmpEvaluator>();
}

TEST(Concurrency, OmpEvaluatorLimitStencils) {
    limitStencilsFromThreads<float, osd::OmpEvaluator>();
    limitStencilsFromThreads<double, osd::OmpEvaluator>();
}
#endif

#ifdef HNUSS_HAVE_OPENCL
// One device and one device copy of each table, shared by every thread; each thread has its own
// source and destination buffers.
TEST(Concurrency, ClEvaluator) {
    std::shared_ptr<osd::ClDevice> dev;
    try {
        dev = osd::ClDevice::create();
    } catch (const far::Error& e) {
        FAIL() << e.what();
    }
    const StencilTable<float> table = far::convertTable<float>(data().table);
    const LimitStencilTable<float> limit = far::convertLimitTable<float>(data().limit);
    const osd::ClStencilTable<float> onDevice(dev, table);
    const osd::ClLimitStencilTable<float> limitOnDevice(dev, limit);
    const std::vector<float> src = points<float>();
    const BufferDescriptor desc(0, 3, 3);
    expectIdenticalFromThreads<float>([&](Output<float>& out) {
        osd::ClBuffer<float> s(dev, int64_t(src.size())), d(dev, int64_t(table.numStencils()) * 3);
        s.write(src.data(), s.count());
        osd::ClEvaluator::evalStencils(s, desc, d, desc, onDevice);
        out.resize(static_cast<size_t>(d.count()));
        d.read(out.data(), d.count());
    });
    expectIdenticalFromThreads<float>([&](Output<float>& out) {
        const int64_t n = int64_t(limit.numStencils()) * 3;
        osd::ClBuffer<float> s(dev, int64_t(src.size())), p(dev, n), u(dev, n), v(dev, n);
        s.write(src.data(), s.count());
        osd::ClEvaluator::evalLimitStencils(s, desc, p, desc, &u, desc, &v, desc, limitOnDevice);
        out.resize(static_cast<size_t>(3 * n));
        p.read(out.data(), n);
        u.read(out.data() + n, n);
        v.read(out.data() + 2 * n, n);
    });
}
#endif

#ifdef HNUSS_HAVE_VULKAN
// The same with Vulkan, under the validation layer (any message fails, as in test_vk_evaluator).
TEST(Concurrency, VulkanEvaluator) {
    std::shared_ptr<osd::VulkanDevice> dev;
    try {
        osd::VulkanOptions options;
        options.validation = true;
        dev = osd::VulkanDevice::create(options);
    } catch (const far::Error& e) {
        FAIL() << e.what();
    }
    const StencilTable<float> table = far::convertTable<float>(data().table);
    const LimitStencilTable<float> limit = far::convertLimitTable<float>(data().limit);
    const osd::VulkanStencilTable<float> onDevice(dev, table);
    const osd::VulkanLimitStencilTable<float> limitOnDevice(dev, limit);
    const std::vector<float> src = points<float>();
    const BufferDescriptor desc(0, 3, 3);
    expectIdenticalFromThreads<float>([&](Output<float>& out) {
        osd::VulkanBuffer<float> s(dev, int64_t(src.size())), d(dev, int64_t(table.numStencils()) * 3);
        s.write(src.data(), s.count());
        osd::VulkanEvaluator::evalStencils(s, desc, d, desc, onDevice);
        out.resize(static_cast<size_t>(d.count()));
        d.read(out.data(), d.count());
    });
    expectIdenticalFromThreads<float>([&](Output<float>& out) {
        const int64_t n = int64_t(limit.numStencils()) * 3;
        osd::VulkanBuffer<float> s(dev, int64_t(src.size())), p(dev, n), u(dev, n), v(dev, n);
        s.write(src.data(), s.count());
        osd::VulkanEvaluator::evalLimitStencils(s, desc, p, desc, &u, desc, &v, desc, limitOnDevice);
        out.resize(static_cast<size_t>(3 * n));
        p.read(out.data(), n);
        u.read(out.data() + n, n);
        v.read(out.data() + 2 * n, n);
    });
    const std::vector<std::string> messages = dev->validationMessages();
    EXPECT_TRUE(messages.empty()) << messages.size() << " validation messages, the first: " << messages.front();
}
#endif

}  // namespace
