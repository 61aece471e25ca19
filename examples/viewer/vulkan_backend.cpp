// The Vulkan backend (osd::VulkanEvaluator; lavapipe on the CPU in CI). Device buffers are made
// once per table; every frame writes the control points into the source buffer and reads the three
// results back (blocking), which is what a renderer without Vulkan-GL interop does.
#include <algorithm>
#include <memory>
#include <string>

#include "evaluator_backend.h"
#include "osd_kernels/vulkan/vk_evaluator.h"

namespace hnuss::viewer {

namespace {

class VulkanBackend final : public EvaluatorBackend {
public:
    VulkanBackend() : device_(osd::VulkanDevice::create()) {}
    std::string name() const override { return "vulkan"; }
    std::string description() const override { return "Vulkan, " + device_->description(); }

    void setTable(std::shared_ptr<const LimitTable> table, int numSources, int stride) override {
        // Build everything first, so that a failure leaves the previous table in use.
        auto deviceTable = std::make_unique<osd::VulkanLimitStencilTable<float>>(device_, *table);
        const int64_t outCount = int64_t(table->numStencils()) * stride;
        auto src =
            std::make_unique<osd::VulkanBuffer<float>>(device_, std::max<int64_t>(1, int64_t(numSources) * stride));
        std::unique_ptr<osd::VulkanBuffer<float>> results[3];
        for (auto& r : results) r = std::make_unique<osd::VulkanBuffer<float>>(device_, std::max<int64_t>(1, outCount));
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
        osd::VulkanEvaluator::evalLimitStencils(*src_, desc, *results_[0], desc, results_[1].get(), desc,
                                            results_[2].get(), desc, *table_);
        results_[0]->read(out.position.data(), count);
        results_[1]->read(out.du.data(), count);
        results_[2]->read(out.dv.data(), count);
    }

private:
    std::shared_ptr<osd::VulkanDevice> device_;
    std::unique_ptr<osd::VulkanLimitStencilTable<float>> table_;
    std::unique_ptr<osd::VulkanBuffer<float>> src_;
    std::unique_ptr<osd::VulkanBuffer<float>> results_[3];
    int numSources_ = 0, numStencils_ = 0, stride_ = 3;
};

}  // namespace

std::unique_ptr<EvaluatorBackend> makeVulkanBackend() { return std::make_unique<VulkanBackend>(); }

}  // namespace hnuss::viewer
