#pragma once
// Where a vertex of a refined level comes from: a vertex point, an edge point or a face point of
// the level above (Refiner::origins).

namespace hnuss::far {

enum class ChildKind : unsigned char { Vertex, Edge, Face };
struct ChildOrigin {
    ChildKind kind;
    int index;  // vertex / edge / face of the parent mesh
};

}  // namespace hnuss::far
