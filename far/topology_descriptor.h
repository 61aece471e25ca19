#pragma once
// Plain description of a control mesh, in the spirit of OpenSubdiv's TopologyDescriptor: face
// sizes, 0-based face-vertex indices, knot intervals given on some edges, optional rational
// weights. Mesh::fromDescriptor validates it and propagates intervals along quad strips.
#include <cstdint>
#include <string>
#include <vector>

namespace hnuss::far {

// A knot interval given for the edge between two vertices (0-based, either order).
struct IntervalTag {
    int vertex0 = 0;
    int vertex1 = 0;
    double value = 1.0;
    int sourceLine = 0;  // line of the OBJ file it came from, 0 if none (for messages)
};

// OpenSubdiv's vertex sharpness (`t corner`): sharp (the vertex point stays put) for floor(s)
// levels, blended with the smooth rule by the fraction at the next, smooth after;
// s >= kInfiniteSharpness is sharp at every level (far/internal/corner_rule.h).
struct CornerTag {
    int vertex = 0;
    double sharpness = 0.0;
    int sourceLine = 0;
};
constexpr double kInfiniteSharpness = 10.0;  // OpenSubdiv's Sdc::Crease::SHARPNESS_INFINITE

// OpenSubdiv's edge sharpness (`t crease`), one per edge of a chain: the edge and its children
// follow the sharp rules for floor(s) levels, blend at the next, are smooth after
// (far/internal/crease_rule.h).
struct CreaseTag {
    int vertex0 = 0;
    int vertex1 = 0;
    double sharpness = 0.0;
    int sourceLine = 0;
};

// Data that differs per face corner (texture coordinates with seams; OpenSubdiv's
// Far::TopologyDescriptor::FVarChannel): one value index per face corner, in faceVertexIndices
// order, into a table of numValues values that the caller keeps (any width). Where the corners at
// a vertex carry different values the channel has a seam (far/face_varying.h).
struct FaceVaryingChannel {
    std::string name;               // for messages ("uv" for an OBJ's vt)
    int numValues = 0;
    std::vector<int> valueIndices;  // one per face corner, 0-based
};

struct TopologyDescriptor {
    int numVertices = 0;
    std::vector<int> faceVertexCounts;   // one entry per face
    std::vector<int> faceVertexIndices;  // concatenated, 0-based, counter-clockwise
    std::vector<IntervalTag> intervals;  // edges reached by no tag (directly or along a strip) get 1
    // Faces that are not part of the limit surface (OpenSubdiv's hole tag): they still support
    // their neighbours, which keep the surface they have without the tag (far/limit_holes.h).
    std::vector<int> holeFaces;
    std::vector<int> holeSourceLines;    // optional, one per holeFaces entry: OBJ line, for messages
    std::vector<CornerTag> corners;      // a vertex tagged twice keeps the last value (OpenSubdiv's)
    std::vector<CreaseTag> creases;      // an edge tagged twice keeps the last value
    std::vector<int> faceSourceLines;    // optional, one per face: OBJ line, for messages
    std::vector<int> vertexSourceLines;  // optional, one per vertex: OBJ line, for messages
    std::vector<FaceVaryingChannel> faceVarying;  // channels, each refined on its own (face_varying.h)
    std::string sourceName;              // optional: file name used in messages
};

}  // namespace hnuss::far
