#include "catmark_samples.h"

#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#ifdef HNUSS_HAVE_OPENSUBDIV
#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#endif

namespace hnuss::shape {

#ifndef HNUSS_HAVE_OPENSUBDIV

bool haveCatmark() { return false; }

test::LimitSamples sampleCatmark(const test::CorpusMesh&, int) {
    throw std::runtime_error("this build has no OpenSubdiv (install libosd-dev and reconfigure)");
}

test::LimitSamples sampleCatmarkOnControlFaces(const test::CorpusMesh&, int, far::BoundaryInterpolation) {
    throw std::runtime_error("this build has no OpenSubdiv (install libosd-dev and reconfigure)");
}

#else

namespace {

namespace Osd = OpenSubdiv;
using RefinerFactory = Osd::Far::TopologyRefinerFactory<Osd::Far::TopologyDescriptor>;

struct Point {
    double p[3];
    void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
    void AddWithWeight(const Point& s, double w) {
        for (int c = 0; c < 3; ++c) p[c] += w * s.p[c];
    }
};

std::unique_ptr<Osd::Far::TopologyRefiner> makeRefiner(
    int numVertices, const std::vector<int>& counts, const std::vector<int>& indices,
    Osd::Sdc::Options::VtxBoundaryInterpolation boundary = Osd::Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER,
    const std::vector<far::CornerTag>& corners = {}, const std::vector<far::CreaseTag>& creases = {}) {
    Osd::Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(boundary);
    Osd::Far::TopologyDescriptor d;
    d.numVertices = numVertices;
    d.numFaces = static_cast<int>(counts.size());
    d.numVertsPerFace = counts.data();
    d.vertIndicesPerFace = indices.data();
    std::vector<int> cornerVertices;
    std::vector<float> cornerWeights;
    for (const far::CornerTag& c : corners) {
        cornerVertices.push_back(c.vertex);
        cornerWeights.push_back(static_cast<float>(c.sharpness));
    }
    std::vector<int> creasePairs;
    std::vector<float> creaseWeights;
    for (const far::CreaseTag& c : creases) {
        creasePairs.insert(creasePairs.end(), {c.vertex0, c.vertex1});
        creaseWeights.push_back(static_cast<float>(c.sharpness));
    }
    d.numCreases = static_cast<int>(creases.size());
    d.creaseVertexIndexPairs = creasePairs.data();
    d.creaseWeights = creaseWeights.data();
    d.numCorners = static_cast<int>(corners.size());
    d.cornerVertexIndices = cornerVertices.data();
    d.cornerWeights = cornerWeights.data();
    std::unique_ptr<Osd::Far::TopologyRefiner> r(
        RefinerFactory::Create(d, RefinerFactory::Options(Osd::Sdc::SCHEME_CATMARK, sdc)));
    if (!r) throw std::runtime_error("OpenSubdiv refused the mesh");
    return r;
}

}  // namespace

bool haveCatmark() { return true; }

namespace {

test::LimitSamples sampleFaces(const Osd::Far::TopologyRefiner& refiner, const Point* points, int perSide) {
    Osd::Bfr::RefinerSurfaceFactory<> factory(refiner);
    const Osd::Bfr::Surface<double>::PointDescriptor desc(3);
    test::LimitSamples s;
    s.faces = refiner.GetLevel(0).GetNumFaces();
    s.perSide = perSide;
    for (int f = 0; f < s.faces; ++f) {
        Osd::Bfr::Surface<double> surface;
        if (refiner.HasHoles() && refiner.GetLevel(0).IsFaceHole(f)) {
            const size_t n = 3 * static_cast<size_t>(perSide + 1) * (perSide + 1);
            const double nan = std::numeric_limits<double>::quiet_NaN();
            s.points.position.insert(s.points.position.end(), n, nan);
            s.points.du.insert(s.points.du.end(), n, nan);
            s.points.dv.insert(s.points.dv.end(), n, nan);
            continue;
        }
        if (!factory.InitVertexSurface(f, &surface)) throw std::runtime_error("Bfr: no surface for a face");
        std::vector<double> patch(3 * static_cast<size_t>(surface.GetNumPatchPoints()));
        surface.PreparePatchPoints(&points[0].p[0], desc, patch.data(), desc);
        for (int j = 0; j <= perSide; ++j)
            for (int i = 0; i <= perSide; ++i) {
                const double uv[2] = {static_cast<double>(i) / perSide, static_cast<double>(j) / perSide};
                double x[3], du[3], dv[3];
                surface.Evaluate(uv, patch.data(), desc, x, du, dv);
                s.points.position.insert(s.points.position.end(), x, x + 3);
                s.points.du.insert(s.points.du.end(), du, du + 3);
                s.points.dv.insert(s.points.dv.end(), dv, dv + 3);
            }
    }
    return s;
}

}  // namespace

test::LimitSamples sampleCatmarkOnControlFaces(const test::CorpusMesh& mesh, int perSide,
                                               far::BoundaryInterpolation boundary) {
    const far::TopologyDescriptor& t = mesh.topology;
    for (int n : t.faceVertexCounts)
        if (n != 4) throw std::runtime_error("sampleCatmarkOnControlFaces: a face is not a quad");
    using O = Osd::Sdc::Options;
    const O::VtxBoundaryInterpolation mode = boundary == far::BoundaryInterpolation::None       ? O::VTX_BOUNDARY_NONE
                                             : boundary == far::BoundaryInterpolation::EdgeOnly ? O::VTX_BOUNDARY_EDGE_ONLY
                                                                                                : O::VTX_BOUNDARY_EDGE_AND_CORNER;
    auto refiner = makeRefiner(t.numVertices, t.faceVertexCounts, t.faceVertexIndices, mode, t.corners, t.creases);
    std::vector<Point> points(static_cast<size_t>(t.numVertices));
    for (int v = 0; v < t.numVertices; ++v)
        for (int c = 0; c < 3; ++c) points[v].p[c] = mesh.positions[3 * static_cast<size_t>(v) + c];
    return sampleFaces(*refiner, points.data(), perSide);
}

test::LimitSamples sampleCatmark(const test::CorpusMesh& mesh, int perSide) {
    const far::TopologyDescriptor& t = mesh.topology;
    auto control = makeRefiner(t.numVertices, t.faceVertexCounts, t.faceVertexIndices);
    control->RefineUniform(Osd::Far::TopologyRefiner::UniformOptions(1));
    std::vector<Point> points(static_cast<size_t>(control->GetNumVerticesTotal()));
    for (int v = 0; v < t.numVertices; ++v)
        for (int c = 0; c < 3; ++c) points[v].p[c] = mesh.positions[3 * static_cast<size_t>(v) + c];
    Point* src = points.data();
    Point* dst = src + t.numVertices;
    Osd::Far::PrimvarRefinerReal<double>(*control).Interpolate(1, src, dst);

    const Osd::Far::TopologyLevel& level1 = control->GetLevel(1);
    std::vector<int> counts, indices;
    for (int f = 0; f < level1.GetNumFaces(); ++f) {
        const auto fv = level1.GetFaceVertices(f);
        counts.push_back(fv.size());
        for (int k = 0; k < fv.size(); ++k) indices.push_back(fv[k]);
    }
    auto quads = makeRefiner(level1.GetNumVertices(), counts, indices);
    return sampleFaces(*quads, dst, perSide);
}

#endif

}  // namespace hnuss::shape
