#include "control_cage.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "far/error.h"

namespace hnuss::viewer {

Bounds boundsOf(const std::vector<double>& positions) {
    Bounds b;
    if (positions.size() < 3) return b;
    double lo[3] = {positions[0], positions[1], positions[2]};
    double hi[3] = {lo[0], lo[1], lo[2]};
    for (size_t i = 0; i < positions.size(); ++i) {
        lo[i % 3] = std::min(lo[i % 3], positions[i]);
        hi[i % 3] = std::max(hi[i % 3], positions[i]);
    }
    b.center = {float((lo[0] + hi[0]) / 2), float((lo[1] + hi[1]) / 2), float((lo[2] + hi[2]) / 2)};
    b.extent = {float(hi[0] - lo[0]), float(hi[1] - lo[1]), float(hi[2] - lo[2])};
    double r2 = 0;
    for (size_t v = 0; v + 2 < positions.size(); v += 3) {
        const double d[3] = {positions[v] - b.center.x, positions[v + 1] - b.center.y,
                             positions[v + 2] - b.center.z};
        r2 = std::max(r2, d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    }
    b.radius = r2 > 0 ? float(std::sqrt(r2)) : 1.0f;
    return b;
}

std::string withMeshName(const std::string& path, const std::string& message) {
    const std::string name = std::filesystem::path(path).filename().string();
    return message.find(name) == std::string::npos ? name + ": " + message : message;
}

ControlCage loadControlCage(const std::string& path) {
    ControlCage cage;
    cage.path = path;
    cage.obj = far::readObj(path);
    for (const std::string& w : cage.obj.warnings) std::cerr << "hnuss_viewer: warning: " << w << "\n";
    try {
        cage.mesh = far::Mesh::fromDescriptor(cage.obj.topology);
    } catch (const far::Error& e) {
        // The library names the vertex / edge / face; add the file when it did not.
        throw far::Error(withMeshName(path, e.what()));
    }
    cage.strips = findKnotStrips(cage.mesh);
    for (int e = 0; e < cage.mesh.numEdges(); ++e) {
        const auto ends = cage.mesh.edgeVertices(e);
        cage.edgeIndices.push_back(static_cast<uint32_t>(ends[0]));
        cage.edgeIndices.push_back(static_cast<uint32_t>(ends[1]));
    }
    // Boundary vertices of valence 2 and 3 are regular, and boundary EPs are refused by far.
    for (int v = 0; v < cage.mesh.numVertices(); ++v)
        if (!cage.mesh.isBoundaryVertex(v) && cage.mesh.valence(v) != 4)
            cage.extraordinaryVertices.push_back(v);
    cage.bounds = boundsOf(cage.obj.positions);
    return cage;
}

}  // namespace hnuss::viewer
