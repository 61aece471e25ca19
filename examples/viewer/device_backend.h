#pragma once
// A GPU backend of the viewer over any of hnuss's device evaluators (OpenCL, Vulkan): `Api` names
// the device, buffer, limit-table and evaluator types, the command-line name and a label. Device
// buffers are made once per table; every frame writes the control points into the source buffer
// and reads the three results back (blocking), which is what a renderer without GL interop does.
#include <algorithm>
#include <memory>
#include <string>

#include "evaluator_backend.h"
#include "osd_kernels/buffer_descriptor.h"

namespace hnuss::viewer {

template <class Api>
class DeviceBackend final : public EvaluatorBackend {
    using Buffer = typename Api::Buffer;

public:
    DeviceBackend() : device_(Api::Device::create()) {}
    std::string name() const override { return Api::name; }
    std::string description() const override { return std::string(Api::label) + ", " + device_->description(); }

    void setTable(std::shared_ptr<const LimitTable> table, int numSources, int stride) override {
        // Build everything first, so that a failure leaves the previous table in use.
        auto deviceTable = std::make_unique<typename Api::LimitTable>(device_, *table);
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
        Api::Evaluator::evalLimitStencils(*src_, desc, *results_[0], desc, results_[1].get(), desc,
                                          results_[2].get(), desc, *table_);
        results_[0]->read(out.position.data(), count);
        results_[1]->read(out.du.data(), count);
        results_[2]->read(out.dv.data(), count);
    }

private:
    std::shared_ptr<typename Api::Device> device_;
    std::unique_ptr<typename Api::LimitTable> table_;
    std::unique_ptr<Buffer> src_;
    std::unique_ptr<Buffer> results_[3];
    int numSources_ = 0, numStencils_ = 0, stride_ = 3;
};

}  // namespace hnuss::viewer
