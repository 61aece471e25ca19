#include "omp_evaluator.h"

#include <omp.h>

#include <algorithm>
#include <exception>
#include <string>

#include "../far/error.h"
#include "internal/cpu_kernels.h"

namespace hnuss::osd {

int OmpEvaluator::numThreads() { return omp_get_max_threads(); }

namespace {

// Runs rows(lo, hi) on contiguous blocks of [start, end), one per thread (serially for small
// ranges). An exception must not leave an OpenMP region: each block keeps its first error and the
// lowest block's is rethrown (the one the serial evaluator would have met first), with the serial
// evaluator's name replaced by ours.
template <class Rows>
void inBlocks(int start, int end, Rows&& rows) {
    const int count = end - start;
    // Small ranges are not worth waking the threads (a block should be well above the ~µs cost
    // of a parallel region).
    constexpr int kMinPerThread = 4096;
    const int threads = std::max(1, std::min(OmpEvaluator::numThreads(), count / kMinPerThread));
    if (threads == 1) {
        rows(start, end);
        return;
    }
    std::exception_ptr errors[256] = {};
    const int blocks = std::min(threads, 256);
#pragma omp parallel for num_threads(blocks) schedule(static, 1)
    for (int b = 0; b < blocks; ++b) {
        const int lo = start + static_cast<int>(static_cast<int64_t>(count) * b / blocks);
        const int hi = start + static_cast<int>(static_cast<int64_t>(count) * (b + 1) / blocks);
        try {
            rows(lo, hi);
        } catch (...) {
            errors[b] = std::current_exception();
        }
    }
    for (int b = 0; b < blocks; ++b)
        if (errors[b]) {
            try {
                std::rethrow_exception(errors[b]);
            } catch (const far::Error& e) {
                const std::string m = e.what();
                const std::string serial = "CpuEvaluator";
                throw far::Error(m.rfind(serial, 0) == 0 ? "OmpEvaluator" + m.substr(serial.size()) : m);
            }
        }
}

}  // namespace

template <class Real>
void OmpEvaluator::evalLimitStencils(const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc, Real* dst,
                                     int64_t dstCount, const BufferDescriptor& dstDesc,
                                     detail::OptionalOut<Real> du, int64_t duCount, const BufferDescriptor& duDesc,
                                     detail::OptionalOut<Real> dv, int64_t dvCount, const BufferDescriptor& dvDesc,
                                     const far::LimitStencilTable<Real>& table,
                                     int start, int end) {
    end = detail::validateLimitCall("OmpEvaluator", src, srcCount, srcDesc, dst, dstCount, dstDesc, du, duCount,
                                    duDesc, dv, dvCount, dvDesc, table, start, end);
    inBlocks(start, end, [&](int lo, int hi) {
        detail::evalLimitRows(src, srcDesc, dst, dstDesc, du, duDesc, dv, dvDesc, table, lo, hi);
    });
}

template void OmpEvaluator::evalLimitStencils<float>(const float*, int64_t, const BufferDescriptor&, float*, int64_t,
                                                     const BufferDescriptor&, float*, int64_t, const BufferDescriptor&,
                                                     float*, int64_t, const BufferDescriptor&,
                                                     const far::LimitStencilTable<float>&, int, int);
template void OmpEvaluator::evalLimitStencils<double>(const double*, int64_t, const BufferDescriptor&, double*,
                                                      int64_t, const BufferDescriptor&, double*, int64_t,
                                                      const BufferDescriptor&, double*, int64_t,
                                                      const BufferDescriptor&, const far::LimitStencilTable<double>&,
                                                      int, int);

template <class Real>
void OmpEvaluator::evalLimitSecondDerivatives(
    const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
    detail::OptionalOut<Real> duu, int64_t duuCount, const BufferDescriptor& duuDesc,
    detail::OptionalOut<Real> duv, int64_t duvCount, const BufferDescriptor& duvDesc,
    detail::OptionalOut<Real> dvv, int64_t dvvCount, const BufferDescriptor& dvvDesc,
    const far::LimitStencilTable<Real>& table, int start, int end) {
    end = detail::validateSecondDerivativeCall("OmpEvaluator", src, srcCount, srcDesc, duu, duuCount, duuDesc, duv,
                                               duvCount, duvDesc, dvv, dvvCount, dvvDesc, table, start, end);
    inBlocks(start, end, [&](int lo, int hi) {
        detail::evalSecondDerivativeRows(src, srcDesc, duu, duuDesc, duv, duvDesc, dvv, dvvDesc, table, lo, hi);
    });
}

#define HNUSS_INSTANTIATE_SECOND(Real)                                                                          \
    template void OmpEvaluator::evalLimitSecondDerivatives<Real>(                                              \
        const Real*, int64_t, const BufferDescriptor&, Real*, int64_t, const BufferDescriptor&, Real*, int64_t, \
        const BufferDescriptor&, Real*, int64_t, const BufferDescriptor&, const far::LimitStencilTable<Real>&,  \
        int, int);
HNUSS_INSTANTIATE_SECOND(float)
HNUSS_INSTANTIATE_SECOND(double)
#undef HNUSS_INSTANTIATE_SECOND

template <class Real>
void OmpEvaluator::evalStencils(const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                                Real* dst, int64_t dstCount, const BufferDescriptor& dstDesc,
                                const far::StencilTable<Real>& table, int start, int end) {
    end = detail::validateStencilCall("OmpEvaluator", src, srcCount, srcDesc, dst, dstCount, dstDesc,
                                      table, start, end);
    inBlocks(start, end, [&](int lo, int hi) { detail::evalRows(src, srcDesc, dst, dstDesc, table, lo, hi); });
}

template void OmpEvaluator::evalStencils<float>(const float*, int64_t, const BufferDescriptor&, float*,
                                                int64_t, const BufferDescriptor&,
                                                const far::StencilTable<float>&, int, int);
template void OmpEvaluator::evalStencils<double>(const double*, int64_t, const BufferDescriptor&,
                                                 double*, int64_t, const BufferDescriptor&,
                                                 const far::StencilTable<double>&, int, int);

}  // namespace hnuss::osd
