#include "bench_measure.h"

#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

namespace hnuss::cli {

double medianMs(int repeat, const std::function<void()>& call) {
    call();
    std::vector<double> ms;
    for (int i = 0; i < std::max(1, repeat); ++i) {
        const auto t0 = std::chrono::steady_clock::now();
        call();
        ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    std::sort(ms.begin(), ms.end());
    const size_t n = ms.size();
    return n % 2 ? ms[n / 2] : 0.5 * (ms[n / 2 - 1] + ms[n / 2]);
}

TriadResult measureTriad(int repeat, int arrayMiB) {
    const int64_t n = (int64_t(arrayMiB) << 20) / int64_t(sizeof(double));
    // Not std::vector: its value-initialisation would touch the pages on one thread; first touch
    // in the same static schedule as the triad puts them where the threads run.
    std::unique_ptr<double[]> a(new double[size_t(n)]), b(new double[size_t(n)]), c(new double[size_t(n)]);
#pragma omp parallel for schedule(static)
    for (int64_t i = 0; i < n; ++i) a[i] = 0.0, b[i] = 1.0, c[i] = 2.0;
    double* pa = a.get();
    const double* pb = b.get();
    const double* pc = c.get();
    const double s = 3.0;
    const double ms = medianMs(repeat, [&] {
#pragma omp parallel for schedule(static)
        for (int64_t i = 0; i < n; ++i) pa[i] = pb[i] + s * pc[i];
    });
    TriadResult r;
    r.arrayBytes = n * int64_t(sizeof(double));
    r.gbPerSecond = 3.0 * double(r.arrayBytes) / (ms * 1e-3) / 1e9;
    r.threads = omp_get_max_threads();
    return r;
}

namespace {

// A "Name:   123 kB" line of /proc/self/status, in bytes; -1 if absent.
int64_t statusBytes(const char* name) {
    std::ifstream in("/proc/self/status");
    std::string line;
    const std::string key = std::string(name) + ":";
    while (std::getline(in, line))
        if (line.compare(0, key.size(), key) == 0) return std::stoll(line.substr(key.size())) * 1024;
    return -1;
}

}  // namespace

int64_t peakBytesAdded(const std::function<void()>& work) {
    malloc_trim(0);
    const int64_t before = statusBytes("VmRSS");
    bool reset = false;
    {
        std::ofstream clear("/proc/self/clear_refs");
        reset = clear && (clear << "5").flush().good();  // "5": reset the peak RSS to the current RSS
    }
    work();
    const int64_t peak = statusBytes("VmHWM");
    if (!reset || before < 0 || peak < 0) return -1;
    return std::max<int64_t>(0, peak - before);
}

}  // namespace hnuss::cli
