// The rules as data (docs/architecture.md): every vertex class has its row in the rule tables of
// the first level and of the later splits, and the classes of small meshes are what their
// construction says (counted here from the mesh's description, not from the classifier).
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "far/internal/hybrid_classes.h"
#include "far/internal/hybrid_rules.h"
#include "far/internal/split_classes.h"
#include "far/internal/split_rules.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"

using namespace hnuss;
using far::Mesh;

namespace {

Mesh bundled(const std::string& name) {
    return Mesh::fromDescriptor(far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name).topology);
}

// How many elements are in each class (0 for a class none is in).
template <class Class>
struct Tally {
    std::map<Class, int> n;
    int operator[](Class c) const { return n.count(c) ? n.at(c) : 0; }
    size_t classesUsed() const { return n.size(); }
};
template <class Class>
Tally<Class> tally(const std::vector<Class>& classes) {
    Tally<Class> t;
    for (Class c : classes) ++t.n[c];
    return t;
}

}  // namespace

TEST(RuleTables, EveryClassHasItsRow) {
    for (int c = 0; c < far::kVertexClasses; ++c) {
        const auto& entry = far::vertexRule(static_cast<far::VertexClass>(c));
        EXPECT_EQ(static_cast<int>(entry.forClass), c);
        EXPECT_NE(entry.rule, nullptr);
        EXPECT_FALSE(std::string(entry.name).empty());
    }
    for (int c = 0; c < far::kHybridVertexClasses; ++c) {
        const auto& entry = far::hybridVertexRule(static_cast<far::HybridVertexClass>(c));
        EXPECT_EQ(static_cast<int>(entry.forClass), c);
        EXPECT_NE(entry.rule, nullptr);
        EXPECT_FALSE(std::string(entry.name).empty());
    }
}

TEST(RuleTables, FirstLevelClassesOfAFanWithLinesToTheBoundary) {
    // square_val5_nonuniform.obj: one valence-5 EP at the centre, 5 sectors of 2 x 2 quads; each
    // spoke line runs centre -> P_i (interior, valence 4) -> B_i (boundary). 31 vertices.
    const Mesh m = bundled("square_val5_nonuniform.obj");
    const far::RefineOptions options;
    const auto n = tally(far::classifyForHybrid(m, options).vertices);
    using C = far::HybridVertexClass;
    EXPECT_EQ(n[C::Extraordinary], 1);
    EXPECT_EQ(n[C::OnLine], 5);
    EXPECT_EQ(n[C::BoundaryLineEnd], 5);
    EXPECT_EQ(n[C::Crossing], 0);
    EXPECT_EQ(n[C::Unchanged], 31 - 11);
}

TEST(RuleTables, SplitClassesOfTheCubesHybridMesh) {
    // The cube's 8 valence-3 EPs become 8 zero triangles (24 corners); its 12 edges 12 zero-width
    // strips (split in 2); its 6 faces stay quads with nonzero intervals (split in 4).
    far::Refiner r(bundled("cube.obj"));
    r.refineHybrid();
    const far::RefineOptions options;
    const far::SplitLevel level = far::classifyForSplit(r.hybridMesh(), options);
    const auto v = tally(level.vertices);
    EXPECT_EQ(v.classesUsed(), 1u);
    EXPECT_EQ(v[far::VertexClass::ZeroFaceCorner], 24);
    const auto f = tally(level.faces);
    using F = far::FaceClass;
    EXPECT_EQ(f[F::Zero], 8);
    EXPECT_EQ((f[F::SplitIn2Even]) + (f[F::SplitIn2Odd]), 12);
    EXPECT_EQ(f[F::SplitIn4], 6);
    const auto e = tally(level.edges);
    // 48 edges (Euler: 24 - E + 26 = 2): the 24 sides of the triangles are zero, the 24 sides of
    // the 6 quads nonzero (the strips' long sides are those); a closed mesh has no boundary.
    EXPECT_EQ(e[far::EdgeClass::Unsplit], 24);
    EXPECT_EQ(e[far::EdgeClass::Interior], 24);
    EXPECT_EQ(e[far::EdgeClass::Boundary], 0);
}

TEST(RuleTables, ClassesOfABoundaryEp) {
    // tests/bad_inputs/boundary_ep.obj: three quads around vertex 0 on the boundary (k = 3,
    // valence 4). Its interior spokes run to vertices 3 and 5 (boundary, two faces each); the
    // other five are corners of one face. First level: the boundary EP, two line ends, five
    // unchanged. Its hybrid mesh: the EP's 3 wedges around a zero triangle on the boundary, each
    // line end's 2 wedges on the boundary curve, 5 corners; faces: the triangle, 2 strips, 3 quads;
    // zero edges: the triangle's 3 and the 2 strip ends at 3 and 5.
    const Mesh m = Mesh::fromDescriptor(
        far::readObj(std::string(HNUSS_SOURCE_DIR) + "/tests/bad_inputs/boundary_ep.obj").topology);
    const far::RefineOptions options;
    const auto n = tally(far::classifyForHybrid(m, options).vertices);
    using C = far::HybridVertexClass;
    EXPECT_EQ(n[C::BoundaryExtraordinary], 1);
    EXPECT_EQ(n[C::BoundaryLineEnd], 2);
    EXPECT_EQ(n[C::Unchanged], 5);
    EXPECT_EQ(n.classesUsed(), 3u);
    far::Refiner r(m);
    r.refineHybrid();
    const far::SplitLevel level = far::classifyForSplit(r.hybridMesh(), options);
    const auto v = tally(level.vertices);
    EXPECT_EQ(v[far::VertexClass::ZeroFaceCorner], 3);
    EXPECT_EQ(v[far::VertexClass::BoundaryCurve], 4);
    EXPECT_EQ(v[far::VertexClass::BoundaryCorner], 5);
    EXPECT_EQ(v.classesUsed(), 3u);
    const auto f = tally(level.faces);
    using F = far::FaceClass;
    EXPECT_EQ(f[F::Zero], 1);
    EXPECT_EQ(f[F::SplitIn2Even] + f[F::SplitIn2Odd], 2);
    EXPECT_EQ(f[F::SplitIn4], 3);
    EXPECT_EQ(tally(level.edges)[far::EdgeClass::Unsplit], 5);
}
