#pragma once
// OBJ with OpenSubdiv-style tags (docs/conventions.md §1): "v x y z [w]", "vt u [v]", "f a b c ..."
// (1-based, a/b/c forms accepted: b is the texture index, kept; c the normal's, whose "vn" lines are
// dropped with a warning), "t interval 2/1/0 i j d" (0-based vertex indices), "t interpolateboundary 1/0/0 N"
// (OpenSubdiv's boundary mode). Other "t" tags are errors.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "refine_options.h"
#include "topology_descriptor.h"

namespace hnuss::far {

class Mesh;

struct ObjData {
    TopologyDescriptor topology;
    std::vector<double> positions;  // 3 per vertex
    std::vector<double> weights;    // 1 per vertex if any "v" line had a w, else empty
    // "vt u [v]" values, 2 per line, when the faces use them (f a/b): their indices are the
    // face-varying channel "uv" of `topology` (TopologyDescriptor::faceVarying).
    std::vector<double> uvs;
    // "t interpolateboundary 1/0/0 N" if the file has one (OpenSubdiv's boundary mode,
    // refine_options.h); repeated tags must agree.
    std::optional<BoundaryInterpolation> boundaryInterpolation;
    // "t facevaryinginterpolateboundary 1/0/0 N" if the file has one (RefineOptions::faceVarying,
    // with the numbers of OpenSubdiv's shapes: docs/conventions.md §1); repeated tags must agree.
    std::optional<FaceVaryingInterpolation> faceVarying;
    // One line per tag name that OpenSubdiv defines and that does not change this scheme's surface
    // ("FILE:LINE: tag 'smoothtriangles' ignored: ..."), first occurrence; the tools print them.
    std::vector<std::string> warnings;
};

// Throws Error("FILE:LINE: what is wrong") on malformed input.
ObjData readObj(const std::string& path);
ObjData parseObj(std::istream& in, const std::string& sourceName);

// Writes positions (3 per vertex), optional weights (1 per vertex, may be null) and one
// "t interval" tag per edge of the mesh, so that the file reloads with the same intervals; the
// first line gives the counts and the last ends the file, so that parseObj refuses a copy that was
// cut short (docs/conventions.md §1).
// One "t corner" tag per vertex of positive `sharpness` (one value per vertex, or empty for none;
// null: the mesh's own, Mesh::vertexSharpness), one "t crease" per edge of positive
// `edgeSharpness` (the same way, Mesh::edgeSharpness), one "t hole" tag per face flagged in `holes` (one
// flag per face; null: the mesh's own hole tags, Mesh::isHole). With `boundary`, the file ends with
// its "t interpolateboundary" tag, so that it reloads with that mode.
// With `texture`, "vt u v" lines (texture->uvs, 2 per value) and "f a/b" corners
// (texture->corners, one 0-based value index per face corner, in face order).
struct ObjTexture {
    std::vector<double> uvs;
    std::vector<int> corners;
    // Written as "t facevaryinginterpolateboundary 1/0/0 N" when set, so that the file reloads
    // with the same option.
    std::optional<FaceVaryingInterpolation> interpolation;
};
void writeObj(std::ostream& out, const Mesh& mesh, const std::vector<double>& positions,
              const std::vector<double>* weights = nullptr,
              std::optional<BoundaryInterpolation> boundary = std::nullopt,
              const std::vector<char>* holes = nullptr, const std::vector<double>* sharpness = nullptr,
              const std::vector<double>* edgeSharpness = nullptr, const ObjTexture* texture = nullptr);

}  // namespace hnuss::far
