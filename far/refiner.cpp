#include "refiner.h"

#include <algorithm>
#include <climits>
#include <string>

#include "error.h"
#include "internal/corner_rule.h"
#include "internal/crease_rule.h"
#include "internal/hybrid_step.h"
#include "internal/linear_boundary.h"
#include "internal/memory_estimate.h"
#include "internal/nurss_step.h"
#include "internal/smooth_corner.h"

namespace hnuss::far {

Refiner::Refiner(Mesh control, RefineOptions options) : options_(options) {
    // At construction, so that every user (limit stencils of regular faces included, which need
    // no refinement) sees the refusal.
    checkCornerTags(control);
    checkCreaseTags(control);
    Level base;
    if (control.hasSharpVertices())
        for (int v = 0; v < control.numVertices(); ++v) base.sharpness.push_back(control.vertexSharpness(v));
    if (control.hasSharpEdges())
        for (int e = 0; e < control.numEdges(); ++e) base.edgeSharpness.push_back(control.edgeSharpness(e));
    for (int v = 0; v < control.numVertices(); ++v)
        if (isSmoothCorner(control, v, options_.boundaryInterpolation, base.sharpness)) {
            if (base.smoothCorners.empty()) base.smoothCorners.assign(control.numVertices(), 0);
            base.smoothCorners[v] = 1;
        }
    // Known from the start, so that a level 1 made by the NURSS step alone is not taken for the
    // hybrid step's (limit_holes.h numbers faces by it).
    hybridBaseLevel_ = needsNurssStep(control) ? 1 : 0;
    if (options_.linearBoundaryCurves)
        for (int e = 0; e < control.numEdges(); ++e) base.linearEdges.push_back(control.isBoundaryEdge(e));
    base.fromPrevious = identityTable(control.numVertices());
    base.mesh = std::make_unique<Mesh>(std::move(control));
    levels_.push_back(std::move(base));
}

Refiner::Level Refiner::makeLevel(SplitResult&& s) {
    Level l;
    l.faces = std::move(s.faces);
    l.fromPrevious = std::move(s.table);
    l.origins = std::move(s.origins);
    l.childFaceOffsets = std::move(s.childFaceOffsets);
    return l;
}

namespace {

// A vertex point keeps its parent's flag (a corner of one face stays one: docs/scheme.md "Numbering").
std::vector<char> childSmoothCorners(const std::vector<char>& parent, const std::vector<ChildOrigin>& origins) {
    if (parent.empty()) return {};
    std::vector<char> out(origins.size(), 0);
    for (size_t c = 0; c < origins.size(); ++c)
        if (origins[c].kind == ChildKind::Vertex) out[c] = parent[origins[c].index];
    return out;
}

std::string budgetHint() {
    return "RefineOptions::memoryBudgetBytes, hnuss --memory-budget GIB";
}

template <class V>
int64_t capacityBytes(const V& v) {
    return static_cast<int64_t>(v.capacity() * sizeof(v[0]));
}

template <class Real>
int64_t tableCapacityBytes(const StencilTable<Real>& t) {
    return capacityBytes(t.sizes) + capacityBytes(t.offsets) + capacityBytes(t.indices) +
           capacityBytes(t.weights);
}

}  // namespace

namespace {

void checkLevelInRange(int level) {
    if (level < 0) throw Error("negative refinement level " + std::to_string(level));
    if (level > Refiner::kMaxLevel)
        throw Error("refinement level " + std::to_string(level) + " exceeds the maximum " +
                    std::to_string(Refiner::kMaxLevel));
}

}  // namespace

void Refiner::checkRefinable() {
    if (refinableChecked_) return;
    // Valence and face-size limits (RefineOptions::maxValence says why): before any step, so that
    // an enormous fan or polygon is refused at once instead of after minutes of dense algebra.
    const Mesh& m = mesh(0);
    const int limit = options_.maxValence;
    for (int v = 0; v < m.numVertices(); ++v)
        if (m.valence(v) > limit)
            throw Error("vertex " + std::to_string(v) + " has valence " + std::to_string(m.valence(v)) +
                        ", above the maximum valence " + std::to_string(limit) +
                        " for refinement (RefineOptions::maxValence)");
    for (int f = 0; f < m.numFaces(); ++f)
        if (m.faceSize(f) > limit)
            throw Error("face " + std::to_string(f) + " has " + std::to_string(m.faceSize(f)) +
                        " corners, above the maximum valence " + std::to_string(limit) +
                        " for refinement (its face point would have that valence; "
                        "RefineOptions::maxValence)");
    refinableChecked_ = true;
}

void Refiner::checkEstimate(const Mesh& parent, int parentLevel, int level, bool nurss) const {
    const RefinementEstimate e = estimateRefinement(countsOf(parent), parentLevel, level, nurss);
    if (!e.overflow.empty())
        throw Error("refining to level " + std::to_string(level) + ": level " +
                    std::to_string(e.overflowLevel) + " would have more than 2^31-1 " + e.overflow +
                    " (up to " + std::to_string(e.overflowCount) + "), beyond 32-bit indices");
    // Saturating: the projections of absurd requests are already near INT64_MAX / 4.
    const auto add = [](int64_t a, int64_t b) { return a > INT64_MAX - b ? INT64_MAX : a + b; };
    const int64_t perVertex = std::max<int64_t>(options_.callerBytesPerFinestVertex, 0);
    const int64_t callerPoints =
        perVertex != 0 && e.finest.vertices > INT64_MAX / perVertex ? INT64_MAX : e.finest.vertices * perVertex;
    const int64_t total = add(add(e.bytes, memoryBytes()),
                              add(std::max<int64_t>(options_.callerHeldBytes, 0), callerPoints));
    if (total > options_.memoryBudgetBytes)
        throw Error("refining to level " + std::to_string(level) + " needs an estimated " +
                    formatBytes(total) + " (up to " + std::to_string(e.finest.vertices) +
                    " vertices at level " + std::to_string(level) + "), above the memory budget of " +
                    formatBytes(options_.memoryBudgetBytes) + " (" + budgetHint() + ")");
}

int64_t Refiner::memoryBytes() const {
    int64_t bytes = 0;
    auto level = [&](const Level& l) {
        if (l.mesh) bytes += l.mesh->memoryBytes();
        bytes += capacityBytes(l.faces.counts) + capacityBytes(l.faces.indices) +
                 capacityBytes(l.faces.cornerIntervals) + capacityBytes(l.faces.faceIntervals);
        bytes += tableCapacityBytes(l.fromPrevious) + capacityBytes(l.origins) +
                 capacityBytes(l.childFaceOffsets);
    };
    for (const Level& l : levels_) level(l);
    if (hybrid_) level(*hybrid_);
    return bytes + capacityBytes(hybridParents_);
}

void Refiner::refineTo(int level) {
    checkLevelInRange(level);
    if (maxLevel() >= level) return;
    checkRefinable();
    while (maxLevel() < level) {
        // Each split adds at most one vertex per edge and per face: check before allocating.
        auto checkBudget = [&](const Mesh& parent) {
            const long long bound = static_cast<long long>(parent.numVertices()) + parent.numEdges() +
                                    parent.numFaces();
            if (bound > options_.maxVertices || bound >= INT32_MAX)
                throw Error("refining to level " + std::to_string(maxLevel() + 1) +
                            " would create up to " + std::to_string(bound) +
                            " vertices, above the limit of " + std::to_string(options_.maxVertices) +
                            " (RefineOptions::maxVertices)");
        };
        if (maxLevel() == 0 && needsNurssStep(mesh(0))) {
            // Non-quad faces: level 1 is one NURSS step, HNUSS starts from its all-quad mesh.
            checkEstimate(mesh(0), 0, level, true);
            checkBudget(mesh(0));
            levels_.push_back(nurssLevel());
            continue;
        }
        refineHybrid();
        const bool first = maxLevel() == hybridBaseLevel_;
        const Mesh& parent = first ? *hybrid_->mesh : mesh(maxLevel());
        checkEstimate(parent, maxLevel(), level, false);
        checkBudget(parent);
        const Level& from = first ? *hybrid_ : levels_[maxLevel()];
        SplitResult split = splitStep(parent, options_, from.sharpness, from.smoothCorners);
        const std::vector<char> creaseRuled = applyCreaseRule(split, parent, from.edgeSharpness, from.sharpness);
        std::vector<double> sharpness = applyCornerRule(split, from.sharpness, creaseRuled);
        if (options_.linearBoundaryCurves) applyLinearBoundaries(split, parent, from.sharpness, from.linearEdges);
        Level next = makeLevel(std::move(split));
        next.sharpness = std::move(sharpness);
        next.smoothCorners = childSmoothCorners(from.smoothCorners, next.origins);
        if (!from.edgeSharpness.empty() || options_.linearBoundaryCurves) {
            next.mesh = std::make_unique<Mesh>(Mesh::fromFaceList(next.faces));
            next.faces = FaceList();
        }
        if (!from.edgeSharpness.empty())
            next.edgeSharpness = childEdgeSharpness(parent, from.edgeSharpness, *next.mesh, next.origins);
        if (options_.linearBoundaryCurves) next.linearEdges = childLinearEdges(*next.mesh, next.origins, from.linearEdges);
        // Without EPs the hybrid step changes nothing and its table is the identity.
        if (first && !isIdentity(hybrid_->fromPrevious)) next.composeWithHybrid = true;
        levels_.push_back(std::move(next));
    }
}

Refiner::Level Refiner::nurssLevel() {
    const Level& from = levels_[0];
    SplitResult split = nurssStep(mesh(0), options_.boundaryInterpolation);
    // Tags: the NURSS step is a split like any other for them (their rules read the crease polygon
    // and the vertex alone), and HNUSS starts from level 1 with what is left.
    const std::vector<char> creaseRuled = applyCreaseRule(split, mesh(0), from.edgeSharpness, from.sharpness);
    std::vector<double> sharpness = applyCornerRule(split, from.sharpness, creaseRuled);
    if (options_.linearBoundaryCurves) applyLinearBoundaries(split, mesh(0), from.sharpness, from.linearEdges);
    Level next = makeLevel(std::move(split));
    next.smoothCorners = childSmoothCorners(from.smoothCorners, next.origins);
    if (options_.linearBoundaryCurves) {
        const Mesh child = Mesh::fromFaceList(next.faces);
        next.linearEdges = childLinearEdges(child, next.origins, from.linearEdges);
    }
    if (from.sharpness.empty() && from.edgeSharpness.empty()) return next;
    Mesh child = Mesh::fromFaceList(next.faces);
    next.faces = FaceList();
    next.edgeSharpness = childEdgeSharpness(mesh(0), from.edgeSharpness, child, next.origins);
    next.sharpness = std::move(sharpness);
    // The hybrid step reads the tags from its mesh, as from a file's (the slit, the checks).
    next.mesh = std::make_unique<Mesh>(std::move(child).withSharpness(next.sharpness, next.edgeSharpness));
    try {
        checkCornerTags(*next.mesh);
        checkCreaseTags(*next.mesh);
    } catch (const Error& e) {
        throw Error(std::string(e.what()) + nurssNumbering());
    }
    return next;
}

std::string Refiner::nurssNumbering() const {
    const Mesh& m = mesh(0);
    return " (at level 1, after the NURSS step of a mesh with non-quad faces: vertices 0-" +
           std::to_string(m.numVertices() - 1) + " are the control's, then one per control edge from " +
           std::to_string(m.numVertices()) + ", then one per face from " +
           std::to_string(m.numVertices() + m.numEdges()) + ")";
}

void Refiner::checkRefinementTo(int level) {
    checkLevelInRange(level);
    if (maxLevel() >= level) return;
    checkRefinable();
    if (maxLevel() == 0 && needsNurssStep(mesh(0))) {
        checkEstimate(mesh(0), 0, level, true);
        return;
    }
    refineHybrid();
    const Mesh& parent = maxLevel() == hybridBaseLevel_ ? *hybrid_->mesh : mesh(maxLevel());
    checkEstimate(parent, maxLevel(), level, false);
}

void Refiner::refineHybrid() {
    if (hybrid_) return;
    checkRefinable();
    if (maxLevel() == 0 && needsNurssStep(mesh(0))) refineTo(1);  // the NURSS level only
    try {
        makeHybrid();
    } catch (const Error& e) {
        // The tags' refusals at level 1 of a mesh with non-quad faces name that level's vertices.
        const Mesh& from = mesh(hybridBaseLevel_);
        if (hybridBaseLevel_ == 0 || (!from.hasSharpEdges() && !from.hasSharpVertices())) throw;
        throw Error(std::string(e.what()) + nurssNumbering());
    }
}

void Refiner::makeHybrid() {
    // Built aside and kept only whole: a refusal (the tags' checks below) leaves no half level.
    HybridResult h = hybridStep(mesh(hybridBaseLevel_), options_);
    auto made = std::make_unique<Level>();
    made->mesh = std::make_unique<Mesh>(std::move(h.mesh));
    made->fromPrevious = std::move(h.table);
    if (h.slit) {  // slit along infinitely sharp creases: the slit mesh's sharpness (crease_slit.h)
        made->sharpness = std::move(h.vertexSharpness);
        made->edgeSharpness = std::move(h.edgeSharpness);
    } else {
        made->sharpness = hybridSharpness(levels_[hybridBaseLevel_].sharpness, h.parents, made->fromPrevious);
        made->edgeSharpness = far::hybridEdgeSharpness(mesh(hybridBaseLevel_), levels_[hybridBaseLevel_].edgeSharpness,
                                                       *made->mesh, h.parents);
    }
    if (options_.linearBoundaryCurves)
        made->linearEdges = hybridLinearEdges(mesh(hybridBaseLevel_), levels_[hybridBaseLevel_].linearEdges, *made->mesh,
                                              h.parents);
    // A smooth corner is never split into wedges (no line reaches a vertex of one face).
    const std::vector<char>& base = levels_[hybridBaseLevel_].smoothCorners;
    made->smoothCorners = std::move(h.smoothCorners);
    if (!base.empty()) {
        made->smoothCorners.resize(h.parents.size(), 0);
        for (size_t w = 0; w < h.parents.size(); ++w) made->smoothCorners[w] |= base[h.parents[w]];
    }
    hybrid_ = std::move(made);
    hybridParents_ = std::move(h.parents);
    firstLevelFallbacks_ = std::move(h.fallbacks);
}

const std::vector<char>& Refiner::smoothCorners(int level) const {
    if (level < 0 || level > maxLevel())
        throw Error("level " + std::to_string(level) + " has not been refined (max " + std::to_string(maxLevel()) + ")");
    return levels_[level].smoothCorners;
}

const std::vector<char>& Refiner::hybridSmoothCorners() const {
    if (!hybrid_) throw Error("the hybrid level has not been made");
    return hybrid_->smoothCorners;
}

const std::vector<double>& Refiner::vertexSharpness(int level) const {
    if (level < 0 || level > maxLevel())
        throw Error("level " + std::to_string(level) + " has not been refined (max " + std::to_string(maxLevel()) + ")");
    return levels_[level].sharpness;
}

const std::vector<double>& Refiner::edgeSharpness(int level) const {
    if (level < 0 || level > maxLevel())
        throw Error("level " + std::to_string(level) + " has not been refined (max " + std::to_string(maxLevel()) + ")");
    return levels_[level].edgeSharpness;
}

const std::vector<double>& Refiner::hybridEdgeSharpness() const {
    if (!hybrid_) throw Error("the hybrid level has not been made");
    return hybrid_->edgeSharpness;
}

const std::vector<double>& Refiner::hybridVertexSharpness() const {
    if (!hybrid_) throw Error("the hybrid level has not been made");
    return hybrid_->sharpness;
}

const Mesh& Refiner::mesh(int level) const {
    if (level < 0 || level > maxLevel())
        throw Error("level " + std::to_string(level) + " has not been refined (max " +
                    std::to_string(maxLevel()) + ")");
    const Level& l = levels_[level];
    if (!l.mesh) {
        l.mesh = std::make_unique<Mesh>(Mesh::fromFaceList(l.faces));
        l.faces = FaceList();  // no longer needed
    }
    return *l.mesh;
}

const std::vector<int>& Refiner::childFaceOffsets(int level) const {
    if (level < 1 || level > maxLevel())
        throw Error("no child faces for level " + std::to_string(level));
    return levels_[level].childFaceOffsets;
}

const StencilTable<double>& Refiner::levelTable(int level) const {
    if (level < 1 || level > maxLevel())
        throw Error("no stencil table for level " + std::to_string(level));
    const Level& l = levels_[level];
    if (l.composeWithHybrid) {
        l.fromPrevious = composeTables(l.fromPrevious, hybrid_->fromPrevious);
        l.composeWithHybrid = false;
    }
    return l.fromPrevious;
}

StencilTable<double> Refiner::factorizedTable(int level) const {
    if (level < 0 || level > maxLevel())
        throw Error("no factorized table for level " + std::to_string(level) + " (refined to level " +
                    std::to_string(maxLevel()) + ")");
    if (level == 0) return identityTable(mesh(0).numVertices());
    StencilTable<double> t = levelTable(1);
    for (int k = 2; k <= level; ++k) {
        // Before allocating: the product's estimated size (and its scratch rows over the control
        // vertices) next to what is held, the previous product included.
        const StencilTable<double>& outer = levelTable(k);
        const int64_t entries = estimateComposedEntries(outer, t);
        const int64_t product = tableBytes(outer.numStencils(), entries, 8) +
                                int64_t(t.numSources) * (8 + 4);
        const int64_t held = memoryBytes() + tableCapacityBytes(t) + std::max<int64_t>(options_.callerHeldBytes, 0);
        if (product > options_.memoryBudgetBytes - std::min(held, options_.memoryBudgetBytes))
            throw Error("the factorized table of level " + std::to_string(level) + " needs an estimated " +
                        formatBytes(product) + " at level " + std::to_string(k) + " (" +
                        std::to_string(entries) + " weights) besides the " + formatBytes(held) +
                        " held, above the memory budget of " + formatBytes(options_.memoryBudgetBytes) +
                        " (" + budgetHint() + ")");
        t = composeTables(outer, t);
    }
    return t;
}

const std::vector<ChildOrigin>& Refiner::origins(int level) const {
    if (level < 1 || level > maxLevel()) throw Error("no origins for level " + std::to_string(level));
    return levels_[level].origins;
}

const Mesh& Refiner::hybridMesh() const {
    if (!hybrid_) throw Error("the hybrid level exists once level 1 has been refined");
    return *hybrid_->mesh;
}

const StencilTable<double>& Refiner::hybridTable() const {
    if (!hybrid_) throw Error("the hybrid level exists once level 1 has been refined");
    return hybrid_->fromPrevious;
}

const std::vector<int>& Refiner::hybridParents() const {
    if (!hybrid_) throw Error("the hybrid level exists once level 1 has been refined");
    return hybridParents_;
}

std::vector<double> refinePoints(const Refiner& refiner, int level, const std::vector<double>& points,
                                 int stride) {
    if (level < 0 || level > refiner.maxLevel())
        throw Error("refinePoints: level " + std::to_string(level) + " has not been refined (max " +
                    std::to_string(refiner.maxLevel()) + ")");
    std::vector<double> p = points;
    for (int k = 1; k <= level; ++k) p = applyTable(refiner.levelTable(k), p, stride);
    return p;
}

}  // namespace hnuss::far
