// The CPU backends: the serial reference (osd::CpuEvaluator) and the OpenMP one (osd::OmpEvaluator).
// Both read the host control points in place, so their "source upload" costs nothing.
#include <memory>
#include <string>
#include <utility>

#include "evaluator_backend.h"
#include "osd_kernels/cpu_evaluator.h"
#include "osd_kernels/omp_evaluator.h"

namespace hnuss::viewer {

namespace {

// Evaluator: a type with CpuEvaluator's static evalLimitStencils (the two share one signature).
template <class Evaluator>
class CpuBackend final : public EvaluatorBackend {
public:
    CpuBackend(std::string name, std::string description)
        : name_(std::move(name)), description_(std::move(description)) {}
    std::string name() const override { return name_; }
    std::string description() const override { return description_; }

    void setTable(std::shared_ptr<const LimitTable> table, int numSources, int stride) override {
        table_ = std::move(table);
        numSources_ = numSources;
        stride_ = stride;
    }

    void evaluate(const float* sources, LimitSamples& out) override {
        const int64_t count = int64_t(table_->numStencils()) * stride_;
        for (auto* v : {&out.position, &out.du, &out.dv})
            if (int64_t(v->size()) != count) v->resize(size_t(count));
        const osd::BufferDescriptor desc(0, stride_, stride_);
        Evaluator::evalLimitStencils(sources, int64_t(numSources_) * stride_, desc,
                                     out.position.data(), count, desc, out.du.data(), count, desc,
                                     out.dv.data(), count, desc, *table_);
    }

private:
    std::string name_, description_;
    std::shared_ptr<const LimitTable> table_;
    int numSources_ = 0, stride_ = 3;
};

}  // namespace

std::unique_ptr<EvaluatorBackend> makeSerialBackend() {
    return std::make_unique<CpuBackend<osd::CpuEvaluator>>("serial", "CPU, serial (the reference)");
}

std::unique_ptr<EvaluatorBackend> makeOpenMpBackend() {
    return std::make_unique<CpuBackend<osd::OmpEvaluator>>(
        "openmp", "CPU, OpenMP, " + std::to_string(osd::OmpEvaluator::numThreads()) + " threads");
}

}  // namespace hnuss::viewer
