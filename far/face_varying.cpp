#include "face_varying.h"

#include <cmath>
#include <string>
#include <utility>

#include "error.h"
#include "internal/channel_topology.h"
#include "internal/nurss_step.h"
#include "limit_stencil_factory.h"

namespace hnuss::far {

namespace {

BoundaryInterpolation channelBoundary(FaceVaryingInterpolation f) {
    // LinearNone smooths the channel's corners of one face (its boundary curve runs through them),
    // as OpenSubdiv's FVAR_LINEAR_NONE; CornersOnly interpolates them. LinearAll uses the channel's
    // refinement for its topology alone.
    // (corners-plus1 and plus2 interpolate the corners too, and hold more: ChannelSharpening.)
    return f == FaceVaryingInterpolation::LinearNone ? BoundaryInterpolation::EdgeOnly : BoundaryInterpolation::EdgeAndCorner;
}

}  // namespace

FaceVaryingRefiner::FaceVaryingRefiner(const Mesh& control, const FaceVaryingChannel& channel, RefineOptions options)
    : name_(channel.name), numValues_(channel.numValues), options_(options) {
    using F = FaceVaryingInterpolation;
    const F f = options.faceVarying;
    ChannelSharpening sharpening;
    sharpening.meshCorners = options.boundaryInterpolation == BoundaryInterpolation::EdgeAndCorner;
    sharpening.junctions = f == F::LinearCornersPlus1 || f == F::LinearCornersPlus2;
    sharpening.cornerPairs = sharpening.darts = f == F::LinearCornersPlus2;
    sharpening.boundary = f == F::LinearBoundaries;
    // Bilinear needs the channel's topology per level alone: no holds, no tags, so that its
    // refinement refuses nothing the mesh's does not.
    sharpening.tags = f != F::LinearAll;
    topology_ = std::make_unique<ChannelTopology>(buildChannelTopology(control, channel, sharpening));
    RefineOptions inner = options;
    inner.boundaryInterpolation = channelBoundary(f);
    inner.linearBoundaryCurves = f == F::LinearBoundaries;
    inner.firstLevelBlends.clear();  // they name the control mesh's vertices
    try {
        refiner_ = std::make_unique<Refiner>(topology_->mesh, inner);
    } catch (const Error& e) {
        options_ = inner;
        throw Error(inChannel(e));
    }
    options_ = inner;
}

FaceVaryingRefiner::~FaceVaryingRefiner() = default;

int FaceVaryingRefiner::numSeamEdges() const { return topology_->numSeamEdges; }
const std::vector<char>& FaceVaryingRefiner::seamEdges() const { return topology_->seamEdge; }
int FaceVaryingRefiner::numChannelVertices() const { return topology_->mesh.numVertices(); }

void FaceVaryingRefiner::refineTo(int level) {
    try {
        refiner_->refineTo(level);
    } catch (const Error& e) {
        throw Error(inChannel(e));
    }
}

// The channel mesh's refusals name its vertices (one per vertex and run) and its holds as corner
// tags: say whose they are.
std::string FaceVaryingRefiner::inChannel(const Error& e) const {
    return "face-varying channel '" + name_ + "' (interpolation " + faceVaryingInterpolationName(options_.faceVarying) +
           "), on its own mesh: " + e.what();
}

StencilTable<double> FaceVaryingRefiner::fromValues() const {
    StencilTable<double> t;
    t.numSources = numValues_;
    for (int c = 0; c < numChannelVertices(); ++c) {
        t.offsets.push_back(c);
        t.sizes.push_back(1);
        t.indices.push_back(topology_->valueOf[c]);
        t.weights.push_back(1.0);
    }
    return t;
}

// Bilinear subdivision on the channel's topology: a vertex point is its vertex (a wedge of the
// first level its vertex), an edge point the mean of its ends, a face point the mean of its corners.
const StencilTable<double>& FaceVaryingRefiner::bilinearTable(int level) const {
    if (bilinear_.size() < static_cast<size_t>(level + 1)) bilinear_.resize(level + 1);
    StencilTable<double>& t = bilinear_[level];
    if (!t.sizes.empty()) return t;
    const Refiner& r = *refiner_;
    const bool fromHybrid = level == r.hybridBaseLevel() + 1;
    const Mesh& parent = fromHybrid ? r.hybridMesh() : r.mesh(level - 1);
    auto source = [&](int v) { return fromHybrid ? r.hybridParents()[v] : v; };
    t.numSources = r.mesh(level - 1).numVertices();
    for (const ChildOrigin& o : r.origins(level)) {
        std::vector<int> from;
        if (o.kind == ChildKind::Vertex) from = {source(o.index)};
        if (o.kind == ChildKind::Edge)
            for (int v : parent.edgeVertices(o.index)) from.push_back(source(v));
        if (o.kind == ChildKind::Face)
            for (int k = 0; k < parent.faceSize(o.index); ++k) from.push_back(source(parent.faceVertex(o.index, k)));
        t.offsets.push_back(static_cast<int64_t>(t.indices.size()));
        const int64_t first = static_cast<int64_t>(t.indices.size());
        for (int v : from) {
            bool merged = false;
            for (int64_t k = first; k < static_cast<int64_t>(t.indices.size()); ++k)
                if (t.indices[k] == v) t.weights[k] += 1.0 / from.size(), merged = true;
            if (!merged) {
                t.indices.push_back(v);
                t.weights.push_back(1.0 / from.size());
            }
        }
        t.sizes.push_back(static_cast<int>(t.indices.size() - first));
    }
    return t;
}

StencilTable<double> FaceVaryingRefiner::levelTable(int level) const {
    if (level == 0) return fromValues();
    if (level < 0 || level > maxLevel())
        throw Error("face-varying channel '" + name_ + "': level " + std::to_string(level) +
                    " has not been refined (max " + std::to_string(maxLevel()) + ")");
    return options_.faceVarying == FaceVaryingInterpolation::LinearAll ? bilinearTable(level) : refiner_->levelTable(level);
}

StencilTable<double> FaceVaryingRefiner::factorizedTable(int level) const {
    StencilTable<double> t = fromValues();
    if (level == 0) return t;
    if (options_.faceVarying != FaceVaryingInterpolation::LinearAll) {
        if (level < 0 || level > maxLevel()) return levelTable(level);  // throws, naming the level
        return composeTables(refiner_->factorizedTable(level), t);
    }
    for (int k = 1; k <= level; ++k) t = composeTables(levelTable(k), t);
    return t;
}

LimitStencilTable<double> FaceVaryingRefiner::limitStencils(const std::vector<LimitLocation>& locations,
                                                            bool secondDerivatives) {
    LimitStencilTable<double> t;
    if (options_.faceVarying != FaceVaryingInterpolation::LinearAll) {
        LimitOptions o;
        o.secondDerivatives = secondDerivatives;
        try {
            if (!limitFactory_) limitFactory_ = std::make_unique<LimitStencilFactory>(topology_->mesh, options_);
            t = limitFactory_->create(locations, o);
        } catch (const Error& e) {
            throw Error(inChannel(e));
        }
        remapSources(t, topology_->valueOf, numValues_);
        return t;
    }
    // Bilinear: the face's corners, or for a non-quad face's child k (docs/conventions.md §2) its
    // corner k, the midpoints of edges k and k-1 and the centroid.
    const Mesh& m = topology_->mesh;
    std::vector<int> locFace, locChild;
    for (int f = 0; f < m.numFaces(); ++f)
        if (m.faceSize(f) == 4) locFace.push_back(f), locChild.push_back(-1);
    if (needsNurssStep(m))
        for (int f = 0; f < m.numFaces(); ++f)
            if (m.faceSize(f) != 4)
                for (int k = 0; k < m.faceSize(f); ++k) locFace.push_back(f), locChild.push_back(k);
    t.numSources = numChannelVertices();
    for (size_t i = 0; i < locations.size(); ++i) {
        const LimitLocation& l = locations[i];
        const std::string at = "face-varying channel '" + name_ + "': location " + std::to_string(i);
        if (l.face < 0 || l.face >= static_cast<int>(locFace.size()))
            throw Error(at + ": face " + std::to_string(l.face) + " out of range (" + std::to_string(locFace.size()) +
                        " location faces)");
        if (!(l.u >= 0.0 && l.u <= 1.0 && l.v >= 0.0 && l.v <= 1.0))
            throw Error(at + ": (u, v) = (" + std::to_string(l.u) + ", " + std::to_string(l.v) + ") is outside [0, 1]^2");
        const int f = locFace[l.face], n = m.faceSize(f), k = locChild[l.face];
        // The four points of the bilinear patch as rows over the face's corners.
        std::vector<std::vector<double>> point(4, std::vector<double>(n, 0.0));
        if (k < 0) {
            for (int c = 0; c < 4; ++c) point[c][c] = 1.0;
        } else {
            point[0][k] = 1.0;
            point[1][k] += 0.5, point[1][(k + 1) % n] += 0.5;
            for (int c = 0; c < n; ++c) point[2][c] = 1.0 / n;
            point[3][k] += 0.5, point[3][(k + n - 1) % n] += 0.5;
        }
        const double u = l.u, v = l.v;
        const double w[4] = {(1 - u) * (1 - v), u * (1 - v), u * v, (1 - u) * v};
        const double wu[4] = {-(1 - v), 1 - v, v, -v}, wv[4] = {-(1 - u), -u, u, 1 - u}, wuv[4] = {1, -1, 1, -1};
        t.offsets.push_back(static_cast<int64_t>(t.indices.size()));
        for (int c = 0; c < n; ++c) {
            double p = 0, du = 0, dv = 0, duv = 0;
            for (int j = 0; j < 4; ++j) {
                p += w[j] * point[j][c];
                du += wu[j] * point[j][c];
                dv += wv[j] * point[j][c];
                duv += wuv[j] * point[j][c];
            }
            t.indices.push_back(m.faceVertex(f, c));
            t.weights.push_back(p);
            t.duWeights.push_back(du);
            t.dvWeights.push_back(dv);
            if (secondDerivatives) {
                t.duuWeights.push_back(0.0);
                t.duvWeights.push_back(duv);
                t.dvvWeights.push_back(0.0);
            }
        }
        t.sizes.push_back(n);
    }
    remapSources(t, topology_->valueOf, numValues_);
    return t;
}

std::vector<int> channelCorners(const Refiner& meshRefiner, const FaceVaryingRefiner& channel, int level) {
    const Mesh& m = meshRefiner.mesh(level);
    const Mesh& c = channel.mesh(level);
    // The descendants of the control faces come first at every level, in the same order in both.
    int real = meshRefiner.mesh(0).numFaces();
    for (int k = 1; k <= level; ++k) real = meshRefiner.childFaceOffsets(k)[real];
    if (real > c.numFaces())
        throw Error("face-varying channel '" + channel.name() + "': level " + std::to_string(level) + " has " +
                    std::to_string(c.numFaces()) + " faces, fewer than the mesh's " + std::to_string(real) +
                    " faces with area (not refined from the same control mesh?)");
    std::vector<int> out(m.numHalfEdges(), -1), anyAt(m.numVertices(), -1);
    for (int f = 0; f < real; ++f) {
        if (m.faceSize(f) != c.faceSize(f))
            throw Error("face-varying channel '" + channel.name() + "': face " + std::to_string(f) + " of level " +
                        std::to_string(level) + " differs from the mesh's");
        for (int k = 0; k < m.faceSize(f); ++k) {
            const int h = m.faceOffset(f) + k;
            out[h] = c.faceVertex(f, k);
            if (anyAt[m.heVertex(h)] < 0) anyAt[m.heVertex(h)] = out[h];
        }
    }
    for (int f = real; f < m.numFaces(); ++f)
        for (int k = 0; k < m.faceSize(f); ++k) {
            const int h = m.faceOffset(f) + k, v = m.heVertex(h);
            // Across the edge leaving this corner, or the one arriving at it: a face with area there
            // has its own corner at v.
            int value = -1;
            for (int e : {h, m.hePrev(h)}) {
                const int t = m.heTwin(e);
                if (value >= 0 || t < 0 || m.heFace(t) >= real) continue;
                const int corner = m.heVertex(t) == v ? t : m.heNext(t);
                value = out[corner];
            }
            out[h] = value >= 0 ? value : std::max(anyAt[v], 0);
        }
    return out;
}

std::vector<double> refineChannel(const FaceVaryingRefiner& channel, int level, const std::vector<double>& values,
                                  int width) {
    if (width < 1 || values.size() != static_cast<size_t>(channel.numValues()) * width)
        throw Error("face-varying channel '" + channel.name() + "': " + std::to_string(values.size()) +
                    " numbers for " + std::to_string(channel.numValues()) + " values of width " + std::to_string(width));
    return applyTable(channel.factorizedTable(level), values, width);
}

}  // namespace hnuss::far
