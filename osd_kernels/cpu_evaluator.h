#pragma once
// Serial CPU evaluator: the reference every other backend is compared with.
//
// start/end: stencils [start, end) are evaluated and stencil r writes destination vertex r (not
// r - start), on every backend. end = -1 means numStencils(). The source buffer must hold
// numSources vertices and the destination numStencils() vertices past their offsets; sizes are
// checked and a mismatch throws hnuss::far::Error naming the buffer. Outputs are written while
// the source is read: an output that overlaps the source (the source passed as destination
// included) or another output is refused, as is an offset whose byte position overflows 64 bits
// (the same checks on every backend: osd_kernels/internal/call_checks.h).
#include <cstdint>

#include "../far/limit_stencil_table.h"
#include "../far/stencil_table.h"
#include "buffer_descriptor.h"
#include "non_deduced.h"
#include "vertex_span.h"

namespace hnuss::osd {

// Each call also takes VertexSpans (vertex_span.h): {data, count, descriptor} per buffer.
struct CpuEvaluator : detail::SpanCalls<CpuEvaluator> {
    using SpanCalls::evalLimitSecondDerivatives;
    using SpanCalls::evalLimitStencils;
    using SpanCalls::evalStencils;

    // srcCount / dstCount: number of Real elements available in each buffer (for size checks).
    template <class Real>
    static void evalStencils(const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                             Real* dst, int64_t dstCount, const BufferDescriptor& dstDesc,
                             const far::StencilTable<Real>& table, int start = 0, int end = -1);
    // Limit tables: positions into dst, du and dv (each with its own buffer and descriptor;
    // null skips it) from the table's parallel derivative weights; the normal is du x dv.
    template <class Real>
    static void evalLimitStencils(const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc, Real* dst,
                                  int64_t dstCount, const BufferDescriptor& dstDesc,
                                  detail::OptionalOut<Real> du, int64_t duCount, const BufferDescriptor& duDesc,
                                  detail::OptionalOut<Real> dv, int64_t dvCount, const BufferDescriptor& dvDesc,
                                  const far::LimitStencilTable<Real>& table,
                                  int start = 0, int end = -1);
    // Second derivatives duu, duv, dvv (each its own buffer; null skips it) of a limit table built
    // with LimitOptions::secondDerivatives (else an error names the missing weights).
    template <class Real>
    static void evalLimitSecondDerivatives(
        const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
        detail::OptionalOut<Real> duu, int64_t duuCount, const BufferDescriptor& duuDesc,
        detail::OptionalOut<Real> duv, int64_t duvCount, const BufferDescriptor& duvDesc,
        detail::OptionalOut<Real> dvv, int64_t dvvCount, const BufferDescriptor& dvvDesc,
        const far::LimitStencilTable<Real>& table, int start = 0, int end = -1);
};

}  // namespace hnuss::osd
