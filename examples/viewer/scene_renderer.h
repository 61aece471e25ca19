#pragma once
// Draws the limit surface (shaded, with patch boundary lines), the control cage (its edges, those
// with crease tags in green, the selected knot strip highlighted, its vertices) and the EPs (discs on the limit surface and on
// the cage). Buffers are sized when the tessellation or the mesh changes (setSurfaceLayout,
// setCage) and only overwritten every frame (uploadSurface, uploadCage): no per-frame allocation.
#include <cstdint>
#include <vector>

#include "control_cage.h"
#include "gl_objects.h"
#include "limit_tessellation.h"
#include "orbit_camera.h"

namespace hnuss::viewer {

struct SceneStyle {
    bool cage = true;
    bool extraordinaryPoints = true;
    bool patchLines = true;
    bool checker = false;  // a checker through the texture coordinates (needs them)
};

// Background colour of every frame (the screenshot tests find the surface against it).
constexpr float kBackground[3] = {0.11f, 0.12f, 0.14f};

class SceneRenderer {
public:
    SceneRenderer();  // compiles the programs: needs a current GL context

    void setSurfaceLayout(const TessellationLayout& layout, const std::vector<uint32_t>& epSamples);
    void setCage(const ControlCage& cage);
    void setHighlightedEdges(const std::vector<int>& edges, const ControlCage& cage);

    void uploadSurface(const std::vector<float>& vertices);  // 6 floats per sample
    void uploadCage(const std::vector<float>& controlPoints);  // 3 floats per control vertex

    // Into the bound framebuffer, over a viewport of width x height.
    void draw(const CameraMatrices& camera, const SceneStyle& style, int width, int height) const;

private:
    GlProgram surfaceProgram_, flatProgram_;
    GlVertexArray surfaceVao_, cageVao_;
    GlBuffer surfaceVertices_, surfaceUv_, surfaceTexture_, surfaceTriangles_, epSurfaceIndices_;
    GlBuffer cageVertices_, cageEdges_, cageHighlight_, cageEps_, cageCreases_;
    GlVertexArray epSurfaceVao_;
    int64_t surfaceFloats_ = 0, cageFloats_ = 0;
    int triangleIndices_ = 0, epSurfaceCount_ = 0;
    int cageEdgeIndices_ = 0, highlightIndices_ = 0, cageEpCount_ = 0, cageVertexCount_ = 0;
    int creaseIndices_ = 0;  // cage edges with crease sharpness, drawn over the cage
};

}  // namespace hnuss::viewer
