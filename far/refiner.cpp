#include "refiner.h"

#include <climits>
#include <string>

#include "error.h"
#include "hybrid_step.h"
#include "nurss_step.h"

namespace hnuss::far {

Refiner::Refiner(Mesh control, RefineOptions options) : options_(options) {
    Level base;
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

void Refiner::refineTo(int level) {
    if (level < 0) throw Error("negative refinement level " + std::to_string(level));
    if (level > kMaxLevel)
        throw Error("refinement level " + std::to_string(level) + " exceeds the maximum " +
                    std::to_string(kMaxLevel));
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
            checkBudget(mesh(0));
            levels_.push_back(makeLevel(nurssStep(mesh(0))));
            continue;
        }
        refineHybrid();
        const bool first = maxLevel() == hybridBaseLevel_;
        const Mesh& parent = first ? *hybrid_->mesh : mesh(maxLevel());
        checkBudget(parent);
        Level next = makeLevel(splitStep(parent, options_));
        // Without EPs the hybrid step changes nothing and its table is the identity.
        if (first && !isIdentity(hybrid_->fromPrevious)) next.composeWithHybrid = true;
        levels_.push_back(std::move(next));
    }
}

void Refiner::refineHybrid() {
    if (hybrid_) return;
    if (maxLevel() == 0 && needsNurssStep(mesh(0))) refineTo(1);  // the NURSS level only
    hybridBaseLevel_ = maxLevel();
    HybridResult h = hybridStep(mesh(maxLevel()), options_);
    hybrid_ = std::make_unique<Level>();
    hybrid_->mesh = std::make_unique<Mesh>(std::move(h.mesh));
    hybrid_->fromPrevious = std::move(h.table);
    hybridParents_ = std::move(h.parents);
    firstLevelFallbacks_ = std::move(h.fallbacks);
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
    if (level == 0) return identityTable(mesh(0).numVertices());
    StencilTable<double> t = levelTable(1);
    for (int k = 2; k <= level; ++k) t = composeTables(levelTable(k), t);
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
    std::vector<double> p = points;
    for (int k = 1; k <= level; ++k) p = applyTable(refiner.levelTable(k), p, stride);
    return p;
}

}  // namespace hnuss::far
