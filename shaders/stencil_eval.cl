// Stencil evaluation, one work-item per stencil: dst[r] = sum_k weights[k] src[indices[k]] over
// the entries of stencil r, for `LENGTH` elements per vertex (a compile-time constant, like the CPU
// kernels), element type REAL (float, or double with cl_khr_fp64). Buffers are interleaved:
// element i of vertex v is at offset + v * stride + i. Stencil r writes destination vertex r.
#ifdef HNUSS_DOUBLE
#pragma OPENCL EXTENSION cl_khr_fp64 : enable
#endif

__kernel void evalStencils(__global const REAL* src, long srcOffset, int srcStride,
                           __global REAL* dst, long dstOffset, int dstStride,
                           __global const int* sizes, __global const long* offsets,
                           __global const int* indices, __global const REAL* weights,
                           int start, int end) {
    const int r = start + (int)get_global_id(0);
    if (r >= end) return;
    REAL acc[LENGTH];
    for (int i = 0; i < LENGTH; ++i) acc[i] = (REAL)0;
    const long b = offsets[r];
    const int n = sizes[r];
    for (int k = 0; k < n; ++k) {
        const REAL w = weights[b + k];
        __global const REAL* s = src + srcOffset + (long)indices[b + k] * srcStride;
        for (int i = 0; i < LENGTH; ++i) acc[i] += w * s[i];
    }
    __global REAL* d = dst + dstOffset + (long)r * dstStride;
    for (int i = 0; i < LENGTH; ++i) d[i] = acc[i];
}
