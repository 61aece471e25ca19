#include "cpu_evaluator.h"

#include <algorithm>
#include <cstdint>
#include <initializer_list>
#include <string>
#include <vector>

#include "../far/error.h"
#include "internal/cpu_kernels.h"
#include "internal/call_checks.h"

namespace hnuss::osd {

namespace {

using far::Error;

[[noreturn]] void badIndex(int r, int idx, int numSources) {
    throw Error("CpuEvaluator: stencil " + std::to_string(r) + " reads source " +
                std::to_string(idx) + " but the table has " + std::to_string(numSources) +
                " sources");
}

[[noreturn]] void badRow(int r, int64_t offset, int size, int64_t numWeights) {
    throw Error("CpuEvaluator: stencil " + std::to_string(r) + " (offset " + std::to_string(offset) + ", size " +
                std::to_string(size) + ") lies outside the table's " + std::to_string(numWeights) + " weights");
}

// How far ahead (in entries) the kernels prefetch the table's streams. The hardware prefetcher
// alone left the loads of a table beyond the caches unoverlapped with the arithmetic (grid 128,
// level 3, float xyz: 11.4 ms -> 6.2 ms with 2 threads); 512 entries (2 KiB of 32-bit indices)
// was the best of 256 / 512 / 1024 there.
constexpr int kPrefetchEntries = 512;

// Row r's entries [b, e), checked against the table as they are read (so a call needs no
// separate validation pass over sizes and offsets), with the streams prefetched ahead.
struct RowExtent {
    int64_t b, e;
};
template <class Real>
inline RowExtent rowExtent(const far::StencilTable<Real>& t, int r, std::initializer_list<const Real*> weights) {
    const int64_t b = t.offsets[r];
    const int n = t.sizes[r];
    const int64_t nw = static_cast<int64_t>(t.indices.size());
    if (n < 0 || b < 0 || b > nw - n) badRow(r, b, n, nw);
    __builtin_prefetch(t.indices.data() + b + kPrefetchEntries);
    for (const Real* w : weights) __builtin_prefetch(w + b + kPrefetchEntries);
    if ((r & 7) == 0) {  // one cache line of offsets holds 8
        __builtin_prefetch(t.offsets.data() + r + kPrefetchEntries / 8);
        __builtin_prefetch(t.sizes.data() + r + kPrefetchEntries / 8);
    }
    return {b, b + n};
}

// Length known at compile time: the accumulator lives in registers and the loop over elements
// unrolls. Stride and offsets stay runtime values (docs/conventions.md §5).
template <class Real, int L>
void kernelFixed(const Real* src, int srcStride, Real* dst, int dstStride,
                 const far::StencilTable<Real>& t, int start, int end) {
    const int* indices = t.indices.data();
    const Real* weights = t.weights.data();
    const unsigned ns = static_cast<unsigned>(t.numSources);
    for (int r = start; r < end; ++r) {
        Real acc[L] = {};
        const auto [b, e] = rowExtent(t, r, {weights});
        for (int64_t k = b; k < e; ++k) {
            const int idx = indices[k];
            if (static_cast<unsigned>(idx) >= ns) badIndex(r, idx, t.numSources);
            const Real w = weights[k];
            const Real* s = src + static_cast<int64_t>(idx) * srcStride;
            for (int i = 0; i < L; ++i) acc[i] += w * s[i];
        }
        Real* d = dst + static_cast<int64_t>(r) * dstStride;
        for (int i = 0; i < L; ++i) d[i] = acc[i];
    }
}

// Three elements (xyz, the common case): named accumulators. GCC keeps a Real[3] array on the
// stack and adds through memory (store-to-load latency on every weight: 2x slower than four
// elements in bench_evaluators).
template <class Real>
void kernelXyz(const Real* src, int srcStride, Real* dst, int dstStride, const far::StencilTable<Real>& t,
               int start, int end) {
    const int* indices = t.indices.data();
    const Real* weights = t.weights.data();
    const unsigned ns = static_cast<unsigned>(t.numSources);
    for (int r = start; r < end; ++r) {
        Real x = 0, y = 0, z = 0;
        const auto [b, e] = rowExtent(t, r, {weights});
        for (int64_t k = b; k < e; ++k) {
            const int idx = indices[k];
            if (static_cast<unsigned>(idx) >= ns) badIndex(r, idx, t.numSources);
            const Real w = weights[k];
            const Real* s = src + static_cast<int64_t>(idx) * srcStride;
            x += w * s[0];
            y += w * s[1];
            z += w * s[2];
        }
        Real* d = dst + static_cast<int64_t>(r) * dstStride;
        d[0] = x, d[1] = y, d[2] = z;
    }
}

// Any length. `weights` parallel to t.indices: the table's own, or a limit table's du / dv ones.
template <class Real>
void kernelGeneric(const Real* src, int srcStride, Real* dst, int dstStride, int length,
                   const far::StencilTable<Real>& t, const Real* weights, int start, int end) {
    const int* indices = t.indices.data();
    const unsigned ns = static_cast<unsigned>(t.numSources);
    std::vector<Real> accv(static_cast<size_t>(length));
    Real* acc = accv.data();
    for (int r = start; r < end; ++r) {
        for (int i = 0; i < length; ++i) acc[i] = Real(0);
        const auto [b, e] = rowExtent(t, r, {weights});
        for (int64_t k = b; k < e; ++k) {
            const int idx = indices[k];
            if (static_cast<unsigned>(idx) >= ns) badIndex(r, idx, t.numSources);
            const Real w = weights[k];
            const Real* s = src + static_cast<int64_t>(idx) * srcStride;
            for (int i = 0; i < length; ++i) acc[i] += w * s[i];
        }
        Real* d = dst + static_cast<int64_t>(r) * dstStride;
        for (int i = 0; i < length; ++i) d[i] = acc[i];
    }
}

// Limit tables, three elements (xyz): one pass reading each index and source once for the
// position and both derivatives.
template <class Real>
void limitKernelXyz(const Real* src, int ss, Real* dst, int ds, Real* du, int dus, Real* dv, int dvs,
                    const far::LimitStencilTable<Real>& t, int start, int end) {
    const int* indices = t.indices.data();
    const Real *w = t.weights.data(), *wu = t.duWeights.data(), *wv = t.dvWeights.data();
    const unsigned ns = static_cast<unsigned>(t.numSources);
    for (int r = start; r < end; ++r) {
        Real px = 0, py = 0, pz = 0, ux = 0, uy = 0, uz = 0, vx = 0, vy = 0, vz = 0;
        const auto [b, e] = rowExtent(t, r, {w, wu, wv});
        for (int64_t k = b; k < e; ++k) {
            const int idx = indices[k];
            if (static_cast<unsigned>(idx) >= ns) badIndex(r, idx, t.numSources);
            const Real* s = src + static_cast<int64_t>(idx) * ss;
            const Real x = s[0], y = s[1], z = s[2];
            px += w[k] * x, py += w[k] * y, pz += w[k] * z;
            ux += wu[k] * x, uy += wu[k] * y, uz += wu[k] * z;
            vx += wv[k] * x, vy += wv[k] * y, vz += wv[k] * z;
        }
        Real* d = dst + static_cast<int64_t>(r) * ds;
        d[0] = px, d[1] = py, d[2] = pz;
        if (du) {
            Real* o = du + static_cast<int64_t>(r) * dus;
            o[0] = ux, o[1] = uy, o[2] = uz;
        }
        if (dv) {
            Real* o = dv + static_cast<int64_t>(r) * dvs;
            o[0] = vx, o[1] = vy, o[2] = vz;
        }
    }
}

}  // namespace

namespace detail {

template <class Real>
int validateStencilCall(const char* who, const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                        const Real* dst, int64_t dstCount, const BufferDescriptor& dstDesc,
                        const far::StencilTable<Real>& table, int start, int end) {
    const int n = table.numStencils();
    end = checks::checkRange(who, start, end, n);
    if (table.offsets.size() != table.sizes.size() ||
        table.indices.size() != table.weights.size() || table.numSources < 0)
        throw Error(std::string(who) + ": malformed stencil table (" + std::to_string(table.sizes.size()) + " sizes, " +
                    std::to_string(table.offsets.size()) + " offsets, " +
                    std::to_string(table.indices.size()) + " indices, " +
                    std::to_string(table.weights.size()) + " weights)");
    const checks::Access source = checks::hostAccess("source", src, srcCount, srcDesc, 0, table.numSources);
    const checks::Access destination = checks::hostAccess("destination", dst, dstCount, dstDesc, start, end - start);
    checks::checkBuffer(who, source, table.numSources);
    checks::checkBuffer(who, destination, n);
    checks::checkLength(who, source, destination);
    checks::checkNoOverlap(who, source, {destination});
    // Row extents and source indices are checked in the kernels as they are read (predictable
    // compares); a bad one throws after earlier rows were written.
    return end;
}

template <class Real>
void evalRows(const Real* src, const BufferDescriptor& srcDesc, Real* dst, const BufferDescriptor& dstDesc,
              const far::StencilTable<Real>& table, int start, int end) {
    if (start == end) return;
    const Real* s = src + srcDesc.offset;
    Real* d = dst + dstDesc.offset;
    const int ss = srcDesc.stride, ds = dstDesc.stride;
    switch (srcDesc.length) {
        case 1: kernelFixed<Real, 1>(s, ss, d, ds, table, start, end); break;
        case 2: kernelFixed<Real, 2>(s, ss, d, ds, table, start, end); break;
        case 3: kernelXyz<Real>(s, ss, d, ds, table, start, end); break;
        case 4: kernelFixed<Real, 4>(s, ss, d, ds, table, start, end); break;
        case 6: kernelFixed<Real, 6>(s, ss, d, ds, table, start, end); break;
        case 8: kernelFixed<Real, 8>(s, ss, d, ds, table, start, end); break;
        default: kernelGeneric<Real>(s, ss, d, ds, srcDesc.length, table, table.weights.data(), start, end); break;
    }
}

template <class Real>
int validateLimitCall(const char* who, const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                      const Real* dst, int64_t dstCount, const BufferDescriptor& dstDesc, const Real* du,
                      int64_t duCount, const BufferDescriptor& duDesc, const Real* dv, int64_t dvCount,
                      const BufferDescriptor& dvDesc, const far::LimitStencilTable<Real>& table, int start,
                      int end) {
    end = validateStencilCall(who, src, srcCount, srcDesc, dst, dstCount, dstDesc, table, start, end);
    const checks::Access source = checks::hostAccess("source", src, srcCount, srcDesc, 0, table.numSources);
    std::vector<checks::Access> outputs = {
        checks::hostAccess("destination", dst, dstCount, dstDesc, start, end - start)};
    auto derivative = [&](const char* which, const Real* p, int64_t count, const BufferDescriptor& d,
                          const std::vector<Real>& weights) {
        if (!p) return;
        if (weights.size() != table.weights.size())
            throw Error(std::string(who) + ": the table has " + std::to_string(weights.size()) + " " + which +
                        " weights for " + std::to_string(table.weights.size()) + " position weights");
        outputs.push_back(checks::hostAccess(which, p, count, d, start, end - start));
        checks::checkBuffer(who, outputs.back(), table.numStencils());
        checks::checkLength(who, outputs.back(), source);
    };
    derivative("du", du, duCount, duDesc, table.duWeights);
    derivative("dv", dv, dvCount, dvDesc, table.dvWeights);
    checks::checkNoOverlap(who, source, outputs);
    return end;
}

template <class Real>
void evalLimitRows(const Real* src, const BufferDescriptor& srcDesc, Real* dst, const BufferDescriptor& dstDesc,
                   Real* du, const BufferDescriptor& duDesc, Real* dv, const BufferDescriptor& dvDesc,
                   const far::LimitStencilTable<Real>& table, int start, int end) {
    if (start == end) return;
    const Real* s = src + srcDesc.offset;
    Real* d = dst + dstDesc.offset;
    Real* u = du ? du + duDesc.offset : nullptr;
    Real* v = dv ? dv + dvDesc.offset : nullptr;
    if (srcDesc.length == 3) {
        limitKernelXyz(s, srcDesc.stride, d, dstDesc.stride, u, duDesc.stride, v, dvDesc.stride, table, start, end);
        return;
    }
    evalRows(src, srcDesc, dst, dstDesc, static_cast<const far::StencilTable<Real>&>(table), start, end);
    if (u)
        kernelGeneric(s, srcDesc.stride, u, duDesc.stride, srcDesc.length, table, table.duWeights.data(), start,
                      end);
    if (v)
        kernelGeneric(s, srcDesc.stride, v, dvDesc.stride, srcDesc.length, table, table.dvWeights.data(), start,
                      end);
}

template <class Real>
int validateSecondDerivativeCall(const char* who, const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                                 const Real* duu, int64_t duuCount, const BufferDescriptor& duuDesc, const Real* duv,
                                 int64_t duvCount, const BufferDescriptor& duvDesc, const Real* dvv, int64_t dvvCount,
                                 const BufferDescriptor& dvvDesc, const far::LimitStencilTable<Real>& table, int start,
                                 int end) {
    const int n = table.numStencils();
    end = checks::checkRange(who, start, end, n);
    if (table.offsets.size() != table.sizes.size() || table.indices.size() != table.weights.size() ||
        table.numSources < 0)
        throw Error(std::string(who) + ": malformed stencil table");
    const checks::Access source = checks::hostAccess("source", src, srcCount, srcDesc, 0, table.numSources);
    checks::checkBuffer(who, source, table.numSources);
    std::vector<checks::Access> outputs;
    auto output = [&](const char* which, const Real* p, int64_t count, const BufferDescriptor& d,
                      const std::vector<Real>& weights) {
        if (!p) return;
        if (weights.size() != table.weights.size())
            throw Error(std::string(who) + ": the table has " + std::to_string(weights.size()) + " " + which +
                        " weights for " + std::to_string(table.weights.size()) +
                        " position weights (build it with LimitOptions::secondDerivatives)");
        outputs.push_back(checks::hostAccess(which, p, count, d, start, end - start));
        checks::checkBuffer(who, outputs.back(), n);
        checks::checkLength(who, outputs.back(), source);
    };
    output("duu", duu, duuCount, duuDesc, table.duuWeights);
    output("duv", duv, duvCount, duvDesc, table.duvWeights);
    output("dvv", dvv, dvvCount, dvvDesc, table.dvvWeights);
    checks::checkNoOverlap(who, source, outputs);
    return end;
}

template <class Real>
void evalSecondDerivativeRows(const Real* src, const BufferDescriptor& srcDesc, Real* duu,
                              const BufferDescriptor& duuDesc, Real* duv, const BufferDescriptor& duvDesc, Real* dvv,
                              const BufferDescriptor& dvvDesc, const far::LimitStencilTable<Real>& table, int start,
                              int end) {
    if (start == end) return;
    const Real* s = src + srcDesc.offset;
    const struct {
        Real* out;
        const BufferDescriptor& desc;
        const std::vector<Real>& weights;
    } outputs[] = {{duu, duuDesc, table.duuWeights}, {duv, duvDesc, table.duvWeights}, {dvv, dvvDesc, table.dvvWeights}};
    for (const auto& o : outputs)
        if (o.out)
            kernelGeneric(s, srcDesc.stride, o.out + o.desc.offset, o.desc.stride, srcDesc.length, table,
                          o.weights.data(), start, end);
}

#define HNUSS_INSTANTIATE(Real)                                                                      \
    template int validateStencilCall<Real>(const char*, const Real*, int64_t, const BufferDescriptor&, \
                                           const Real*, int64_t, const BufferDescriptor&,             \
                                           const far::StencilTable<Real>&, int, int);                 \
    template void evalRows<Real>(const Real*, const BufferDescriptor&, Real*, const BufferDescriptor&, \
                                 const far::StencilTable<Real>&, int, int);                            \
    template int validateLimitCall<Real>(const char*, const Real*, int64_t, const BufferDescriptor&,   \
                                         const Real*, int64_t, const BufferDescriptor&, const Real*,   \
                                         int64_t, const BufferDescriptor&, const Real*, int64_t,       \
                                         const BufferDescriptor&, const far::LimitStencilTable<Real>&, \
                                         int, int);                                                   \
    template void evalLimitRows<Real>(const Real*, const BufferDescriptor&, Real*, const BufferDescriptor&, \
                                      Real*, const BufferDescriptor&, Real*, const BufferDescriptor&,      \
                                      const far::LimitStencilTable<Real>&, int, int);                  \
    template int validateSecondDerivativeCall<Real>(                                                   \
        const char*, const Real*, int64_t, const BufferDescriptor&, const Real*, int64_t,              \
        const BufferDescriptor&, const Real*, int64_t, const BufferDescriptor&, const Real*, int64_t,  \
        const BufferDescriptor&, const far::LimitStencilTable<Real>&, int, int);                       \
    template void evalSecondDerivativeRows<Real>(const Real*, const BufferDescriptor&, Real*,          \
                                                 const BufferDescriptor&, Real*, const BufferDescriptor&, \
                                                 Real*, const BufferDescriptor&,                        \
                                                 const far::LimitStencilTable<Real>&, int, int);
HNUSS_INSTANTIATE(float)
HNUSS_INSTANTIATE(double)
#undef HNUSS_INSTANTIATE

}  // namespace detail

template <class Real>
void CpuEvaluator::evalStencils(const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
                                Real* dst, int64_t dstCount, const BufferDescriptor& dstDesc,
                                const far::StencilTable<Real>& table, int start, int end) {
    end = detail::validateStencilCall("CpuEvaluator", src, srcCount, srcDesc, dst, dstCount, dstDesc,
                                      table, start, end);
    detail::evalRows(src, srcDesc, dst, dstDesc, table, start, end);
}

template <class Real>
void CpuEvaluator::evalLimitStencils(const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc, Real* dst,
                                     int64_t dstCount, const BufferDescriptor& dstDesc,
                                     detail::OptionalOut<Real> du, int64_t duCount, const BufferDescriptor& duDesc,
                                     detail::OptionalOut<Real> dv, int64_t dvCount, const BufferDescriptor& dvDesc,
                                     const far::LimitStencilTable<Real>& table,
                                     int start, int end) {
    end = detail::validateLimitCall("CpuEvaluator", src, srcCount, srcDesc, dst, dstCount, dstDesc, du, duCount,
                                    duDesc, dv, dvCount, dvDesc, table, start, end);
    detail::evalLimitRows(src, srcDesc, dst, dstDesc, du, duDesc, dv, dvDesc, table, start, end);
}

template <class Real>
void CpuEvaluator::evalLimitSecondDerivatives(
    const Real* src, int64_t srcCount, const BufferDescriptor& srcDesc,
    detail::OptionalOut<Real> duu, int64_t duuCount, const BufferDescriptor& duuDesc,
    detail::OptionalOut<Real> duv, int64_t duvCount, const BufferDescriptor& duvDesc,
    detail::OptionalOut<Real> dvv, int64_t dvvCount, const BufferDescriptor& dvvDesc,
    const far::LimitStencilTable<Real>& table, int start, int end) {
    end = detail::validateSecondDerivativeCall("CpuEvaluator", src, srcCount, srcDesc, duu, duuCount, duuDesc, duv,
                                               duvCount, duvDesc, dvv, dvvCount, dvvDesc, table, start, end);
    detail::evalSecondDerivativeRows(src, srcDesc, duu, duuDesc, duv, duvDesc, dvv, dvvDesc, table, start, end);
}

#define HNUSS_INSTANTIATE_SECOND(Real)                                                                          \
    template void CpuEvaluator::evalLimitSecondDerivatives<Real>(                                              \
        const Real*, int64_t, const BufferDescriptor&, Real*, int64_t, const BufferDescriptor&, Real*, int64_t, \
        const BufferDescriptor&, Real*, int64_t, const BufferDescriptor&, const far::LimitStencilTable<Real>&,  \
        int, int);
HNUSS_INSTANTIATE_SECOND(float)
HNUSS_INSTANTIATE_SECOND(double)
#undef HNUSS_INSTANTIATE_SECOND

template void CpuEvaluator::evalLimitStencils<float>(const float*, int64_t, const BufferDescriptor&, float*, int64_t,
                                                     const BufferDescriptor&, float*, int64_t, const BufferDescriptor&,
                                                     float*, int64_t, const BufferDescriptor&,
                                                     const far::LimitStencilTable<float>&, int, int);
template void CpuEvaluator::evalLimitStencils<double>(const double*, int64_t, const BufferDescriptor&, double*,
                                                      int64_t, const BufferDescriptor&, double*, int64_t,
                                                      const BufferDescriptor&, double*, int64_t,
                                                      const BufferDescriptor&, const far::LimitStencilTable<double>&,
                                                      int, int);

template void CpuEvaluator::evalStencils<float>(const float*, int64_t, const BufferDescriptor&,
                                                float*, int64_t, const BufferDescriptor&,
                                                const far::StencilTable<float>&, int, int);
template void CpuEvaluator::evalStencils<double>(const double*, int64_t, const BufferDescriptor&,
                                                 double*, int64_t, const BufferDescriptor&,
                                                 const far::StencilTable<double>&, int, int);

}  // namespace hnuss::osd
