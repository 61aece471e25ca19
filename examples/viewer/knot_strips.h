#pragma once
// Knot-interval strips of a control mesh: the edges that must carry one interval because they are
// opposite edges of quads (docs/conventions.md §1). The viewer scales one strip's interval at a
// time, so it needs the strips themselves, not only the per-edge values far::Mesh keeps.
#include <vector>

#include "far/mesh.h"
#include "far/topology_descriptor.h"

namespace hnuss::viewer {

struct KnotStrips {
    std::vector<int> stripOfEdge;             // per mesh edge
    std::vector<std::vector<int>> edges;      // per strip, in edge order
    std::vector<double> intervals;            // per strip, as the mesh was built
    int size() const { return static_cast<int>(edges.size()); }
};

// Strips numbered by their first edge; an edge of non-quad faces only is a strip of its own.
KnotStrips findKnotStrips(const far::Mesh& mesh);

// `topology` with its interval tags replaced by one tag per strip (on the strip's first edge).
far::TopologyDescriptor withStripIntervals(const far::TopologyDescriptor& topology,
                                           const far::Mesh& mesh, const KnotStrips& strips,
                                           const std::vector<double>& intervals);

}  // namespace hnuss::viewer
