// OpenSubdiv's boundary modes (RefineOptions::boundaryInterpolation, OBJ tag
// `t interpolateboundary 1/0/0 N` with OpenSubdiv's numbers: 0 none, 1 edge and corner, 2 edge
// only). What is implemented so far: edge-and-corner everywhere; the other two where they mean the
// same (edge-only without corners, both on closed meshes); elsewhere a refusal naming the vertex.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far/refiner.h"

using namespace hnuss;
using far::BoundaryInterpolation;

namespace {

far::ObjData parse(const std::string& text) {
    std::istringstream in(text);
    return far::parseObj(in, "test.obj");
}

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const far::Error& e) {
        return e.what();
    }
    return "<no error>";
}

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

TEST(BoundaryInterpolation, ModesWithoutRulesYetAreRefusedNamingTheVertex) {
    const far::Mesh grid = far::Mesh::fromDescriptor(parse(openGrid()).topology);
    const std::string edgeOnly = errorOf([&] { far::Refiner r(grid, withMode(BoundaryInterpolation::EdgeOnly)); });
    EXPECT_NE(edgeOnly.find("interpolateboundary edge-only (2): vertex 0 is a corner"), std::string::npos) << edgeOnly;
    // Limit stencils of regular faces need no refinement: the factory refuses as well.
    EXPECT_NE(errorOf([&] { far::LimitStencilFactory f(grid, withMode(BoundaryInterpolation::EdgeOnly)); }),
              "<no error>");
    const far::Mesh tube = far::Mesh::fromDescriptor(parse(openTube()).topology);
    const std::string none = errorOf([&] { far::Refiner r(tube, withMode(BoundaryInterpolation::None)); });
    EXPECT_NE(none.find("interpolateboundary none (0)"), std::string::npos) << none;
    EXPECT_NE(none.find("vertex 0 is on the boundary"), std::string::npos) << none;
}

}  // namespace
