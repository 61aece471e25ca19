// Resource limits: the memory estimate of refinement and tables (far/internal/memory_estimate.h) against
// what is really allocated, refusals above the budget before anything is allocated, the valence
// and level limits, and 32-bit overflow: sizes just above 2^31 (and near INT64_MAX) are only
// computed, never allocated.
#include <gtest/gtest.h>

#include <chrono>
#include <climits>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/internal/memory_estimate.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "far/stencil_table.h"
#include "mesh_generators.h"
#include "osd_kernels/cpu_evaluator.h"
#include "osd_kernels/omp_evaluator.h"
#ifdef HNUSS_HAVE_OPENCL
#include "osd_kernels/opencl/cl_evaluator.h"
#endif
#ifdef HNUSS_HAVE_VULKAN
#include "osd_kernels/vulkan/vk_evaluator.h"
#endif

using namespace hnuss;
using far::LevelCounts;
using far::Mesh;
using far::Refiner;
using far::TopologyDescriptor;

namespace {

far::TopologyDescriptor bundled(const std::string& name) {
    return far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name).topology;
}

TopologyDescriptor grid(int nx, int ny) {
    TopologyDescriptor d;
    d.numVertices = (nx + 1) * (ny + 1);
    for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
            const int a = j * (nx + 1) + i;
            d.faceVertexCounts.push_back(4);
            d.faceVertexIndices.insert(d.faceVertexIndices.end(), {a, a + 1, a + nx + 2, a + nx + 1});
        }
    return d;
}

// Runs f, expects far::Error whose message is one line and contains every fragment.
template <class F>
std::string expectError(F&& f, std::initializer_list<const char*> fragments) {
    try {
        f();
        ADD_FAILURE() << "no error thrown";
    } catch (const far::Error& e) {
        const std::string msg = e.what();
        EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
        for (const char* frag : fragments) EXPECT_NE(msg.find(frag), std::string::npos) << "'" << frag << "' not in: " << msg;
        return msg;
    }
    return "";
}

constexpr int64_t kTwo31 = int64_t(1) << 31;

}  // namespace

// --- the estimate against what is allocated -----------------------------------------------------

TEST(MemoryEstimate, CountsAreExactAndBytesWithinAFifthToAHalfAbove) {
    // From the level the Refiner estimates from (the hybrid mesh, or the control mesh before a
    // NURSS step): exact vertex counts at every level, and bytes at most 1.5x (at least 1x) of
    // what the Refiner then holds (the estimate also counts build temporaries).
    for (const char* name : {"cube.obj", "closed_ep56.obj", "torus_nonuniform.obj", "grid_open_6x5.obj",
                             "nonquad.obj", "square_val5_nonuniform.obj"}) {
        for (int level = 1; level <= 4; ++level) {
            SCOPED_TRACE(std::string(name) + " level " + std::to_string(level));
            Refiner r(Mesh::fromDescriptor(bundled(name)));
            r.refineHybrid();
            const int base = r.hybridBaseLevel();
            if (level <= base) continue;
            const int64_t held = r.memoryBytes();
            const far::RefinementEstimate e = far::estimateRefinement(far::countsOf(r.hybridMesh()), base, level);
            r.refineTo(level);
            const Mesh& finest = r.mesh(level);
            EXPECT_EQ(e.finest.vertices, finest.numVertices());
            EXPECT_EQ(e.finest.faces, finest.numFaces());
            EXPECT_EQ(e.finest.edges, finest.numEdges());
            EXPECT_EQ(e.finest.corners, finest.numHalfEdges());
            EXPECT_TRUE(e.overflow.empty());
            const double ratio = double(held + e.bytes) / double(r.memoryBytes());
            EXPECT_GE(ratio, 1.0);
            EXPECT_LE(ratio, 1.5);
        }
    }
}

TEST(MemoryEstimate, NurssStepCountsAreExact) {
    const Mesh control = Mesh::fromDescriptor(bundled("nonquad.obj"));
    const LevelCounts c = far::nurssCounts(far::countsOf(control));
    Refiner r(control);
    r.refineTo(1);
    EXPECT_EQ(c.vertices, r.mesh(1).numVertices());
    EXPECT_EQ(c.faces, r.mesh(1).numFaces());
    EXPECT_EQ(c.edges, r.mesh(1).numEdges());
    EXPECT_EQ(c.corners, r.mesh(1).numHalfEdges());
}

TEST(MemoryEstimate, ComposedEntriesBoundSmallTablesAndAreCloseForLarge) {
    // Up to 512 rows: the unmerged count, an upper bound. Beyond: sampled rows (with a margin).
    Refiner cube(Mesh::fromDescriptor(bundled("cube.obj")));
    cube.refineTo(3);  // 486 vertices
    const far::StencilTable<double> c2 = cube.factorizedTable(2);
    EXPECT_GE(far::estimateComposedEntries(cube.levelTable(3), c2),
              far::composeTables(cube.levelTable(3), c2).numWeights());
    Refiner r(Mesh::fromDescriptor(bundled("closed_ep56.obj")));
    r.refineTo(4);  // 6936 vertices
    const far::StencilTable<double> f3 = r.factorizedTable(3);
    const int64_t estimate = far::estimateComposedEntries(r.levelTable(4), f3);
    const int64_t actual = far::composeTables(r.levelTable(4), f3).numWeights();
    EXPECT_GE(estimate, actual * 0.95);
    EXPECT_LE(estimate, actual * 1.15);
}

// --- refusals before allocating -------------------------------------------------------------------

TEST(MemoryBudget, RefinementAboveTheBudgetIsRefusedBeforeTheFirstStep) {
    far::RefineOptions o;
    o.memoryBudgetBytes = int64_t(8) << 20;  // 8 MiB
    Refiner r(Mesh::fromDescriptor(grid(16, 16)), o);
    r.refineTo(2);  // about 1 MiB
    const std::string msg = expectError([&] { r.refineTo(5); },
                                        {"refining to level 5", "needs an estimated", "MiB", "up to 263169 vertices",
                                         "above the memory budget of 8.0 MiB", "memoryBudgetBytes", "--memory-budget"});
    EXPECT_EQ(r.maxLevel(), 2) << "the refusal came after allocating a level: " << msg;
    EXPECT_NO_THROW(r.refineTo(3));
}

TEST(MemoryBudget, WhatTheCallerHoldsCountsAgainstTheBudget) {
    // Level 3 of a 16 x 16 grid (16641 vertices) fits 8 MiB by itself; 7 MiB held by the caller,
    // or 512 bytes per finest vertex (8.1 MiB), does not.
    const Mesh control = Mesh::fromDescriptor(grid(16, 16));
    far::RefineOptions o;
    o.memoryBudgetBytes = int64_t(8) << 20;
    EXPECT_NO_THROW(Refiner(control, o).checkRefinementTo(3));
    far::RefineOptions held = o;
    held.callerHeldBytes = int64_t(7) << 20;
    expectError([&] { Refiner(control, held).checkRefinementTo(3); }, {"refining to level 3", "above the memory budget"});
    far::RefineOptions perVertex = o;
    perVertex.callerBytesPerFinestVertex = 512;
    expectError([&] { Refiner(control, perVertex).checkRefinementTo(3); }, {"up to 16641 vertices", "above the memory budget"});
    perVertex.callerBytesPerFinestVertex = INT64_MAX;  // saturates, does not wrap
    expectError([&] { Refiner(control, perVertex).checkRefinementTo(3); }, {"above the memory budget"});
}

TEST(MemoryBudget, DefaultIsEightGibAndRefusesLevelTwelveOfACube) {
    EXPECT_EQ(far::RefineOptions{}.memoryBudgetBytes, int64_t(8) << 30);
    // Level 12 of a cube: 2.5e7 vertices, fewer than maxVertices' 5e7, but ~50 GiB.
    far::RefineOptions o;
    o.maxVertices = LLONG_MAX;
    Refiner r(Mesh::fromDescriptor(bundled("cube.obj")), o);
    expectError([&] { r.refineTo(12); }, {"refining to level 12", "GiB", "above the memory budget of 8.0 GiB"});
    EXPECT_EQ(r.maxLevel(), 0);
}

TEST(MemoryBudget, FactorizedTableIsEstimatedBeforeComposing) {
    const Mesh control = Mesh::fromDescriptor(grid(16, 16));
    // A budget that the refinement to level 4 fits (estimated from the control mesh, its finest
    // mesh included) but not the refinement plus its factorized table (about 16 weights per
    // vertex of level 4, 11 MiB here, next to 26 MiB held).
    const far::RefinementEstimate e = far::estimateRefinement(far::countsOf(control), 0, 4);
    far::RefineOptions o;
    o.memoryBudgetBytes = e.bytes + e.bytes / 20;
    Refiner r(control, o);
    ASSERT_NO_THROW(r.refineTo(4));
    r.mesh(4);
    EXPECT_NO_THROW(r.factorizedTable(2));
    expectError([&] { r.factorizedTable(4); },
                {"the factorized table of level 4", "needs an estimated", "weights", "held", "above the memory budget"});
}

TEST(MemoryBudget, LimitTableIsEstimatedBeforeAllocating) {
    far::RefineOptions o;
    o.memoryBudgetBytes = int64_t(1) << 20;
    far::LimitStencilFactory factory(Mesh::fromDescriptor(grid(4, 4)), o);
    std::vector<far::LimitLocation> few(100, {5, 0.5, 0.5}), many(20000, {5, 0.5, 0.5});
    EXPECT_EQ(factory.create(few).numStencils(), 100);
    expectError([&] { factory.create(many); }, {"limit stencils at 20000 locations", "MiB", "above the memory budget of 1.0 MiB"});
}

// --- valence and level limits ---------------------------------------------------------------------

TEST(Limits, ValenceAboveTheMaximumIsRefusedNamingTheVertex) {
    test::Fan fan = test::makeFan(70, 1, std::vector<std::vector<double>>(70, std::vector<double>(1, 1.0)));
    const Mesh m = Mesh::fromDescriptor(fan.topology);
    Refiner r(m);
    expectError([&] { r.refineTo(1); }, {"vertex 0 has valence 70", "maximum valence 64", "maxValence"});
    expectError([&] { r.refineHybrid(); }, {"vertex 0 has valence 70"});
    EXPECT_NO_THROW(r.refineTo(0));  // level 0 is the control mesh: nothing to refuse
    far::RefineOptions o;
    o.maxValence = 70;
    Refiner raised(m, o);
    EXPECT_NO_THROW(raised.refineTo(1));
    expectError([&] { far::LimitStencilFactory f(m); f.create({{0, 0.5, 0.5}}); }, {"has valence 70"});
}

TEST(Limits, FaceWithMoreCornersThanTheMaximumValenceIsRefused) {
    TopologyDescriptor d;
    d.numVertices = 80;
    d.faceVertexCounts = {80};
    for (int i = 0; i < 80; ++i) d.faceVertexIndices.push_back(i);
    Refiner r(Mesh::fromDescriptor(d));
    expectError([&] { r.refineTo(1); }, {"face 0 has 80 corners", "maximum valence 64"});
}

TEST(Limits, LevelIsCheckedEverywhere) {
    Refiner r(Mesh::fromDescriptor(grid(2, 2)));
    r.refineTo(1);
    expectError([&] { r.refineTo(Refiner::kMaxLevel + 1); }, {"exceeds the maximum 12"});
    expectError([&] { r.factorizedTable(-1); }, {"level -1"});
    expectError([&] { r.factorizedTable(2); }, {"level 2", "refined to level 1"});
    expectError([&] { far::refinePoints(r, -1, std::vector<double>(27, 0.0), 3); }, {"level -1"});
    expectError([&] { far::refinePoints(r, 2, std::vector<double>(27, 0.0), 3); }, {"level 2"});
    expectError([&] { r.mesh(2); }, {"level 2"});
    far::LimitStencilFactory factory(Mesh::fromDescriptor(grid(2, 2)));
    far::LimitOptions lo;
    lo.sourceLevel = Refiner::kMaxLevel + 1;
    expectError([&] { factory.create({{0, 0.5, 0.5}}, lo); }, {"source level 13"});
}

// --- 32-bit overflow, by computation only -----------------------------------------------------------

TEST(Overflow, SplitCountsAboveTwoToThe31AreExactIn64Bits) {
    // A closed all-quad mesh of 2^29 faces (as a torus: V = F, E = 2F, corners = 4F).
    LevelCounts c;
    c.faces = int64_t(1) << 29;
    c.vertices = c.faces;
    c.edges = 2 * c.faces;
    c.corners = 4 * c.faces;
    const LevelCounts n = far::splitCounts(c);
    EXPECT_EQ(n.vertices, 4 * c.faces);  // 2^31: one above INT32_MAX
    EXPECT_EQ(n.vertices, kTwo31);
    EXPECT_EQ(n.faces, kTwo31);
    EXPECT_EQ(n.edges, 2 * kTwo31);
    EXPECT_EQ(n.corners, 4 * kTwo31);
    const far::RefinementEstimate e = far::estimateRefinement(c, 5, 6);
    EXPECT_EQ(e.overflow, "vertices");
    EXPECT_EQ(e.overflowLevel, 6);
    EXPECT_EQ(e.overflowCount, kTwo31);
    EXPECT_GT(e.bytes, 100 * kTwo31);  // positive, no wrap-around
    // From 2^25 faces: level 2 has 2^29 vertices, 2^30 edges, but 2^31 corners (+ 2^29 slots).
    LevelCounts half = c;
    half.faces = half.vertices = int64_t(1) << 25;
    half.edges = 2 * half.faces;
    half.corners = 4 * half.faces;
    const far::RefinementEstimate h = far::estimateRefinement(half, 0, 1);
    EXPECT_EQ(h.overflow, "");
    const far::RefinementEstimate h2 = far::estimateRefinement(half, 0, 2);
    EXPECT_EQ(h2.overflow, "face corners and vertex slots");
    EXPECT_EQ(h2.overflowLevel, 2);
}

TEST(Overflow, DeepProjectionsSaturateInsteadOfWrapping) {
    LevelCounts c;
    c.faces = c.vertices = 1000;
    c.edges = 2000;
    c.corners = 4000;
    const far::RefinementEstimate e = far::estimateRefinement(c, 0, 60);  // 4^60 faces
    EXPECT_GT(e.bytes, 0);
    EXPECT_GT(e.finest.vertices, 0);
    EXPECT_EQ(e.overflowLevel, 10);  // 4.2e9 corners at level 10
    EXPECT_GE(e.bytes, INT64_MAX / 8);
    EXPECT_GT(far::tableBytes(INT64_MAX / 2, INT64_MAX / 2, 8, 6), 0);
}

TEST(Overflow, RefinerRefusesLevelsBeyondThirtyTwoBitIndicesWhateverTheBudget) {
    far::RefineOptions o;
    o.memoryBudgetBytes = INT64_MAX;
    o.maxVertices = LLONG_MAX;
    Refiner r(Mesh::fromDescriptor(bundled("torus_nonuniform.obj")), o);  // 96 quads
    // Level 12: 96 * 4^12 = 1.6e9 faces and vertices, 3.2e9 edges.
    expectError([&] { r.refineTo(12); }, {"refining to level 12", "level 12 would have more than 2^31-1 edges",
                                          "3221225472", "32-bit"});
    EXPECT_EQ(r.maxLevel(), 0);
}

TEST(Overflow, EvaluatorSizeChecksNearInt64Limits) {
    // A table with no stencils over 2^31 - 1 sources: the checks compute the span of the source
    // buffer, (2^31 - 2) * stride + length with a stride of 2^31 - 1 (about 4.6e18), in 64 bits;
    // no element is read, so a dummy pointer stands for the buffer.
    far::StencilTable<double> t;
    t.numSources = INT32_MAX;
    static double dummy[8];
    const osd::BufferDescriptor huge(0, 3, INT32_MAX);
    const int64_t span = int64_t(INT32_MAX - 1) * INT32_MAX + 3;
    const osd::BufferDescriptor dst(0, 3, 3);
    EXPECT_NO_THROW(osd::CpuEvaluator::evalStencils(dummy, span, huge, dummy, 0, dst, t));
    EXPECT_NO_THROW(osd::OmpEvaluator::evalStencils(dummy, span, huge, dummy, 0, dst, t));
    expectError([&] { osd::CpuEvaluator::evalStencils(dummy, span - 1, huge, dummy, 0, dst, t); },
                {"source buffer too small", "2147483647 vertices", std::to_string(span).c_str(),
                 std::to_string(span - 1).c_str()});
    // An offset near INT64_MAX: offset + span would overflow; the check says so instead.
    const osd::BufferDescriptor farOffset(INT64_MAX - 5, 3, INT32_MAX);
    expectError([&] { osd::CpuEvaluator::evalStencils(dummy, INT64_MAX, farOffset, dummy, 0, dst, t); },
                {"source buffer too small", "more than 2^63"});
    expectError([&] { osd::OmpEvaluator::evalStencils(dummy, INT64_MAX, farOffset, dummy, 0, dst, t); },
                {"source buffer too small", "more than 2^63"});
    // Stencil ranges at the int limits.
    expectError([&] { osd::CpuEvaluator::evalStencils(dummy, span, huge, dummy, 0, dst, t, 0, INT32_MAX); },
                {"stencil range [0, 2147483647)"});
}

#ifdef HNUSS_HAVE_OPENCL
TEST(Overflow, ClBufferCountsNearInt64Limits) {
    std::shared_ptr<osd::ClDevice> dev;
    try {
        dev = osd::ClDevice::create();
    } catch (const far::Error& e) {
        FAIL() << e.what();
    }
    // count * sizeof(Real) would wrap for these counts: refused before any allocation.
    // The message computed count * sizeof(Real) in int64 (UB for these counts, caught by UBSan).
    expectError([&] { osd::ClBuffer<double> b(dev, INT64_MAX); }, {"9223372036854775807 elements", "exceeds"});
    expectError([&] { osd::ClBuffer<float> b(dev, INT64_MAX / 4 + 1); }, {"exceeds"});
    osd::ClBuffer<float> small(dev, 4);
    float host[4] = {};
    expectError([&] { small.write(host, INT64_MAX, 1); }, {"do not fit"});
    expectError([&] { small.read(host, 1, INT64_MAX); }, {"do not fit"});
}
#endif

#ifdef HNUSS_HAVE_VULKAN
TEST(Overflow, VulkanBufferCountsNearInt64Limits) {
    std::shared_ptr<osd::VulkanDevice> dev;
    try {
        dev = osd::VulkanDevice::create();
    } catch (const far::Error& e) {
        FAIL() << e.what();
    }
    // 2^62 + 1 floats are 2^64 + 4 bytes: the byte count wrapped to 4, and a 4-byte buffer
    // claimed 2^62 + 1 elements (evaluations then passed their size checks).
    expectError([&] { osd::VulkanBuffer<float> b(dev, (int64_t(1) << 62) + 1); }, {"4611686018427387905 elements", "64-bit"});
    expectError([&] { osd::VulkanBuffer<double> b(dev, INT64_MAX); }, {"elements"});
    expectError([&] { osd::VulkanBuffer<float> b(dev, INT64_MAX / 8); }, {"maxMemoryAllocationSize"});
    osd::VulkanBuffer<float> small(dev, 4);
    float host[4] = {};
    expectError([&] { small.write(host, INT64_MAX, 1); }, {});
    expectError([&] { small.read(host, 1, INT64_MAX); }, {});
}
#endif

// --- topology at scale: linear, not quadratic, in valence and face size ---------------------------

TEST(Scale, HugeValenceAndHugeFacesValidateInLinearTime) {
    // A fan of 200000 triangles (one vertex of valence 200001) and one face of 200000 corners:
    // the pairwise checks of Mesh took minutes and seconds on these (found while writing the
    // bad-input catalogue); sorted buckets and a per-vertex stamp take milliseconds.
    const int n = 200000;
    TopologyDescriptor fan;
    fan.numVertices = n + 1;
    for (int k = 0; k < n; ++k) {
        fan.faceVertexCounts.push_back(3);
        fan.faceVertexIndices.insert(fan.faceVertexIndices.end(), {0, 1 + k, 1 + (k + 1) % n});
    }
    fan.intervals.push_back({0, 1, 2.0, 0});  // a tag on the hub: the edge lookup is logarithmic
    TopologyDescriptor polygon;
    polygon.numVertices = n;
    polygon.faceVertexCounts = {n};
    for (int k = 0; k < n; ++k) polygon.faceVertexIndices.push_back(k);
    const auto t0 = std::chrono::steady_clock::now();
    const Mesh a = Mesh::fromDescriptor(fan);
    const Mesh b = Mesh::fromDescriptor(polygon);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    EXPECT_EQ(a.valence(0), n);
    EXPECT_EQ(a.edgeInterval(a.vertexEdge(0, 0)), 2.0);
    EXPECT_EQ(b.faceSize(0), n);
    EXPECT_LT(seconds, 20.0);  // linear: ~0.1 s here (2 s under ASan); quadratic: minutes
    // Refinement refuses both at once (maxValence).
    expectError([&] { Refiner(a).refineTo(1); }, {"valence 200000"});
    expectError([&] { Refiner(b).refineTo(1); }, {"face 0 has 200000 corners"});
}
