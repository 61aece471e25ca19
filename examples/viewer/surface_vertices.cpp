#include "surface_vertices.h"

#include <cmath>

#include "vec_math.h"

namespace hnuss::viewer {

namespace {

// Relative tolerance of |du x dv| against |du| |dv|: float evaluation gives ~1e-7 noise, so a
// sine of the angle between du and dv below 1e-5 is treated as parallel.
constexpr float kParallel = 1e-5f;

}  // namespace

void updateSurfaceVertices(const LimitSamples& samples, int stride, const TessellationLayout& layout,
                           SurfaceVertices& surface) {
    const size_t n = size_t(layout.numSamples());
    const bool fresh = surface.data.size() != 6 * n;
    if (fresh) surface.data.assign(6 * n, 0.0f);
    std::vector<float>& vertices = surface.data;
    std::vector<char>& valid = surface.valid;
    valid.assign(n, 0);
    surface.degenerate = 0;
    for (size_t i = 0; i < n; ++i) {
        const float* P = &samples.position[stride * i];
        const float* U = &samples.du[stride * i];
        const float* V = &samples.dv[stride * i];
        Vec3 p{P[0], P[1], P[2]}, du{U[0], U[1], U[2]}, dv{V[0], V[1], V[2]};
        if (stride == 4) {
            // Rational: p = P / w, dp = (dP - p dw) / w.
            const float w = P[3];
            const float inv = w != 0.0f ? 1.0f / w : 0.0f;
            p = inv * p;
            du = inv * (du - U[3] * p);
            dv = inv * (dv - V[3] * p);
        }
        float* out = &vertices[6 * i];
        out[0] = p.x, out[1] = p.y, out[2] = p.z;
        const Vec3 nn = cross(du, dv);
        const float ln = length(nn), scale = length(du) * length(dv);
        if (std::isfinite(ln) && scale > 0.0f && ln > kParallel * scale) {
            out[3] = nn.x / ln, out[4] = nn.y / ln, out[5] = nn.z / ln;
            valid[i] = 1;
        }
    }
    for (size_t i = 0; i < n; ++i) {
        if (valid[i]) continue;
        ++surface.degenerate;
        float* out = &vertices[6 * i];
        size_t j = i;
        for (int steps = 0; steps < layout.tess && !valid[j]; ++steps) j = layout.towardCentre[j];
        if (valid[j]) {
            out[3] = vertices[6 * j + 3], out[4] = vertices[6 * j + 4], out[5] = vertices[6 * j + 5];
        } else if (fresh || !(std::fabs(out[3]) + std::fabs(out[4]) + std::fabs(out[5]) > 0.0f)) {
            out[3] = 0, out[4] = 0, out[5] = 1;
        }  // else: keep the previous frame's normal
    }
}

}  // namespace hnuss::viewer
