#pragma once
// Animation of the control points, a pure function of time so that a frame is the same on every
// backend and every run (the headless mode derives time from the frame index).
#include <vector>

#include "control_cage.h"

namespace hnuss::viewer {

enum class AnimationKind { Twist, Wave };
const char* toString(AnimationKind kind);

struct AnimationSettings {
    bool enabled = true;
    AnimationKind kind = AnimationKind::Twist;
    float amplitude = 1.0f;  // 1: a twist of up to +-0.6 rad at the ends, a wave of 12% of the size
};

// `rest`: 3 doubles per control point; `out` gets 3 floats per point (resized only if needed).
// Twist: rotation about the bounding box's longest axis through its centre, the angle growing
// linearly along that axis and swinging with a 4 s period. Wave: a displacement along the
// shortest axis (the normal of a flat mesh), a sine travelling along the longest axis.
void animateControlPoints(const std::vector<double>& rest, const Bounds& bounds,
                          const AnimationSettings& settings, double seconds, std::vector<float>& out);

}  // namespace hnuss::viewer
