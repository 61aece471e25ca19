#pragma once
// Where a vertex's data sits in an interleaved buffer: element i of vertex v is at
// offset + v * stride + i, i < length. Keeps data layout out of the kernels (as OpenSubdiv's).
#include <cstdint>

namespace hnuss::osd {

struct BufferDescriptor {
    int64_t offset = 0;
    int length = 0;
    int stride = 0;

    BufferDescriptor() = default;
    BufferDescriptor(int64_t o, int l, int s) : offset(o), length(l), stride(s) {}
    bool isValid() const { return offset >= 0 && length > 0 && stride >= length; }
};

}  // namespace hnuss::osd
