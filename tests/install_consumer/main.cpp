// Uses an installed hnuss through find_package(hnuss): builds a 2x2-face quad grid, refines it
// once and prints the vertex counts. Exit status 0 when the counts make sense.
#include <hnuss/far/mesh.h>
#include <hnuss/far/refiner.h>

#include <cstdio>
#include <exception>
#include <utility>

int main() {
    try {
        // 3x3 vertices, row-major; 4 counter-clockwise quads.
        hnuss::far::TopologyDescriptor desc;
        desc.numVertices = 9;
        for (int j = 0; j < 2; ++j) {
            for (int i = 0; i < 2; ++i) {
                const int v = 3 * j + i;
                desc.faceVertexCounts.push_back(4);
                desc.faceVertexIndices.insert(desc.faceVertexIndices.end(),
                                              {v, v + 1, v + 4, v + 3});
            }
        }
        desc.sourceName = "2x2 grid";

        hnuss::far::Mesh mesh = hnuss::far::Mesh::fromDescriptor(desc);
        const int v0 = mesh.numVertices();
        const int f0 = mesh.numFaces();

        hnuss::far::Refiner r(std::move(mesh));
        r.refineTo(1);
        const int v1 = r.mesh(1).numVertices();
        const int f1 = r.mesh(1).numFaces();

        std::printf("level 0: %d vertices, %d faces\n", v0, f0);
        std::printf("level 1: %d vertices, %d faces\n", v1, f1);
        if (v0 != 9 || f0 != 4 || v1 <= v0 || f1 <= f0) {
            std::fprintf(stderr, "hnuss_consumer: unexpected counts\n");
            return 1;
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hnuss_consumer: %s\n", e.what());
        return 1;
    }
}
