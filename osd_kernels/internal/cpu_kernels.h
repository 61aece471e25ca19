#pragma once
// Internal to the CPU evaluators (serial and threaded): the argument checks and the row kernels,
// so that both backends share one implementation of the semantics.
#include <cstdint>

#include "../../far/limit_stencil_table.h"
#include "../../far/stencil_table.h"
#include "../buffer_descriptor.h"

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

// Limit tables: position, du and dv outputs ([du, dv] may be null: skipped). Checks as
// validateStencilCall plus the derivative buffers and weight arrays; returns the resolved end.
template <class Real>
int validateLimitCall(const char* who, const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                      const Real* dst, int64_t dstCount, const BufferDescriptor& dstDesc, const Real* du,
                      int64_t duCount, const BufferDescriptor& duDesc, const Real* dv, int64_t dvCount,
                      const BufferDescriptor& dvDesc, const far::LimitStencilTable<Real>& table, int start,
                      int end);

template <class Real>
void evalLimitRows(const Real* src, const BufferDescriptor& srcDesc, Real* dst, const BufferDescriptor& dstDesc,
                   Real* du, const BufferDescriptor& duDesc, Real* dv, const BufferDescriptor& dvDesc,
                   const far::LimitStencilTable<Real>& table, int start, int end);

// Second derivatives (duu, duv, dvv; each may be null: skipped) from a limit table built with
// LimitOptions::secondDerivatives. Checks range, source, outputs and weight arrays; returns the
// resolved end.
template <class Real>
int validateSecondDerivativeCall(const char* who, const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                                 const Real* duu, int64_t duuCount, const BufferDescriptor& duuDesc, const Real* duv,
                                 int64_t duvCount, const BufferDescriptor& duvDesc, const Real* dvv, int64_t dvvCount,
                                 const BufferDescriptor& dvvDesc, const far::LimitStencilTable<Real>& table, int start,
                                 int end);

template <class Real>
void evalSecondDerivativeRows(const Real* src, const BufferDescriptor& srcDesc, Real* duu,
                              const BufferDescriptor& duuDesc, Real* duv, const BufferDescriptor& duvDesc, Real* dvv,
                              const BufferDescriptor& dvvDesc, const far::LimitStencilTable<Real>& table, int start,
                              int end);

}  // namespace hnuss::osd::detail
