// Stencil evaluation, one work-item per stencil: dst[r] = sum_k weights[k] src[indices[k]] over
// the entries of stencil r, for `LENGTH` elements per vertex (a compile-time constant, like the CPU
// kernels), element type REAL (float, or double with cl_khr_fp64). Buffers are interleaved:
// element i of vertex v is at offset + v * stride + i. Stencil r writes destination vertex r.
//
// A table reaches the device in chunks of consecutive stencils (each array of a chunk within the
// device's maximum allocation); `first` is the chunk's first stencil, its offsets start at 0.
// Limit tables (evalLimitStencils) also have du and dv weights parallel to `weights`; DU / DV
// (0 or 1) say which derivative outputs this build writes.
//
// ROWS_PER_ITEM consecutive stencils per work-item: 1 on GPUs (neighbouring work-items read
// neighbouring rows); on CPU devices the host asks for 64, one work-item per group, which made
// PoCL 1.25x faster than 1 row per item in groups of 64 (grid 128 level 3, float xyz, best of 14:
// 8.5 vs 10.5 ms; 16 or 32 rows in groups of 8 were as fast in float, slower in double).
#ifdef HNUSS_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif
#ifndef ROWS_PER_ITEM
#define ROWS_PER_ITEM 1
#endif

__kernel void evalStencils(__global const REAL* src, long srcOffset, int srcStride,
                           __global REAL* dst, long dstOffset, int dstStride,
                           __global const int* sizes, __global const long* offsets,
                           __global const int* indices, __global const REAL* weights,
                           int first, int start, int end) {
    const int r0 = start + (int)get_global_id(0) * ROWS_PER_ITEM;
    const int r1 = min(end, r0 + ROWS_PER_ITEM);
    for (int r = r0; r < r1; ++r) {
        REAL acc[LENGTH];
        for (int i = 0; i < LENGTH; ++i) acc[i] = (REAL)0;
        const long b = offsets[r - first];
        const int n = sizes[r - first];
        for (int k = 0; k < n; ++k) {
            const REAL w = weights[b + k];
            __global const REAL* s = src + srcOffset + (long)indices[b + k] * srcStride;
            for (int i = 0; i < LENGTH; ++i) acc[i] += w * s[i];
        }
        __global REAL* d = dst + dstOffset + (long)r * dstStride;
        for (int i = 0; i < LENGTH; ++i) d[i] = acc[i];
    }
}

#if defined(DU) && defined(DV)
__kernel void evalLimitStencils(__global const REAL* src, long srcOffset, int srcStride,
                                __global REAL* dst, long dstOffset, int dstStride,
                                __global REAL* du, long duOffset, int duStride,
                                __global REAL* dv, long dvOffset, int dvStride,
                                __global const int* sizes, __global const long* offsets,
                                __global const int* indices, __global const REAL* weights,
                                __global const REAL* duWeights, __global const REAL* dvWeights,
                                int first, int start, int end) {
    const int r0 = start + (int)get_global_id(0) * ROWS_PER_ITEM;
    const int r1 = min(end, r0 + ROWS_PER_ITEM);
    for (int r = r0; r < r1; ++r) {
        REAL p[LENGTH], a[LENGTH], c[LENGTH];
        for (int i = 0; i < LENGTH; ++i) p[i] = a[i] = c[i] = (REAL)0;
        const long b = offsets[r - first];
        const int n = sizes[r - first];
        for (int k = 0; k < n; ++k) {
            __global const REAL* s = src + srcOffset + (long)indices[b + k] * srcStride;
            const REAL w = weights[b + k];
#if DU
            const REAL wu = duWeights[b + k];
#endif
#if DV
            const REAL wv = dvWeights[b + k];
#endif
            for (int i = 0; i < LENGTH; ++i) {
                p[i] += w * s[i];
#if DU
                a[i] += wu * s[i];
#endif
#if DV
                c[i] += wv * s[i];
#endif
            }
        }
        __global REAL* d = dst + dstOffset + (long)r * dstStride;
        for (int i = 0; i < LENGTH; ++i) d[i] = p[i];
#if DU
        __global REAL* e = du + duOffset + (long)r * duStride;
        for (int i = 0; i < LENGTH; ++i) e[i] = a[i];
#endif
#if DV
        __global REAL* f = dv + dvOffset + (long)r * dvStride;
        for (int i = 0; i < LENGTH; ++i) f[i] = c[i];
#endif
    }
}
#endif
