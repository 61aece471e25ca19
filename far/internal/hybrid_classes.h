#pragma once
// The first level's view of the control mesh (hybrid_step.h), made once: the virtual edges (the
// parametric lines traced from every EP), the virtual slots around each vertex, and the class of
// each vertex, which picks its rule (hybrid_rules.h). A new class of vertex is a value here, a
// line in classifyVertex and a rule function.
#include <string>
#include <vector>

#include "../mesh.h"
#include "../refine_options.h"

namespace hnuss::far {

enum class HybridVertexClass : unsigned char {
    Unchanged,       // on no virtual line: one copy of itself
    Extraordinary,   // interior valence != 4: n wedges by the first-level rule (Sections 3, 4.2)
    BoundaryLineEnd, // a virtual line ends at this boundary vertex: two copies along the boundary
    OnLine,          // one virtual line passes through: two copies moved across it
    Crossing,        // two virtual lines cross: four copies (a zero quad)
    BoundaryExtraordinary,  // boundary vertex of k >= 3 faces: k wedges around a zero k-gon on the
                            // boundary (docs/math.md §8)
};
constexpr int kHybridVertexClasses = 6;

// A boundary vertex with three faces or more (boundary valence > 3).
bool isBoundaryExtraordinary(const Mesh& m, int v);

struct HybridLevel {
    const Mesh& mesh;
    const RefineOptions& options;
    std::vector<char> virtualEdge;               // per edge: on a parametric line from an EP
    std::vector<std::vector<int>> virtualSlots;  // per vertex: slots k whose edge is virtual
    std::vector<HybridVertexClass> vertices;
    std::vector<const FirstLevelBlend*> blendOf;  // per vertex: options.firstLevelBlends entry
};

// Checks what the first level needs (all faces quads, positive spoke intervals at EPs, interior
// and boundary, blends only at interior EPs and in [0, 1]) and classifies every vertex. Throws Error
// naming the face or vertex.
HybridLevel classifyForHybrid(const Mesh& control, const RefineOptions& options);

}  // namespace hnuss::far
