#pragma once
// One Catmull–Clark level by OpenSubdiv (Far::PrimvarRefiner), with the mesh's corner and crease
// tags and a boundary mode, reordered to hnuss's numbering (vertex points, edge points, face
// points): the reference for the NURSS step, which with uniform intervals is Catmull–Clark's
// level 1 (tests/test_nurss.cpp, tests/test_nonquad_tags.cpp). Only where OpenSubdiv was found.
#ifdef HNUSS_HAVE_OPENSUBDIV
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <algorithm>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "far/mesh.h"
#include "far/obj_io.h"

namespace hnuss::test {

struct OsdPoint {
    double p[3] = {0, 0, 0};
    void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
    void AddWithWeight(const OsdPoint& s, float w) {
        for (int i = 0; i < 3; ++i) p[i] += w * s.p[i];
    }
};

// OpenSubdiv's weights are floats (and so are its fractional-sharpness blends): compare to 1e-6.
inline std::vector<double> openSubdivLevel1(
    const far::ObjData& o, const far::Mesh& mesh,
    OpenSubdiv::Sdc::Options::VtxBoundaryInterpolation boundary =
        OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER) {
    using namespace OpenSubdiv;
    Far::TopologyDescriptor desc;
    desc.numVertices = o.topology.numVertices;
    desc.numFaces = static_cast<int>(o.topology.faceVertexCounts.size());
    desc.numVertsPerFace = o.topology.faceVertexCounts.data();
    desc.vertIndicesPerFace = o.topology.faceVertexIndices.data();
    std::vector<int> creasePairs, cornerVertices;
    std::vector<float> creaseWeights, cornerWeights;
    for (const far::CreaseTag& c : o.topology.creases) {
        creasePairs.insert(creasePairs.end(), {c.vertex0, c.vertex1});
        creaseWeights.push_back(static_cast<float>(c.sharpness));
    }
    for (const far::CornerTag& c : o.topology.corners) {
        cornerVertices.push_back(c.vertex);
        cornerWeights.push_back(static_cast<float>(c.sharpness));
    }
    desc.numCreases = static_cast<int>(creaseWeights.size());
    desc.creaseVertexIndexPairs = creasePairs.data();
    desc.creaseWeights = creaseWeights.data();
    desc.numCorners = static_cast<int>(cornerWeights.size());
    desc.cornerVertexIndices = cornerVertices.data();
    desc.cornerWeights = cornerWeights.data();
    Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(boundary);
    using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
    std::unique_ptr<Far::TopologyRefiner> refiner(Factory::Create(desc, Factory::Options(Sdc::SCHEME_CATMARK, sdc)));
    Far::TopologyRefiner::UniformOptions uniform(1);
    uniform.orderVerticesFromFacesFirst = true;  // face, edge, then vertex children
    refiner->RefineUniform(uniform);
    const auto& l0 = refiner->GetLevel(0);
    std::vector<OsdPoint> src(desc.numVertices), dst(refiner->GetLevel(1).GetNumVertices());
    for (int v = 0; v < desc.numVertices; ++v)
        for (int i = 0; i < 3; ++i) src[v].p[i] = o.positions[3 * v + i];
    OsdPoint* srcPtr = src.data();
    OsdPoint* dstPtr = dst.data();
    Far::PrimvarRefiner(*refiner).Interpolate(1, srcPtr, dstPtr);
    // OpenSubdiv's level 1: face children, then edge children, then vertex children.
    const int nf = l0.GetNumFaces(), ne = l0.GetNumEdges(), nv = l0.GetNumVertices();
    std::map<std::pair<int, int>, int> ourEdge;
    for (int e = 0; e < mesh.numEdges(); ++e) {
        auto ab = mesh.edgeVertices(e);
        ourEdge[{std::min(ab[0], ab[1]), std::max(ab[0], ab[1])}] = e;
    }
    std::vector<double> out(static_cast<size_t>(nv + ne + nf) * 3);
    auto put = [&](int ours, const OsdPoint& p) {
        for (int i = 0; i < 3; ++i) out[3 * ours + i] = p.p[i];
    };
    for (int v = 0; v < nv; ++v) put(v, dst[nf + ne + v]);
    for (int e = 0; e < ne; ++e) {
        auto ev = l0.GetEdgeVertices(e);
        put(nv + ourEdge.at({std::min(ev[0], ev[1]), std::max(ev[0], ev[1])}), dst[nf + e]);
    }
    for (int f = 0; f < nf; ++f) put(nv + ne + f, dst[f]);
    return out;
}

}  // namespace hnuss::test
#endif
