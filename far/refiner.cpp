#include "refiner.h"

#include <string>

#include "error.h"
#include "hybrid_step.h"
#include "nurss_step.h"

namespace hnuss::far {

Refiner::Refiner(Mesh control, RefineOptions options) : options_(options) {
    levels_.push_back(Level{std::move(control), identityTable(0), {}});
    levels_[0].fromPrevious = identityTable(levels_[0].mesh.numVertices());
}

void Refiner::refineTo(int level) {
    if (level < 0) throw Error("negative refinement level " + std::to_string(level));
    if (level > kMaxLevel)
        throw Error("refinement level " + std::to_string(level) + " exceeds the maximum " +
                    std::to_string(kMaxLevel));
    while (maxLevel() < level) {
        if (maxLevel() == 0 && needsNurssStep(levels_[0].mesh)) {
            // Non-quad faces: level 1 is one NURSS step, HNUSS starts from its all-quad mesh.
            SplitResult s = nurssStep(levels_[0].mesh);
            levels_.push_back(Level{std::move(s.mesh), std::move(s.table), std::move(s.origins)});
            continue;
        }
        const bool first = !hybrid_;
        if (first) {
            hybridBaseLevel_ = maxLevel();
            HybridResult h = hybridStep(levels_.back().mesh, options_);
            hybrid_ = std::make_unique<Level>(Level{std::move(h.mesh), std::move(h.table), {}});
            hybridParents_ = std::move(h.parents);
        }
        const Mesh& parent = first ? hybrid_->mesh : levels_.back().mesh;
        SplitResult s = splitStep(parent, options_);
        StencilTable<double> table =
            first ? composeTables(s.table, hybrid_->fromPrevious) : std::move(s.table);
        levels_.push_back(Level{std::move(s.mesh), std::move(table), std::move(s.origins)});
    }
}

const Mesh& Refiner::mesh(int level) const {
    if (level < 0 || level > maxLevel())
        throw Error("level " + std::to_string(level) + " has not been refined (max " +
                    std::to_string(maxLevel()) + ")");
    return levels_[level].mesh;
}

const StencilTable<double>& Refiner::levelTable(int level) const {
    if (level < 1 || level > maxLevel())
        throw Error("no stencil table for level " + std::to_string(level));
    return levels_[level].fromPrevious;
}

StencilTable<double> Refiner::factorizedTable(int level) const {
    if (level == 0) return identityTable(levels_[0].mesh.numVertices());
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
    return hybrid_->mesh;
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
