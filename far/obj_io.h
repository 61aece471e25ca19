#pragma once
// OBJ with OpenSubdiv-style tags (docs/conventions.md §1): "v x y z [w]", "f a b c ..." (1-based, a/b/c forms
// accepted), "t interval 2/1/0 i j d" (0-based vertex indices). Unknown "t" tags are errors.
#include <iosfwd>
#include <string>
#include <vector>

#include "topology_descriptor.h"

namespace hnuss::far {

class Mesh;

struct ObjData {
    TopologyDescriptor topology;
    std::vector<double> positions;  // 3 per vertex
    std::vector<double> weights;    // 1 per vertex if any "v" line had a w, else empty
};

// Throws Error("FILE:LINE: what is wrong") on malformed input.
ObjData readObj(const std::string& path);
ObjData parseObj(std::istream& in, const std::string& sourceName);

// Writes positions (3 per vertex), optional weights (1 per vertex, may be null) and one
// "t interval" tag per edge of the mesh, so that the file reloads with the same intervals; the
// first line gives the counts and the last ends the file, so that parseObj refuses a copy that was
// cut short (docs/conventions.md §1).
void writeObj(std::ostream& out, const Mesh& mesh, const std::vector<double>& positions,
              const std::vector<double>* weights = nullptr);

}  // namespace hnuss::far
