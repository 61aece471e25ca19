#pragma once
// A camera on a sphere around a target: yaw and pitch from mouse drags, distance from the wheel.
// fit() frames a bounding sphere (with room for the animation) in any aspect ratio.
#include "control_cage.h"
#include "vec_math.h"

namespace hnuss::viewer {

struct CameraMatrices {
    Mat4 view, projection;
};

struct OrbitCamera {
    Vec3 target;
    float distance = 5;
    float yaw = 0.6f;     // radians about +y
    float pitch = 0.35f;  // radians above the xz plane
    float fovy = 0.7f;    // vertical field of view, radians
    float radius = 1;     // of what is framed: sets the clip planes

    void fit(const Bounds& bounds, float aspect);
    void orbit(float dxPixels, float dyPixels);
    void zoom(float wheelSteps);
    CameraMatrices matrices(float aspect) const;
};

}  // namespace hnuss::viewer
