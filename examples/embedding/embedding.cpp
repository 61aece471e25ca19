// How a renderer embeds hnuss: build the limit stencil table once, then every frame update the
// control points, evaluate the limit surface (positions and derivatives) and hand the vertices to
// the GPU. The drawing itself is left out (examples/viewer does it with OpenGL); where a renderer
// would upload or bind the results is marked.
//
//   hnuss_embedding MESH.obj     (e.g. examples/data/torus_nonuniform.obj)
// Prints one line; exit status 0 when the evaluation is finite (and CPU and OpenCL agree).
#include <hnuss/far/error.h>
#include <hnuss/far/limit_stencil_factory.h>
#include <hnuss/far/mesh.h>
#include <hnuss/far/obj_io.h>
#include <hnuss/osd_kernels/cpu_evaluator.h>
#ifdef HNUSS_HAVE_OPENCL
#include <hnuss/osd_kernels/opencl/cl_evaluator.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <vector>

using namespace hnuss;

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: hnuss_embedding MESH.obj\n");
        return 2;
    }
    try {
        // --- Once: the control mesh (topology and knot intervals) and the table. ---------------
        const far::ObjData obj = far::readObj(argv[1]);
        const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
        far::LimitStencilFactory factory(mesh);  // default scheme options (far/refine_options.h)

        // Where to sample the limit surface: a (K+1) x (K+1) grid on every face of the domain.
        const int K = 4;
        std::vector<far::LimitLocation> locations;
        for (int f = 0; f < factory.numFaces(); ++f)
            for (int j = 0; j <= K; ++j)
                for (int i = 0; i <= K; ++i) locations.push_back({f, double(i) / K, double(j) / K});
        // Float stencils (computed in double, rounded once): what GPUs and vertex buffers use.
        const far::LimitStencilTable<float> table = factory.createAs<float>(locations);

        // Buffers sized once; reused every frame. Interleaved xyz per point (descriptor 0, 3, 3).
        const int64_t n = mesh.numVertices(), m = int64_t(locations.size());
        std::vector<float> control(3 * n), position(3 * m), du(3 * m), dv(3 * m);
        std::vector<float> vertices(6 * m);  // what the renderer draws: position + normal
        const osd::BufferDescriptor xyz(0, 3, 3);

        for (int frame = 0; frame < 3; ++frame) {
            // --- Every frame: move the control points (here a vertical bob). ------------------
            for (int64_t v = 0; v < n; ++v)
                for (int c = 0; c < 3; ++c)
                    control[3 * v + c] = float(obj.positions[3 * v + c] + (c == 2 ? 0.1 * frame : 0.0));

            // Apply the table: positions, d/du and d/dv of every sample (CPU; OmpEvaluator has
            // the same call with threads).
            osd::CpuEvaluator::evalLimitStencils(control.data(), 3 * n, xyz, position.data(), 3 * m, xyz,
                                                 du.data(), 3 * m, xyz, dv.data(), 3 * m, xyz, table);

            // Normals: du x dv, normalized (the viewer also handles du x dv = 0).
            for (int64_t s = 0; s < m; ++s) {
                const float* a = &du[3 * s];
                const float* b = &dv[3 * s];
                const float nx = a[1] * b[2] - a[2] * b[1], ny = a[2] * b[0] - a[0] * b[2],
                            nz = a[0] * b[1] - a[1] * b[0];
                const float len = std::sqrt(nx * nx + ny * ny + nz * nz);
                const float inv = len > 0 ? 1 / len : 0;
                std::copy(&position[3 * s], &position[3 * s] + 3, &vertices[6 * s]);
                vertices[6 * s + 3] = nx * inv, vertices[6 * s + 4] = ny * inv, vertices[6 * s + 5] = nz * inv;
            }
            // Here a renderer uploads into a vertex buffer it allocated once, e.g.
            //   glBufferSubData(GL_ARRAY_BUFFER, 0, vertices.size() * sizeof(float), vertices.data());
            // and draws 2 K^2 triangles per face (indices made once, like the locations).
        }
        for (float x : vertices)
            if (!std::isfinite(x)) throw std::runtime_error("the evaluation is not finite");

        std::string gpu = "no OpenCL in this build";
#ifdef HNUSS_HAVE_OPENCL
        // The same evaluation on an OpenCL device: the table and the buffers live on the device
        // (made once); each frame writes the control points and reads the results back (or a
        // renderer with CL-GL sharing would bind them instead).
        try {
            auto device = osd::ClDevice::create();
            const osd::ClLimitStencilTable<float> clTable(device, table);
            osd::ClBuffer<float> clControl(device, 3 * n), clPosition(device, 3 * m), clDu(device, 3 * m),
                clDv(device, 3 * m);
            clControl.write(control.data(), 3 * n);  // the last frame's control points
            osd::ClEvaluator::evalLimitStencils(clControl, xyz, clPosition, xyz, &clDu, xyz, &clDv, xyz, clTable);
            std::vector<float> clResult(3 * m);
            clPosition.read(clResult.data(), 3 * m);
            double worst = 0;
            for (int64_t i = 0; i < 3 * m; ++i) worst = std::max(worst, double(std::fabs(clResult[i] - position[i])));
            if (!(worst < 1e-4)) throw std::runtime_error("OpenCL and CPU differ by " + std::to_string(worst));
            gpu = "OpenCL (" + device->description() + ") agrees with the CPU";
        } catch (const far::Error& e) {
            gpu = std::string("OpenCL not available (") + e.what() + ")";
        }
#endif
        std::printf("hnuss_embedding: %d faces, %lld samples, %lld stencil weights, 3 frames; %s\n",
                    factory.numFaces(), static_cast<long long>(m),
                    static_cast<long long>(table.weights.size()), gpu.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hnuss_embedding: %s\n", e.what());
        return 1;
    }
}
