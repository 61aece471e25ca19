#pragma once
// Threaded CPU evaluator (OpenMP): the serial evaluator's kernels (cpu_kernels.h) on contiguous
// blocks of stencils, one block per thread. Same API, semantics, checks and messages as
// CpuEvaluator (errors say "OmpEvaluator"); every stencil is computed by one thread in the same
// order of operations, so results are bit-identical to the serial reference.
#include <cstdint>

#include "../far/limit_stencil_table.h"
#include "../far/stencil_table.h"
#include "buffer_descriptor.h"
#include "non_deduced.h"
#include "vertex_span.h"

namespace hnuss::osd {

// Each call also takes VertexSpans (vertex_span.h): {data, count, descriptor} per buffer.
struct OmpEvaluator : detail::SpanCalls<OmpEvaluator> {
    using SpanCalls::evalLimitSecondDerivatives;
    using SpanCalls::evalLimitStencils;
    using SpanCalls::evalStencils;

    template <class Real>
    static void evalStencils(const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                             Real* dst, int64_t dstCount, const BufferDescriptor& dstDesc,
                             const far::StencilTable<Real>& table, int start = 0, int end = -1);
    // As CpuEvaluator::evalLimitStencils.
    template <class Real>
    static void evalLimitStencils(const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc, Real* dst,
                                  int64_t dstCount, const BufferDescriptor& dstDesc,
                                  detail::OptionalOut<Real> du, int64_t duCount, const BufferDescriptor& duDesc,
                                  detail::OptionalOut<Real> dv, int64_t dvCount, const BufferDescriptor& dvDesc,
                                  const far::LimitStencilTable<Real>& table,
                                  int start = 0, int end = -1);
    // As CpuEvaluator::evalLimitSecondDerivatives.
    template <class Real>
    static void evalLimitSecondDerivatives(
        const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
        detail::OptionalOut<Real> duu, int64_t duuCount, const BufferDescriptor& duuDesc,
        detail::OptionalOut<Real> duv, int64_t duvCount, const BufferDescriptor& duvDesc,
        detail::OptionalOut<Real> dvv, int64_t dvvCount, const BufferDescriptor& dvvDesc,
        const far::LimitStencilTable<Real>& table, int start = 0, int end = -1);
    // Threads an evaluation uses (omp_get_max_threads: OMP_NUM_THREADS or the cores).
    static int numThreads();
};

}  // namespace hnuss::osd
