// Stencil evaluation for the Vulkan evaluator (osd_kernels/vulkan), one invocation per stencil:
// dst[r] = sum_k weights[k] src[indices[k]] over the entries of stencil r, for LENGTH elements per
// vertex (a specialization constant, like the CPU kernels' template length). Compiled at build
// time by glslc with -DREAL=float or -DREAL=double (double needs shaderFloat64), and with
// -DHNUSS_LIMIT for limit tables, which also write du and dv from their parallel weight arrays
// (each output switched on by a specialization constant).
//
// Every binding is one chunk's range (VulkanStencilTable cuts a table into chunks that each fit
// maxStorageBufferRange), so all indices here are 32-bit: `offsets` are the chunk's rebased row
// starts (rowCount + 1 of them, row r's entries are [offsets[r], offsets[r + 1])), and each vertex
// buffer is bound from an aligned byte offset at or below its first element, `*Shift` elements
// ahead of it. Element i of source vertex v is src[srcShift + v * srcStride + i]; invocation j of
// a dispatch evaluates chunk row firstRow + j and writes dst[dstShift + j * dstStride + i].
#version 450

layout(local_size_x = 64) in;

// Elements per vertex, and how many of them one pass over a stencil's entries accumulates
// (min(LENGTH, 16): long vertices are done in blocks, re-reading the entries, so that the
// accumulators stay in registers).
layout(constant_id = 0) const uint LENGTH = 1;
layout(constant_id = 1) const uint BLOCK = 1;
#ifdef HNUSS_LIMIT
layout(constant_id = 2) const bool WITH_DU = true;
layout(constant_id = 3) const bool WITH_DV = true;
#endif

layout(push_constant) uniform Push {
    uint srcShift, srcStride;
    uint dstShift, dstStride;
    uint duShift, duStride;
    uint dvShift, dvStride;
    uint firstRow, rowCount;
} pc;

layout(std430, binding = 0) readonly buffer Source { REAL src[]; };
layout(std430, binding = 1) writeonly buffer Destination { REAL dst[]; };
layout(std430, binding = 2) readonly buffer Offsets { uint offsets[]; };
layout(std430, binding = 3) readonly buffer Indices { uint indices[]; };
layout(std430, binding = 4) readonly buffer Weights { REAL weights[]; };
#ifdef HNUSS_LIMIT
layout(std430, binding = 5) writeonly buffer DuOutput { REAL du[]; };
layout(std430, binding = 6) writeonly buffer DvOutput { REAL dv[]; };
layout(std430, binding = 7) readonly buffer DuWeights { REAL duWeights[]; };
layout(std430, binding = 8) readonly buffer DvWeights { REAL dvWeights[]; };
#endif

void main() {
    const uint j = gl_GlobalInvocationID.x;
    if (j >= pc.rowCount) return;
    const uint row = pc.firstRow + j;
    const uint begin = offsets[row], end = offsets[row + 1];
    for (uint first = 0; first < LENGTH; first += BLOCK) {
        REAL acc[BLOCK];
#ifdef HNUSS_LIMIT
        REAL accDu[BLOCK], accDv[BLOCK];
#endif
        for (uint i = 0; i < BLOCK; ++i) {
            acc[i] = REAL(0);
#ifdef HNUSS_LIMIT
            accDu[i] = REAL(0);
            accDv[i] = REAL(0);
#endif
        }
        for (uint k = begin; k < end; ++k) {
            const uint s = pc.srcShift + indices[k] * pc.srcStride + first;
            const REAL w = weights[k];
#ifdef HNUSS_LIMIT
            const REAL wu = WITH_DU ? duWeights[k] : REAL(0);
            const REAL wv = WITH_DV ? dvWeights[k] : REAL(0);
#endif
            for (uint i = 0; i < BLOCK; ++i) {
                if (first + i < LENGTH) {
                    const REAL x = src[s + i];
                    acc[i] += w * x;
#ifdef HNUSS_LIMIT
                    accDu[i] += wu * x;
                    accDv[i] += wv * x;
#endif
                }
            }
        }
        const uint d = pc.dstShift + j * pc.dstStride + first;
#ifdef HNUSS_LIMIT
        const uint u = pc.duShift + j * pc.duStride + first;
        const uint v = pc.dvShift + j * pc.dvStride + first;
#endif
        for (uint i = 0; i < BLOCK; ++i) {
            if (first + i < LENGTH) {
                dst[d + i] = acc[i];
#ifdef HNUSS_LIMIT
                if (WITH_DU) du[u + i] = accDu[i];
                if (WITH_DV) dv[v + i] = accDv[i];
#endif
            }
        }
    }
}
