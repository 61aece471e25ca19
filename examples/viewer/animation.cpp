#include "animation.h"

#include <algorithm>
#include <cmath>

namespace hnuss::viewer {

namespace {

constexpr double kPi = 3.14159265358979323846;

float component(const Vec3& v, int axis) { return axis == 0 ? v.x : axis == 1 ? v.y : v.z; }

int longestAxis(const Vec3& e) { return e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2); }
int shortestAxis(const Vec3& e) { return e.z <= e.y && e.z <= e.x ? 2 : (e.y <= e.x ? 1 : 0); }

}  // namespace

const char* toString(AnimationKind kind) { return kind == AnimationKind::Twist ? "twist" : "wave"; }

void animateControlPoints(const std::vector<double>& rest, const Bounds& bounds,
                          const AnimationSettings& settings, double seconds, std::vector<float>& out) {
    if (out.size() != rest.size()) out.resize(rest.size());
    const size_t n = rest.size() / 3;
    if (!settings.enabled || settings.amplitude == 0.0f) {
        for (size_t i = 0; i < rest.size(); ++i) out[i] = float(rest[i]);
        return;
    }
    const int along = longestAxis(bounds.extent);
    const double c[3] = {bounds.center.x, bounds.center.y, bounds.center.z};
    const double half = std::max(1e-9, 0.5 * double(component(bounds.extent, along)));
    if (settings.kind == AnimationKind::Twist) {
        const double swing = 0.6 * settings.amplitude * std::sin(2 * kPi * seconds / 4.0);
        const int a1 = (along + 1) % 3, a2 = (along + 2) % 3;
        for (size_t v = 0; v < n; ++v) {
            const double* p = &rest[3 * v];
            const double angle = swing * (p[along] - c[along]) / half;
            const double x = p[a1] - c[a1], y = p[a2] - c[a2];
            const double cs = std::cos(angle), sn = std::sin(angle);
            out[3 * v + along] = float(p[along]);
            out[3 * v + a1] = float(c[a1] + cs * x - sn * y);
            out[3 * v + a2] = float(c[a2] + sn * x + cs * y);
        }
        return;
    }
    const int normal = shortestAxis(bounds.extent) == along ? (along + 2) % 3 : shortestAxis(bounds.extent);
    const double height = 0.12 * settings.amplitude * bounds.radius;
    for (size_t v = 0; v < n; ++v) {
        const double* p = &rest[3 * v];
        const double phase = 2 * kPi * (seconds / 2.0 - 0.75 * (p[along] - c[along]) / half);
        for (int k = 0; k < 3; ++k) out[3 * v + k] = float(p[k]);
        out[3 * v + normal] = float(p[normal] + height * std::sin(phase));
    }
}

}  // namespace hnuss::viewer
