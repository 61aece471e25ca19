#pragma once
// The split step's rules (split_step.h), one function per class of split_classes.h. Each adds the
// sources of one new vertex to `rows` (the caller finishes the row). A new class of vertex is a
// VertexClass, a function here and its row in the table vertexRule() reads.
#include "split_classes.h"
#include "stencil_builder.h"

namespace hnuss::far {

using SplitVertexRule = void (*)(const SplitLevel& level, int v, StencilBuilder& rows);

struct SplitVertexRuleEntry {
    VertexClass forClass;
    const char* name;  // for messages and docs/architecture.md
    SplitVertexRule rule;
};

// The rule of a vertex class (a lookup in a table indexed by VertexClass).
const SplitVertexRuleEntry& vertexRule(VertexClass c);

// Edge point of a nonzero edge: the 1D edge rule along it, times the vertex rule across it
// inside (Eq 2); on the boundary the edge rule alone.
void edgePointRule(const SplitLevel& level, int e, StencilBuilder& rows);

// Face point of a 4-split quad: the tensor product of two edge rules (Eq 1).
void facePointRule(const SplitLevel& level, int f, StencilBuilder& rows);

}  // namespace hnuss::far
