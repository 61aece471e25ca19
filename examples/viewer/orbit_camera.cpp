#include "orbit_camera.h"

#include <algorithm>
#include <cmath>

namespace hnuss::viewer {

namespace {
// The wave moves points by 12% of the radius: frame a little more than the rest shape.
constexpr float kFitMargin = 1.2f;
}  // namespace

void OrbitCamera::fit(const Bounds& bounds, float aspect) {
    target = bounds.center;
    radius = bounds.radius * kFitMargin;
    const float fovx = 2 * std::atan(std::tan(fovy / 2) * aspect);
    distance = radius / std::sin(std::min(fovy, fovx) / 2);
}

void OrbitCamera::orbit(float dxPixels, float dyPixels) {
    yaw -= 0.008f * dxPixels;
    pitch = std::clamp(pitch + 0.008f * dyPixels, -1.5f, 1.5f);
}

void OrbitCamera::zoom(float wheelSteps) {
    distance = std::clamp(distance * std::pow(0.9f, wheelSteps), 0.05f * radius, 50.0f * radius);
}

CameraMatrices OrbitCamera::matrices(float aspect) const {
    const Vec3 offset{std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw)};
    const Vec3 eye = target + distance * offset;
    const float zNear = std::max(0.01f * radius, distance - 2.5f * radius);
    const float zFar = distance + 2.5f * radius;
    return {lookAt(eye, target, {0, 1, 0}), perspective(fovy, aspect, zNear, zFar)};
}

}  // namespace hnuss::viewer
