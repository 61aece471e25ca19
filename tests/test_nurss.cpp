// The NURSS pre-step for non-quad faces (far/internal/nurss_step.h). With uniform intervals NURSS is
// Catmull–Clark, so OpenSubdiv's Catmull–Clark refinement is an independent reference; with
// non-uniform intervals we check what must hold whatever the rule: affine invariance, sums to 1,
// interval structure, and that HNUSS continues from the all-quad result.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "far/error.h"
#include "far/mesh.h"
#include "far/internal/nurss_step.h"
#include "far/obj_io.h"
#include "far/refiner.h"

#include "opensubdiv_level1.h"

using namespace hnuss;

namespace {

std::string dataPath(const std::string& name) {
    return std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name;
}

// A closed mesh with a triangle, pentagons and quads: a pentagonal prism with one side split.
far::ObjData pentagonalPrism() {
    far::ObjData o;
    const double pi = std::acos(-1.0);
    for (int ring = 0; ring < 2; ++ring)
        for (int i = 0; i < 5; ++i)
            o.positions.insert(o.positions.end(),
                               {std::cos(2 * pi * i / 5), std::sin(2 * pi * i / 5), ring * 1.5 - 0.75});
    auto& t = o.topology;
    t.numVertices = 10;
    t.faceVertexCounts = {5, 5};
    t.faceVertexIndices = {4, 3, 2, 1, 0, 5, 6, 7, 8, 9};
    for (int i = 0; i < 5; ++i) {
        t.faceVertexCounts.push_back(4);
        t.faceVertexIndices.insert(t.faceVertexIndices.end(), {i, (i + 1) % 5, 5 + (i + 1) % 5, 5 + i});
    }
    return o;
}


}  // namespace

TEST(Nurss, UniformIntervalsEqualOpenSubdivCatmullClark) {
#ifndef HNUSS_HAVE_OPENSUBDIV
    FAIL() << "OpenSubdiv (libosd-dev) was not found at configure time: this reference is required";
#else
    for (const far::ObjData& o : {far::readObj(dataPath("nonquad.obj")), pentagonalPrism()}) {
        const far::Mesh mesh = far::Mesh::fromDescriptor(o.topology);
        ASSERT_TRUE(far::needsNurssStep(mesh));
        far::Refiner r(mesh);
        r.refineTo(1);
        const auto ours = far::refinePoints(r, 1, o.positions, 3);
        const auto ref = test::openSubdivLevel1(o, mesh);
        ASSERT_EQ(ours.size(), ref.size());
        double diff = 0;
        // OpenSubdiv accumulates with float weights: compare at float precision.
        for (size_t i = 0; i < ours.size(); ++i) {
            if (std::abs(ours[i] - ref[i]) > 1e-6 && getenv("HNUSS_DEBUG"))
                std::printf("vertex %zu coord %zu ours %g osd %g\n", i / 3, i % 3, ours[i], ref[i]);
            diff = std::max(diff, std::abs(ours[i] - ref[i]));
        }
        EXPECT_LT(diff, 1e-6);
        EXPECT_EQ(r.mesh(1).numFaces(), static_cast<int>(o.topology.faceVertexIndices.size()));
    }
#endif
}

TEST(Nurss, NonUniformPrismContinuesIntoHnuss) {
    far::ObjData o = pentagonalPrism();
    // The pentagons' edges lie on strips of the side quads: give the vertical strip interval 3
    // (all five side edges are opposite edges in a loop of quads) and keep the pentagons at 1.
    o.topology.intervals.push_back({0, 5, 3.0, 0});
    const far::Mesh mesh = far::Mesh::fromDescriptor(o.topology);
    far::Refiner r(mesh);
    r.refineTo(3);
    EXPECT_EQ(r.hybridBaseLevel(), 1);
    // After the NURSS step: all quads, two valence-5 EPs (the pentagons' face points) and the ten
    // original valence-3 corners.
    const far::Mesh& l1 = r.mesh(1);
    int ep5 = 0, ep3 = 0;
    for (int f = 0; f < l1.numFaces(); ++f) ASSERT_EQ(l1.faceSize(f), 4);
    for (int v = 0; v < l1.numVertices(); ++v) {
        ep5 += l1.valence(v) == 5;
        ep3 += l1.valence(v) == 3;
    }
    EXPECT_EQ(ep5, 2);
    EXPECT_EQ(ep3, 10);
    for (int e = 0; e < l1.numEdges(); ++e) {
        const double d = l1.edgeInterval(e);
        EXPECT_TRUE(d == 0.5 || d == 1.5) << d;
    }
    for (int l = 1; l <= 3; ++l) {
        const auto& t = r.levelTable(l);
        for (int s = 0; s < t.numStencils(); ++s) {
            double sum = 0;
            for (int k = 0; k < t.sizes[s]; ++k) sum += t.weights[t.offsets[s] + k];
            ASSERT_NEAR(sum, 1.0, 1e-13);
        }
    }
    // Affine invariance through the whole pipeline.
    std::vector<double> moved = o.positions;
    for (size_t v = 0; v < moved.size() / 3; ++v) {
        const double x = moved[3 * v], y = moved[3 * v + 1], z = moved[3 * v + 2];
        moved[3 * v] = 2 * x - y + 1;
        moved[3 * v + 1] = 0.5 * y + z;
        moved[3 * v + 2] = x + y + z - 3;
    }
    const auto a = far::refinePoints(r, 3, o.positions, 3);
    const auto b = far::refinePoints(r, 3, moved, 3);
    for (size_t v = 0; v < a.size() / 3; ++v) {
        EXPECT_NEAR(b[3 * v], 2 * a[3 * v] - a[3 * v + 1] + 1, 1e-12);
        EXPECT_NEAR(b[3 * v + 2], a[3 * v] + a[3 * v + 1] + a[3 * v + 2] - 3, 1e-12);
    }
}

TEST(Nurss, RefusesWhatItCannotDo) {
    // A pentagon whose alternate edges differ cannot be cut into quads with equal opposite edges.
    far::ObjData o = pentagonalPrism();
    o.topology.intervals.push_back({0, 1, 2.0, 0});
    const far::Mesh mesh = far::Mesh::fromDescriptor(o.topology);
    try {
        far::nurssStep(mesh);
        ADD_FAILURE() << "no error";
    } catch (const far::Error& e) {
        EXPECT_NE(std::string(e.what()).find("alternate edges"), std::string::npos) << e.what();
    }
    far::ObjData z = far::readObj(dataPath("nonquad.obj"));
    z.topology.intervals.push_back({z.topology.faceVertexIndices[0], z.topology.faceVertexIndices[1],
                                    0.0, 0});
    try {
        far::nurssStep(far::Mesh::fromDescriptor(z.topology));
        ADD_FAILURE() << "no error";
    } catch (const far::Error& e) {
        EXPECT_NE(std::string(e.what()).find("interval 0"), std::string::npos) << e.what();
    }
}
