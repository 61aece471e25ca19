#pragma once
// Faces that are not part of the limit surface, with OpenSubdiv's meaning: faces tagged as holes
// (`t hole`, TopologyDescriptor::holeFaces) and, with BoundaryInterpolation::None, every face with
// a boundary vertex. They are a mask only: refinement uses their points as before, so every other
// face keeps exactly the surface it has without the mask (its limit depends on interior rules
// alone). LimitStencilFactory::create refuses locations on them, `limitElements`, `hnuss limit` and
// the viewer leave them out, and `hnuss refine` writes their descendants as hole tags, so that the
// refined mesh reloads with the same surface.
#include <string>
#include <vector>

#include "mesh.h"
#include "refine_options.h"

namespace hnuss::far {

class Refiner;

// One flag per face of `control`.
std::vector<char> limitHoles(const Mesh& control, BoundaryInterpolation mode);

// Why face f is not part of the limit ("" if it is), for one-line messages: "face 3 is tagged as a
// hole" or "face 3 touches the boundary at vertex 7 and the boundary interpolation is none".
std::string holeReason(const Mesh& control, BoundaryInterpolation mode, int f);

// One flag per face of refiner.mesh(level): the descendants of the control holes (with the
// refiner's boundary interpolation). A zero-width strip or zero polygon of the hybrid step (no
// area) is a hole where every control face around it is one.
std::vector<char> levelHoles(const Refiner& refiner, int level);

}  // namespace hnuss::far
