#pragma once
// What Refiner::firstLevelFallbacks() reports about an EP whose first-level rule is not the one
// selected in RefineOptions.
#include <string>

namespace hnuss::far {

// An EP at which the selected rule could not be applied and the Section 3 rule was used instead
// (weight 0), or where the fold guard blended it with Section 3's (weight of the selected rule in
// (0, 1); weight 0 there too when only Section 3 unfolds it).
struct FirstLevelFallback {
    int vertex;          // in the mesh the hybrid step was applied to
    std::string reason;  // from section42Applicable, or FirstLevelBlend::reason
    double weight = 0;   // of the selected rule
    bool foldGuard = false;  // made by the fold guard (fold_guard.h), not by applicability
};

}  // namespace hnuss::far
