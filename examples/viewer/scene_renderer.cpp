#include "scene_renderer.h"

#include <stdexcept>
#include <string>

#include "scene_shaders.h"

namespace hnuss::viewer {

namespace {

// Colours (linear RGB, no gamma: what is written is what the PNG holds).
constexpr float kFront[3] = {0.86f, 0.66f, 0.42f};
constexpr float kBack[3] = {0.38f, 0.52f, 0.78f};
constexpr float kCage[3] = {0.55f, 0.58f, 0.62f};
constexpr float kHighlight[3] = {1.0f, 0.45f, 0.1f};
constexpr float kEp[3] = {0.9f, 0.12f, 0.15f};        // on the limit surface
constexpr float kCageEp[3] = {0.62f, 0.22f, 0.24f};   // the control vertex
constexpr float kCrease[3] = {0.1f, 0.75f, 0.3f};     // cage edges with crease tags

void uploadIndices(const GlBuffer& buffer, const std::vector<uint32_t>& indices) {
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer.id());
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indices.size() * sizeof(uint32_t)),
                 indices.empty() ? nullptr : indices.data(), GL_STATIC_DRAW);
}

void setMatrices(GLuint program, const CameraMatrices& camera) {
    glUniformMatrix4fv(glGetUniformLocation(program, "viewMatrix"), 1, GL_FALSE, camera.view.data());
    glUniformMatrix4fv(glGetUniformLocation(program, "projectionMatrix"), 1, GL_FALSE,
                       camera.projection.data());
}

// Overwrites a buffer sized by a set...() call; a size mismatch is a bug of the caller.
void overwrite(const GlBuffer& buffer, int64_t expectedFloats, const std::vector<float>& data,
               const char* what) {
    if (int64_t(data.size()) != expectedFloats)
        throw std::runtime_error(std::string("internal error: ") + what + " has " +
                                 std::to_string(data.size()) + " floats, its buffer " +
                                 std::to_string(expectedFloats));
    glBindBuffer(GL_ARRAY_BUFFER, buffer.id());
    glBufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(data.size() * sizeof(float)), data.data());
}

}  // namespace

SceneRenderer::SceneRenderer()
    : surfaceProgram_(buildProgram("surface", shaders::kSurfaceVertex, shaders::kSurfaceFragment)),
      flatProgram_(buildProgram("flat", shaders::kFlatVertex, shaders::kFlatFragment)) {
    // Surface: interleaved position + normal (per frame), uv (per layout).
    glBindVertexArray(surfaceVao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, surfaceVertices_.id());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(3 * sizeof(float)));
    glBindBuffer(GL_ARRAY_BUFFER, surfaceUv_.id());
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, surfaceTriangles_.id());

    // EP discs on the surface: the same vertex buffer, positions only.
    glBindVertexArray(epSurfaceVao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, surfaceVertices_.id());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float), nullptr);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, epSurfaceIndices_.id());

    glBindVertexArray(cageVao_.id());
    glBindBuffer(GL_ARRAY_BUFFER, cageVertices_.id());
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
    glBindVertexArray(0);
}

void SceneRenderer::setSurfaceLayout(const TessellationLayout& layout,
                                     const std::vector<uint32_t>& epSamples) {
    surfaceFloats_ = int64_t(layout.numSamples()) * 6;
    glBindBuffer(GL_ARRAY_BUFFER, surfaceVertices_.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(surfaceFloats_ * sizeof(float)), nullptr, GL_STREAM_DRAW);
    glBindBuffer(GL_ARRAY_BUFFER, surfaceUv_.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(layout.uv.size() * sizeof(float)), layout.uv.data(),
                 GL_STATIC_DRAW);
    glBindVertexArray(surfaceVao_.id());
    // Texture coordinates: per sample where the mesh has them, else the constant (0, 0).
    if (layout.texture.empty()) {
        glDisableVertexAttribArray(3);
        glVertexAttrib2f(3, 0.0f, 0.0f);
    } else {
        glBindBuffer(GL_ARRAY_BUFFER, surfaceTexture_.id());
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(layout.texture.size() * sizeof(float)), layout.texture.data(),
                     GL_STATIC_DRAW);
        glEnableVertexAttribArray(3);
        glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
    }
    uploadIndices(surfaceTriangles_, layout.triangles);
    triangleIndices_ = int(layout.triangles.size());
    glBindVertexArray(epSurfaceVao_.id());
    uploadIndices(epSurfaceIndices_, epSamples);
    epSurfaceCount_ = int(epSamples.size());
    glBindVertexArray(0);
}

void SceneRenderer::setCage(const ControlCage& cage) {
    cageVertexCount_ = cage.numVertices();
    cageFloats_ = int64_t(cageVertexCount_) * 3;
    glBindBuffer(GL_ARRAY_BUFFER, cageVertices_.id());
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(cageFloats_ * sizeof(float)), nullptr, GL_STREAM_DRAW);
    // Element buffers are bound to a VAO when drawn (one VAO, three index lists).
    glBindVertexArray(cageVao_.id());
    uploadIndices(cageEdges_, cage.edgeIndices);
    cageEdgeIndices_ = int(cage.edgeIndices.size());
    std::vector<uint32_t> eps(cage.extraordinaryVertices.begin(), cage.extraordinaryVertices.end());
    uploadIndices(cageEps_, eps);
    cageEpCount_ = int(eps.size());
    std::vector<uint32_t> creases;
    for (int e = 0; e < cage.mesh.numEdges(); ++e)
        if (cage.mesh.edgeSharpness(e) > 0.0)
            creases.insert(creases.end(), {cage.edgeIndices[2 * size_t(e)], cage.edgeIndices[2 * size_t(e) + 1]});
    uploadIndices(cageCreases_, creases);
    creaseIndices_ = int(creases.size());
    glBindVertexArray(0);
    highlightIndices_ = 0;
}

void SceneRenderer::setHighlightedEdges(const std::vector<int>& edges, const ControlCage& cage) {
    std::vector<uint32_t> indices;
    for (int e : edges) {
        indices.push_back(cage.edgeIndices[2 * size_t(e)]);
        indices.push_back(cage.edgeIndices[2 * size_t(e) + 1]);
    }
    glBindVertexArray(cageVao_.id());
    uploadIndices(cageHighlight_, indices);
    glBindVertexArray(0);
    highlightIndices_ = int(indices.size());
}

void SceneRenderer::uploadSurface(const std::vector<float>& vertices) {
    overwrite(surfaceVertices_, surfaceFloats_, vertices, "the surface");
}

void SceneRenderer::uploadCage(const std::vector<float>& controlPoints) {
    overwrite(cageVertices_, cageFloats_, controlPoints, "the cage");
}

void SceneRenderer::draw(const CameraMatrices& camera, const SceneStyle& style, int width, int height) const {
    glViewport(0, 0, width, height);
    glClearColor(kBackground[0], kBackground[1], kBackground[2], 1.0f);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LEQUAL);
    glDisable(GL_CULL_FACE);
    glEnable(GL_PROGRAM_POINT_SIZE);

    // The surface is pushed back a little so that lines and discs on it win the depth test.
    glUseProgram(surfaceProgram_.id());
    setMatrices(surfaceProgram_.id(), camera);
    glUniform3fv(glGetUniformLocation(surfaceProgram_.id(), "frontColor"), 1, kFront);
    glUniform3fv(glGetUniformLocation(surfaceProgram_.id(), "backColor"), 1, kBack);
    glUniform1f(glGetUniformLocation(surfaceProgram_.id(), "patchLines"), style.patchLines ? 1.0f : 0.0f);
    glUniform1f(glGetUniformLocation(surfaceProgram_.id(), "checker"), style.checker ? 1.0f : 0.0f);
    glEnable(GL_POLYGON_OFFSET_FILL);
    glPolygonOffset(1.0f, 1.0f);
    glBindVertexArray(surfaceVao_.id());
    glDrawElements(GL_TRIANGLES, triangleIndices_, GL_UNSIGNED_INT, nullptr);
    glDisable(GL_POLYGON_OFFSET_FILL);

    const GLuint flat = flatProgram_.id();
    glUseProgram(flat);
    setMatrices(flat, camera);
    const GLint color = glGetUniformLocation(flat, "color");
    const GLint pointSize = glGetUniformLocation(flat, "pointSize");
    const GLint roundPoints = glGetUniformLocation(flat, "roundPoints");
    if (style.cage) {
        glBindVertexArray(cageVao_.id());
        glUniform1f(roundPoints, 0.0f);
        glUniform3fv(color, 1, kCage);
        glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, cageEdges_.id());
        glDrawElements(GL_LINES, cageEdgeIndices_, GL_UNSIGNED_INT, nullptr);
        if (creaseIndices_ > 0) {
            glUniform3fv(color, 1, kCrease);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, cageCreases_.id());
            glDrawElements(GL_LINES, creaseIndices_, GL_UNSIGNED_INT, nullptr);
        }
        if (highlightIndices_ > 0) {
            glUniform3fv(color, 1, kHighlight);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, cageHighlight_.id());
            glDrawElements(GL_LINES, highlightIndices_, GL_UNSIGNED_INT, nullptr);
        }
        glUniform1f(roundPoints, 1.0f);
        glUniform1f(pointSize, 5.0f);
        glUniform3fv(color, 1, kCage);
        glDrawArrays(GL_POINTS, 0, cageVertexCount_);
        if (style.extraordinaryPoints && cageEpCount_ > 0) {
            glUniform1f(pointSize, 7.0f);
            glUniform3fv(color, 1, kCageEp);
            glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, cageEps_.id());
            glDrawElements(GL_POINTS, cageEpCount_, GL_UNSIGNED_INT, nullptr);
        }
    }
    if (style.extraordinaryPoints && epSurfaceCount_ > 0) {
        glBindVertexArray(epSurfaceVao_.id());
        glUniform1f(roundPoints, 1.0f);
        glUniform1f(pointSize, 10.0f);
        glUniform3fv(color, 1, kEp);
        glDrawElements(GL_POINTS, epSurfaceCount_, GL_UNSIGNED_INT, nullptr);
    }
    glBindVertexArray(0);
    glUseProgram(0);
}

}  // namespace hnuss::viewer
