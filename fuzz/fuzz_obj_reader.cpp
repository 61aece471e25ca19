// libFuzzer target: the OBJ + tag reader (far::parseObj from memory) and the writeObj round trip
// of what it accepts (fuzz_targets.h). Build with -DHNUSS_FUZZ=ON and clang; run it as
// .ci/run does: build-fuzz/fuzz/fuzz_obj_reader -dict=fuzz/obj.dict CORPUS examples/data ...
#include <cstddef>
#include <cstdint>

#include "fuzz_targets.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    // -1: not worth keeping in the corpus (skipped as too large).
    if (size > hnuss::fuzz::kMaxReaderInputBytes) return -1;
    hnuss::fuzz::runObjReader(data, size);
    return 0;
}
