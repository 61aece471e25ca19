#pragma once
// The viewer's backend over any of hnuss's evaluators, through their traits (osd::SerialBackend,
// osd::OpenMpBackend, osd::ClBackend, osd::VulkanBackend; osd_kernels/backends/backends.h): `B`
// names the device, buffer, limit-table and evaluator types, the command-line name and a label.
// Buffers are made once per table; every frame writes the control points into the source buffer
// and reads the three results back (blocking), which is what a renderer without GL interop does.
#include <algorithm>
#include <memory>
#include <string>

#include "evaluator_backend.h"
#include "osd_kernels/buffer_descriptor.h"

namespace hnuss::viewer {

template <class B>
class DeviceBackend final : public EvaluatorBackend {
    using Buffer = typename B::template Buffer<float>;
    using Table = typename B::template LimitTable<float>;

public:
    DeviceBackend() : device_(B::createDevice()) {}
    std::string name() const override { return B::kName; }
    std::string description() const override { return std::string(B::kLabel) + ", " + device_->description(); }

    void setTable(std::shared_ptr<const LimitTable> table, int numSources, int stride) override {
        // Build everything first, so that a failure leaves the previous table in use.
        auto deviceTable = std::make_unique<Table>(device_, *table);
        const int64_t outCount = int64_t(table->numStencils()) * stride;
        auto src = std::make_unique<Buffer>(device_, std::max<int64_t>(1, int64_t(numSources) * stride));
        std::unique_ptr<Buffer> results[3];
        for (auto& r : results) r = std::make_unique<Buffer>(device_, std::max<int64_t>(1, outCount));
        table_ = std::move(deviceTable);
        src_ = std::move(src);
        for (int i = 0; i < 3; ++i) results_[i] = std::move(results[i]);
        numSources_ = numSources;
        numStencils_ = table->numStencils();
        stride_ = stride;
    }

    void evaluate(const float* sources, LimitSamples& out) override {
        const int64_t count = int64_t(numStencils_) * stride_;
        for (auto* v : {&out.position, &out.du, &out.dv})
            if (int64_t(v->size()) != count) v->resize(size_t(count));
        if (count == 0) return;
        src_->write(sources, int64_t(numSources_) * stride_);
        const osd::BufferDescriptor desc(0, stride_, stride_);
        B::Evaluator::evalLimitStencils(*src_, desc, *results_[0], desc, results_[1].get(), desc,
                                          results_[2].get(), desc, *table_);
        results_[0]->read(out.position.data(), count);
        results_[1]->read(out.du.data(), count);
        results_[2]->read(out.dv.data(), count);
    }

private:
    std::shared_ptr<typename B::Device> device_;
    std::unique_ptr<Table> table_;
    std::unique_ptr<Buffer> src_;
    std::unique_ptr<Buffer> results_[3];
    int numSources_ = 0, numStencils_ = 0, stride_ = 3;
};

}  // namespace hnuss::viewer
