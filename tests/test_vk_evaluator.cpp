// Vulkan evaluator against the double-precision serial reference, as test_cl_evaluator.cpp:
// per-level and factorized tables with random descriptors and subranges, limit tables (positions,
// du, dv), tables split into many chunks and dispatches (small limits forced through
// VulkanOptions), the staging path, a table past lavapipe's real limits (128 MiB per binding,
// 65535 groups per dispatch), and bad inputs. Tolerance per destination element, derived from the
// stencil: sum_k |w_k| * max |x| * epsilon(Real) * 8. The device runs with the Khronos validation
// layer; every test ends by failing on any message it reported. Built with Vulkan (lavapipe is
// installed in CI): a missing loader, driver, device or layer fails, with the reason.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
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
#ifdef HNUSS_HAVE_VULKAN
#include "osd_kernels/vulkan/vk_evaluator.h"
#endif

namespace {

using hnuss::far::LimitStencilTable;
using hnuss::far::StencilTable;
using hnuss::osd::BufferDescriptor;

#ifndef HNUSS_HAVE_VULKAN
TEST(VulkanEvaluator, Available) {
    FAIL() << "hnuss was built without Vulkan (CMake did not find the Vulkan loader and glslc: install "
              "libvulkan-dev glslc mesa-vulkan-drivers vulkan-validationlayers, see .ci/install-deps.sh)";
}
#else
using hnuss::osd::CpuEvaluator;
using hnuss::osd::VulkanBuffer;
using hnuss::osd::VulkanDevice;
using hnuss::osd::VulkanEvaluator;
using hnuss::osd::VulkanLimitStencilTable;
using hnuss::osd::VulkanOptions;
using hnuss::osd::VulkanStencilTable;

constexpr double kUntouched = -7.0;  // what destination buffers hold before an evaluation

std::string dataPath(const std::string& f) { return std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + f; }

hnuss::far::Mesh loadMesh(const std::string& file) {
    return hnuss::far::Mesh::fromDescriptor(hnuss::far::readObj(dataPath(file)).topology);
}

// Creates a device with the validation layer on; null (and a test failure with the reason) if it
// cannot.
std::shared_ptr<VulkanDevice> makeDevice(VulkanOptions options = {}) {
    options.validation = true;
    try {
        return VulkanDevice::create(options);
    } catch (const hnuss::far::Error& e) {
        ADD_FAILURE() << e.what();
        return nullptr;
    }
}

// The device most tests share.
std::shared_ptr<VulkanDevice> sharedDevice() {
    static std::shared_ptr<VulkanDevice> d = makeDevice();
    return d;
}

// A device that cuts tables into chunks of at most `bindingBytes` per array and dispatches of at
// most `groups` workgroups, so that the mesh tables need many of both.
std::shared_ptr<VulkanDevice> splittingDevice(int64_t bindingBytes, uint32_t groups) {
    VulkanOptions o;
    o.maxBindingBytes = bindingBytes;
    o.maxGroupsPerDispatch = groups;
    return makeDevice(o);
}

void expectNoValidationMessages(const VulkanDevice& d, size_t from = 0) {
    const std::vector<std::string> m = d.validationMessages();
    for (size_t i = from; i < m.size(); ++i) ADD_FAILURE() << "validation layer: " << m[i];
}

// Every test: the shared device must be there, and the validation layer must stay silent.
class VulkanEvaluatorTest : public ::testing::Test {
protected:
    void SetUp() override {
        dev = sharedDevice();
        ASSERT_TRUE(dev) << "no Vulkan device";
        seen = dev->validationMessages().size();
    }
    void TearDown() override {
        if (dev) expectNoValidationMessages(*dev, seen);
    }
    std::shared_ptr<VulkanDevice> dev;
    size_t seen = 0;
};

struct Stats {
    double worst = 0;  // largest error / tolerance
    int runs = 0;
};

std::vector<StencilTable<double>> meshTables() {
    std::vector<StencilTable<double>> out;
    for (const char* f : {"closed_ep56.obj", "torus_nonuniform.obj", "square_val5_nonuniform.obj"}) {
        hnuss::far::Refiner r(loadMesh(f));
        r.refineTo(3);
        out.push_back(r.levelTable(3));
        out.push_back(r.factorizedTable(3));
    }
    return out;
}

BufferDescriptor randomDescriptor(std::mt19937& rng, int length, int maxPad = 5) {
    std::uniform_int_distribution<int> pad(0, maxPad), offset(0, 7);
    return BufferDescriptor(offset(rng), length, length + pad(rng));
}

template <class Real>
std::vector<Real> randomValues(std::mt19937& rng, int64_t count) {
    std::uniform_real_distribution<double> value(-10.0, 10.0);
    std::vector<Real> v(static_cast<size_t>(count));
    for (Real& x : v) x = static_cast<Real>(value(rng));
    return v;
}

double maxAbs(const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m = std::max(m, std::abs(x));
    return m;
}

// Rows [a, b) of `got` (laid out by d) against the reference within the per-row tolerance from
// `weights` (parallel to t's); the other rows' elements untouched. Returns false after the first
// failure.
template <class Real>
bool expectRows(const std::vector<Real>& got, const std::vector<double>& reference, const BufferDescriptor& d,
                const StencilTable<double>& t, const std::vector<double>& weights, int a, int b, double sourceMax,
                const std::string& what, Stats& stats) {
    for (int r = 0; r < t.numStencils(); ++r) {
        double sumAbs = 0;
        for (int k = 0; k < t.sizes[r]; ++k) sumAbs += std::abs(weights[static_cast<size_t>(t.offsets[r] + k)]);
        // float tables: the weights themselves were rounded to float
        const double tol = sumAbs * sourceMax * std::numeric_limits<Real>::epsilon() * 8 + 1e-300;
        for (int i = 0; i < d.length; ++i) {
            const size_t at = static_cast<size_t>(d.offset + int64_t(r) * d.stride + i);
            if (r < a || r >= b) {
                if (got[at] != Real(kUntouched)) {
                    ADD_FAILURE() << what << ": stencil " << r << " outside [" << a << ", " << b << ") written";
                    return false;
                }
                continue;
            }
            const double err = std::abs(double(got[at]) - reference[at]);
            stats.worst = std::max(stats.worst, err / tol);
            if (!(err <= tol)) {
                ADD_FAILURE() << what << ": stencil " << r << " element " << i << ": " << double(got[at])
                              << " vs reference " << reference[at] << ", error " << err << " > tolerance " << tol;
                return false;
            }
        }
    }
    return true;
}

// Random source values, descriptors and subranges: the device against CpuEvaluator in double on
// the same (rounded) inputs.
// Lengths 1..maxLength, trial 3 of length 19 when maxLength is 16 (longer than one block of 16).
template <class Real>
void compareStencils(const std::shared_ptr<VulkanDevice>& dev, const StencilTable<double>& table64,
                     const VulkanStencilTable<Real>& onDevice, std::mt19937& rng, Stats& stats, int trials,
                     int maxLength = 16, int maxPad = 5) {
    std::uniform_int_distribution<int> length(1, maxLength);
    const int n = table64.numStencils();
    for (int trial = 0; trial < trials; ++trial) {
        const int len = trial == 3 && maxLength == 16 ? 19 : length(rng);
        const BufferDescriptor sd = randomDescriptor(rng, len, maxPad), dd = randomDescriptor(rng, len, maxPad);
        const int64_t srcCount = sd.offset + int64_t(table64.numSources) * sd.stride;
        const std::vector<Real> src = randomValues<Real>(rng, srcCount);
        const std::vector<double> src64(src.begin(), src.end());
        std::uniform_int_distribution<int> cut(0, n);
        int a = cut(rng), b = cut(rng);
        if (trial == 0) a = 0, b = n;
        if (a > b) std::swap(a, b);
        const int64_t dstCount = dd.offset + int64_t(n) * dd.stride;
        std::vector<double> reference(static_cast<size_t>(dstCount), kUntouched);
        CpuEvaluator::evalStencils(src64.data(), srcCount, sd, reference.data(), dstCount, dd, table64, a, b);
        VulkanBuffer<Real> s(dev, srcCount), d(dev, dstCount);
        std::vector<Real> got(static_cast<size_t>(dstCount), Real(kUntouched));
        s.write(src.data(), srcCount);
        d.write(got.data(), dstCount);
        VulkanEvaluator::evalStencils(s, sd, d, dd, onDevice, a, b);
        d.read(got.data(), dstCount);
        const std::string what = std::string(sizeof(Real) == 8 ? "double" : "float") + ", length " +
                                 std::to_string(len) + ", [" + std::to_string(a) + ", " + std::to_string(b) + ")";
        if (!expectRows(got, reference, dd, table64, table64.weights, a, b, maxAbs(src64), what, stats)) return;
        ++stats.runs;
    }
}

TEST_F(VulkanEvaluatorTest, DeviceReportsWhatItIs) {
    const auto& l = dev->limits();
    std::printf("  device: %s (double: %s)\n", dev->description().c_str(), dev->supportsDouble() ? "yes" : "no");
    std::printf("  maxStorageBufferRange %lld, maxComputeWorkGroupCount.x %u, minStorageBufferOffsetAlignment %lld, "
                "maxMemoryAllocationSize %lld\n",
                static_cast<long long>(l.maxStorageBufferRange), l.maxComputeWorkGroupCountX,
                static_cast<long long>(l.minStorageBufferOffsetAlignment),
                static_cast<long long>(l.maxMemoryAllocationSize));
    EXPECT_EQ(dev->description().rfind("Vulkan 1.", 0), 0u) << dev->description();
    EXPECT_EQ(l.bindingBytes, l.maxStorageBufferRange);
    EXPECT_EQ(l.groupsPerDispatch, l.maxComputeWorkGroupCountX);
    if (dev->description().find("llvmpipe") != std::string::npos) {
        // lavapipe (docs/conventions.md §5): these are what the big-table test is sized against.
        EXPECT_TRUE(dev->supportsDouble()) << "lavapipe has shaderFloat64";
        EXPECT_EQ(l.maxStorageBufferRange, int64_t(128) << 20);
        EXPECT_EQ(l.maxComputeWorkGroupCountX, 65535u);
    }
}

TEST_F(VulkanEvaluatorTest, MatchesTheDoubleSerialReference) {
    std::mt19937 rng(11);
    Stats stats;
    for (const StencilTable<double>& t : meshTables()) {
        const VulkanStencilTable<float> f(dev, hnuss::far::convertTable<float>(t));
        compareStencils(dev, t, f, rng, stats, 4);
        if (dev->supportsDouble()) {
            const VulkanStencilTable<double> d(dev, t);
            compareStencils(dev, t, d, rng, stats, 4);
        }
    }
    std::printf("  %d evaluations, worst error / tolerance %.3f\n", stats.runs, stats.worst);
    EXPECT_GT(stats.runs, 0);
}

TEST_F(VulkanEvaluatorTest, TablesSplitIntoManyChunksAndDispatchesMatchTheReference) {
    std::mt19937 rng(12);
    Stats stats;
    int minChunks = 1 << 30, maxChunks = 0;
    int64_t dispatches = 0;
    for (const StencilTable<double>& t : meshTables()) {
        // The source is bound whole, so the binding must hold it: short vertices (length up to 3,
        // stride up to 4 doubles, offset up to 7) keep it small next to the table.
        const int64_t sourceBytes = (7 + int64_t(t.numSources) * 4) * 8;
        const int64_t binding = std::max<int64_t>(4096, (sourceBytes + 255) / 256 * 256);
        const std::shared_ptr<VulkanDevice> small = splittingDevice(binding, 3);
        ASSERT_TRUE(small);
        const VulkanStencilTable<float> f(small, hnuss::far::convertTable<float>(t));
        EXPECT_GT(f.numChunks(), 1) << t.numWeights() << " weights in bindings of " << binding << " bytes";
        minChunks = std::min(minChunks, f.numChunks());
        maxChunks = std::max(maxChunks, f.numChunks());
        compareStencils(small, t, f, rng, stats, 4, 3, 1);
        if (small->supportsDouble()) {
            const VulkanStencilTable<double> d(small, t);
            compareStencils(small, t, d, rng, stats, 4, 3, 1);
        }
        dispatches += small->dispatchCount();
        expectNoValidationMessages(*small);
    }
    std::printf("  %d evaluations, %d to %d chunks per table, %lld dispatches, worst error / tolerance %.3f\n",
                stats.runs, minChunks, maxChunks, static_cast<long long>(dispatches), stats.worst);
}

TEST_F(VulkanEvaluatorTest, StagingPathMatchesTheReference) {
    VulkanOptions o;
    o.forceStaging = true;
    const std::shared_ptr<VulkanDevice> staged = makeDevice(o);
    ASSERT_TRUE(staged);
    std::mt19937 rng(13);
    Stats stats;
    const std::vector<StencilTable<double>> tables = meshTables();
    for (size_t i : {size_t(0), size_t(3)}) {
        const VulkanStencilTable<float> f(staged, hnuss::far::convertTable<float>(tables[i]));
        compareStencils(staged, tables[i], f, rng, stats, 3);
        if (staged->supportsDouble()) {
            const VulkanStencilTable<double> d(staged, tables[i]);
            compareStencils(staged, tables[i], d, rng, stats, 3);
        }
    }
    // Partial writes and reads through the staging buffer.
    VulkanBuffer<float> b(staged, 1000);
    std::vector<float> ones(1000, 1.0f), part(300), back(1000);
    for (int i = 0; i < 300; ++i) part[static_cast<size_t>(i)] = float(i);
    b.write(ones.data(), 1000);
    b.write(part.data(), 300, 500);
    b.read(back.data(), 1000);
    for (int i = 0; i < 1000; ++i)
        ASSERT_EQ(back[static_cast<size_t>(i)], i >= 500 && i < 800 ? float(i - 500) : 1.0f) << i;
    std::vector<float> tail(200);
    b.read(tail.data(), 200, 700);
    EXPECT_EQ(tail[0], 200.0f);
    EXPECT_EQ(tail[199], 1.0f);
    std::printf("  %d evaluations through staging buffers, worst error / tolerance %.3f\n", stats.runs, stats.worst);
    expectNoValidationMessages(*staged);
}

// Limit tables: positions, du and dv (each, both or neither) against CpuEvaluator in double.
template <class Real>
void compareLimits(const std::shared_ptr<VulkanDevice>& dev, const LimitStencilTable<double>& table64,
                   std::mt19937& rng, Stats& stats) {
    const LimitStencilTable<Real> table = hnuss::far::convertLimitTable<Real>(table64);
    const VulkanLimitStencilTable<Real> onDevice(dev, table);
    const int n = table64.numStencils();
    std::uniform_int_distribution<int> length(1, 16), cut(0, n);
    // 0: everything, 1: du only, 2: dv only, 3: neither, 4: dst, du, dv interleaved in one buffer,
    // 5..: random subranges and descriptors with both derivatives.
    for (int trial = 0; trial < 7; ++trial) {
        const int len = trial == 0 || trial == 4 ? 3 : length(rng);
        const BufferDescriptor sd = randomDescriptor(rng, len);
        BufferDescriptor pd = randomDescriptor(rng, len), ud = randomDescriptor(rng, len), vd = randomDescriptor(rng, len);
        const bool shared = trial == 4;
        if (shared) pd = BufferDescriptor(1, len, 3 * len + 2), ud = BufferDescriptor(1 + len, len, 3 * len + 2),
                    vd = BufferDescriptor(1 + 2 * len, len, 3 * len + 2);
        const bool withDu = trial != 2 && trial != 3, withDv = trial != 1 && trial != 3;
        int a = 0, b = n;
        if (trial >= 5) {
            a = cut(rng), b = cut(rng);
            if (a > b) std::swap(a, b);
        }
        const int64_t srcCount = sd.offset + int64_t(table64.numSources) * sd.stride;
        const std::vector<Real> src = randomValues<Real>(rng, srcCount);
        const std::vector<double> src64(src.begin(), src.end());
        auto count = [&](const BufferDescriptor& d) { return d.offset + int64_t(n) * d.stride; };
        const int64_t pc = count(pd), uc = shared ? pc : count(ud), vc = shared ? pc : count(vd);
        std::vector<double> refP(static_cast<size_t>(pc), kUntouched), refU(static_cast<size_t>(uc), kUntouched),
            refV(static_cast<size_t>(vc), kUntouched);
        double* ru = shared ? refP.data() : refU.data();
        double* rv = shared ? refP.data() : refV.data();
        CpuEvaluator::evalLimitStencils(src64.data(), srcCount, sd, refP.data(), pc, pd, withDu ? ru : nullptr, uc, ud,
                                        withDv ? rv : nullptr, vc, vd, table64, a, b);
        VulkanBuffer<Real> s(dev, srcCount), p(dev, pc), u(dev, uc), v(dev, vc);
        const std::vector<Real> fill(static_cast<size_t>(std::max({pc, uc, vc})), Real(kUntouched));
        s.write(src.data(), srcCount);
        p.write(fill.data(), pc);
        u.write(fill.data(), uc);
        v.write(fill.data(), vc);
        VulkanBuffer<Real>* du = withDu ? (shared ? &p : &u) : nullptr;
        VulkanBuffer<Real>* dv = withDv ? (shared ? &p : &v) : nullptr;
        VulkanEvaluator::evalLimitStencils(s, sd, p, pd, du, ud, dv, vd, onDevice, a, b);
        std::vector<Real> gotP(static_cast<size_t>(pc)), gotU(static_cast<size_t>(uc)), gotV(static_cast<size_t>(vc));
        p.read(gotP.data(), pc);
        u.read(gotU.data(), uc);
        v.read(gotV.data(), vc);
        const std::string what = std::string(sizeof(Real) == 8 ? "double" : "float") + " limit trial " +
                                 std::to_string(trial) + ", length " + std::to_string(len) + ", [" +
                                 std::to_string(a) + ", " + std::to_string(b) + ")";
        const double m = maxAbs(src64);
        if (!expectRows(gotP, refP, pd, table64, table64.weights, a, b, m, what + " position", stats)) return;
        // A skipped output stays untouched everywhere (checked as an empty range).
        const std::vector<Real>& gu = shared ? gotP : gotU;
        const std::vector<Real>& gv = shared ? gotP : gotV;
        const std::vector<double>& eu = shared ? refP : refU;
        const std::vector<double>& ev = shared ? refP : refV;
        if (!expectRows(gu, eu, ud, table64, table64.duWeights, withDu ? a : 0, withDu ? b : 0, m, what + " du", stats))
            return;
        if (!expectRows(gv, ev, vd, table64, table64.dvWeights, withDv ? a : 0, withDv ? b : 0, m, what + " dv", stats))
            return;
        ++stats.runs;
    }
}

std::vector<hnuss::far::LimitLocation> randomLocations(int numFaces, int count, std::mt19937& rng) {
    std::uniform_int_distribution<int> face(0, numFaces - 1);
    std::uniform_real_distribution<double> param(0.0, 1.0);
    std::vector<hnuss::far::LimitLocation> locs;
    for (int f = 0; f < numFaces; ++f)  // every corner, EPs included
        for (double u : {0.0, 1.0})
            for (double v : {0.0, 1.0}) locs.push_back({f, u, v});
    while (int(locs.size()) < count) locs.push_back({face(rng), param(rng), param(rng)});
    return locs;
}

TEST_F(VulkanEvaluatorTest, LimitTablesMatchTheReference) {
    hnuss::far::LimitStencilFactory factory(loadMesh("closed_ep56.obj"));
    std::mt19937 rng(14);
    const LimitStencilTable<double> table = factory.create(randomLocations(factory.numFaces(), 3000, rng));
    ASSERT_EQ(table.numStencils(), 3000);
    Stats stats;
    compareLimits<float>(dev, table, rng, stats);
    if (dev->supportsDouble()) compareLimits<double>(dev, table, rng, stats);
    // evalStencils takes a limit table as the stencil table of its positions.
    const VulkanLimitStencilTable<float> positions(dev, hnuss::far::convertLimitTable<float>(table));
    compareStencils(dev, table, positions, rng, stats, 2);
    // The same split into chunks and dispatches.
    const int64_t binding = std::max<int64_t>(4096, ((7 + int64_t(table.numSources) * 21) * 8 + 255) / 256 * 256);
    const std::shared_ptr<VulkanDevice> small = splittingDevice(binding, 2);
    ASSERT_TRUE(small);
    compareLimits<float>(small, table, rng, stats);
    if (small->supportsDouble()) compareLimits<double>(small, table, rng, stats);
    const VulkanLimitStencilTable<float> split(small, hnuss::far::convertLimitTable<float>(table));
    EXPECT_GT(split.numChunks(), 1);
    std::printf("  %d limit evaluations (3000 locations, %lld weights), split: %d chunks, %lld dispatches; worst "
                "error / tolerance %.3f\n",
                stats.runs, static_cast<long long>(table.numWeights()), split.numChunks(),
                static_cast<long long>(small->dispatchCount()), stats.worst);
    expectNoValidationMessages(*small);
}

// A table past lavapipe's limits: 4.5 million stencils (more than 65535 groups of 64 in one
// dispatch) of 8 random sources each, 36 million float weights (144 MB, more than one 128 MiB
// binding), over 100000 sources of length 3; every row against the double serial reference.
TEST_F(VulkanEvaluatorTest, BigTableNeedsSeveralChunksAndDispatches) {
    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); };
    const Clock::time_point begin = Clock::now();
    constexpr int kStencils = 4500000, kPerStencil = 8, kSources = 100000, kLength = 3;
    StencilTable<float> table;
    table.numSources = kSources;
    table.sizes.assign(kStencils, kPerStencil);
    table.offsets.resize(kStencils);
    table.indices.resize(size_t(kStencils) * kPerStencil);
    table.weights.resize(table.indices.size());
    uint64_t state = 0x9E3779B97F4A7C15ull;  // xorshift64*: fast and deterministic
    auto next = [&state] {
        state ^= state >> 12, state ^= state << 25, state ^= state >> 27;
        return state * 0x2545F4914F6CDD1Dull;
    };
    for (int r = 0; r < kStencils; ++r) {
        table.offsets[size_t(r)] = int64_t(r) * kPerStencil;
        for (int k = 0; k < kPerStencil; ++k) {
            const uint64_t x = next();
            table.indices[size_t(r) * kPerStencil + k] = int((x >> 32) % kSources);
            table.weights[size_t(r) * kPerStencil + k] = float(int64_t(x & 0xFFFFFF) - 0x800000) / float(0x800000);
        }
    }
    const int64_t weightBytes = table.numWeights() * int64_t(sizeof(float));
    ASSERT_GT(weightBytes, dev->limits().maxStorageBufferRange);
    ASSERT_GT(int64_t(kStencils), int64_t(dev->limits().maxComputeWorkGroupCountX) * 64);

    std::mt19937 rng(15);
    const BufferDescriptor desc(0, kLength, kLength);
    const std::vector<float> src = randomValues<float>(rng, int64_t(kSources) * kLength);
    const int64_t dstCount = int64_t(kStencils) * kLength;
    const double built = seconds(begin);

    Clock::time_point t = Clock::now();
    const VulkanStencilTable<float> onDevice(dev, table);
    const double uploaded = seconds(t);
    VulkanBuffer<float> s(dev, int64_t(src.size())), d(dev, dstCount);
    s.write(src.data(), int64_t(src.size()));
    std::vector<float> got(static_cast<size_t>(dstCount), float(kUntouched));
    d.write(got.data(), dstCount);
    const int64_t dispatchesBefore = dev->dispatchCount();
    t = Clock::now();
    VulkanEvaluator::evalStencils(s, desc, d, desc, onDevice);
    const double evaluated = seconds(t);
    const int64_t dispatches = dev->dispatchCount() - dispatchesBefore;
    d.read(got.data(), dstCount);
    EXPECT_GE(onDevice.numChunks(), 2);
    EXPECT_GE(dispatches, 3);  // the first chunk has more stencils than one dispatch reaches

    // The reference, in blocks of rows (a double table of each block through CpuEvaluator).
    t = Clock::now();
    const std::vector<double> src64(src.begin(), src.end());
    const double sourceMax = maxAbs(src64);
    double worst = 0;
    constexpr int kBlock = 250000;
    for (int first = 0; first < kStencils; first += kBlock) {
        const int rows = std::min(kBlock, kStencils - first);
        StencilTable<double> block;
        block.numSources = kSources;
        block.sizes.assign(table.sizes.begin() + first, table.sizes.begin() + first + rows);
        block.offsets.resize(size_t(rows));
        const int64_t b0 = table.offsets[size_t(first)], b1 = table.offsets[size_t(first + rows - 1)] + kPerStencil;
        for (int r = 0; r < rows; ++r) block.offsets[size_t(r)] = table.offsets[size_t(first + r)] - b0;
        block.indices.assign(table.indices.begin() + b0, table.indices.begin() + b1);
        block.weights.assign(table.weights.begin() + b0, table.weights.begin() + b1);
        std::vector<double> reference(static_cast<size_t>(rows) * kLength);
        CpuEvaluator::evalStencils(src64.data(), int64_t(src64.size()), desc, reference.data(),
                                   int64_t(reference.size()), desc, block);
        for (int r = 0; r < rows; ++r) {
            double sumAbs = 0;
            for (int k = 0; k < kPerStencil; ++k) sumAbs += std::abs(block.weights[size_t(r) * kPerStencil + k]);
            const double tol = sumAbs * sourceMax * std::numeric_limits<float>::epsilon() * 8 + 1e-300;
            for (int i = 0; i < kLength; ++i) {
                const double err = std::abs(double(got[(size_t(first) + r) * kLength + i]) - reference[size_t(r) * kLength + i]);
                worst = std::max(worst, err / tol);
                ASSERT_LE(err, tol) << "stencil " << first + r << " element " << i;
            }
        }
    }
    const double checked = seconds(t);
    std::printf("  %d stencils, %lld weights (%.1f MB of float weights, binding limit %.1f MB): %d chunks, %lld "
                "dispatches (at most %u groups of 64 each)\n",
                kStencils, static_cast<long long>(table.numWeights()), weightBytes / 1e6,
                dev->limits().maxStorageBufferRange / 1e6, onDevice.numChunks(), static_cast<long long>(dispatches),
                dev->limits().maxComputeWorkGroupCountX);
    std::printf("  all rows checked, worst error / tolerance %.3f; build %.2f s, upload %.2f s, evaluate %.2f s, "
                "reference %.2f s\n",
                worst, built, uploaded, evaluated, checked);
}

template <class F>
void expectError(F&& f, const std::string& words) {
    try {
        f();
        ADD_FAILURE() << "no error, expected one saying \"" << words << "\"";
    } catch (const hnuss::far::Error& e) {
        EXPECT_NE(std::string(e.what()).find(words), std::string::npos) << e.what();
    }
}

TEST_F(VulkanEvaluatorTest, BadInputsAreErrorsNamingTheProblem) {
    StencilTable<float> t;
    t.numSources = 2;
    t.sizes = {2};
    t.offsets = {0};
    t.indices = {0, 5};
    t.weights = {0.5f, 0.5f};
    expectError([&] { VulkanStencilTable<float> bad(dev, t); }, "reads source 5");
    t.indices = {0, 1};
    const VulkanStencilTable<float> good(dev, t);
    VulkanBuffer<float> s(dev, 6), d(dev, 3);
    const BufferDescriptor xyz(0, 3, 3);
    expectError([&] { VulkanEvaluator::evalStencils(s, BufferDescriptor(0, 3, 4), d, xyz, good); },
                "source buffer too small");
    expectError([&] { VulkanEvaluator::evalStencils(s, xyz, d, BufferDescriptor(1, 3, 3), good); },
                "destination buffer too small");
    expectError([&] { VulkanEvaluator::evalStencils(s, xyz, d, xyz, good, 0, 2); }, "stencil range [0, 2)");
    expectError([&] { VulkanEvaluator::evalStencils(s, xyz, d, xyz, good, 1, 0); }, "is not within [0, 1]");
    expectError([&] { VulkanEvaluator::evalStencils(s, BufferDescriptor(0, 2, 3), d, xyz, good); },
                "source length 2 differs from destination length 3");
    expectError([&] { VulkanEvaluator::evalStencils(s, BufferDescriptor(0, 3, 2), d, xyz, good); },
                "invalid source buffer descriptor");
    std::vector<float> host(10);
    expectError([&] { s.write(host.data(), 7); }, "VulkanBuffer::write: 7 elements at 0 do not fit a buffer of 6");
    expectError([&] { s.read(host.data(), 2, 5); }, "VulkanBuffer::read: 2 elements at 5 do not fit");
    expectError([&] { VulkanBuffer<float> negative(dev, -1); }, "negative size");

    // Limit tables: derivative buffers and weights.
    LimitStencilTable<float> lt;
    static_cast<StencilTable<float>&>(lt) = t;
    lt.duWeights = {1.0f, -1.0f};
    lt.dvWeights = {1.0f};
    expectError([&] { VulkanLimitStencilTable<float> bad(dev, lt); }, "1 dv weights for 2 position weights");
    lt.dvWeights = {0.0f, 2.0f};
    const VulkanLimitStencilTable<float> limit(dev, lt);
    VulkanBuffer<float> du(dev, 2);
    expectError([&] { VulkanEvaluator::evalLimitStencils(s, xyz, d, xyz, &du, xyz, nullptr, xyz, limit); },
                "du buffer too small");
    expectError(
        [&] { VulkanEvaluator::evalLimitStencils(s, xyz, d, xyz, nullptr, xyz, &du, BufferDescriptor(0, 2, 2), limit); },
        "dv length 2 differs from source length 3");

    // A source longer than one binding: bound whole, so refused by name.
    const std::shared_ptr<VulkanDevice> small = splittingDevice(4096, 0);
    ASSERT_TRUE(small);
    StencilTable<float> wide;
    wide.numSources = 2000;
    wide.sizes = {1};
    wide.offsets = {0};
    wide.indices = {1999};
    wide.weights = {1.0f};
    const VulkanStencilTable<float> wideTable(small, wide);
    VulkanBuffer<float> ws(small, 6000), wd(small, 3);
    expectError([&] { VulkanEvaluator::evalStencils(ws, xyz, wd, xyz, wideTable); },
                "span 24000 bytes, more than one storage-buffer binding holds (4096 bytes");
    // Buffers of one device, table of another.
    expectError([&] { VulkanEvaluator::evalStencils(ws, xyz, wd, xyz, good); }, "belongs to another VulkanDevice");
    expectError([] { VulkanOptions o; o.maxBindingBytes = 100; VulkanDevice::create(o); }, "maxBindingBytes 100");
    expectNoValidationMessages(*small);

    // Double on a device without shaderFloat64 (enableDouble = false behaves as one).
    VulkanOptions noDouble;
    noDouble.enableDouble = false;
    const std::shared_ptr<VulkanDevice> floatOnly = makeDevice(noDouble);
    ASSERT_TRUE(floatOnly);
    EXPECT_FALSE(floatOnly->supportsDouble());
    expectError([&] { VulkanBuffer<double> b(floatOnly, 3); }, "has no double precision (shaderFloat64)");
    expectError([&] { VulkanStencilTable<double> b(floatOnly, hnuss::far::identityTable(3)); },
                "has no double precision (shaderFloat64)");
    expectNoValidationMessages(*floatOnly);
}

TEST_F(VulkanEvaluatorTest, EmptyRangesAndTablesDoNothing) {
    StencilTable<float> empty;
    empty.numSources = 0;
    const VulkanStencilTable<float> none(dev, empty);
    EXPECT_EQ(none.numChunks(), 0);
    VulkanBuffer<float> s(dev, 0), d(dev, 0);
    EXPECT_EQ(s.count(), 0);
    VulkanEvaluator::evalStencils(s, BufferDescriptor(0, 3, 3), d, BufferDescriptor(0, 3, 3), none);
    const StencilTable<float> id = hnuss::far::convertTable<float>(hnuss::far::identityTable(4));
    const VulkanStencilTable<float> four(dev, id);
    VulkanBuffer<float> s4(dev, 4), d4(dev, 4);
    const std::vector<float> in = {1, 2, 3, 4};
    std::vector<float> out(4, float(kUntouched));
    s4.write(in.data(), 4);
    d4.write(out.data(), 4);
    const int64_t before = dev->dispatchCount();
    VulkanEvaluator::evalStencils(s4, BufferDescriptor(0, 1, 1), d4, BufferDescriptor(0, 1, 1), four, 2, 2);
    EXPECT_EQ(dev->dispatchCount(), before);
    VulkanEvaluator::evalStencils(s4, BufferDescriptor(0, 1, 1), d4, BufferDescriptor(0, 1, 1), four, 1, 3);
    d4.read(out.data(), 4);
    EXPECT_EQ(out, (std::vector<float>{float(kUntouched), 2, 3, float(kUntouched)}));
}

// Creating, using and destroying a device and its objects: nothing reported, teardown included
// (messages arrive through onMessage, which outlives the device).
TEST(VulkanEvaluator, TeardownLeavesTheValidationLayerSilent) {
    auto messages = std::make_shared<std::vector<std::string>>();
    {
        VulkanOptions o;
        o.onMessage = [messages](const std::string& m) { messages->push_back(m); };
        const std::shared_ptr<VulkanDevice> d = makeDevice(o);
        ASSERT_TRUE(d);
        hnuss::far::Refiner r(loadMesh("closed_ep56.obj"));
        r.refineTo(2);
        const StencilTable<float> t = hnuss::far::convertTable<float>(r.levelTable(2));
        const VulkanStencilTable<float> table(d, t);
        VulkanBuffer<float> s(d, int64_t(t.numSources) * 3), out(d, int64_t(t.numStencils()) * 3);
        const std::vector<float> zeros(size_t(t.numSources) * 3, 0.0f);
        s.write(zeros.data(), int64_t(zeros.size()));
        VulkanEvaluator::evalStencils(s, BufferDescriptor(0, 3, 3), out, BufferDescriptor(0, 3, 3), table);
        if (d->supportsDouble()) {
            const VulkanStencilTable<double> t64(d, r.levelTable(2));
            VulkanBuffer<double> s64(d, int64_t(t.numSources) * 3), o64(d, int64_t(t.numStencils()) * 3);
            const std::vector<double> zeros64(zeros.size(), 0.0);
            s64.write(zeros64.data(), int64_t(zeros64.size()));
            VulkanEvaluator::evalStencils(s64, BufferDescriptor(0, 3, 3), o64, BufferDescriptor(0, 3, 3), t64);
        }
    }
    for (const std::string& m : *messages) ADD_FAILURE() << "validation layer: " << m;
}
#endif

}  // namespace
