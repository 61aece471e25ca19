#pragma once
// One interface over hnuss's evaluators, so that the viewer can switch backends at run time.
// A backend gets a limit stencil table once per rebuild (it copies it to its device and sizes
// its buffers there) and then, every frame, control points to evaluate: it writes them into its
// source buffer (no reallocation), applies the stencils for positions, du and dv, and leaves the
// results in host memory for the normals and the GL upload.
//
// Every evaluator of the build is offered through one implementation over its traits
// (device_backend.h, evaluator_backends.cpp).
#include <memory>
#include <string>
#include <vector>

#include "far/limit_stencil_table.h"

namespace hnuss::viewer {

using LimitTable = far::LimitStencilTable<float>;

// Limit samples: numStencils * stride floats each (stride 3, or 4 for a rational mesh's
// homogeneous points).
struct LimitSamples {
    std::vector<float> position, du, dv;
};

class EvaluatorBackend {
public:
    virtual ~EvaluatorBackend() = default;
    virtual std::string name() const = 0;         // as on the command line: "serial"
    virtual std::string description() const = 0;  // for the panel: "OpenMP, 2 threads"
    // Called after every table rebuild. numSources: control points of `stride` floats each.
    virtual void setTable(std::shared_ptr<const LimitTable> table, int numSources, int stride) = 0;
    // Every frame: `sources` holds numSources * stride floats; `out` is resized by the backend
    // only when the table changed.
    virtual void evaluate(const float* sources, LimitSamples& out) = 0;
};

// The names of the backends this build has, in the order the viewer offers them.
std::vector<std::string> backendNames();
// Throws far::Error for an unknown name, or when the backend's device cannot be had (e.g. no
// OpenCL platform), with the reason.
std::unique_ptr<EvaluatorBackend> createBackend(const std::string& name);

}  // namespace hnuss::viewer
