#pragma once
// Polygon-mesh topology with one knot interval per edge: a half-edge structure built once from a
// TopologyDescriptor (validated: manifold, consistently oriented, no degenerate faces, intervals
// finite and >= 0, opposite edges of every quad equal along each strip). Immutable afterwards.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "topology_descriptor.h"

namespace hnuss::far {

// Faces with one interval per corner (the edge from corner k to k+1): what refinement produces.
// Building the half-edge structure from it is the costly part of a level, so the finest level is
// built only when asked for.
struct FaceList {
    int numVertices = 0;
    std::vector<int> counts, indices;
    std::vector<double> cornerIntervals;  // one per corner, or empty and then:
    std::vector<double> faceIntervals;    // two per face: edges 0 and 1 (2, 3 equal; non-quads 0)
};

class Mesh {
public:
    // Validates and builds. Throws Error naming the vertex / edge / face (and OBJ line) at fault.
    // Intervals: tags are propagated across quads to opposite edges (whole strips); edges that no
    // tag reaches get `defaultInterval`. Two tags that disagree along one strip are an error.
    static Mesh fromDescriptor(const TopologyDescriptor& desc, double defaultInterval = 1.0);

    // Builds without tag propagation from one interval per face corner (the edge from corner k to
    // corner k+1, in faceVertexIndices order); the two sides of an edge must agree. Used by
    // refinement, whose children carry exact intervals. Validates the same way.
    static Mesh fromFacesAndIntervals(int numVertices, const std::vector<int>& faceVertexCounts,
                                      const std::vector<int>& faceVertexIndices,
                                      const std::vector<double>& cornerIntervals);

    static Mesh fromFaceList(const FaceList& faces);

    // This mesh with the sharpness a refinement step left (per vertex, per edge; empty for none),
    // so that the next step reads it as it reads the tags of a file. Throws Error on a size that
    // does not match the mesh.
    Mesh withSharpness(std::vector<double> vertices, std::vector<double> edges) &&;

    int numVertices() const { return numVertices_; }
    int numFaces() const { return static_cast<int>(faceOffsets_.size()) - 1; }
    int numEdges() const { return static_cast<int>(edgeHalfEdge_.size()); }
    int numHalfEdges() const { return static_cast<int>(heVertex_.size()); }

    // Faces: corners in file order; half-edge faceOffset(f)+k runs from corner k to corner k+1.
    int faceSize(int f) const { return faceOffsets_[f + 1] - faceOffsets_[f]; }
    int faceOffset(int f) const { return faceOffsets_[f]; }
    int faceVertex(int f, int k) const { return heVertex_[faceOffsets_[f] + k]; }
    int faceEdge(int f, int k) const { return heEdge_[faceOffsets_[f] + k]; }

    // Half-edges.
    int heVertex(int h) const { return heVertex_[h]; }  // origin
    int heTip(int h) const { return heVertex_[heNext(h)]; }
    int heFace(int h) const { return heFace_[h]; }
    int heEdge(int h) const { return heEdge_[h]; }
    int heTwin(int h) const { return heTwin_[h]; }  // -1 on the boundary
    int heNext(int h) const { return heNext_[h]; }
    int hePrev(int h) const;
    double heInterval(int h) const { return edgeInterval_[heEdge_[h]]; }

    // Edges.
    std::array<int, 2> edgeVertices(int e) const;
    double edgeInterval(int e) const { return edgeInterval_[e]; }
    int edgeHalfEdge(int e) const { return edgeHalfEdge_[e]; }  // one of its half-edges
    bool isBoundaryEdge(int e) const { return heTwin_[edgeHalfEdge_[e]] < 0; }
    // Faces tagged as holes (TopologyDescriptor::holeFaces; only fromDescriptor sets them).
    bool isHole(int f) const { return !faceIsHole_.empty() && faceIsHole_[f] != 0; }
    bool hasHoles() const { return !faceIsHole_.empty(); }
    // Vertex sharpness of corner tags (TopologyDescriptor::corners, or withSharpness).
    double vertexSharpness(int v) const { return vertexSharpness_.empty() ? 0.0 : vertexSharpness_[v]; }
    bool hasSharpVertices() const { return !vertexSharpness_.empty(); }
    // Edge sharpness of crease tags (TopologyDescriptor::creases, or withSharpness).
    double edgeSharpness(int e) const { return edgeSharpness_.empty() ? 0.0 : edgeSharpness_[e]; }
    bool hasSharpEdges() const { return !edgeSharpness_.empty(); }
    const std::vector<double>& edgeIntervals() const { return edgeInterval_; }

    // Vertices. The edges around v in rotation order (slot k+1 follows slot k through the face
    // vertexFace(v, k)); a boundary vertex's fan starts and ends on its two boundary edges, so it
    // has faces = valence - 1, an interior vertex faces = valence.
    bool isBoundaryVertex(int v) const { return vertexIsBoundary_[v] != 0; }
    int valence(int v) const { return vertexOffsets_[v + 1] - vertexOffsets_[v]; }
    int vertexFaceCount(int v) const { return valence(v) - (isBoundaryVertex(v) ? 1 : 0); }
    int vertexEdge(int v, int k) const { return vertexEdge_[vertexOffsets_[v] + k]; }
    int vertexNeighbor(int v, int k) const { return vertexNeighbor_[vertexOffsets_[v] + k]; }
    // Face between slots k and k+1 (k < vertexFaceCount), and the half-edge of that face leaving v.
    int vertexFace(int v, int k) const { return heFace_[vertexCorner_[vertexOffsets_[v] + k]]; }
    int vertexCorner(int v, int k) const { return vertexCorner_[vertexOffsets_[v] + k]; }
    // Slot of edge e around v, or -1.
    int vertexEdgeSlot(int v, int e) const;

    // The edge that continues the parametric line of edge e through v: across an interior valence-4
    // vertex, or along the boundary through a boundary vertex of two faces or more (a boundary EP
    // included). -1 where the line ends (EP, corner, or an interior edge arriving at the boundary).
    int continuationEdge(int v, int e) const;
    // Interval of continuationEdge(w, e). Where the line ends at w: on the boundary the interval of
    // e itself (the mirrored phantom of the open end condition, docs/scheme.md "Open boundaries"); at an EP,
    // where e is spoke i, (d_{i-2} + d_{i+2}) / 2, the average Eq 5 uses in ω_i (docs/shape.md).
    double intervalBeyond(int w, int e) const;
    // The vertex at the other end of edge e from v.
    int otherVertex(int e, int v) const;

    // Bytes held by this mesh's arrays (capacities), for memory accounting.
    int64_t memoryBytes() const;

private:
    int numVertices_ = 0;
    std::vector<int> faceOffsets_{0};
    std::vector<int> heVertex_, heFace_, heEdge_, heTwin_, heNext_;
    std::vector<int> edgeHalfEdge_;
    std::vector<double> edgeInterval_;
    std::vector<int> vertexOffsets_{0};
    std::vector<int> vertexCorner_;  // outgoing half-edge per slot, -1 in a boundary fan's last slot
    std::vector<int> vertexNeighbor_;
    std::vector<int> vertexEdge_;
    std::vector<char> vertexIsBoundary_;
    std::vector<char> faceIsHole_;  // empty without holes
    std::vector<double> vertexSharpness_;  // empty without corner tags
    std::vector<double> edgeSharpness_;    // empty without crease tags

    void build(int numVertices, const std::vector<int>& counts, const std::vector<int>& indices,
               const std::vector<int>* faceLines, const std::vector<int>* vertexLines,
               const std::string& sourceName);
};

}  // namespace hnuss::far
