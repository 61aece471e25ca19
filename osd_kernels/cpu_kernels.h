#pragma once
// Internal to the CPU evaluators (serial and threaded): the argument checks and the row kernels,
// so that both backends share one implementation of the semantics.
#include <cstdint>

#include "../far/stencil_table.h"
#include "buffer_descriptor.h"

namespace hnuss::osd::detail {

// Checks range, table and buffers as CpuEvaluator documents (errors start with `who`); returns
// the resolved end (-1 -> numStencils()).
template <class Real>
int validateStencilCall(const char* who, const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                        const Real* dst, int64_t dstCount, const BufferDescriptor& dstDesc,
                        const far::StencilTable<Real>& table, int start, int end);

// Stencils [start, end) after validateStencilCall; throws Error on a source index out of range.
template <class Real>
void evalRows(const Real* src, const BufferDescriptor& srcDesc, Real* dst, const BufferDescriptor& dstDesc,
              const far::StencilTable<Real>& table, int start, int end);

}  // namespace hnuss::osd::detail
