#pragma once
// The tags of an OBJ file ("t NAME COUNTS VALUES...", docs/conventions.md §1): intervals, the
// boundary mode, the face-varying interpolation, holes, corners, creases, and OpenSubdiv's tags that
// do not change this scheme's surface
// (named once in ObjData::warnings); anything else is an error naming the line.
#include <string_view>
#include <vector>

#include "../obj_io.h"
#include "obj_statement.h"

namespace hnuss::far::obj {

class TagReader {
public:
    explicit TagReader(ObjData& data) : data_(data) {}
    // One tag statement (tokens[0] == "t"); vertex and face indices are checked against the mesh
    // later (intervals by the reader at the end, holes and corners by Mesh::fromDescriptor).
    void read(const std::vector<std::string_view>& tokens, const Reporter& at);

    // Lines of the interpolateboundary and facevaryinginterpolateboundary tags, for a conflicting one.
    struct Lines {
        int boundary = 0, faceVarying = 0;
    };

private:
    ObjData& data_;
    Lines lines_;
};

}  // namespace hnuss::far::obj
