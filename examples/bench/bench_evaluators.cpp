// Evaluation speed of one factorized stencil table: hnuss's serial and threaded (OpenMP) CPU
// evaluators, the same row kernels under TBB (when found: the threading choice), its OpenCL and
// Vulkan evaluators (when built with them) against OpenSubdiv's Osd::CpuEvaluator and
// Osd::OmpEvaluator on its Catmull–Clark table of the same mesh and level, for 3- and 4-float vertices, with a STREAM-like triad
// (a = b + s c over doubles) in the same run as the bandwidth yardstick.
//
//   build/bench/bench_evaluators [--grid=N] [--level=L] [google-benchmark flags]
//
// Mesh: N x N open quad grid (default 128), uniform intervals (the same surface in both
// libraries), refined to level L (default 3); tables built before timing. Bytes per evaluation
// (the GB/s counter): sizes + offsets + indices + weights of the table, each source vertex read
// once, each destination vertex written once (evalBytes).
#include <benchmark/benchmark.h>
#include <opensubdiv/far/stencilTableFactory.h>
#include <opensubdiv/far/topologyRefinerFactory.h>
#include <opensubdiv/osd/bufferDescriptor.h>
#include <opensubdiv/osd/cpuEvaluator.h>
#include <opensubdiv/osd/ompEvaluator.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/refiner.h"
#include "far/stencil_table.h"
#include "osd_descriptor.h"
#include "osd_kernels/cpu_evaluator.h"
#include "osd_kernels/omp_evaluator.h"
#ifdef HNUSS_HAVE_OPENCL
#include "osd_kernels/opencl/cl_evaluator.h"
#endif
#ifdef HNUSS_HAVE_VULKAN
#include "osd_kernels/vulkan/vk_evaluator.h"
#endif
#ifdef HNUSS_HAVE_TBB
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "osd_kernels/internal/cpu_kernels.h"
#endif

namespace {

namespace Far = OpenSubdiv::Far;
namespace Osd = OpenSubdiv::Osd;
namespace hf = hnuss::far;

int g_grid = 128, g_level = 3;

hf::TopologyDescriptor makeGrid(int n) {
    hf::TopologyDescriptor d;
    const int row = n + 1;
    d.numVertices = row * row;
    d.faceVertexCounts.assign(static_cast<size_t>(n) * n, 4);
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i)
            d.faceVertexIndices.insert(d.faceVertexIndices.end(),
                                       {j * row + i, j * row + i + 1, (j + 1) * row + i + 1, (j + 1) * row + i});
    return d;
}

struct Tables {
    hf::TopologyDescriptor desc;
    hf::StencilTable<float> hnuss;
    std::unique_ptr<const Far::StencilTable> osd;
};

const Tables& tables() {
    static const Tables t = [] {
        Tables r;
        r.desc = makeGrid(g_grid);
        hf::Refiner refiner(hf::Mesh::fromDescriptor(r.desc));
        refiner.refineTo(g_level);
        r.hnuss = hf::convertTable<float>(refiner.factorizedTable(g_level));
        using Factory = Far::TopologyRefinerFactory<Far::TopologyDescriptor>;
        OpenSubdiv::Sdc::Options sdc;
        sdc.SetVtxBoundaryInterpolation(OpenSubdiv::Sdc::Options::VTX_BOUNDARY_EDGE_AND_CORNER);
        const Far::TopologyDescriptor od = hnuss::bench::osdDescriptor(r.desc);
        std::unique_ptr<Far::TopologyRefiner> osdRefiner(
            Factory::Create(od, Factory::Options(OpenSubdiv::Sdc::SCHEME_CATMARK, sdc)));
        osdRefiner->RefineUniform(Far::TopologyRefiner::UniformOptions(g_level));
        Far::StencilTableFactory::Options o;
        o.generateIntermediateLevels = false;
        o.factorizeIntermediateLevels = true;
        o.generateOffsets = true;
        o.maxLevel = static_cast<unsigned>(g_level);
        r.osd.reset(Far::StencilTableFactory::Create(*osdRefiner, o));
        std::printf("grid %d level %d: hnuss %d stencils, %lld weights; OpenSubdiv %d stencils, %zu weights\n",
                    g_grid, g_level, r.hnuss.numStencils(), static_cast<long long>(r.hnuss.numWeights()),
                    r.osd->GetNumStencils(), r.osd->GetWeights().size());
        return r;
    }();
    return t;
}

// The bytes an evaluation must move at least (as `hnuss bench`): sizes and offsets per stencil,
// index and weight per entry, each source vertex once (neighbouring stencils' re-reads hit the
// caches), each destination vertex once. float vertices.
double evalBytes(int64_t stencils, int64_t weights, int64_t sources, int offsetBytes, int length) {
    return static_cast<double>(stencils) * (4 + offsetBytes) + static_cast<double>(weights) * (4 + 4) +
           static_cast<double>(sources + stencils) * 4 * length;
}

template <bool Threaded>
void hnussEval(benchmark::State& state) {
    const Tables& t = tables();
    const int L = static_cast<int>(state.range(0));
    std::vector<float> src(static_cast<size_t>(t.hnuss.numSources) * L, 1.0f);
    std::vector<float> dst(static_cast<size_t>(t.hnuss.numStencils()) * L);
    const hnuss::osd::BufferDescriptor d(0, L, L);
    for (auto _ : state) {
        if (Threaded)
            hnuss::osd::OmpEvaluator::evalStencils(src.data(), int64_t(src.size()), d, dst.data(),
                                                   int64_t(dst.size()), d, t.hnuss);
        else
            hnuss::osd::CpuEvaluator::evalStencils(src.data(), int64_t(src.size()), d, dst.data(),
                                                   int64_t(dst.size()), d, t.hnuss);
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations() *
                                                 evalBytes(t.hnuss.numStencils(), t.hnuss.numWeights(), t.hnuss.numSources, 8, L)));
}

#ifdef HNUSS_HAVE_TBB
// The threading choice (OpenMP or TBB) was made by measurement: the OpenMP evaluator's row kernels
// (detail::evalRows) driven by tbb::parallel_for instead, grain 4096 stencils as OmpEvaluator's
// smallest block, automatic partitioning.
void tbbEval(benchmark::State& state) {
    const Tables& t = tables();
    const int L = static_cast<int>(state.range(0));
    std::vector<float> src(static_cast<size_t>(t.hnuss.numSources) * L, 1.0f);
    std::vector<float> dst(static_cast<size_t>(t.hnuss.numStencils()) * L);
    const hnuss::osd::BufferDescriptor d(0, L, L);
    for (auto _ : state) {
        tbb::parallel_for(tbb::blocked_range<int>(0, t.hnuss.numStencils(), 4096),
                          [&](const tbb::blocked_range<int>& r) {
                              hnuss::osd::detail::evalRows(src.data(), d, dst.data(), d, t.hnuss, r.begin(),
                                                           r.end());
                          });
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations() *
                                                 evalBytes(t.hnuss.numStencils(), t.hnuss.numWeights(), t.hnuss.numSources, 8, L)));
}
#endif

template <bool Threaded>
void osdEval(benchmark::State& state) {
    const Tables& t = tables();
    const int L = static_cast<int>(state.range(0));
    const Far::StencilTable& s = *t.osd;
    const int nsrc = t.desc.numVertices;
    std::vector<float> src(static_cast<size_t>(nsrc) * L, 1.0f);
    std::vector<float> dst(static_cast<size_t>(s.GetNumStencils()) * L);
    const Osd::BufferDescriptor d(0, L, L);
    for (auto _ : state) {
        if (Threaded)
            Osd::OmpEvaluator::EvalStencils(src.data(), d, dst.data(), d, &s.GetSizes()[0], &s.GetOffsets()[0],
                                            &s.GetControlIndices()[0], &s.GetWeights()[0], 0, s.GetNumStencils());
        else
            Osd::CpuEvaluator::EvalStencils(src.data(), d, dst.data(), d, &s.GetSizes()[0], &s.GetOffsets()[0],
                                            &s.GetControlIndices()[0], &s.GetWeights()[0], 0, s.GetNumStencils());
        benchmark::DoNotOptimize(dst.data());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<int64_t>(
        state.iterations() * evalBytes(s.GetNumStencils(), static_cast<int64_t>(s.GetWeights().size()), nsrc, 4, L)));
}

// A device evaluator (OpenCL or Vulkan) through its traits (osd_kernels/backends/backends.h): the
// table and source buffer on the device made once; per iteration one evaluation (the call returns
// when the results are on the device; no read-back).
template <class B>
void deviceEval(benchmark::State& state) {
    const Tables& t = tables();
    const int L = static_cast<int>(state.range(0));
    std::shared_ptr<typename B::Device> device;
    try {
        device = B::createDevice();
    } catch (const std::exception& e) {
        state.SkipWithError(e.what());
        return;
    }
    const typename B::template Table<float> table(device, t.hnuss);
    typename B::template Buffer<float> src(device, int64_t(t.hnuss.numSources) * L),
        dst(device, int64_t(t.hnuss.numStencils()) * L);
    const std::vector<float> ones(static_cast<size_t>(src.count()), 1.0f);
    src.write(ones.data(), src.count());
    const hnuss::osd::BufferDescriptor d(0, L, L);
    B::Evaluator::evalStencils(src, d, dst, d, table);  // build the kernel / pipeline untimed
    for (auto _ : state) B::Evaluator::evalStencils(src, d, dst, d, table);
    state.SetBytesProcessed(static_cast<int64_t>(
        state.iterations() * evalBytes(t.hnuss.numStencils(), t.hnuss.numWeights(), t.hnuss.numSources, 8, L)));
    state.SetLabel(device->description());
}

// Real-time limit evaluation: positions and both derivatives (the normal is du x dv) of the
// limit surface at 1 048 576 locations (8 x 8 cell centres per face of the 128 x 128 grid; float
// table from createAs<float>, built untimed), xyz vertices.
const hf::LimitStencilTable<float>& limitTable() {
    static const hf::LimitStencilTable<float> t = [] {
        const Tables& base = tables();
        const hf::Mesh mesh = hf::Mesh::fromDescriptor(base.desc);
        hf::LimitStencilFactory factory(mesh);
        std::vector<hf::LimitLocation> locs;
        const int k = std::max(1, static_cast<int>(std::lround(std::sqrt((1 << 20) / double(mesh.numFaces())))));
        for (int f = 0; f < mesh.numFaces(); ++f)
            for (int j = 0; j < k; ++j)
                for (int i = 0; i < k; ++i) locs.push_back({f, (i + 0.5) / k, (j + 0.5) / k});
        hf::LimitStencilTable<float> table = factory.createAs<float>(locs);
        std::printf("limit table: %d locations, %lld entries\n", table.numStencils(),
                    static_cast<long long>(table.numWeights()));
        return table;
    }();
    return t;
}

template <bool Threaded>
void limitEval(benchmark::State& state) {
    const hf::LimitStencilTable<float>& t = limitTable();
    std::vector<float> src(static_cast<size_t>(t.numSources) * 3, 1.0f);
    const int64_t count = int64_t(t.numStencils()) * 3;
    std::vector<float> p(count), du(count), dv(count);
    const hnuss::osd::BufferDescriptor d(0, 3, 3);
    for (auto _ : state) {
        if (Threaded)
            hnuss::osd::OmpEvaluator::evalLimitStencils(src.data(), int64_t(src.size()), d, p.data(), count, d,
                                                        du.data(), count, d, dv.data(), count, d, t);
        else
            hnuss::osd::CpuEvaluator::evalLimitStencils(src.data(), int64_t(src.size()), d, p.data(), count, d,
                                                        du.data(), count, d, dv.data(), count, d, t);
        benchmark::DoNotOptimize(p.data());
        benchmark::ClobberMemory();
    }
    state.counters["locations"] = t.numStencils();
}

// a = b + s c on doubles, arrays of 256 MiB each, threaded like the evaluator. Smaller arrays
// measure cache, not memory, here: 3 x 32 MiB gave 33 GB/s, 3 x 128 MiB and more 21-24 GB/s
// (the L3 this VM reports is 480 MiB, shared).
void triad(benchmark::State& state) {
    const size_t n = size_t(256) << 17;
    // First touch on the threads that run the triad (std::vector would fill them on one thread;
    // here that left the second OpenMP thread on the first core for seconds: 12 instead of 24 GB/s).
    std::unique_ptr<double[]> a(new double[n]), b(new double[n]), c(new double[n]);
#pragma omp parallel for schedule(static)
    for (long long i = 0; i < static_cast<long long>(n); ++i) a[i] = 0.0, b[i] = 1.0, c[i] = 2.0;
    for (auto _ : state) {
        const double s = 3.0;
#pragma omp parallel for schedule(static)
        for (long long i = 0; i < static_cast<long long>(n); ++i) a[i] = b[i] + s * c[i];
        benchmark::DoNotOptimize(a.get());
        benchmark::ClobberMemory();
    }
    state.SetBytesProcessed(static_cast<int64_t>(state.iterations() * 3 * n * sizeof(double)));
}

}  // namespace

int main(int argc, char** argv) {
    std::vector<char*> rest;
    for (int i = 0; i < argc; ++i) {
        if (std::strncmp(argv[i], "--grid=", 7) == 0) g_grid = std::max(1, std::atoi(argv[i] + 7));
        else if (std::strncmp(argv[i], "--level=", 8) == 0) g_level = std::max(1, std::atoi(argv[i] + 8));
        else rest.push_back(argv[i]);
    }
    int n = static_cast<int>(rest.size());
    benchmark::Initialize(&n, rest.data());
    benchmark::RegisterBenchmark("hnuss_serial", hnussEval<false>)->Arg(3)->Arg(4)->UseRealTime();
    benchmark::RegisterBenchmark("hnuss_omp", hnussEval<true>)->Arg(3)->Arg(4)->UseRealTime();
#ifdef HNUSS_HAVE_TBB
    benchmark::RegisterBenchmark("hnuss_tbb", tbbEval)->Arg(3)->Arg(4)->UseRealTime();
#endif
#ifdef HNUSS_HAVE_OPENCL
    benchmark::RegisterBenchmark("hnuss_opencl", deviceEval<hnuss::osd::ClBackend>)->Arg(3)->Arg(4)->UseRealTime();
#endif
#ifdef HNUSS_HAVE_VULKAN
    benchmark::RegisterBenchmark("hnuss_vulkan", deviceEval<hnuss::osd::VulkanBackend>)->Arg(3)->Arg(4)->UseRealTime();
#endif
    benchmark::RegisterBenchmark("osd_cpu", osdEval<false>)->Arg(3)->Arg(4)->UseRealTime();
    benchmark::RegisterBenchmark("osd_omp", osdEval<true>)->Arg(3)->Arg(4)->UseRealTime();
    benchmark::RegisterBenchmark("hnuss_limit_serial", limitEval<false>)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("hnuss_limit_omp", limitEval<true>)->UseRealTime()->Unit(benchmark::kMillisecond);
    benchmark::RegisterBenchmark("triad", triad)->UseRealTime();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
