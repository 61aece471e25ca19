#pragma once
// The same control mesh for OpenSubdiv: its TopologyDescriptor views hnuss's descriptor arrays
// (no copy), so both libraries in a benchmark read identical topology.
#include <opensubdiv/far/topologyDescriptor.h>

#include "far/topology_descriptor.h"

namespace hnuss::bench {

inline OpenSubdiv::Far::TopologyDescriptor osdDescriptor(const far::TopologyDescriptor& desc) {
    OpenSubdiv::Far::TopologyDescriptor d;
    d.numVertices = desc.numVertices;
    d.numFaces = static_cast<int>(desc.faceVertexCounts.size());
    d.numVertsPerFace = desc.faceVertexCounts.data();
    d.vertIndicesPerFace = desc.faceVertexIndices.data();
    return d;
}

}  // namespace hnuss::bench
