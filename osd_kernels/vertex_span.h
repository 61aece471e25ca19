#pragma once
// A CPU vertex buffer in one argument: where it is, how many Real elements it holds (for the size
// checks) and how vertices sit in it. The CPU evaluators take these, three per call, besides their
// OpenSubdiv-shaped forms (pointer, count, descriptor for every buffer: 13 arguments for a limit
// evaluation), so that a call reads as what goes in and what comes out:
//
//     osd::CpuEvaluator::evalLimitStencils({points.data(), n, xyz}, {{limit.data(), m, xyz}}, table);
//
// Both forms do the same checks and give the same results.
#include <cstdint>

#include "../far/limit_stencil_table.h"
#include "../far/stencil_table.h"
#include "buffer_descriptor.h"
#include "non_deduced.h"

namespace hnuss::osd {

template <class Real>
struct VertexSpan {
    Real* data = nullptr;  // null: not computed (optional outputs only)
    int64_t count = 0;     // Real elements available from data
    BufferDescriptor desc;
};

// Where a limit evaluation writes: positions, and du, dv unless their data is null. (Constructors
// rather than an aggregate, so that {{positions}} leaves du and dv out without -Wextra warnings.)
template <class Real>
struct LimitOutputs {
    VertexSpan<Real> position, du, dv;

    LimitOutputs() = default;
    LimitOutputs(VertexSpan<Real> p, VertexSpan<Real> u = {}, VertexSpan<Real> v = {}) : position(p), du(u), dv(v) {}
};

// Where second derivatives go (each skipped when its data is null).
template <class Real>
struct LimitSecondDerivativeOutputs {
    VertexSpan<Real> duu, duv, dvv;

    LimitSecondDerivativeOutputs() = default;
    LimitSecondDerivativeOutputs(VertexSpan<Real> uu, VertexSpan<Real> uv = {}, VertexSpan<Real> vv = {})
        : duu(uu), duv(uv), dvv(vv) {}
};

namespace detail {

// The span forms of a CPU evaluator's calls, forwarded to its pointer forms. Real is deduced from
// the table alone, so that the spans can be written as braced lists.
template <class Evaluator>
struct SpanCalls {
    template <class Real>
    static void evalStencils(typename NonDeduced<VertexSpan<const Real>>::type src,
                             typename NonDeduced<VertexSpan<Real>>::type dst, const far::StencilTable<Real>& table,
                             int start = 0, int end = -1) {
        Evaluator::evalStencils(src.data, src.count, src.desc, dst.data, dst.count, dst.desc, table, start, end);
    }
    template <class Real>
    static void evalLimitStencils(typename NonDeduced<VertexSpan<const Real>>::type src,
                                  const typename NonDeduced<LimitOutputs<Real>>::type& out,
                                  const far::LimitStencilTable<Real>& table, int start = 0, int end = -1) {
        Evaluator::evalLimitStencils(src.data, src.count, src.desc, out.position.data, out.position.count,
                                     out.position.desc, out.du.data, out.du.count, out.du.desc, out.dv.data,
                                     out.dv.count, out.dv.desc, table, start, end);
    }
    template <class Real>
    static void evalLimitSecondDerivatives(typename NonDeduced<VertexSpan<const Real>>::type src,
                                           const typename NonDeduced<LimitSecondDerivativeOutputs<Real>>::type& out,
                                           const far::LimitStencilTable<Real>& table, int start = 0, int end = -1) {
        Evaluator::evalLimitSecondDerivatives(src.data, src.count, src.desc, out.duu.data, out.duu.count,
                                              out.duu.desc, out.duv.data, out.duv.count, out.duv.desc,
                                              out.dvv.data, out.dvv.count, out.dvv.desc, table, start, end);
    }
};

}  // namespace detail

}  // namespace hnuss::osd
