#pragma once
// A cubic B-spline takes knots of multiplicity up to 4 (three zero intervals in a row: a C^-1
// seam, as in NURBS). At multiplicity 5 or more the basis functions of the control points between
// the repeated knots are identically zero: those points have no influence, and the faces of zero
// width between them have no surface at all. Such meshes are refused.
//
// Knot vectors run along the parametric lines of the mesh: chains of edges through interior
// valence-4 vertices and along the boundary through boundary vertices of valence 3
// (Mesh::continuationEdge). Where a line ends at an open boundary the mirrored phantom repeats the
// first two intervals (docs/scheme.md "Open boundaries"), so r zero intervals at that end count as
// r + min(r, 2): one zero strip at the boundary is a triple knot (the clamped end of NURBS IGA),
// two are a knot of multiplicity 5.
#include <string>

#include "../mesh.h"

namespace hnuss::far {

// Throws Error naming the first edge of a run of zero intervals that makes a knot of multiplicity
// 5 or more, the run's length and the end where the mirrored phantom adds to it. `source` (a file
// name, may be empty) prefixes the message.
void checkKnotMultiplicity(const Mesh& mesh, const std::string& source);

}  // namespace hnuss::far
