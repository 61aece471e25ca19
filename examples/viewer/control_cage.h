#pragma once
// The control mesh as loaded: OBJ data (positions, optional rational weights, interval tags), its
// far::Mesh, knot strips, extraordinary points and the cage's edges for drawing. Immutable; the
// viewer's interval edits make new meshes from it (knot_strips.h).
#include <cstdint>
#include <string>
#include <vector>

#include "far/mesh.h"
#include "far/obj_io.h"
#include "knot_strips.h"
#include "vec_math.h"

namespace hnuss::viewer {

struct Bounds {
    Vec3 center;
    Vec3 extent;       // size of the axis-aligned box
    float radius = 1;  // of the bounding sphere around center
};
Bounds boundsOf(const std::vector<double>& positions);

struct ControlCage {
    std::string path;
    far::ObjData obj;
    far::Mesh mesh;  // with the file's intervals
    KnotStrips strips;
    std::vector<uint32_t> edgeIndices;       // 2 per mesh edge, for GL_LINES
    std::vector<int> extraordinaryVertices;  // interior vertices of valence != 4
    Bounds bounds;
    int numVertices() const { return mesh.numVertices(); }
    bool isRational() const { return !obj.weights.empty(); }
};

// `message` prefixed with the mesh's file name, unless it already names it.
std::string withMeshName(const std::string& path, const std::string& message);

// Throws far::Error naming the file (and line) on bad input.
ControlCage loadControlCage(const std::string& path);

}  // namespace hnuss::viewer
