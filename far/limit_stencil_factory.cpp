// The limit factory's public face (limit_stencil_factory.h): checks on the locations, the size
// estimate before allocating, and the assembly of rows into a LimitStencilTable. The work per
// location is in internal/limit_factory_impl.cpp and internal/limit_ep_schemes.cpp.
#include "limit_stencil_factory.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cmath>
#include <string>
#include <vector>

#include "error.h"
#include "internal/limit_factory_impl.h"
#include "internal/memory_estimate.h"
#include "internal/patch_basis.h"
#include "limit_holes.h"

namespace hnuss::far {

using namespace limit;

LimitStencilFactory::LimitStencilFactory(const Mesh& control, RefineOptions options, bool localRefinement)
    : impl_(std::make_unique<Impl>(control, options, localRefinement)) {}

LimitStencilFactory::~LimitStencilFactory() = default;

int LimitStencilFactory::numFaces() const { return static_cast<int>(impl_->locationBaseFace.size()); }

const Refiner& LimitStencilFactory::refiner() const { return impl_->refiner; }

bool LimitStencilFactory::usesLocalRefinement() const { return impl_->local != nullptr; }

LimitStencilTable<double> LimitStencilFactory::create(const std::vector<LimitLocation>& locations,
                                                      const LimitOptions& options) {
    return createAs<double>(locations, options);
}

template <class Real>
LimitStencilTable<Real> LimitStencilFactory::createAs(const std::vector<LimitLocation>& locations,
                                                      const LimitOptions& options) {
    if (options.sourceLevel < 0 || options.sourceLevel > Refiner::kMaxLevel)
        throw Error("source level " + std::to_string(options.sourceLevel) + " out of range");
    for (size_t i = 0; i < locations.size(); ++i) {
        const LimitLocation& l = locations[i];
        if (l.face < 0 || l.face >= numFaces())
            throw Error("location " + std::to_string(i) + ": face " + std::to_string(l.face) +
                        " out of range (" + std::to_string(numFaces()) + " faces)");
        if (!(l.u >= 0.0 && l.u <= 1.0) || !(l.v >= 0.0 && l.v <= 1.0))
            throw Error("location " + std::to_string(i) + ": (u, v) = (" + std::to_string(l.u) + ", " +
                        std::to_string(l.v) + ") is not in [0, 1]^2");
        const int control = impl_->locationControlFace[l.face];
        const bool zeroArea = !impl_->zeroArea.empty() && impl_->zeroArea[control];
        if (zeroArea || (impl_->maskHoles && impl_->controlHoles[control]))
            throw Error("location " + std::to_string(i) + " is not on the limit surface: " + holeReason(l.face));
    }
    // Before allocating: 16 sources per location (a regular patch; near EPs more), each with its
    // index and one weight per quantity. Row indices are int.
    if (locations.size() > static_cast<size_t>(INT32_MAX))
        throw Error(std::to_string(locations.size()) + " limit locations, more than 2^31-1 stencils");
    {
        const int64_t n = static_cast<int64_t>(locations.size());
        const int64_t bytes =
            tableBytes(n, 16 * n, static_cast<int>(sizeof(Real)), options.secondDerivatives ? 6 : 3);
        const int64_t budget = impl_->refiner.options().memoryBudgetBytes;
        if (bytes > budget)
            throw Error("limit stencils at " + std::to_string(n) + " locations need an estimated " +
                        formatBytes(bytes) + ", above the memory budget of " + formatBytes(budget) +
                        " (RefineOptions::memoryBudgetBytes, hnuss --memory-budget GIB)");
    }
    impl_->refiner.refineTo(options.sourceLevel);
    // Locations on irregular faces go to the submesh factory first (one call for all of them);
    // their rows are copied in order below with the sources mapped back.
    const bool useLocal = impl_->local && options.sourceLevel == 0;
    LimitStencilTable<double> delegatedRows;
    if (useLocal) {
        std::vector<LimitLocation> onSubmesh;
        for (const LimitLocation& l : locations)
            if (impl_->delegated[l.face]) onSubmesh.push_back({impl_->localFace[l.face], l.u, l.v});
        if (!onSubmesh.empty()) delegatedRows = impl_->local->create(onSubmesh, options);
    } else {
        impl_->ensureSchemes(options.sourceLevel);
    }
    size_t nextDelegated = 0;
    LimitStencilTable<Real> t;
    t.numSources = impl_->refiner.mesh(options.sourceLevel).numVertices();
    const bool second = options.secondDerivatives;
    RowAccumulator row(t.numSources, second ? kQuantities : 3);
    const int used = row.quantities;
    t.sizes.reserve(locations.size());
    t.offsets.reserve(locations.size());
    // At most 16 sources per location of a regular patch, and the delegated rows exactly:
    // reserving avoids growing ~0.5 GB of output by doubling for a million locations (perf:
    // copies and page faults were half the time).
    size_t delegatedCount = 0;
    if (useLocal)
        for (const LimitLocation& l : locations) delegatedCount += impl_->delegated[l.face];
    const size_t expected = (locations.size() - delegatedCount) * 16 + delegatedRows.indices.size();
    t.indices.reserve(expected);
    t.weights.reserve(expected);
    t.duWeights.reserve(expected);
    t.dvWeights.reserve(expected);
    if (second) {
        t.duuWeights.reserve(expected);
        t.duvWeights.reserve(expected);
        t.dvvWeights.reserve(expected);
    }
    const bool directPossible = options.sourceLevel == impl_->base;
    for (const LimitLocation& l : locations) {
        t.offsets.push_back(static_cast<int64_t>(t.indices.size()));
        int size = 0;
        if (useLocal && impl_->delegated[l.face]) {
            const LimitStencilTable<double>& d = delegatedRows;
            const size_t r = nextDelegated++;
            for (int64_t e = d.offsets[r]; e < d.offsets[r] + d.sizes[r]; ++e) {
                t.indices.push_back(impl_->localControlVertex[d.indices[e]]);
                t.weights.push_back(static_cast<Real>(d.weights[e]));
                t.duWeights.push_back(static_cast<Real>(d.duWeights[e]));
                t.dvWeights.push_back(static_cast<Real>(d.dvWeights[e]));
                if (second) {
                    t.duuWeights.push_back(static_cast<Real>(d.duuWeights[e]));
                    t.duvWeights.push_back(static_cast<Real>(d.duvWeights[e]));
                    t.dvvWeights.push_back(static_cast<Real>(d.dvvWeights[e]));
                }
            }
            t.sizes.push_back(d.sizes[r]);
            continue;
        }
        const int baseFace = impl_->locationBaseFace[l.face];
        if (directPossible && baseFace >= 0 && impl_->directPatch(baseFace).state > 0) {
            // The tensor-product basis of the 16 points is the stencil (basis functions that
            // vanish at knots are dropped, as below).
            const Impl::DirectPatch& p = impl_->directPatch(baseFace);
            const CubicBasis bu = cubicBasis(p.intervalsU, l.u, second),
                             bv = cubicBasis(p.intervalsV, l.v, second);
            for (int b = 0; b < 4; ++b)
                for (int a = 0; a < 4; ++a) {
                    const double w = bu.value[a] * bv.value[b], du = bu.d1[a] * bv.value[b],
                                 dv = bu.value[a] * bv.d1[b];
                    const double duu = second ? bu.d2[a] * bv.value[b] : 0.0,
                                 duv = second ? bu.d1[a] * bv.d1[b] : 0.0,
                                 dvv = second ? bu.value[a] * bv.d2[b] : 0.0;
                    if (w == 0.0 && du == 0.0 && dv == 0.0 && duu == 0.0 && duv == 0.0 && dvv == 0.0)
                        continue;
                    ++size;
                    t.indices.push_back(p.vertex[b * 4 + a]);
                    t.weights.push_back(static_cast<Real>(w));
                    t.duWeights.push_back(static_cast<Real>(du));
                    t.dvWeights.push_back(static_cast<Real>(dv));
                    if (second) {
                        t.duuWeights.push_back(static_cast<Real>(duu));
                        t.duvWeights.push_back(static_cast<Real>(duv));
                        t.dvvWeights.push_back(static_cast<Real>(dvv));
                    }
                }
            t.sizes.push_back(size);
            continue;
        }
        impl_->evaluate(l.face, l.u, l.v, options.sourceLevel, row);
        for (size_t i = 0; i < row.touched.size(); ++i) {
            const double* w = &row.acc[i * used];
            bool any = false;  // basis functions vanish at knots: drop sources with no weight
            for (int k = 0; k < used; ++k) any |= w[k] != 0.0;
            if (!any) continue;
            ++size;
            t.indices.push_back(row.touched[i]);
            t.weights.push_back(static_cast<Real>(w[kPos]));
            t.duWeights.push_back(static_cast<Real>(w[kDu]));
            t.dvWeights.push_back(static_cast<Real>(w[kDv]));
            if (second) {
                t.duuWeights.push_back(static_cast<Real>(w[kDuu]));
                t.duvWeights.push_back(static_cast<Real>(w[kDuv]));
                t.dvvWeights.push_back(static_cast<Real>(w[kDvv]));
            }
        }
        t.sizes.push_back(size);
        row.clear();
    }
    return t;
}
template LimitStencilTable<float> LimitStencilFactory::createAs<float>(const std::vector<LimitLocation>&,
                                                                      const LimitOptions&);
template LimitStencilTable<double> LimitStencilFactory::createAs<double>(const std::vector<LimitLocation>&,
                                                                        const LimitOptions&);

LimitStencilTable<double> LimitStencilFactory::createForVertices(int level, const LimitOptions& options) {
    impl_->refiner.refineTo(std::max(level, 1));
    const Refiner& r = impl_->refiner;
    const Mesh& m = r.mesh(level);
    const int base = impl_->base;
    std::vector<LimitLocation> locations(m.numVertices());
    static const double cornerUV[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    // Parent faces per level, for walking a face up to the evaluation domain.
    auto parentsOf = [&](int l) {
        const auto& off = r.childFaceOffsets(l);
        std::vector<int> parent(off.back());
        for (int f = 0; f + 1 < static_cast<int>(off.size()); ++f)
            for (int k = off[f]; k < off[f + 1]; ++k) parent[k] = f;
        return parent;
    };
    std::vector<std::vector<int>> parent(level + 1);
    for (int l = base + 1; l <= level; ++l) parent[l] = parentsOf(l);
    const Mesh& base0 = r.mesh(0);
    const std::vector<int> parentOfLevel1 = base == 1 ? parentsOf(1) : std::vector<int>();
    std::vector<int> locationOfBaseFace(base == 1 ? r.mesh(1).numFaces() : 0, -1);
    for (int i = 0; i < numFaces(); ++i)
        if (impl_->locationBaseFace[i] >= 0 && base == 1) locationOfBaseFace[impl_->locationBaseFace[i]] = i;
    for (int vtx = 0; vtx < m.numVertices(); ++vtx) {
        bool found = false;
        if (level < base) {  // control vertex of a mesh with non-quad faces
            for (int s = 0; s < m.vertexFaceCount(vtx) && !found; ++s) {
                const int f = m.vertexFace(vtx, s);
                int corner = 0;
                while (m.faceVertex(f, corner) != vtx) ++corner;
                if (m.faceSize(f) == 4) {
                    locations[vtx] = {impl_->quadOfControl[f], cornerUV[corner][0], cornerUV[corner][1]};
                } else {  // child `corner` of the NURSS split has this vertex at its (0, 0)
                    locations[vtx] = {locationOfBaseFace[r.childFaceOffsets(1)[f] + corner], 0.0, 0.0};
                }
                found = true;
            }
            continue;
        }
        for (int s = 0; s < m.vertexFaceCount(vtx) && !found; ++s) {
            int f = m.vertexFace(vtx, s);
            if (m.faceSize(f) != 4) continue;
            int corner = 0;
            while (m.faceVertex(f, corner) != vtx) ++corner;
            double u = cornerUV[corner][0], v = cornerUV[corner][1];
            int l = level;
            bool ok = true;
            while (l > base) {
                const int p = parent[l][f];
                const Mesh& pm = l == base + 1 ? r.hybridMesh() : r.mesh(l - 1);
                const auto& off = r.childFaceOffsets(l);
                const int count = off[p + 1] - off[p];
                const int kind = (count == 2 && pm.edgeInterval(pm.faceEdge(p, 0)) == 0.0) ? 1 : 0;
                outOfChild(count, kind, f - off[p], u, v);
                f = p;
                --l;
                if (l == base && f >= r.mesh(base).numFaces()) ok = false;  // strip or zero face
                if (!ok) break;
            }
            if (!ok) continue;
            // f is now a face of level `base`.
            int loc = -1;
            if (base == 0) {
                loc = f;
            } else {
                const int cp = parentOfLevel1[f];
                if (base0.faceSize(cp) == 4) {
                    outOfChild(4, 0, f - r.childFaceOffsets(1)[cp], u, v);
                    loc = impl_->quadOfControl[cp];
                } else {
                    loc = locationOfBaseFace[f];
                }
            }
            if (!impl_->zeroArea.empty() && impl_->zeroArea[loc]) continue;  // another face has the vertex
            locations[vtx] = {loc, std::clamp(u, 0.0, 1.0), std::clamp(v, 0.0, 1.0)};
            found = true;
        }
        if (!found) throw Error("vertex " + std::to_string(vtx) + " of level " + std::to_string(level) +
                                " lies on no face of the evaluation domain");
    }
    // Vertices on holes too: the rules define the surface there, the mask is for locations asked.
    impl_->maskHoles = false;
    try {
        LimitStencilTable<double> t = create(locations, options);
        impl_->maskHoles = true;
        return t;
    } catch (...) {
        impl_->maskHoles = true;
        throw;
    }
}

std::string LimitStencilFactory::holeReason(int face) const {
    if (!isHole(face)) return "";
    const int control = impl_->locationControlFace[face];
    if (!impl_->zeroArea.empty() && impl_->zeroArea[control])
        return "face " + std::to_string(face) +
               " has no area (a zero polygon, strip or zero quad of a refined level): evaluate the quads beside it, "
               "which meet along it";
    return far::holeReason(impl_->refiner.mesh(0), impl_->refiner.options().boundaryInterpolation, control) +
           (face != control ? " (location face " + std::to_string(face) + ")" : "");
}

bool LimitStencilFactory::isHole(int face) const {
    if (face < 0 || face >= numFaces())
        throw Error("face " + std::to_string(face) + " out of range (" + std::to_string(numFaces()) + " faces)");
    const int control = impl_->locationControlFace[face];
    return impl_->controlHoles[control] != 0 || (!impl_->zeroArea.empty() && impl_->zeroArea[control]);
}

}  // namespace hnuss::far
