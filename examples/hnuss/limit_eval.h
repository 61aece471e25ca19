#pragma once
// Shared by `hnuss eval` and `hnuss limit`: limit positions and derivatives of the control points
// at (face, u, v) locations (rational meshes in homogeneous coordinates, projected back), an
// output file that is removed again when the command fails, and %.17g formatting.
#include <cstddef>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "commands.h"
#include "examples/common/output_file.h"
#include "far/limit_stencil_factory.h"

namespace hnuss::cli {

// Locations per LimitStencilFactory::create() call: bounds the memory of the stencil tables
// whatever the number of locations (the output is streamed batch by batch).
constexpr size_t kLimitBatch = 1 << 16;

// The control points as the limit tables are applied to them: positions (stride 3) or, for a
// rational mesh, homogeneous points (w x, w y, w z, w) (stride 4).
struct ControlPoints {
    std::vector<double> data;
    int stride = 3;
};
ControlPoints controlPoints(const far::ObjData& obj);

// Limit samples, 3 doubles per location each: position, d/du, d/dv (in the face parameters).
struct LimitSamples {
    std::vector<double> position, du, dv;
    size_t size() const { return position.size() / 3; }
};

// Evaluates `locations` (already range-checked by the caller). Errors of the library are
// prefixed with the mesh's file name (rethrowWithMesh); a rational point whose projected weight
// is not > 0, or a position or derivative that is not finite, throws far::Error("<where(i)>: ...").
LimitSamples evaluateLimit(far::LimitStencilFactory& factory, const ControlPoints& points,
                           const std::vector<far::LimitLocation>& locations,
                           const std::string& meshPath,
                           const std::function<std::string(size_t)>& where);

// Appends x as printf("%.17g") (round-trips every double); -0 is written as 0.
void appendNumber(std::string& out, double x);

// A file written by a command, never in place (examples/common/output_file.h).
using tools::OutputFile;

}  // namespace hnuss::cli
