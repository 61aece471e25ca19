#include "call_checks.h"

#include <string>

#include "../../far/error.h"

namespace hnuss::osd::checks {

namespace {

using far::Error;
using Wide = __int128;  // byte addresses of host buffers plus 64-bit element spans

std::string describe(const BufferDescriptor& d) {
    return "offset " + std::to_string(d.offset) + ", length " + std::to_string(d.length) + ", stride " +
           std::to_string(d.stride);
}

// Accesses in bytes: vertex v of the touched range occupies [start + v stride, + length).
struct Strided {
    Wide start, stride, length;
    int64_t count;
};

Strided inBytes(const Access& a) {
    const Wide es = a.host ? a.elementBytes : 1;
    const Wide base = a.host ? static_cast<Wide>(a.memory) : 0;
    return {base + (static_cast<Wide>(a.desc.offset) + static_cast<Wide>(a.firstVertex) * a.desc.stride) * es,
            static_cast<Wide>(a.desc.stride) * es, static_cast<Wide>(a.desc.length) * es, a.vertices};
}

Wide floorDiv(Wide a, Wide b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0)) ? 1 : 0); }

bool overlaps(const Access& a, const Access& b) {
    if (!a.present || !b.present || a.vertices <= 0 || b.vertices <= 0) return false;
    if (a.host != b.host || (!a.host && a.memory != b.memory)) return false;
    const Strided x = inBytes(a), y = inBytes(b);
    if (x.stride == y.stride) {
        // Vertex i of x and vertex j of y meet iff -y.length < d + (j - i) s < x.length.
        const Wide s = x.stride, d = y.start - x.start;
        const Wide kLow = floorDiv(-y.length - d, s) + 1;          // smallest k with d + k s > -y.length
        const Wide kHigh = -floorDiv(-(x.length - d), s) - 1;      // largest k with d + k s < x.length
        const Wide lo = kLow > -(x.count - 1) ? kLow : -(x.count - 1);
        const Wide hi = kHigh < y.count - 1 ? kHigh : y.count - 1;
        return lo <= hi;
    }
    const Wide xEnd = x.start + (x.count - 1) * x.stride + x.length;
    const Wide yEnd = y.start + (y.count - 1) * y.stride + y.length;
    return x.start < yEnd && y.start < xEnd;
}

}  // namespace

int checkRange(const char* who, int start, int end, int numStencils) {
    if (end == -1) end = numStencils;
    if (start < 0 || start > end || end > numStencils)
        throw Error(std::string(who) + ": stencil range [" + std::to_string(start) + ", " + std::to_string(end) +
                    ") is not within [0, " + std::to_string(numStencils) + "]");
    return end;
}

void checkBuffer(const char* who, const Access& a, int64_t neededVertices) {
    const BufferDescriptor& d = a.desc;
    if (!d.isValid())
        throw Error(std::string(who) + ": invalid " + a.name + " buffer descriptor (" + describe(d) +
                    "; need offset >= 0, length > 0, stride >= length)");
    if (a.count < 0) throw Error(std::string(who) + ": negative " + a.name + " buffer size " + std::to_string(a.count));
    if (neededVertices <= 0) return;
    // offset + (vertices - 1) * stride + length <= count, in a width where nothing overflows.
    const Wide span = static_cast<Wide>(neededVertices - 1) * d.stride + d.length;
    const Wide needed = span + d.offset;
    if (needed > a.count) {
        const std::string need = needed <= INT64_MAX ? std::to_string(static_cast<int64_t>(needed)) : "more than 2^63";
        throw Error(std::string(who) + ": " + a.name + " buffer too small: " + std::to_string(neededVertices) +
                    " vertices (" + describe(d) + ") need " + need + " elements but it has " + std::to_string(a.count));
    }
    if (a.host && a.memory == 0) throw Error(std::string(who) + ": null " + a.name + " buffer");
}

void checkLength(const char* who, const Access& a, const Access& source) {
    if (a.desc.length != source.desc.length)
        throw Error(std::string(who) + ": " + a.name + " length " + std::to_string(a.desc.length) + " differs from " +
                    source.name + " length " + std::to_string(source.desc.length));
}

ElementSpan spanOf(const Access& a) {
    const int64_t first = a.desc.offset + a.firstVertex * a.desc.stride;
    return {first, a.vertices > 0 ? first + (a.vertices - 1) * a.desc.stride + a.desc.length : first};
}

void checkNoOverlap(const char* who, const Access& source, const std::vector<Access>& outputs) {
    auto fail = [&](const Access& out, const Access& other) {
        const ElementSpan o = spanOf(out), s = spanOf(other);
        throw Error(std::string(who) + ": the " + out.name + " buffer overlaps the " + other.name + " (the same " +
                    (out.host ? "memory" : "device buffer") + ": " + out.name + " elements [" + std::to_string(o.first) +
                    ", " + std::to_string(o.last) + "), " + other.name + " elements [" + std::to_string(s.first) +
                    ", " + std::to_string(s.last) + ")" +
                    (out.host && out.memory != other.memory ? ", from another pointer" : "") +
                    "): evaluate into a buffer of its own");
    };
    for (size_t i = 0; i < outputs.size(); ++i) {
        if (overlaps(outputs[i], source)) fail(outputs[i], source);
        for (size_t j = 0; j < i; ++j)
            if (overlaps(outputs[i], outputs[j])) fail(outputs[i], outputs[j]);
    }
}

}  // namespace hnuss::osd::checks
