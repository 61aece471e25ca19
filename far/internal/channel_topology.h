#pragma once
// A face-varying channel's own mesh (docs/scheme.md "Face-varying data"): the faces of the control
// mesh with each corner on a channel vertex, one per vertex and sector of its faces between seams
// (where the two faces at an edge carry different values at the vertex). Seams are therefore the
// channel mesh's boundaries, and a value index used at two vertices, or in two sectors of one
// vertex, is a separate channel vertex at each (as in OpenSubdiv, a value belongs to a vertex).
// The channel mesh has the control mesh's knot intervals on the same edges and its corner and
// crease tags on the channel vertices and edges that lie on tagged ones.
#include <vector>

#include "../mesh.h"
#include "../topology_descriptor.h"

namespace hnuss::far {

struct ChannelTopology {
    Mesh mesh;                   // the channel's faces, in the control mesh's face order
    std::vector<int> valueOf;    // per channel vertex: the caller's value index
    std::vector<int> vertexOf;   // per channel vertex: the control vertex it lies on
    std::vector<char> seamEdge;  // per control edge: the values differ across it at an end
    int numSeamEdges = 0;
};

// Which channel vertices are infinitely sharp (sharpness 10: held at every level), as OpenSubdiv
// sharpens a channel's values (Vtr::FVarLevel) for the option at hand; docs/scheme.md
// "Face-varying data". Always: a control vertex's corner tag, and a value index that two runs of
// one vertex share (a disjoint run).
struct ChannelSharpening {
    bool tags = true;          // false: none of these, and none of the control mesh's tags either
    bool meshCorners = false;  // the control mesh's corners of one face (edge-and-corner interpolates them)
    bool junctions = false;    // every channel vertex of a vertex with 3 runs or more (corners-plus1, plus2)
    bool cornerPairs = false;  // both runs of a vertex with 2 where one is a corner of one face (plus2)
    bool darts = false;        // an inside vertex with one run where a seam ends (plus2)
    bool boundary = false;     // every channel vertex on the channel mesh's boundary (boundaries)
};

// Throws Error naming the channel and the face corner for a wrong count or an index out of range.
ChannelTopology buildChannelTopology(const Mesh& control, const FaceVaryingChannel& channel,
                                     const ChannelSharpening& sharpening);

}  // namespace hnuss::far
