// OpenSubdiv's boundary modes (RefineOptions::boundaryInterpolation, OBJ tag
// `t interpolateboundary 1/0/0 N` with OpenSubdiv's numbers: 0 none, 1 edge and corner, 2 edge
// only). Edge-and-corner everywhere; none as OpenSubdiv's mask of the faces at the boundary (and
// hole tags, the same mask); edge-only where it means edge-and-corner (no corners); its smooth
// corners are in tests/test_smooth_corners.cpp.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "far/error.h"
#include "far_test_support.h"
#include "far/limit_elements.h"
#include "far/limit_holes.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far/refiner.h"

using namespace hnuss;
using far::BoundaryInterpolation;

namespace {

far::ObjData parse(const std::string& text) { return test::parseObjText(text); }
using test::errorOf;

// An open 3 x 3 grid: four corners (one face each), boundary vertices of valence 3.
std::string openGrid() {
    std::string s;
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) s += "v " + std::to_string(i) + " " + std::to_string(j) + " 0\n";
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 3; ++i) {
            const int a = 4 * j + i + 1;
            s += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 5) + " " +
                 std::to_string(a + 4) + "\n";
        }
    return s;
}

// An open tube: 8 quads around, 3 rows; two boundary loops of valence-3 vertices, no corners.
std::string openTube() {
    std::string s;
    const double pi = std::acos(-1.0);
    for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 8; ++i)
            s += "v " + std::to_string(std::cos(2 * pi * i / 8)) + " " + std::to_string(std::sin(2 * pi * i / 8)) +
                 " " + std::to_string(0.5 * j) + "\n";
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 8; ++i) {
            const int a = 8 * j + i + 1, b = 8 * j + (i + 1) % 8 + 1;
            s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(b + 8) + " " +
                 std::to_string(a + 8) + "\n";
        }
    return s + "t interval 2/1/0 0 1 2.5\n";
}

far::RefineOptions withMode(BoundaryInterpolation b) {
    far::RefineOptions o;
    o.boundaryInterpolation = b;
    return o;
}

void expectSameTables(const far::Mesh& mesh, BoundaryInterpolation mode) {
    far::Refiner reference(mesh), other(mesh, withMode(mode));
    reference.refineTo(2);
    other.refineTo(2);
    const far::StencilTable<double> a = reference.factorizedTable(2), b = other.factorizedTable(2);
    EXPECT_EQ(a.offsets, b.offsets);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.weights, b.weights);
    far::LimitStencilFactory fa(mesh), fb(mesh, withMode(mode));
    const std::vector<far::LimitLocation> at = {{0, 0.3, 0.7}, {3, 0.0, 0.0}, {5, 1.0, 0.5}};
    EXPECT_EQ(fa.create(at).weights, fb.create(at).weights);
}

TEST(BoundaryInterpolation, TagValuesAreOpenSubdivs) {
    EXPECT_FALSE(parse(openGrid()).boundaryInterpolation.has_value());
    EXPECT_EQ(parse(openGrid() + "t interpolateboundary 1/0/0 0\n").boundaryInterpolation, BoundaryInterpolation::None);
    EXPECT_EQ(parse(openGrid() + "t interpolateboundary 1/0/0 1\n").boundaryInterpolation,
              BoundaryInterpolation::EdgeAndCorner);
    EXPECT_EQ(parse(openGrid() + "t interpolateboundary 1/0/0 2\n").boundaryInterpolation,
              BoundaryInterpolation::EdgeOnly);
    // Repeated and equal is fine; different is an error naming both lines.
    EXPECT_EQ(parse("t interpolateboundary 1/0/0 2\n" + openGrid() + "t interpolateboundary 1/0/0 2\n").boundaryInterpolation,
              BoundaryInterpolation::EdgeOnly);
    const std::string conflict =
        errorOf([] { parse("t interpolateboundary 1/0/0 1\n" + openGrid() + "t interpolateboundary 1/0/0 0\n"); });
    EXPECT_NE(conflict.find("test.obj:27:"), std::string::npos) << conflict;
    EXPECT_NE(conflict.find("on line 1"), std::string::npos) << conflict;
    EXPECT_NE(errorOf([] { parse(openGrid() + "t interpolateboundary 1/0/0 -1\n"); }).find("not a boundary mode"),
              std::string::npos);
    EXPECT_NE(errorOf([] { parse(openGrid() + "t interpolateboundary 1/0/0 1 2\n"); }).find("values after 1/0/0"),
              std::string::npos);
}

TEST(BoundaryInterpolation, WrittenFilesReadBackWithTheirMode) {
    const far::ObjData obj = parse(openTube());
    const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
    for (BoundaryInterpolation mode :
         {BoundaryInterpolation::None, BoundaryInterpolation::EdgeOnly, BoundaryInterpolation::EdgeAndCorner}) {
        std::ostringstream out;
        far::writeObj(out, mesh, obj.positions, nullptr, mode);
        EXPECT_EQ(parse(out.str()).boundaryInterpolation, mode) << far::boundaryInterpolationName(mode);
    }
    std::ostringstream plain;
    far::writeObj(plain, mesh, obj.positions);
    EXPECT_FALSE(parse(plain.str()).boundaryInterpolation.has_value());
}

TEST(BoundaryInterpolation, ModesAgreeOnAClosedMesh) {
    const far::Mesh cube = far::Mesh::fromDescriptor(far::readObj(std::string(HNUSS_SOURCE_DIR) +
                                                                  "/examples/data/cube_nonuniform.obj")
                                                         .topology);
    expectSameTables(cube, BoundaryInterpolation::None);
    expectSameTables(cube, BoundaryInterpolation::EdgeOnly);
}

TEST(BoundaryInterpolation, EdgeOnlyWithoutCornersIsEdgeAndCorner) {
    expectSameTables(far::Mesh::fromDescriptor(parse(openTube()).topology), BoundaryInterpolation::EdgeOnly);
}

far::ObjData dataObj(const std::string& name) {
    return far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + name);
}

// Random locations on the faces flagged `on` (or all of them), 5 per face.
std::vector<far::LimitLocation> locationsOn(const std::vector<char>& on, bool wanted, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    std::vector<far::LimitLocation> at;
    for (int f = 0; f < static_cast<int>(on.size()); ++f)
        if ((on[f] != 0) == wanted)
            for (int k = 0; k < 5; ++k) at.push_back({f, u01(rng), u01(rng)});
    return at;
}

// OpenSubdiv's VTX_BOUNDARY_NONE: every face with a boundary vertex is a hole (counted here from
// the grid's coordinates, not from the mesh's boundary flags); refinement is unchanged and every
// other face keeps exactly the limit of edge-and-corner; locations on the holes are refused,
// naming the face and its boundary vertex; the elements leave them out.
TEST(BoundaryInterpolation, NoneMasksTheFacesAtTheBoundaryAndKeepsTheOthers) {
    const far::ObjData obj = dataObj("grid_open_6x5.obj");  // 6 x 5 quads, non-uniform intervals
    const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int v = 0; v < mesh.numVertices(); ++v)
        for (int c = 0; c < 2; ++c) {
            lo[c] = std::min(lo[c], obj.positions[3 * v + c]);
            hi[c] = std::max(hi[c], obj.positions[3 * v + c]);
        }
    std::vector<char> expected(mesh.numFaces(), 0);
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int k = 0; k < 4; ++k) {
            const double* p = &obj.positions[3 * mesh.faceVertex(f, k)];
            for (int c = 0; c < 2; ++c) expected[f] |= p[c] == lo[c] || p[c] == hi[c];
        }
    const std::vector<char> holes = far::limitHoles(mesh, BoundaryInterpolation::None);
    EXPECT_EQ(holes, expected);
    EXPECT_EQ(std::count(holes.begin(), holes.end(), 0), 4 * 3);
    EXPECT_EQ(far::limitHoles(mesh, BoundaryInterpolation::EdgeAndCorner), std::vector<char>(mesh.numFaces(), 0));

    far::Refiner reference(mesh), none(mesh, withMode(BoundaryInterpolation::None));
    reference.refineTo(2);
    none.refineTo(2);
    EXPECT_EQ(reference.factorizedTable(2).weights, none.factorizedTable(2).weights);

    far::LimitStencilFactory fa(mesh), fn(mesh, withMode(BoundaryInterpolation::None));
    const std::vector<far::LimitLocation> inside = locationsOn(holes, false, 3);
    const far::LimitStencilTable<double> a = fa.create(inside), b = fn.create(inside);
    EXPECT_EQ(a.indices, b.indices);
    EXPECT_EQ(a.weights, b.weights);
    EXPECT_EQ(a.duWeights, b.duWeights);
    for (int f = 0; f < mesh.numFaces(); ++f) EXPECT_EQ(fn.isHole(f), holes[f] != 0) << "face " << f;
    const std::vector<far::LimitLocation> outside = locationsOn(holes, true, 4);
    ASSERT_FALSE(outside.empty());
    const std::string e = errorOf([&] { fn.create({inside[0], outside[0]}); });
    EXPECT_NE(e.find("location 1 is not on the limit surface: face " + std::to_string(outside[0].face) +
                     " touches the boundary at vertex"),
              std::string::npos) << e;
    EXPECT_NE(e.find("boundary interpolation is none"), std::string::npos) << e;
    EXPECT_EQ(far::limitElements(mesh, 1, BoundaryInterpolation::None).size(), 4u * 3 * 4);
}

// A hole tag masks its faces alone: the rest of the surface is the untagged mesh's, bit for bit.
TEST(BoundaryInterpolation, HoleTagsMaskTheirFacesOnly) {
    const std::string text = openTube() + "t hole 2/0/0 3 12\n";
    const far::ObjData obj = parse(text);
    EXPECT_EQ(obj.topology.holeFaces, (std::vector<int>{3, 12}));
    const far::Mesh tagged = far::Mesh::fromDescriptor(obj.topology);
    const far::Mesh plain = far::Mesh::fromDescriptor(parse(openTube()).topology);
    const std::vector<char> holes = far::limitHoles(tagged, BoundaryInterpolation::EdgeAndCorner);
    EXPECT_EQ(std::count(holes.begin(), holes.end(), 1), 2);
    EXPECT_TRUE(holes[3] && holes[12]);
    far::LimitStencilFactory ft(tagged), fp(plain);
    const std::vector<far::LimitLocation> inside = locationsOn(holes, false, 5);
    EXPECT_EQ(ft.create(inside).weights, fp.create(inside).weights);
    const std::string e = errorOf([&] { ft.create({{12, 0.5, 0.5}}); });
    EXPECT_NE(e.find("location 0 is not on the limit surface: face 12 is tagged as a hole"), std::string::npos) << e;
    // The parser takes any face index; the mesh refuses one out of range, naming the tag's line.
    const std::string range = errorOf([&] { far::Mesh::fromDescriptor(parse(openTube() + "t hole 1/0/0 24\n").topology); });
    EXPECT_NE(range.find("test.obj:58: hole tag names face 24, but the mesh has 24 faces"), std::string::npos) << range;
}

// `hnuss refine`'s output keeps the mask: the descendants of holes are written as hole tags with
// the mode, and the reloaded level has the same surface: at every corner of every face that is
// not a hole, the reloaded mesh's limit is the original's limit at that level-1 vertex.
TEST(BoundaryInterpolation, RefinedMeshesWithHolesReloadWithTheSameSurface) {
    for (BoundaryInterpolation mode : {BoundaryInterpolation::None, BoundaryInterpolation::EdgeAndCorner}) {
        SCOPED_TRACE(far::boundaryInterpolationName(mode));
        far::ObjData obj = dataObj("grid_open_6x5.obj");  // non-uniform intervals
        obj.topology.holeFaces = {7};
        const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
        far::LimitStencilFactory original(mesh, withMode(mode));
        const far::Refiner& r = original.refiner();
        const_cast<far::Refiner&>(r).refineTo(1);
        const std::vector<double> points = far::refinePoints(r, 1, obj.positions, 3);
        const std::vector<char> holes = far::levelHoles(r, 1);
        ASSERT_EQ(holes.size(), static_cast<size_t>(r.mesh(1).numFaces()));
        std::ostringstream out;
        far::writeObj(out, r.mesh(1), points, nullptr, mode, &holes);
        const far::ObjData back = parse(out.str());
        ASSERT_EQ(back.boundaryInterpolation, mode);
        const far::Mesh reloaded = far::Mesh::fromDescriptor(back.topology);
        far::LimitStencilFactory again(reloaded, withMode(mode));
        const far::LimitPoints atVertices = far::applyLimitTable(original.createForVertices(1), obj.positions, 3);
        const std::vector<char> reloadedHoles = far::limitHoles(reloaded, mode);
        // The tags alone are the mask again (with none, the faces at the new boundary are
        // descendants of faces at the old one).
        EXPECT_EQ(reloadedHoles, holes);
        int compared = 0;
        const double worst = test::reloadedCornerDistance(reloaded, again, points, atVertices, &compared);
        EXPECT_EQ(compared, mode == BoundaryInterpolation::None ? 4 * (4 * 3 - 1) : 4 * (6 * 5 - 1));
        EXPECT_GE(std::count(reloadedHoles.begin(), reloadedHoles.end(), 1), 4);  // face 7's four children at least
        EXPECT_LT(worst, 1e-12);
    }
}

}  // namespace
