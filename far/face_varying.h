#pragma once
// Face-varying channels (texture coordinates with seams; TopologyDescriptor::faceVarying):
// refined and evaluated on their own topology (docs/scheme.md "Face-varying data"). The channel's
// mesh has the control mesh's faces, a vertex per control vertex and sector between seams
// (internal/channel_topology.h), the control mesh's knot intervals and tags; seams are its
// boundaries. RefineOptions::faceVarying picks the rule with OpenSubdiv's meaning: LinearAll
// (OpenSubdiv's default) is bilinear on every face; the others are this scheme on the channel's
// mesh, with what OpenSubdiv holds for each held (channel_topology.h); LinearBoundaries also makes
// every boundary of a chart the polyline of its values (internal/linear_boundary.h).
//
// Levels match the control mesh's Refiner: level k's first faces (the descendants of the control
// faces, in the same order) are the same faces in both, corner for corner; the faces without
// area that the first level adds (zero polygons, strips) follow the channel's own topology.
// Tables are over the caller's values (FaceVaryingChannel::numValues, any width).
#include <memory>
#include <string>
#include <vector>

#include "limit_stencil_table.h"
#include "mesh.h"
#include "refine_options.h"
#include "refiner.h"
#include "stencil_table.h"
#include "topology_descriptor.h"

namespace hnuss::far {

class Error;
struct LimitOptions;
class LimitStencilFactory;
struct ChannelTopology;

class FaceVaryingRefiner {
public:
    // Validates the channel against the mesh (Error naming the channel and face corner) and the
    // option (Error naming an option that has no rule yet).
    FaceVaryingRefiner(const Mesh& control, const FaceVaryingChannel& channel, RefineOptions options = {});
    ~FaceVaryingRefiner();
    FaceVaryingRefiner(const FaceVaryingRefiner&) = delete;
    FaceVaryingRefiner& operator=(const FaceVaryingRefiner&) = delete;

    const std::string& name() const { return name_; }
    int numValues() const { return numValues_; }
    // Control edges across which the values differ at an end (the channel's seams), and the
    // channel's vertices at level 0 (one per control vertex and sector between seams).
    int numSeamEdges() const;
    const std::vector<char>& seamEdges() const;
    int numChannelVertices() const;

    void refineTo(int level);
    int maxLevel() const { return refiner_->maxLevel(); }
    // The channel's topology at `level` (level 0: its mesh; faces as the control mesh's Refiner's).
    const Mesh& mesh(int level) const { return refiner_->mesh(level); }
    // Level `level`'s channel values from the caller's: rows per channel vertex of the level.
    StencilTable<double> factorizedTable(int level) const;
    // Level `level` from level `level - 1` (level 0: from the caller's values).
    StencilTable<double> levelTable(int level) const;

    // The channel's limit (value, du, dv; second derivatives on request) at locations of the
    // control mesh (LimitLocation: the same faces and (u, v) as LimitStencilFactory's), over the
    // caller's values. Throws Error for a bad location, naming its index. The first call builds
    // the channel's limit factory; later ones reuse it (call in batches freely).
    LimitStencilTable<double> limitStencils(const std::vector<LimitLocation>& locations, bool secondDerivatives = false);

private:
    std::string name_;
    int numValues_ = 0;
    RefineOptions options_;
    std::unique_ptr<ChannelTopology> topology_;
    std::unique_ptr<Refiner> refiner_;
    std::unique_ptr<LimitStencilFactory> limitFactory_;  // made on first use, then reused
    // Bilinear (LinearAll) level tables, over the previous level's channel vertices.
    mutable std::vector<StencilTable<double>> bilinear_;
    const StencilTable<double>& bilinearTable(int level) const;
    StencilTable<double> fromValues() const;  // channel vertices of level 0 from the caller's values
    std::string inChannel(const Error& e) const;
};

// For every face corner of `meshRefiner`'s level `level` (in face order, as Mesh::faceOffset),
// the channel vertex of `channel`'s level `level` it carries: the descendants of the control faces
// corner for corner; a face without area that the first level added (zero polygon, strip) takes
// at each corner the value of a face with area beside it across an edge at that corner, else of
// any face with area at that vertex. Both must be refined to `level` from the same control mesh.
std::vector<int> channelCorners(const Refiner& meshRefiner, const FaceVaryingRefiner& channel, int level);

// The channel's values at every vertex of `level` (width values each) from the caller's.
std::vector<double> refineChannel(const FaceVaryingRefiner& channel, int level, const std::vector<double>& values,
                                  int width);

}  // namespace hnuss::far
