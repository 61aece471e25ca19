#pragma once
// GLSL 4.10 sources of the viewer's drawing (rendering only: evaluation is the backends' job).

namespace hnuss::viewer::shaders {

// The limit surface: positions and normals from the evaluation, face parameters (u, v) for the
// patch boundary lines (the images of the control faces, where the knot lines run).
inline const char* const kSurfaceVertex = R"GLSL(#version 410 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 faceUv;
layout(location = 3) in vec2 textureUv;  // the mesh's texture coordinates' limit (0 without)
uniform mat4 viewMatrix;
uniform mat4 projectionMatrix;
out vec3 viewPosition;
out vec3 viewNormal;
out vec2 uv;
out vec2 texUv;
void main() {
    vec4 p = viewMatrix * vec4(position, 1.0);
    viewPosition = p.xyz;
    viewNormal = mat3(viewMatrix) * normal;  // the view is a rigid motion
    uv = faceUv;
    texUv = textureUv;
    gl_Position = projectionMatrix * p;
}
)GLSL";

inline const char* const kSurfaceFragment = R"GLSL(#version 410 core
in vec3 viewPosition;
in vec3 viewNormal;
in vec2 uv;
in vec2 texUv;
uniform vec3 frontColor;
uniform vec3 backColor;
uniform float patchLines;  // 0: off, 1: on
uniform float checker;     // 0: off, 1: an 8 x 8 checker through the texture coordinates
out vec4 fragColor;
void main() {
    // Two-sided: an open mesh shows its back, and a coarse closed one may fold (docs/shape.md).
    vec3 n = normalize(viewNormal);
    if (!gl_FrontFacing) n = -n;
    vec3 base = gl_FrontFacing ? frontColor : backColor;
    vec2 cell = floor(texUv * 8.0);
    base *= mix(1.0, mix(0.35, 1.0, mod(cell.x + cell.y, 2.0)), checker);
    vec3 toEye = normalize(-viewPosition);
    vec3 key = normalize(vec3(0.45, 0.65, 0.6));
    vec3 fill = normalize(vec3(-0.7, -0.25, 0.45));
    float diffuse = 0.72 * max(dot(n, key), 0.0) + 0.25 * max(dot(n, fill), 0.0) + 0.12;
    float specular = 0.3 * pow(max(dot(n, normalize(key + toEye)), 0.0), 40.0);
    vec3 color = base * diffuse + vec3(specular);
    // Patch boundaries (each face's edges, 1 pixel on each side of them whatever the zoom).
    vec2 w = max(fwidth(uv), vec2(1e-6));
    vec2 d = min(uv, 1.0 - uv) / w;
    float line = 1.0 - clamp(min(d.x, d.y) - 0.25, 0.0, 1.0);
    color = mix(color, color * 0.6, line * patchLines);
    fragColor = vec4(color, 1.0);
}
)GLSL";

// Cage lines and points (control points, EP markers): one colour per draw.
inline const char* const kFlatVertex = R"GLSL(#version 410 core
layout(location = 0) in vec3 position;
uniform mat4 viewMatrix;
uniform mat4 projectionMatrix;
uniform float pointSize;
void main() {
    gl_Position = projectionMatrix * (viewMatrix * vec4(position, 1.0));
    gl_PointSize = pointSize;
}
)GLSL";

inline const char* const kFlatFragment = R"GLSL(#version 410 core
uniform vec3 color;
uniform float roundPoints;  // 1: discs (points), 0: lines
out vec4 fragColor;
void main() {
    if (roundPoints > 0.5 && length(gl_PointCoord - vec2(0.5)) > 0.5) discard;
    fragColor = vec4(color, 1.0);
}
)GLSL";

}  // namespace hnuss::viewer::shaders
