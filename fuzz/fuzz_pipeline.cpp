// libFuzzer target: the whole pipeline on small meshes: read, validate, refine to level 2,
// factorize, evaluate on the CPU, limit stencils at a few locations (fuzz_targets.h).
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    if (size > hnuss::fuzz::kMaxPipelineInputBytes) return -1;
    hnuss::fuzz::runPipeline(data, size);
    return 0;
}
