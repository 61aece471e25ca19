#pragma once
// A submesh around some faces of a control mesh, for refining only where it is needed (limit
// evaluation near EPs). The chosen faces are grown by whole vertex rings, then closed so that the
// submesh's new boundary passes through regular vertices only: every vertex of the cut keeps at
// most two adjacent faces of its four (boundary valence 2 or 3), EPs are always inside. Knot
// intervals are copied edge by edge, so no strip propagation reaches across the cut.
#include <optional>
#include <vector>

#include "../mesh.h"

namespace hnuss::far {

struct LocalSubmesh {
    Mesh mesh;
    std::vector<int> controlVertex;  // submesh vertex -> control vertex
    std::vector<int> localFace;      // control face -> submesh face, -1 outside
};

// The submesh of the faces flagged in `seed` grown by `rings` rings; nullopt if it would hold
// more than maxFraction of the mesh's faces (refining everything is then as cheap).
std::optional<LocalSubmesh> makeLocalSubmesh(const Mesh& m, const std::vector<char>& seed, int rings,
                                             double maxFraction);

}  // namespace hnuss::far
