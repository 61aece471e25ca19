#pragma once
// Where the limit surface is sampled and how the samples are drawn, as `hnuss limit --tess K`
// does it: per face of the evaluation domain (the control quads, then the NURSS quads of non-quad
// faces; far/limit_stencil_table.h), (K+1)^2 samples row-major (v outer, u inner) at u = i/K,
// v = j/K, and 2 K^2 triangles. Faces are not welded: a boundary shared by two faces is sampled
// by each at coinciding positions (the limit surface is continuous), which keeps every face's
// grid independent and its normals exactly those of its own parameterization. Faces that are not
// part of the limit (holes, far/limit_holes.h) get no samples.
#include <cstdint>
#include <vector>

#include "far/limit_stencil_table.h"
#include "far/mesh.h"

namespace hnuss::viewer {

struct TessellationLayout {
    int tess = 0;
    int numFaces = 0;  // of the domain, holes included
    int samplesPerFace = 0;
    std::vector<int> firstSample;               // per domain face, -1 for a hole
    std::vector<far::LimitLocation> locations;  // one per sample
    std::vector<uint32_t> triangles;            // 3 per triangle, oriented like the face
    std::vector<float> uv;                      // 2 per sample: the face parameters (patch lines)
    std::vector<float> texture;                 // 2 per sample: the mesh's texture coordinates, or empty
    // Per sample: the sample one step nearer its face's centre, where a degenerate normal
    // (du x dv = 0, e.g. on a zero knot interval) borrows one from (surface_normals.h).
    std::vector<uint32_t> towardCentre;
    int numSamples() const { return static_cast<int>(locations.size()); }
};

constexpr int kMinTess = 1;
constexpr int kMaxTess = 64;

// Throws far::Error if tess is outside [kMinTess, kMaxTess]. `holes`: one flag per domain face
// (LimitStencilFactory::isHole), or empty for none.
TessellationLayout makeTessellationLayout(int numDomainFaces, int tess, const std::vector<char>& holes = {});

// Samples that lie at extraordinary points of the limit surface: control vertices of interior
// valence != 4 and the face points of non-quad faces (the EPs the NURSS pre-step makes).
std::vector<uint32_t> extraordinarySamples(const far::Mesh& control, const TessellationLayout& layout);

}  // namespace hnuss::viewer
