#pragma once
// What turns the control cage into the drawn limit surface, without any GL: the current knot
// intervals and first-level rule (-> far::Mesh and far::LimitStencilFactory), the tessellation
// (-> limit stencil table), the evaluator backend holding that table, and every frame's
// evaluation (control points -> backend -> positions, du, dv -> vertices with normals).
//
// Setters rebuild what depends on them and are all-or-nothing: on failure (e.g. an interval
// that far refuses) they throw far::Error and the previous surface stays.
#include <memory>
#include <string>
#include <vector>

#include "control_cage.h"
#include "evaluator_backend.h"
#include "far/limit_stencil_factory.h"
#include "far/refine_options.h"
#include "limit_tessellation.h"
#include "surface_vertices.h"

namespace hnuss::viewer {

struct RebuildInfo {
    double milliseconds = 0;   // mesh + factory (when they changed) + table + backend upload
    bool factoryRebuilt = false;
    int firstLevelFallbacks = 0;  // EPs where Section 4.2 could not be applied (Section 3 used)
    int foldGuardBlends = 0;      // EPs where the fold guard blended it with Section 3
    int64_t tableEntries = 0;     // stencil weights (each with a du and a dv weight)
};

class SurfacePipeline {
public:
    SurfacePipeline(std::shared_ptr<const ControlCage> cage, std::unique_ptr<EvaluatorBackend> backend,
                    int tess, far::FirstLevelRule rule, bool foldGuard = true);
    ~SurfacePipeline();
    SurfacePipeline(const SurfacePipeline&) = delete;
    SurfacePipeline& operator=(const SurfacePipeline&) = delete;

    void setTessellation(int tess);
    void setFirstLevelRule(far::FirstLevelRule rule);
    // Interval of one knot strip (KnotStrips numbering), > 0 near EPs, >= 0 elsewhere (far checks).
    void setStripInterval(int strip, double interval);
    // The new backend gets the current table first; on failure the old one stays.
    void setBackend(std::unique_ptr<EvaluatorBackend> backend);

    // One frame: `controlPoints` (3 floats per control vertex, e.g. animated) -> vertices().
    void evaluate(const std::vector<float>& controlPoints);

    const ControlCage& cage() const { return *cage_; }
    const far::Mesh& mesh() const { return *mesh_; }  // with the current intervals
    const std::vector<double>& stripIntervals() const { return intervals_; }
    int tessellation() const { return layout_.tess; }
    far::FirstLevelRule firstLevelRule() const { return rule_; }
    // Whether the fold guard (far/fold_guard.h) runs on the cage's rest pose at each rebuild.
    bool foldGuard() const { return foldGuard_; }
    const TessellationLayout& layout() const { return layout_; }
    const std::vector<uint32_t>& extraordinarySamples() const { return epSamples_; }
    const SurfaceVertices& vertices() const { return vertices_; }
    const EvaluatorBackend& backend() const { return *backend_; }
    const RebuildInfo& lastRebuild() const { return lastRebuild_; }

private:
    void rebuild(int tess, far::FirstLevelRule rule, const std::vector<double>& intervals);

    std::shared_ptr<const ControlCage> cage_;
    std::unique_ptr<EvaluatorBackend> backend_;
    std::vector<double> intervals_;
    far::FirstLevelRule rule_ = far::FirstLevelRule::Section42;
    bool foldGuard_ = true;
    std::unique_ptr<far::Mesh> mesh_;
    std::unique_ptr<far::LimitStencilFactory> factory_;
    TessellationLayout layout_;
    std::vector<uint32_t> epSamples_;
    std::shared_ptr<const LimitTable> table_;
    RebuildInfo lastRebuild_;
    int stride_ = 3;
    std::vector<float> sources_;  // control points as the backend reads them
    LimitSamples samples_;
    SurfaceVertices vertices_;
};

}  // namespace hnuss::viewer
