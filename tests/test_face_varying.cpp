// Face-varying channels (far/face_varying.h, docs/scheme.md "Face-varying data"): the OBJ's vt and
// its errors; seams; "linear all" against bilinear interpolation written here; a channel without
// seams whose values are the vertices' x, y against the limit surface's x, y (the same scheme on
// the same topology); seams stay sharp and each side of one is the B-spline of its side's values
// (tests/bspline_reference.h); continuity inside a chart; OpenSubdiv's face-varying limit (Bfr)
// with the same option on uniform intervals.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <tuple>
#include <map>
#include <random>
#include <sstream>
#include <tuple>
#include <string>
#include <vector>

#include "bspline_reference.h"
#include "far/error.h"
#include "far/face_varying.h"
#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "far_test_support.h"
#include "mesh_generators.h"
#include "osd_kernels/cpu_backend.h"
#ifdef HNUSS_HAVE_OPENCL
#include "osd_kernels/opencl/cl_evaluator.h"
#endif
#ifdef HNUSS_HAVE_VULKAN
#include "osd_kernels/vulkan/vk_evaluator.h"
#endif

#ifdef HNUSS_HAVE_OPENSUBDIV
#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#endif

using namespace hnuss;
using test::errorOf;

namespace {

// A 6 x 4 grid whose UVs are its x, y, cut along the column i = 3 into two charts: the right
// chart's values are its own (shifted by 10 in u), so the seam is the column's 5 edges.
struct Charted {
    test::Grid grid;
    far::FaceVaryingChannel channel;
    std::vector<double> values;  // 2 per value
};

Charted chartedGrid(bool seam) {
    Charted c;
    c.grid = test::makeGrid(6);
    const test::Grid& g = c.grid;
    c.channel.name = "uv";
    auto valueOf = [&](int i, int j, bool right) {
        return right && i == 3 ? (g.n + 1) * (g.n + 1) + j : g.at(i, j);
    };
    c.values.resize(2 * static_cast<size_t>((g.n + 1) * (g.n + 1) + (g.n + 1)));
    for (int j = 0; j <= g.n; ++j)
        for (int i = 0; i <= g.n; ++i) {
            for (bool right : {false, true}) {
                const int id = valueOf(i, j, right);
                c.values[2 * id] = g.positions[3 * g.at(i, j)] + (seam && (i > 3 || (i == 3 && right)) ? 10.0 : 0.0);
                c.values[2 * id + 1] = g.positions[3 * g.at(i, j) + 1];
            }
        }
    c.channel.numValues = static_cast<int>(c.values.size() / 2);
    for (int f = 0; f < g.n * g.n; ++f) {
        const bool right = seam && f % g.n >= 3;
        for (int k = 0; k < 4; ++k) {
            const int v = g.topology.faceVertexIndices[4 * f + k];
            c.channel.valueIndices.push_back(valueOf(v % (g.n + 1), v / (g.n + 1), right));
        }
    }
    return c;
}

#ifdef HNUSS_HAVE_OPENSUBDIV
// OpenSubdiv's Catmull–Clark refiner of the grid with the channel and the face-varying option
// (boundary edge-and-corner, as hnuss's default).
std::unique_ptr<OpenSubdiv::Far::TopologyRefiner> openSubdivRefiner(const Charted& c,
                                                                   OpenSubdiv::Sdc::Options::FVarLinearInterpolation option) {
    namespace Osd = OpenSubdiv;
    const auto& t = c.grid.topology;
    Osd::Far::TopologyDescriptor d;
    d.numVertices = t.numVertices;
    d.numFaces = static_cast<int>(t.faceVertexCounts.size());
    d.numVertsPerFace = t.faceVertexCounts.data();
    d.vertIndicesPerFace = t.faceVertexIndices.data();
    Osd::Far::TopologyDescriptor::FVarChannel channel;
    channel.numValues = c.channel.numValues;
    channel.valueIndices = c.channel.valueIndices.data();
    d.numFVarChannels = 1;
    d.fvarChannels = &channel;
    Osd::Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Osd::Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    sdc.SetFVarLinearInterpolation(option);
    using Factory = Osd::Far::TopologyRefinerFactory<Osd::Far::TopologyDescriptor>;
    return std::unique_ptr<Osd::Far::TopologyRefiner>(Factory::Create(d, Factory::Options(Osd::Sdc::SCHEME_CATMARK, sdc)));
}
#endif

#ifdef HNUSS_HAVE_OPENSUBDIV
// OpenSubdiv's face-varying limit (Bfr) of a two-wide channel at one location: value, du, dv.
struct BfrPoint {
    double x[2], du[2], dv[2];
};
BfrPoint bfrFaceVarying(OpenSubdiv::Bfr::RefinerSurfaceFactory<>& factory, const far::LimitLocation& at,
                        const std::vector<double>& values) {
    namespace Osd = OpenSubdiv;
    const Osd::Bfr::Surface<double>::PointDescriptor desc(2);
    Osd::Bfr::Surface<double> surface;
    BfrPoint out{};
    EXPECT_TRUE(factory.InitFaceVaryingSurface(at.face, &surface, 0)) << "face " << at.face;
    std::vector<double> patch(2 * static_cast<size_t>(surface.GetNumPatchPoints()));
    surface.PreparePatchPoints(values.data(), desc, patch.data(), desc);
    const double uv[2] = {at.u, at.v};
    surface.Evaluate(uv, patch.data(), desc, out.x, out.du, out.dv);
    return out;
}
#endif

std::vector<far::LimitLocation> samples(int faces, int perSide) {
    std::vector<far::LimitLocation> at;
    for (int f = 0; f < faces; ++f)
        for (int j = 0; j <= perSide; ++j)
            for (int i = 0; i <= perSide; ++i) at.push_back({f, double(i) / perSide, double(j) / perSide});
    return at;
}

}  // namespace

TEST(FaceVarying, ObjTextureCoordinatesAreAChannel) {
    const std::string quad = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";
    const far::ObjData d = test::parseObjText(quad + "vt 0 0\nvt 1 0\nvt 1 1 0\nvt 0.5\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4/4/1\n");
    ASSERT_EQ(d.topology.faceVarying.size(), 1u);
    EXPECT_EQ(d.topology.faceVarying[0].name, "uv");
    EXPECT_EQ(d.topology.faceVarying[0].numValues, 4);
    EXPECT_EQ(d.topology.faceVarying[0].valueIndices, (std::vector<int>{0, 1, 2, 3}));
    EXPECT_EQ(d.uvs, (std::vector<double>{0, 0, 1, 0, 1, 1, 0.5, 0}));
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_NE(d.warnings[0].find("test.obj:9: 'vn' normals ignored"), std::string::npos) << d.warnings[0];
    // Relative indices count back from the last vt.
    EXPECT_EQ(test::parseObjText(quad + "vt 0 0\nvt 1 0\nf 1/-1 2/-2 3/-1 4/-2\n").topology.faceVarying[0].valueIndices,
              (std::vector<int>{1, 0, 1, 0}));
    // Unused vt lines are named, not kept.
    const far::ObjData unused = test::parseObjText(quad + "vt 0 0\nf 1 2 3 4\n");
    EXPECT_TRUE(unused.topology.faceVarying.empty());
    ASSERT_EQ(unused.warnings.size(), 1u);
    EXPECT_NE(unused.warnings[0].find("1 texture coordinates (vt) ignored: no face corner uses them"), std::string::npos);
    // Errors name the line.
    EXPECT_NE(errorOf([&] { test::parseObjText(quad + "vt 0 0\nf 1/1 2/1 3 4\n"); })
                  .find("test.obj:6: face corner '3' has no texture index, but the first face corner (line 6) has one"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { test::parseObjText(quad + "vt 0 0\nf 1/1 2/1 3/1 4/2\n"); })
                  .find("test.obj:6: face texture index 2 in '4/2' out of range (1 texture coordinates defined before this line"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { test::parseObjText(quad + "vt 0 0\nf 1/0 2/1 3/1 4/1\n"); }).find("texture index 0 is invalid"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { test::parseObjText(quad + "vt 0 nan\n"); }).find("test.obj:5:"), std::string::npos);
    EXPECT_NE(errorOf([&] { test::parseObjText(quad + "vt\n"); }).find("texture coordinate has 0 values"), std::string::npos);
}

TEST(FaceVarying, BadChannelsAreRefusedNamingTheCorner) {
    Charted c = chartedGrid(true);
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    far::FaceVaryingChannel bad = c.channel;
    bad.valueIndices[9] = c.channel.numValues;
    EXPECT_NE(errorOf([&] { far::FaceVaryingRefiner r(mesh, bad); })
                  .find("face-varying channel 'uv': face 2 corner 1 has value index " + std::to_string(c.channel.numValues) +
                        ", but the channel has " + std::to_string(c.channel.numValues) + " values"),
              std::string::npos);
    bad = c.channel;
    bad.valueIndices.pop_back();
    EXPECT_NE(errorOf([&] { far::FaceVaryingRefiner r(mesh, bad); }).find("143 value indices for the mesh's 144 face corners"),
              std::string::npos);
    far::RefineOptions o;
    far::FaceVaryingRefiner r(mesh, c.channel);
    EXPECT_NE(errorOf([&] { r.limitStencils({{36, 0.5, 0.5}}); }).find("location 0: face 36 out of range"), std::string::npos);
    EXPECT_NE(errorOf([&] { r.limitStencils({{0, 0.5, 0.5}, {0, 1.5, 0.5}}); }).find("location 1: (u, v)"), std::string::npos);
}

// The seam's 6 edges; its 7 vertices get a second channel vertex each.
TEST(FaceVarying, SeamsSplitTheChannelsVertices) {
    Charted c = chartedGrid(true);
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    far::FaceVaryingRefiner r(mesh, c.channel);
    EXPECT_EQ(r.numSeamEdges(), 6);
    EXPECT_EQ(r.numChannelVertices(), 49 + 7);
    Charted plain = chartedGrid(false);
    far::FaceVaryingRefiner none(mesh, plain.channel);
    EXPECT_EQ(none.numSeamEdges(), 0);
    EXPECT_EQ(none.numChannelVertices(), 49);
}

// "Linear all" (OpenSubdiv's default) is bilinear interpolation of the corner values on every face,
// written out here from (u, v), and on a non-quad face's children from its corners, edge midpoints
// and centroid; its refinement puts edge points at midpoints and face points at centroids.
TEST(FaceVarying, LinearAllIsBilinear) {
    const far::ObjData o = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/nonquad.obj");
    const far::Mesh mesh = far::Mesh::fromDescriptor(o.topology);
    far::FaceVaryingChannel ch;
    ch.name = "uv";
    ch.numValues = static_cast<int>(o.topology.faceVertexIndices.size());  // every corner its own value
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> U(-1, 1);
    std::vector<double> values;
    for (int i = 0; i < ch.numValues; ++i) {
        ch.valueIndices.push_back(i);
        values.push_back(U(rng));
    }
    far::FaceVaryingRefiner r(mesh, ch);
    std::vector<far::LimitLocation> at;
    std::vector<double> want, wantDu, wantDv;
    int location = 0;
    // Quads first (location = their rank), then each non-quad face's children.
    for (int f = 0; f < mesh.numFaces(); ++f)
        if (mesh.faceSize(f) == 4) {
            for (int s = 0; s < 5; ++s) {
                const double u = U(rng) * 0.5 + 0.5, v = U(rng) * 0.5 + 0.5;
                const double* c = &values[mesh.faceOffset(f)];
                at.push_back({location, u, v});
                want.push_back((1 - u) * (1 - v) * c[0] + u * (1 - v) * c[1] + u * v * c[2] + (1 - u) * v * c[3]);
                wantDu.push_back((1 - v) * (c[1] - c[0]) + v * (c[2] - c[3]));
                wantDv.push_back((1 - u) * (c[3] - c[0]) + u * (c[2] - c[1]));
            }
            ++location;
        }
    for (int f = 0; f < mesh.numFaces(); ++f)
        if (mesh.faceSize(f) != 4)
            for (int k = 0; k < mesh.faceSize(f); ++k, ++location) {
                const int n = mesh.faceSize(f);
                const double* c = &values[mesh.faceOffset(f)];
                double centroid = 0;
                for (int j = 0; j < n; ++j) centroid += c[j] / n;
                const double p0 = c[k], p1 = 0.5 * (c[k] + c[(k + 1) % n]), p2 = centroid, p3 = 0.5 * (c[k] + c[(k + n - 1) % n]);
                const double u = 0.3, v = 0.8;
                at.push_back({location, u, v});
                want.push_back((1 - u) * (1 - v) * p0 + u * (1 - v) * p1 + u * v * p2 + (1 - u) * v * p3);
                wantDu.push_back((1 - v) * (p1 - p0) + v * (p2 - p3));
                wantDv.push_back((1 - u) * (p3 - p0) + u * (p2 - p1));
            }
    const far::LimitPoints p = far::applyLimitTable(r.limitStencils(at), values, 1);
    for (size_t i = 0; i < at.size(); ++i) {
        EXPECT_NEAR(p.position[i], want[i], 1e-15);
        EXPECT_NEAR(p.du[i], wantDu[i], 1e-14);
        EXPECT_NEAR(p.dv[i], wantDv[i], 1e-14);
    }
    // Level 1 (the NURSS step's topology): vertex points keep their value, edge points are the
    // mean of their ends', face points of their face's corners'.
    r.refineTo(2);
    const std::vector<double> one = far::refineChannel(r, 1, values, 1);
    const std::vector<double> zero = far::refineChannel(r, 0, values, 1);
    // Children of face f at level 1 are consecutive, child k at corner k: its corners are corner k,
    // the midpoint of edge k, the face point and the midpoint of edge k - 1 (docs/conventions.md §2).
    const far::Mesh& m1 = r.mesh(1);
    int child = 0;
    double worst = 0;
    for (int f = 0; f < mesh.numFaces(); ++f) {
        const int n = mesh.faceSize(f);
        const double* c = &values[mesh.faceOffset(f)];
        double centroid = 0;
        for (int j = 0; j < n; ++j) centroid += c[j] / n;
        for (int k = 0; k < n; ++k, ++child) {
            ASSERT_EQ(m1.faceSize(child), 4);
            const double want4[4] = {c[k], 0.5 * (c[k] + c[(k + 1) % n]), centroid, 0.5 * (c[k] + c[(k + n - 1) % n])};
            for (int j = 0; j < 4; ++j) worst = std::max(worst, std::abs(one[m1.faceVertex(child, j)] - want4[j]));
        }
    }
    EXPECT_EQ(child, m1.numFaces());
    EXPECT_LT(worst, 1e-15);
    EXPECT_EQ(zero.size(), static_cast<size_t>(r.numChannelVertices()));
    // Every level's rows are convex combinations (partition of unity, weights in [0, 1]).
    for (int level = 1; level <= 2; ++level) {
        const far::StencilTable<double> t = r.factorizedTable(level);
        EXPECT_EQ(t.numSources, ch.numValues);
        for (int s = 0; s < t.numStencils(); ++s) {
            double sum = 0;
            for (int k = 0; k < t.sizes[s]; ++k) {
                const double w = t.weights[t.offsets[s] + k];
                EXPECT_GE(w, 0.0);
                sum += w;
            }
            EXPECT_NEAR(sum, 1.0, 1e-14);
        }
    }
    EXPECT_EQ(one.size(), static_cast<size_t>(r.mesh(1).numVertices()));
}

// Without seams a channel of the vertices' x, y is refined by the same scheme on the same topology:
// its limit is the limit surface's x, y at every location (LinearNone: the boundary's corners
// smoothed, as edge-only; LinearCornersOnly: interpolated, as edge-and-corner), EPs included.
TEST(FaceVarying, ASeamlessChannelIsTheSurfacesOwnScheme) {
    for (const char* file : {"square_val5.obj", "nonquad.obj", "grid_open_6x5.obj", "cube.obj"}) {
        for (auto [fv, mode] : {std::pair{far::FaceVaryingInterpolation::LinearNone, far::BoundaryInterpolation::EdgeOnly},
                                std::pair{far::FaceVaryingInterpolation::LinearCornersOnly, far::BoundaryInterpolation::EdgeAndCorner}}) {
            SCOPED_TRACE(std::string(file) + " " + far::faceVaryingInterpolationName(fv));
            const far::ObjData o = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/" + file);
            const far::Mesh mesh = far::Mesh::fromDescriptor(o.topology);
            far::FaceVaryingChannel ch;
            ch.name = "xy";
            ch.numValues = o.topology.numVertices;
            ch.valueIndices = o.topology.faceVertexIndices;
            std::vector<double> xy;
            for (int v = 0; v < ch.numValues; ++v) xy.insert(xy.end(), {o.positions[3 * v], o.positions[3 * v + 1]});
            far::RefineOptions options;
            options.faceVarying = fv;
            options.boundaryInterpolation = mode;
            far::FaceVaryingRefiner channel(mesh, ch, options);
            far::LimitStencilFactory surface(mesh, options);
            const std::vector<far::LimitLocation> at = samples(surface.numFaces(), 3);
            const far::LimitPoints c = far::applyLimitTable(channel.limitStencils(at), xy, 2);
            const far::LimitPoints s = far::applyLimitTable(surface.create(at), o.positions, 3);
            double worst = 0;
            for (size_t i = 0; i < at.size(); ++i)
                for (int d = 0; d < 2; ++d) {
                    worst = std::max(worst, std::abs(c.position[2 * i + d] - s.position[3 * i + d]));
                    worst = std::max(worst, std::abs(c.du[2 * i + d] - s.du[3 * i + d]));
                }
            EXPECT_LT(worst, 1e-12);
        }
    }
}

// A seam stays sharp: along it each side's limit is the open cubic B-spline of that side's values
// on the seam (its own boundary curve), the two differ by the shift, and inside each chart the
// limit is continuous across edges.
TEST(FaceVarying, SeamsStaySharpAndChartsContinuous) {
    Charted c = chartedGrid(true);
    c.grid.topology.intervals = {{c.grid.at(0, 0), c.grid.at(0, 1), 2.0, 0}, {c.grid.at(0, 2), c.grid.at(0, 3), 0.5, 0}};
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    // Corners only: the seam's ends (corners of one face of each chart) are interpolated, so each
    // side is an open curve with the mirrored phantoms (with "none" it runs on round the chart).
    far::RefineOptions options;
    options.faceVarying = far::FaceVaryingInterpolation::LinearCornersOnly;
    far::FaceVaryingRefiner r(mesh, c.channel, options);
    const test::Grid& g = c.grid;
    for (bool right : {false, true}) {
        // The seam polygon of one side: its values at (3, j), with the column's intervals.
        std::vector<double> pts, intervals;
        for (int j = 0; j <= g.n; ++j) {
            const int face = std::min(j, g.n - 1) * g.n + (right ? 3 : 2);
            const int corner = right ? (j < g.n ? 0 : 3) : (j < g.n ? 1 : 2);
            const int id = c.channel.valueIndices[4 * face + corner];
            pts.insert(pts.end(), {c.values[2 * id], c.values[2 * id + 1]});
        }
        for (int j = 0; j < g.n; ++j) intervals.push_back(mesh.edgeInterval(mesh.faceEdge(j * g.n + 3, 3)));
        EXPECT_NE(intervals[0], intervals[2]);
        const bspline_ref::Curve curve = bspline_ref::extendOpen(pts, g.n + 1, 2, intervals);
        double worst = 0;
        for (int j = 0; j < g.n; ++j)
            for (double t : {0.0, 0.25, 0.6}) {
                const far::LimitLocation at = right ? far::LimitLocation{j * g.n + 3, 0.0, t} : far::LimitLocation{j * g.n + 2, 1.0, t};
                const far::LimitPoints p = far::applyLimitTable(r.limitStencils({at}), c.values, 2);
                const double k0 = curve.knots[j + 2], k1 = curve.knots[j + 3];
                const std::vector<double> x = bspline_ref::evaluate(curve, k0 + t * (k1 - k0));
                worst = std::max({worst, std::abs(p.position[0] - x[0]), std::abs(p.position[1] - x[1])});
            }
        EXPECT_LT(worst, 1e-12) << (right ? "right" : "left");
    }
    // Across the seam the values jump by the shift (10 in u); across every other interior edge
    // the two faces agree.
    double jump = 1e9, gap = 0;
    for (int j = 0; j < g.n; ++j)
        for (int i = 0; i + 1 < g.n; ++i)
            for (double t : {0.1, 0.5, 0.9}) {
                const far::LimitPoints p =
                    far::applyLimitTable(r.limitStencils({{j * g.n + i, 1.0, t}, {j * g.n + i + 1, 0.0, t}}), c.values, 2);
                const double d = std::hypot(p.position[0] - p.position[2], p.position[1] - p.position[3]);
                if (i == 2) jump = std::min(jump, d);
                else gap = std::max(gap, d);
            }
    EXPECT_GT(jump, 9.0);
    EXPECT_LT(gap, 1e-12);
}

// With uniform intervals and no EP HNUSS is Catmull–Clark: the channel's limit is OpenSubdiv's
// face-varying limit with the same option, seam included.
TEST(FaceVarying, UniformIntervalsGiveOpenSubdivsFaceVaryingLimit) {
#ifndef HNUSS_HAVE_OPENSUBDIV
    FAIL() << "OpenSubdiv (libosd-dev) was not found at configure time: this reference is required";
#else
    namespace Osd = OpenSubdiv;
    const Charted c = chartedGrid(true);
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    using O = Osd::Sdc::Options;
    for (auto [fv, osd] : {std::pair{far::FaceVaryingInterpolation::LinearAll, O::FVAR_LINEAR_ALL},
                           std::pair{far::FaceVaryingInterpolation::LinearNone, O::FVAR_LINEAR_NONE},
                           std::pair{far::FaceVaryingInterpolation::LinearCornersOnly, O::FVAR_LINEAR_CORNERS_ONLY}}) {
        SCOPED_TRACE(far::faceVaryingInterpolationName(fv));
        const std::unique_ptr<Osd::Far::TopologyRefiner> refiner = openSubdivRefiner(c, osd);
        Osd::Bfr::RefinerSurfaceFactory<> factory(*refiner);
        far::RefineOptions options;
        options.faceVarying = fv;
        far::FaceVaryingRefiner ours(mesh, c.channel, options);
        const std::vector<far::LimitLocation> at = samples(mesh.numFaces(), 4);
        const far::LimitPoints p = far::applyLimitTable(ours.limitStencils(at), c.values, 2);
        double worst = 0;
        for (size_t i = 0; i < at.size(); ++i) {
            const auto [x, du, dv] = bfrFaceVarying(factory, at[i], c.values);
            for (int k = 0; k < 2; ++k)
                worst = std::max({worst, std::abs(x[k] - p.position[2 * i + k]), std::abs(du[k] - p.du[2 * i + k]),
                                  std::abs(dv[k] - p.dv[2 * i + k])});
        }
        std::printf("[ fvar     ] %s: distance to OpenSubdiv's face-varying limit %.2e\n", far::faceVaryingInterpolationName(fv),
                    worst);
        EXPECT_LT(worst, 1e-12);
    }
#endif
}

// A written level reads back with its channel: away from EPs (no faces without area) the seams
// are the original's, and refining the reloaded level once more gives the original's next level
// corner for corner.
TEST(FaceVarying, AWrittenLevelReloadsWithItsSeams) {
    Charted c = chartedGrid(true);
    c.grid.topology.intervals = {{c.grid.at(0, 0), c.grid.at(0, 1), 2.0, 0}};
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    far::RefineOptions options;
    options.faceVarying = far::FaceVaryingInterpolation::LinearNone;
    far::Refiner r(mesh, options);
    r.refineTo(2);
    far::FaceVaryingRefiner uv(mesh, c.channel, options);
    uv.refineTo(2);
    far::ObjTexture texture{far::refineChannel(uv, 1, c.values, 2), far::channelCorners(r, uv, 1), options.faceVarying};
    std::ostringstream out;
    far::writeObj(out, r.mesh(1), far::refinePoints(r, 1, c.grid.positions, 3), nullptr, std::nullopt, nullptr, nullptr,
                  nullptr, &texture);
    const far::ObjData back = test::parseObjText(out.str());
    ASSERT_EQ(back.topology.faceVarying.size(), 1u);
    const far::Mesh reloaded = far::Mesh::fromDescriptor(back.topology);
    far::Refiner r2(reloaded, options);
    r2.refineTo(1);
    far::FaceVaryingRefiner uv2(reloaded, back.topology.faceVarying[0], options);
    EXPECT_EQ(uv2.numSeamEdges(), 2 * uv.numSeamEdges());
    uv2.refineTo(1);
    const std::vector<double> a = far::refineChannel(uv, 2, c.values, 2), b = far::refineChannel(uv2, 1, back.uvs, 2);
    const std::vector<int> ca = far::channelCorners(r, uv, 2), cb = far::channelCorners(r2, uv2, 1);
    ASSERT_EQ(ca.size(), cb.size());
    double worst = 0;
    for (size_t h = 0; h < ca.size(); ++h)
        for (int d = 0; d < 2; ++d) worst = std::max(worst, std::abs(a[2 * ca[h] + d] - b[2 * cb[h] + d]));
    EXPECT_LT(worst, 1e-14);
}

namespace {

// The channel's limit table (float) applied by backend B, against the double reference applied
// here, within a bound derived per stencil: sum |w| * max |value| * 64 float epsilons.
template <class B>
void checkBackend(const far::LimitStencilTable<double>& table, const std::vector<double>& values) {
    SCOPED_TRACE(B::kName);
    std::shared_ptr<typename B::Device> device;
    try {
        device = B::createDevice();
    } catch (const std::exception& e) {
        ADD_FAILURE() << B::kName << " has no device here (" << e.what() << "): the channel's tables were not run on it";
        return;
    }
    const far::LimitStencilTable<float> tf = far::convertLimitTable<float>(table);
    typename B::template LimitTable<float> t(device, tf);
    std::vector<float> src(values.begin(), values.end());
    typename B::template Buffer<float> in(device, int64_t(src.size())), p(device, int64_t(2 * table.numStencils())),
        du(device, int64_t(2 * table.numStencils())), dv(device, int64_t(2 * table.numStencils()));
    in.write(src.data(), int64_t(src.size()));
    const osd::BufferDescriptor d(0, 2, 2);
    B::Evaluator::evalLimitStencils(in, d, p, d, &du, d, &dv, d, t);
    const far::LimitPoints want = far::applyLimitTable(table, values, 2);
    double maxValue = 0;
    for (double x : values) maxValue = std::max(maxValue, std::abs(x));
    const double eps = std::numeric_limits<float>::epsilon();
    int compared = 0;
    for (const auto& [buffer, ref, weights] :
         {std::tuple{&p, &want.position, &table.weights}, std::tuple{&du, &want.du, &table.duWeights},
          std::tuple{&dv, &want.dv, &table.dvWeights}}) {
        std::vector<float> got(size_t(buffer->count()));
        buffer->read(got.data(), buffer->count());
        for (int s = 0; s < table.numStencils(); ++s) {
            double sum = 0;
            for (int k = 0; k < table.sizes[s]; ++k) sum += std::abs((*weights)[table.offsets[s] + k]);
            for (int c = 0; c < 2; ++c) {
                EXPECT_LE(std::abs(got[2 * s + c] - (*ref)[2 * s + c]), 64 * eps * sum * maxValue + 1e-30) << "stencil " << s;
                ++compared;
            }
        }
    }
    EXPECT_EQ(compared, 6 * table.numStencils());
}

}  // namespace

// The channel's tables are the vertices' types: every backend of this build applies them (a
// backend without its device here fails, saying so).
TEST(FaceVarying, EveryBackendAppliesTheChannelsTables) {
    const far::ObjData o = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/cube_uv.obj");
    const far::Mesh mesh = far::Mesh::fromDescriptor(o.topology);
    far::RefineOptions options;
    options.faceVarying = far::FaceVaryingInterpolation::LinearNone;
    far::FaceVaryingRefiner uv(mesh, o.topology.faceVarying[0], options);
    const far::LimitStencilTable<double> table = uv.limitStencils(samples(mesh.numFaces(), 5));
    checkBackend<osd::SerialBackend>(table, o.uvs);
    checkBackend<osd::OpenMpBackend>(table, o.uvs);
#ifdef HNUSS_HAVE_OPENCL
    checkBackend<osd::ClBackend>(table, o.uvs);
#endif
#ifdef HNUSS_HAVE_VULKAN
    checkBackend<osd::VulkanBackend>(table, o.uvs);
#endif
}

namespace {

// A 6 x 6 grid whose texture coordinates have the seams OpenSubdiv's options tell apart: three
// charts meeting at a junction (3, 3) (a seam along column 3, and along row 3 right of it, both
// reaching the boundary; runs of 2, 1 and 1 faces at the junction). With `darts`, also a seam
// ending inside at (1, 2) (a dart: column 1 below it) and a chart of the one face (4, 0) (its inner
// corners (4, 1), (5, 1) each a corner of one face beside a run of three): those make EPs of the
// channel's mesh. Values: x + 0.3 y^2, y + 0.2 x^2 plus an offset per chart (not affine, so that
// smooth rules move them; offsets, so that seams jump).
Charted seamZoo(bool darts) {
    Charted c;
    c.grid = test::makeGrid(6);
    const test::Grid& g = c.grid;
    c.channel.name = "uv";
    auto chartOf = [&](int f) {
        const int i = f % g.n, j = f / g.n;
        if (darts && i == 4 && j == 0) return 3;
        if (i >= 3) return j >= 3 ? 2 : 1;
        return (darts && i == 0 && j < 2) ? 4 : 0;  // the dart's faces left of its seam
    };
    std::map<std::pair<int, int>, int> id;  // (vertex, chart) -> value
    for (int f = 0; f < g.n * g.n; ++f)
        for (int k = 0; k < 4; ++k) {
            const int v = g.topology.faceVertexIndices[4 * f + k];
            int chart = chartOf(f);
            // Left of the dart's seam only its two lower vertices (1, 0), (1, 1) have values of
            // their own: the seam is the two edges between them and (1, 2), where it ends.
            if (chart == 4 && v != g.at(1, 0) && v != g.at(1, 1)) chart = 0;
            auto [it, fresh] = id.emplace(std::pair{v, chart}, static_cast<int>(id.size()));
            const double x = g.positions[3 * v], y = g.positions[3 * v + 1];
            if (fresh) c.values.insert(c.values.end(), {x + 0.3 * y * y + 10.0 * chart, y + 0.2 * x * x - 3.0 * chart});
            c.channel.valueIndices.push_back(it->second);
        }
    c.channel.numValues = static_cast<int>(id.size());
    return c;
}

}  // namespace

namespace {

// Whether the channel's value at control vertex (i, j), in the run of the face whose corner it is
// towards (di, dj) = (+-1, +-1), is still its control value at level `level` (held there): found
// at the level's face corner at that vertex in the level's face towards (di, dj).
bool heldAt(const Charted& c, const far::Refiner& r, const far::FaceVaryingRefiner& uv, int level, int i, int j,
            int di, int dj) {
    const test::Grid& g = c.grid;
    const far::Mesh& m = r.mesh(level);
    const std::vector<double> points = far::refinePoints(r, level, g.positions, 3);
    const std::vector<double> values = far::refineChannel(uv, level, c.values, 2);
    const std::vector<int> corners = far::channelCorners(r, uv, level);
    const double* p = &g.positions[3 * g.at(i, j)];
    // The control face towards (di, dj) and its corner at (i, j): corners run (0,0) (1,0) (1,1) (0,1).
    const int fi = di > 0 ? i : i - 1, fj = dj > 0 ? j : j - 1;
    const int corner = di > 0 ? (dj > 0 ? 0 : 3) : (dj > 0 ? 1 : 2);
    const int control = c.channel.valueIndices[4 * (fj * g.n + fi) + corner];
    const double step = 0.5 / (1 << level);  // a level-k face's centre is this far from its corners
    for (int f = 0; f < m.numFaces(); ++f) {
        if (m.faceSize(f) != 4) continue;
        double cx = 0, cy = 0;
        for (int k = 0; k < 4; ++k) cx += points[3 * m.faceVertex(f, k)] / 4, cy += points[3 * m.faceVertex(f, k) + 1] / 4;
        if (std::abs(cx - p[0] - di * step) > 0.25 * step || std::abs(cy - p[1] - dj * step) > 0.25 * step) continue;
        for (int k = 0; k < 4; ++k) {
            const double* q = &points[3 * m.faceVertex(f, k)];
            if (std::abs(q[0] - p[0]) > 1e-9 || std::abs(q[1] - p[1]) > 1e-9) continue;
            const int at = corners[m.faceOffset(f) + k];
            return std::abs(values[2 * at] - c.values[2 * control]) + std::abs(values[2 * at + 1] - c.values[2 * control + 1]) < 1e-12;
        }
    }
    ADD_FAILURE() << "no level-" << level << " face beside (" << i << ", " << j << ") towards (" << di << ", " << dj << ")";
    return false;
}

}  // namespace

// OpenSubdiv's face-varying refinement (Far::PrimvarRefiner, double weights) with every option
// hnuss has, at every face corner of level 2 (uniform intervals and no EP in the channel's mesh:
// HNUSS is Catmull–Clark there): the same values, so the same seams, corners and junction are held
// or smoothed; and what is held stays at its control value.
TEST(FaceVarying, EveryOptionRefinesAsOpenSubdivs) {
#ifndef HNUSS_HAVE_OPENSUBDIV
    FAIL() << "OpenSubdiv (libosd-dev) was not found at configure time: this reference is required";
#else
    namespace Osd = OpenSubdiv;
    using O = Osd::Sdc::Options;
    using F = far::FaceVaryingInterpolation;
    const Charted c = seamZoo(false);
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    far::Refiner r(mesh);
    r.refineTo(2);
    const std::vector<double> ours = far::refinePoints(r, 2, c.grid.positions, 3);
    for (auto [fv, osd] : {std::pair{F::LinearAll, O::FVAR_LINEAR_ALL}, std::pair{F::LinearNone, O::FVAR_LINEAR_NONE},
                           std::pair{F::LinearCornersOnly, O::FVAR_LINEAR_CORNERS_ONLY},
                           std::pair{F::LinearCornersPlus1, O::FVAR_LINEAR_CORNERS_PLUS1},
                           std::pair{F::LinearCornersPlus2, O::FVAR_LINEAR_CORNERS_PLUS2},
                           std::pair{F::LinearBoundaries, O::FVAR_LINEAR_BOUNDARIES}}) {
        SCOPED_TRACE(far::faceVaryingInterpolationName(fv));
        const auto& t = c.grid.topology;
        const std::unique_ptr<Osd::Far::TopologyRefiner> refiner = openSubdivRefiner(c, osd);
        refiner->RefineUniform(Osd::Far::TopologyRefiner::UniformOptions(2));
        struct P2 {
            double p[2] = {0, 0};
            void Clear(void* = nullptr) { p[0] = p[1] = 0; }
            void AddWithWeight(const P2& s, double w) { p[0] += w * s.p[0], p[1] += w * s.p[1]; }
        };
        struct P3 {
            double p[3] = {0, 0, 0};
            void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
            void AddWithWeight(const P3& s, double w) {
                for (int k = 0; k < 3; ++k) p[k] += w * s.p[k];
            }
        };
        std::vector<P2> fvar(static_cast<size_t>(refiner->GetNumFVarValuesTotal(0)));
        std::vector<P3> vertex(static_cast<size_t>(refiner->GetNumVerticesTotal()));
        for (int i = 0; i < c.channel.numValues; ++i) fvar[i].p[0] = c.values[2 * i], fvar[i].p[1] = c.values[2 * i + 1];
        for (int v = 0; v < t.numVertices; ++v)
            for (int k = 0; k < 3; ++k) vertex[v].p[k] = c.grid.positions[3 * v + k];
        Osd::Far::PrimvarRefinerReal<double> primvar(*refiner);
        P2* fsrc = fvar.data();
        P3* vsrc = vertex.data();
        for (int level = 1; level <= 2; ++level) {
            P2* fdst = fsrc + refiner->GetLevel(level - 1).GetNumFVarValues(0);
            P3* vdst = vsrc + refiner->GetLevel(level - 1).GetNumVertices();
            primvar.InterpolateFaceVarying(level, fsrc, fdst, 0);
            primvar.Interpolate(level, vsrc, vdst);
            fsrc = fdst;
            vsrc = vdst;
        }
        far::RefineOptions options;
        options.faceVarying = fv;
        far::FaceVaryingRefiner uv(mesh, c.channel, options);
        uv.refineTo(2);
        const std::vector<double> values = far::refineChannel(uv, 2, c.values, 2);
        const std::vector<int> corners = far::channelCorners(r, uv, 2);
        const auto& l2 = refiner->GetLevel(2);
        const far::Mesh& m2 = r.mesh(2);
        ASSERT_EQ(l2.GetNumFaces(), m2.numFaces());
        // The two number level 2's faces and corners differently: match them by the corners'
        // positions, whose x and y stay on the lattice of quarter steps (linear precision of both
        // on this grid), so they name a vertex with no rounding ambiguity.
        auto key = [](const double* p) { return std::pair{std::lround(p[0] * 8), std::lround(p[1] * 8)}; };
        std::map<std::pair<long, long>, int> ourVertex;
        for (int v = 0; v < m2.numVertices(); ++v) ourVertex[key(&ours[3 * v])] = v;
        std::map<std::vector<int>, int> ourFace;  // sorted corners -> face
        for (int f = 0; f < m2.numFaces(); ++f) {
            std::vector<int> k;
            for (int j = 0; j < 4; ++j) k.push_back(m2.faceVertex(f, j));
            std::sort(k.begin(), k.end());
            ourFace[k] = f;
        }
        double worst = 0;
        int compared = 0;
        for (int f = 0; f < l2.GetNumFaces(); ++f) {
            const auto fv2 = l2.GetFaceFVarValues(f, 0);
            const auto vv2 = l2.GetFaceVertices(f);
            std::vector<int> mine;
            for (int k = 0; k < 4; ++k) {
                auto it = ourVertex.find(key(vsrc[vv2[k]].p));
                ASSERT_NE(it, ourVertex.end()) << "OpenSubdiv's vertex " << vv2[k] << " is no vertex of ours";
                mine.push_back(it->second);
            }
            std::vector<int> sorted = mine;
            std::sort(sorted.begin(), sorted.end());
            auto g = ourFace.find(sorted);
            ASSERT_NE(g, ourFace.end()) << "OpenSubdiv's face " << f << " is no face of ours";
            for (int k = 0; k < 4; ++k)
                for (int j = 0; j < 4; ++j)
                    if (m2.faceVertex(g->second, j) == mine[k]) {
                        for (int a = 0; a < 2; ++a)
                            worst = std::max(worst, std::abs(fsrc[fv2[k]].p[a] - values[2 * corners[m2.faceOffset(g->second) + j] + a]));
                        ++compared;
                    }
        }
        EXPECT_EQ(compared, 4 * m2.numFaces());
        std::printf("[ fvar     ] %s: level 2 against OpenSubdiv's, largest difference %.2e\n",
                    far::faceVaryingInterpolationName(fv), worst);
        EXPECT_LT(worst, 1e-12);
        if (fv == F::LinearAll) continue;
        const bool plus = fv == F::LinearCornersPlus1 || fv == F::LinearCornersPlus2 || fv == F::LinearBoundaries;
        EXPECT_EQ(heldAt(c, r, uv, 2, 3, 3, -1, 1), plus) << "the junction's run of two faces";
        EXPECT_EQ(heldAt(c, r, uv, 2, 3, 3, 1, -1), fv != F::LinearNone) << "the junction's corner of one face";
        EXPECT_EQ(heldAt(c, r, uv, 2, 3, 0, 1, 1), fv != F::LinearNone) << "where the seam meets the boundary";
        EXPECT_EQ(heldAt(c, r, uv, 2, 3, 1, -1, 1), fv == F::LinearBoundaries) << "on the seam";
    }
#endif
}

// What corners-plus2 adds (OpenSubdiv's Vtr::FVarLevel): the end of a seam inside (a dart) and
// both runs at a corner of one face are held; corners-plus1 smooths them. (Both make EPs in the
// channel's mesh, where HNUSS is not Catmull–Clark, so this is checked against the values alone.)
TEST(FaceVarying, CornersPlusTwoHoldsDartsAndCornerPairs) {
    const Charted c = seamZoo(true);
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    far::Refiner r(mesh);
    r.refineTo(2);
    for (auto fv : {far::FaceVaryingInterpolation::LinearCornersPlus1, far::FaceVaryingInterpolation::LinearCornersPlus2}) {
        SCOPED_TRACE(far::faceVaryingInterpolationName(fv));
        far::RefineOptions options;
        options.faceVarying = fv;
        far::FaceVaryingRefiner uv(mesh, c.channel, options);
        uv.refineTo(2);
        const bool plus2 = fv == far::FaceVaryingInterpolation::LinearCornersPlus2;
        EXPECT_EQ(heldAt(c, r, uv, 2, 1, 2, 1, 1), plus2) << "the dart";
        EXPECT_EQ(heldAt(c, r, uv, 2, 4, 1, -1, 1), plus2) << "the run of three beside a corner of one face";
        EXPECT_TRUE(heldAt(c, r, uv, 2, 4, 1, 1, -1)) << "the corner of one face";
        EXPECT_TRUE(heldAt(c, r, uv, 2, 3, 3, -1, 1)) << "the junction";
        // The limit is finite everywhere (held EPs have their local schemes).
        const std::vector<far::LimitLocation> at = samples(mesh.numFaces(), 2);
        for (double x : far::applyTable(uv.limitStencils(at), c.values, 2)) ASSERT_TRUE(std::isfinite(x));
    }
}

namespace {

// The channel's value of face f's corner k (a control value).
const double* cornerValue(const Charted& c, int f, int k) { return &c.values[2 * c.channel.valueIndices[4 * f + k]]; }

// (u, v) at parameter t along edge k of a quad (corner k to corner k + 1), and the sign with which
// du (edges 0, 2) or dv (edges 1, 3) runs along it.
far::LimitLocation alongEdge(int f, int k, double t) {
    const double u[4] = {t, 1.0, 1.0 - t, 0.0}, v[4] = {0.0, t, 1.0, 1.0 - t};
    return {f, u[k], v[k]};
}

}  // namespace

// Boundaries (FVAR_LINEAR_BOUNDARIES) on a grid whose charts meet at a junction, no EP in the
// channel's mesh, uniform intervals: the limit is OpenSubdiv's (Bfr) with the same option. At a
// held value itself the stencils give no derivatives, as at every cone point (docs/math.md §10):
// where the boundary polyline has a kink the derivative across it grows without bound there.
TEST(FaceVarying, LinearBoundariesAreOpenSubdivsWithUniformIntervals) {
#ifndef HNUSS_HAVE_OPENSUBDIV
    FAIL() << "OpenSubdiv (libosd-dev) was not found at configure time: this reference is required";
#else
    namespace Osd = OpenSubdiv;
    const Charted c = seamZoo(false);
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    const std::unique_ptr<Osd::Far::TopologyRefiner> refiner = openSubdivRefiner(c, Osd::Sdc::Options::FVAR_LINEAR_BOUNDARIES);
    Osd::Bfr::RefinerSurfaceFactory<> factory(*refiner);
    far::RefineOptions options;
    options.faceVarying = far::FaceVaryingInterpolation::LinearBoundaries;
    far::FaceVaryingRefiner ours(mesh, c.channel, options);
    const far::Mesh& channelMesh = ours.mesh(0);
    const std::vector<far::LimitLocation> at = samples(mesh.numFaces(), 4);
    const far::LimitPoints p = far::applyLimitTable(ours.limitStencils(at), c.values, 2);
    double position = 0, derivative = 0;
    int heldPoints = 0;
    for (size_t i = 0; i < at.size(); ++i) {
        const auto [x, du, dv] = bfrFaceVarying(factory, at[i], c.values);
        const bool corner = (at[i].u == 0.0 || at[i].u == 1.0) && (at[i].v == 0.0 || at[i].v == 1.0);
        const int k = at[i].v == 0.0 ? (at[i].u == 0.0 ? 0 : 1) : (at[i].u == 0.0 ? 3 : 2);
        const int cv = channelMesh.faceVertex(at[i].face, k);
        // A corner of one face is a B-spline corner patch's corner, with derivatives.
        const bool held = corner && channelMesh.isBoundaryVertex(cv) && channelMesh.vertexFaceCount(cv) > 1;
        heldPoints += held;
        for (int a = 0; a < 2; ++a) {
            position = std::max(position, std::abs(x[a] - p.position[2 * i + a]));
            if (held) {
                EXPECT_EQ(p.du[2 * i + a], 0.0);
                EXPECT_EQ(p.dv[2 * i + a], 0.0);
            } else {
                derivative = std::max({derivative, std::abs(du[a] - p.du[2 * i + a]), std::abs(dv[a] - p.dv[2 * i + a])});
            }
        }
    }
    std::printf("[ fvar     ] boundaries: distance to OpenSubdiv's limit %.2e (positions), %.2e (derivatives away from "
                "the %d held points)\n", position, derivative, heldPoints);
    EXPECT_GT(heldPoints, 50);
    EXPECT_LT(position, 1e-12);
    EXPECT_LT(derivative, 1e-10);
#endif
}

// Boundaries with non-uniform intervals (on the grid's boundary and on seams) and EPs in the
// channel's mesh (a dart, a run of three faces beside a corner of one face): every seam and
// boundary of a chart is the polyline of its values, linear in the parameter (value and derivative
// along it), and the charts' faces meet inside.
TEST(FaceVarying, LinearBoundariesAreTheirPolylines) {
  for (bool darts : {false, true}) {
    SCOPED_TRACE(darts ? "with a dart" : "no EP in the channel's mesh");
    Charted c = seamZoo(darts);
    const test::Grid& g = c.grid;
    c.grid.topology.intervals = {{g.at(0, 0), g.at(0, 1), 2.0, 0}, {g.at(2, 0), g.at(3, 0), 0.5, 0}, {g.at(3, 4), g.at(3, 5), 1.7, 0}};
    const far::Mesh mesh = far::Mesh::fromDescriptor(c.grid.topology);
    far::RefineOptions options;
    options.faceVarying = far::FaceVaryingInterpolation::LinearBoundaries;
    far::FaceVaryingRefiner uv(mesh, c.channel, options);
    const far::Mesh& channelMesh = uv.mesh(0);
    double worst = 0, worstAlong = 0, gap = 0;
    int edges = 0;
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int k = 0; k < 4; ++k) {
            const int e = channelMesh.faceEdge(f, k);
            if (!channelMesh.isBoundaryEdge(e)) {
                // Inside a chart: the two faces at the edge agree along it.
                const int t = mesh.heTwin(mesh.faceOffset(f) + k);
                if (t < 0) continue;
                const int f2 = mesh.heFace(t), k2 = t - mesh.faceOffset(f2);
                for (double s : {0.2, 0.5, 0.9}) {
                    const far::LimitPoints p = far::applyLimitTable(uv.limitStencils({alongEdge(f, k, s), alongEdge(f2, k2, 1.0 - s)}),
                                                                    c.values, 2);
                    gap = std::max({gap, std::abs(p.position[0] - p.position[2]), std::abs(p.position[1] - p.position[3])});
                }
                continue;
            }
            ++edges;
            const double *a = cornerValue(c, f, k), *b = cornerValue(c, f, (k + 1) % 4);
            for (double s : {0.0, 0.1, 0.37, 0.5, 0.83, 1.0}) {
                const far::LimitPoints p = far::applyLimitTable(uv.limitStencils({alongEdge(f, k, s)}), c.values, 2);
                const std::vector<double>& along = k % 2 == 0 ? p.du : p.dv;
                const double sign = k < 2 ? 1.0 : -1.0;
                for (int x = 0; x < 2; ++x) {
                    worst = std::max(worst, std::abs(p.position[x] - ((1 - s) * a[x] + s * b[x])));
                    if (s > 0.0 && s < 1.0) worstAlong = std::max(worstAlong, std::abs(along[x] - sign * (b[x] - a[x])));
                }
            }
        }
    std::printf("[ fvar     ] boundaries, non-uniform intervals, %s: %d boundary edges of charts, off their polylines by "
                "%.2e (derivative along %.2e); faces inside charts meet to %.2e\n", darts ? "a dart" : "no EP", edges, worst,
                worstAlong, gap);
    EXPECT_GT(edges, 30);
    EXPECT_LT(worst, 1e-12);
    EXPECT_LT(worstAlong, 1e-10);
    EXPECT_LT(gap, 1e-12);
  }
}

// Boundaries linearizes the channel's boundaries only: an infinitely sharp crease inside a chart
// (slit into boundaries before the first level) keeps its B-spline crease curve. On a closed mesh
// without seams there is no channel boundary at all, so `boundaries` is `corners-only` exactly,
// with non-uniform intervals along the crease.
TEST(FaceVarying, LinearBoundariesLeaveInfiniteCreasesInsideAChartAlone) {
    far::ObjData obj = far::readObj(std::string(HNUSS_SOURCE_DIR) + "/examples/data/torus_nonuniform.obj");
    far::Mesh plain = far::Mesh::fromDescriptor(obj.topology);
    // A crease loop: edge 0's parametric line around the torus.
    std::vector<double> along;
    for (int e = 0, v = plain.edgeVertices(0)[1], guard = 0; guard < 1000; ++guard) {
        const std::array<int, 2> ends = plain.edgeVertices(e);
        obj.topology.creases.push_back({ends[0], ends[1], 10.0, 0});
        along.push_back(plain.edgeInterval(e));
        e = plain.continuationEdge(v, e);
        const std::array<int, 2> next = plain.edgeVertices(e);
        v = next[0] == v ? next[1] : next[0];
        if (e == 0) break;
    }
    ASSERT_GT(obj.topology.creases.size(), 3u);
    EXPECT_NE(*std::min_element(along.begin(), along.end()), *std::max_element(along.begin(), along.end()));
    const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
    far::FaceVaryingChannel channel;
    channel.name = "uv";
    channel.numValues = mesh.numVertices();
    for (int f = 0; f < mesh.numFaces(); ++f)
        for (int k = 0; k < mesh.faceSize(f); ++k) channel.valueIndices.push_back(mesh.faceVertex(f, k));
    std::vector<double> values;
    for (int v = 0; v < mesh.numVertices(); ++v) values.insert(values.end(), {obj.positions[3 * v], obj.positions[3 * v + 2]});
    std::vector<std::vector<double>> refined;
    for (auto fv : {far::FaceVaryingInterpolation::LinearCornersOnly, far::FaceVaryingInterpolation::LinearBoundaries}) {
        far::RefineOptions options;
        options.faceVarying = fv;
        far::FaceVaryingRefiner uv(mesh, channel, options);
        EXPECT_EQ(uv.numSeamEdges(), 0);
        uv.refineTo(2);
        refined.push_back(far::refineChannel(uv, 2, values, 2));
    }
    ASSERT_EQ(refined[0].size(), refined[1].size());
    double worst = 0;
    for (size_t i = 0; i < refined[0].size(); ++i) worst = std::max(worst, std::abs(refined[0][i] - refined[1][i]));
    EXPECT_LT(worst, 1e-13);
}
