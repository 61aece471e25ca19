#pragma once
// The checks every evaluator makes before it evaluates (serial, OpenMP, OpenCL, Vulkan: one
// implementation, so the backends cannot drift apart): the stencil range, each buffer's
// descriptor and size (in 64-bit arithmetic that cannot overflow), equal vertex lengths, and that
// no output shares memory with the source or with another output (an evaluation that reads what
// it writes returns wrong values). Every error is one far::Error line starting with the
// evaluator's name.
#include <cstdint>
#include <vector>

#include <string>

#include "../../far/error.h"
#include "../../far/stencil_table.h"
#include "../buffer_descriptor.h"

namespace hnuss::osd::checks {

// One buffer as a call reads or writes it. `memory` identifies the memory: for host buffers the
// address of the pointer the caller passed (`host` true; element e is at memory + e *
// elementBytes, so two pointers into one allocation compare), for device buffers the buffer's
// handle (elements of two accesses overlap only within one handle).
struct Access {
    const char* name = "";  // "source", "destination", "du", ...
    uintptr_t memory = 0;
    bool host = true;
    int elementBytes = 0;
    int64_t count = 0;  // elements the buffer holds
    BufferDescriptor desc;
    int64_t firstVertex = 0, vertices = 0;  // the vertices the call touches: [first, first + vertices)
    bool present = true;                    // false: an optional output that was not passed
};

// Host access to `vertices` vertices from `first` of the buffer `ptr` (count elements).
template <class Real>
Access hostAccess(const char* name, const Real* ptr, int64_t count, const BufferDescriptor& desc, int64_t first,
                  int64_t vertices) {
    Access a;
    a.name = name;
    a.memory = reinterpret_cast<uintptr_t>(ptr);
    a.host = true;
    a.elementBytes = static_cast<int>(sizeof(Real));
    a.count = count;
    a.desc = desc;
    a.firstVertex = first;
    a.vertices = vertices;
    a.present = ptr != nullptr;
    return a;
}

// Device access to a buffer identified by `handle` (a cl_mem, a VkBuffer), `count` elements of
// elementBytes each; absent (an optional output not passed) when present is false.
inline Access deviceAccess(const char* name, uintptr_t handle, int elementBytes, int64_t count,
                           const BufferDescriptor& desc, int64_t first, int64_t vertices, bool present = true) {
    Access a;
    a.name = name;
    a.memory = handle;
    a.host = false;
    a.elementBytes = elementBytes;
    a.count = count;
    a.desc = desc;
    a.firstVertex = first;
    a.vertices = vertices;
    a.present = present;
    return a;
}

// Resolves end == -1 to numStencils and checks 0 <= start <= end <= numStencils.
int checkRange(const char* who, int start, int end, int numStencils);

// The descriptor is valid (offset >= 0, length > 0, stride >= length), the size is not negative,
// the buffer holds every vertex up to firstVertex + vertices past the offset, and a host buffer is
// not null. `neededVertices` is how many vertices from 0 the buffer must hold (the table's sources,
// or its stencils for an output).
void checkBuffer(const char* who, const Access& a, int64_t neededVertices);

// a's vertex length equals the source's.
void checkLength(const char* who, const Access& a, const Access& source);

// No output overlaps the source or another output (element by element for equal strides, by
// whole ranges otherwise). Absent outputs are skipped.
void checkNoOverlap(const char* who, const Access& source, const std::vector<Access>& outputs);

// The element range [first, last) an access spans (first vertex's first element to the last
// vertex's last), for messages.
struct ElementSpan {
    int64_t first = 0, last = 0;
};
ElementSpan spanOf(const Access& a);

// A table a device backend uploads: its arrays agree, every row lies within its entries, every
// entry reads one of its sources, and derivative weights (limit tables; null when absent) are
// parallel to the weights. Checked once there, so that the kernels read indices unchecked.
template <class Real>
void checkTable(const std::string& who, const far::StencilTable<Real>& t, const std::vector<Real>* duWeights,
                const std::vector<Real>* dvWeights) {
    if (t.offsets.size() != t.sizes.size() || t.indices.size() != t.weights.size() || t.numSources < 0)
        throw far::Error(who + ": malformed stencil table");
    for (const auto* w : {duWeights, dvWeights})
        if (w && w->size() != t.weights.size())
            throw far::Error(who + ": the table has " + std::to_string(w->size()) + " " +
                             (w == duWeights ? "du" : "dv") + " weights for " + std::to_string(t.weights.size()) +
                             " position weights");
    const int64_t nw = t.numWeights();
    for (int r = 0; r < t.numStencils(); ++r) {
        if (t.sizes[r] < 0 || t.offsets[r] < 0 || t.offsets[r] > nw - t.sizes[r])
            throw far::Error(who + ": stencil " + std::to_string(r) + " lies outside the table's " +
                             std::to_string(nw) + " weights");
        for (int64_t k = t.offsets[r]; k < t.offsets[r] + t.sizes[r]; ++k)
            if (t.indices[k] < 0 || t.indices[k] >= t.numSources)
                throw far::Error(who + ": stencil " + std::to_string(r) + " reads source " +
                                 std::to_string(t.indices[k]) + " but the table has " +
                                 std::to_string(t.numSources) + " sources");
    }
}

}  // namespace hnuss::osd::checks
