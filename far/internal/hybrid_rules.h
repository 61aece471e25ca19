#pragma once
// The first level's rules (hybrid_step.h), one function per HybridVertexClass. A rule adds and
// finishes one row per wedge of its vertex, in wedge order (hybrid_step.cpp numbers the wedges);
// the EP rule records where it fell back to Section 3 or was blended (the fold guard).
#include <vector>

#include "../first_level_fallback.h"
#include "hybrid_classes.h"
#include "stencil_builder.h"

namespace hnuss::far {

using HybridVertexRule = void (*)(const HybridLevel& level, int v, StencilBuilder& rows,
                                  std::vector<FirstLevelFallback>& fallbacks);

struct HybridVertexRuleEntry {
    HybridVertexClass forClass;
    const char* name;  // for messages and docs/architecture.md
    HybridVertexRule rule;
};

// The rule of a vertex class (a lookup in a table indexed by HybridVertexClass).
const HybridVertexRuleEntry& hybridVertexRule(HybridVertexClass c);

}  // namespace hnuss::far
