// Catmull–Clark basis of level k from OpenSubdiv: refine the control mesh uniformly k times
// (Far::TopologyRefiner, Far::PrimvarRefiner for the points) and take OpenSubdiv's level-k mesh as
// a new control mesh: its Catmull–Clark limit is the same surface, and the limit functions of its
// vertices are the level-k basis. They are evaluated per face with Bfr (Surface::EvaluateStencil:
// weights over the face's control points). Boundary interpolation EDGE_AND_CORNER: boundary edges
// are infinitely sharp creases (the curve rule, the same cubic B-spline boundary as HNUSS's
// mirrored phantoms with uniform intervals), valence-2 corners are interpolated. Knot intervals
// are ignored (Catmull–Clark is uniform).
//
// Bfr represents a face at an EP by adaptive refinement to its approximation level (here 15, the
// most Far's adaptive refinement takes; both the smooth and the sharp level must be raised, Bfr
// uses the smaller) and a Gregory patch within 2^-15 of the EP: an approximation there, not
// Catmull–Clark. Quadrature points fall into it for --ep-subdivisions > 11 (the default 16: those
// of the innermost sub-elements, an area below 4^-15 of the element). It leaves a patch-test
// residual of up to 2e-10 (valence 8, level 0) that falls with that depth, not with more
// sub-elements (tests/test_poisson.cpp).
#include "discretization.h"
#include "far/error.h"

#ifdef HNUSS_HAVE_OPENSUBDIV
#include <opensubdiv/bfr/refinerSurfaceFactory.h>
#include <opensubdiv/bfr/surface.h>
#include <opensubdiv/far/primvarRefiner.h>
#include <opensubdiv/far/topologyDescriptor.h>
#include <opensubdiv/far/topologyRefinerFactory.h>

#include <memory>
#include <string>
#endif

namespace hnuss::poisson {

#ifndef HNUSS_HAVE_OPENSUBDIV

bool haveCatmark() { return false; }

std::unique_ptr<Discretization> catmarkDiscretization(const far::ObjData&, int) {
    throw far::Error("this build has no OpenSubdiv (install libosd-dev and reconfigure): no Catmull-Clark basis");
}

#else

namespace {

namespace Osd = OpenSubdiv;
using Osd::Far::TopologyRefiner;
using RefinerFactory = Osd::Far::TopologyRefinerFactory<Osd::Far::TopologyDescriptor>;

// Bfr's depth of exact refinement at an EP (see the file comment).
constexpr int kApproxLevel = 15;

struct RefinedPoint {
    double p[3];
    void Clear(void* = nullptr) { p[0] = p[1] = p[2] = 0; }
    void AddWithWeight(const RefinedPoint& s, double w) {
        p[0] += w * s.p[0];
        p[1] += w * s.p[1];
        p[2] += w * s.p[2];
    }
};

RefinerFactory::Options catmarkOptions() {
    Osd::Sdc::Options sdc;
    sdc.SetVtxBoundaryInterpolation(Osd::Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
    return RefinerFactory::Options(Osd::Sdc::SCHEME_CATMARK, sdc);
}

std::unique_ptr<TopologyRefiner> makeRefiner(int numVertices, const std::vector<int>& counts,
                                             const std::vector<int>& indices) {
    Osd::Far::TopologyDescriptor d;
    d.numVertices = numVertices;
    d.numFaces = static_cast<int>(counts.size());
    d.numVertsPerFace = counts.data();
    d.vertIndicesPerFace = indices.data();
    std::unique_ptr<TopologyRefiner> r(RefinerFactory::Create(d, catmarkOptions()));
    if (!r) throw far::Error("OpenSubdiv refused the control mesh");
    return r;
}

constexpr double kCornerU[4] = {0, 1, 1, 0}, kCornerV[4] = {0, 0, 1, 1};

class CatmarkDiscretization : public Discretization {
public:
    CatmarkDiscretization(const far::ObjData& obj, int level) : Discretization(Scheme::Catmark, level) {
        const far::TopologyDescriptor& desc = obj.topology;
        std::unique_ptr<TopologyRefiner> control =
            makeRefiner(desc.numVertices, desc.faceVertexCounts, desc.faceVertexIndices);
        if (level > 0) control->RefineUniform(TopologyRefiner::UniformOptions(level));
        // Points of every level, level by level.
        std::vector<RefinedPoint> points(static_cast<size_t>(control->GetNumVerticesTotal()));
        for (int v = 0; v < desc.numVertices; ++v)
            for (int c = 0; c < 3; ++c) points[v].p[c] = obj.positions[3 * static_cast<size_t>(v) + c];
        Osd::Far::PrimvarRefinerReal<double> primvar(*control);
        RefinedPoint* src = points.data();
        for (int l = 1; l <= level; ++l) {
            RefinedPoint* dst = src + control->GetLevel(l - 1).GetNumVertices();
            primvar.Interpolate(l, src, dst);
            src = dst;
        }
        // The level-k mesh as a control mesh of its own.
        const Osd::Far::TopologyLevel& finest = control->GetLevel(level);
        std::vector<int> counts, indices;
        for (int f = 0; f < finest.GetNumFaces(); ++f) {
            const auto fv = finest.GetFaceVertices(f);
            if (fv.size() != 4)
                throw far::Error("Catmull-Clark basis: face " + std::to_string(f) + " of level " +
                                 std::to_string(level) + " is not a quad (only all-quad control meshes)");
            counts.push_back(fv.size());
            for (int k = 0; k < fv.size(); ++k) indices.push_back(fv[k]);
        }
        const int nv = finest.GetNumVertices();
        mesh_ = makeRefiner(nv, counts, indices);
        controlPoints_.resize(2 * static_cast<size_t>(nv));
        for (int v = 0; v < nv; ++v) {
            controlPoints_[2 * v] = src[v].p[0];
            controlPoints_[2 * v + 1] = src[v].p[1];
        }
        const Osd::Far::TopologyLevel& top = mesh_->GetLevel(0);
        boundaryDofs_.resize(nv);
        for (int v = 0; v < nv; ++v) boundaryDofs_[v] = top.IsVertexBoundary(v) ? 1 : 0;
        // Elements: the faces of level k (each one bicubic patch unless it has an EP corner: an
        // interior vertex of valence != 4 or a boundary vertex of 3 faces or more); boundary
        // segments: their boundary edges.
        for (int f = 0; f < top.GetNumFaces(); ++f) {
            const auto fv = top.GetFaceVertices(f);
            far::LimitElement e;
            e.face = f;
            for (int j = 0; j < 4; ++j)
                if (top.GetVertexFaces(fv[j]).size() != (top.IsVertexBoundary(fv[j]) ? 2 : 4) &&
                    !(top.IsVertexBoundary(fv[j]) && top.GetVertexFaces(fv[j]).size() == 1))
                    e.epCorners |= 1 << j;
            elements_.push_back(e);
            // Face edge k joins corners k and k + 1.
            const auto fe = top.GetFaceEdges(f);
            for (int k = 0; k < 4; ++k)
                if (top.IsEdgeBoundary(fe[k]))
                    boundary_.push_back({f, kCornerU[k], kCornerV[k], kCornerU[(k + 1) % 4], kCornerV[(k + 1) % 4]});
        }
        Osd::Bfr::SurfaceFactory::Options options;
        // Bfr refines to the smaller of the two levels (the sharp one defaults to 6).
        options.SetApproxLevelSmooth(kApproxLevel).SetApproxLevelSharp(kApproxLevel);
        factory_ = std::make_unique<Osd::Bfr::RefinerSurfaceFactory<>>(*mesh_, options);
    }

    far::LimitStencilTable<double> evaluate(const std::vector<far::LimitLocation>& locations) override {
        far::LimitStencilTable<double> t;
        t.numSources = numDofs();
        t.sizes.reserve(locations.size());
        t.offsets.reserve(locations.size());
        int current = -1;
        std::vector<int> cvs;
        std::vector<double> wP, wDu, wDv;
        for (size_t i = 0; i < locations.size(); ++i) {
            const far::LimitLocation& l = locations[i];
            if (l.face != current) {
                if (l.face < 0 || l.face >= mesh_->GetLevel(0).GetNumFaces())
                    throw far::Error("location " + std::to_string(i) + ": face " + std::to_string(l.face) +
                                     " out of range");
                if (!factory_->InitVertexSurface<double>(l.face, &surface_))
                    throw far::Error("Catmull-Clark basis: face " + std::to_string(l.face) + " has no limit surface");
                cvs.resize(surface_.GetNumControlPoints());
                surface_.GetControlPointIndices(cvs.data());
                wP.resize(cvs.size());
                wDu.resize(cvs.size());
                wDv.resize(cvs.size());
                current = l.face;
            }
            const double uv[2] = {l.u, l.v};
            surface_.EvaluateStencil(uv, wP.data(), wDu.data(), wDv.data());
            t.offsets.push_back(static_cast<int64_t>(t.indices.size()));
            int size = 0;
            for (size_t k = 0; k < cvs.size(); ++k) {
                if (wP[k] == 0.0 && wDu[k] == 0.0 && wDv[k] == 0.0) continue;
                t.indices.push_back(cvs[k]);
                t.weights.push_back(wP[k]);
                t.duWeights.push_back(wDu[k]);
                t.dvWeights.push_back(wDv[k]);
                ++size;
            }
            t.sizes.push_back(size);
        }
        return t;
    }

private:
    std::unique_ptr<TopologyRefiner> mesh_;
    std::unique_ptr<Osd::Bfr::RefinerSurfaceFactory<>> factory_;
    Osd::Bfr::Surface<double> surface_;
};

}  // namespace

bool haveCatmark() { return true; }

std::unique_ptr<Discretization> catmarkDiscretization(const far::ObjData& obj, int level) {
    requirePlanar(obj);
    return std::make_unique<CatmarkDiscretization>(obj, level);
}

#endif

}  // namespace hnuss::poisson
