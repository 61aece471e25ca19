// The README's quick start: an OBJ file to points of its limit surface, with the library alone.
//   hnuss_quickstart MESH.obj   prints the limit point at the centre of every face
#include <cstdio>
#include <exception>
#include <vector>

#include "far/limit_stencil_factory.h"
#include "far/obj_io.h"
#include "osd_kernels/cpu_evaluator.h"

int main(int argc, char** argv) try {
    using namespace hnuss;
    if (argc != 2) return std::fprintf(stderr, "usage: hnuss_quickstart MESH.obj\n"), 2;
    const far::ObjData obj = far::readObj(argv[1]);                     // points, faces, knot intervals
    far::LimitStencilFactory factory(far::Mesh::fromDescriptor(obj.topology));
    std::vector<far::LimitLocation> at;                                  // (face, u, v) on the surface
    for (int f = 0; f < factory.numFaces(); ++f) at.push_back({f, 0.5, 0.5});
    const far::LimitStencilTable<double> table = factory.create(at);    // once per mesh
    std::vector<double> limit(3 * at.size());                            // every frame: apply it
    const osd::BufferDescriptor xyz(0, 3, 3);
    osd::CpuEvaluator::evalLimitStencils({obj.positions.data(), int64_t(obj.positions.size()), xyz},
                                         {{limit.data(), int64_t(limit.size()), xyz}}, table);  // du, dv: none
    for (size_t i = 0; i < at.size(); ++i)
        std::printf("face %d: %.6f %.6f %.6f\n", at[i].face, limit[3 * i], limit[3 * i + 1], limit[3 * i + 2]);
    return 0;
} catch (const std::exception& e) {
    std::fprintf(stderr, "hnuss_quickstart: %s\n", e.what());
    return 1;
}
