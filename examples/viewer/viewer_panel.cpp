#include "viewer_panel.h"

#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <stdexcept>

namespace hnuss::viewer {

namespace {

// Runs a change; a failure (an interval far refuses, a backend without a device) becomes the
// panel's message and leaves the session as it was.
template <class Change>
void attempt(PanelState& state, Change&& change) {
    try {
        change();
        state.message.clear();
    } catch (const std::exception& e) {
        state.message = e.what();
    }
}

constexpr float kTextWidth = 330;  // pixels: where long lines wrap

std::string fileName(const std::string& path) { return std::filesystem::path(path).filename().string(); }

}  // namespace

ImGuiLayer::ImGuiLayer(GLFWwindow* window, bool installCallbacks) {
    IMGUI_CHECKVERSION();
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;  // no imgui.ini next to wherever it was started
    ImGui::StyleColorsDark();
    if (!ImGui_ImplGlfw_InitForOpenGL(window, installCallbacks) || !ImGui_ImplOpenGL3_Init("#version 410")) {
        ImGui::DestroyContext();
        throw std::runtime_error("cannot initialise Dear ImGui's GLFW / OpenGL 3 backends");
    }
}

ImGuiLayer::~ImGuiLayer() {
    ImGui_ImplOpenGL3_Shutdown();
    ImGui_ImplGlfw_Shutdown();
    ImGui::DestroyContext();
}

void ImGuiLayer::beginFrame() {
    ImGui_ImplOpenGL3_NewFrame();
    ImGui_ImplGlfw_NewFrame();
    ImGui::NewFrame();
}

void ImGuiLayer::endFrame() {
    ImGui::Render();
    ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());
}

bool ImGuiLayer::wantsMouse() const { return ImGui::GetIO().WantCaptureMouse; }
bool ImGuiLayer::wantsKeyboard() const { return ImGui::GetIO().WantCaptureKeyboard; }

std::vector<std::string> meshesIn(const std::string& directory) {
    std::vector<std::string> out;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(directory, ec))
        if (entry.path().extension() == ".obj") out.push_back(entry.path().string());
    std::sort(out.begin(), out.end());
    return out;
}

void drawViewerPanel(ViewerSession& session, PanelState& state, float aspect) {
    if (!state.visible) return;
    ImGui::SetNextWindowPos(ImVec2(10, 10), ImGuiCond_FirstUseEver);
    ImGui::Begin("hnuss viewer (H hides)", nullptr, ImGuiWindowFlags_AlwaysAutoResize);
    const ControlCage& cage = session.cage();
    const SurfacePipeline& pipeline = session.pipeline();

    // Model.
    const std::string current = fileName(cage.path);
    if (ImGui::BeginCombo("model", current.c_str())) {
        for (const auto& path : state.models) {
            const std::string name = fileName(path);
            if (ImGui::Selectable(name.c_str(), name == current))
                attempt(state, [&] { session.loadMesh(path, aspect); });
        }
        ImGui::EndCombo();
    }
    ImGui::Text("%d vertices, %d faces, %d EPs, %d knot strips", cage.numVertices(), cage.mesh.numFaces(),
                int(cage.extraordinaryVertices.size()), cage.strips.size());

    // Backend.
    const std::string backend = pipeline.backend().name();
    if (ImGui::BeginCombo("backend", backend.c_str())) {
        for (const auto& name : backendNames())
            if (ImGui::Selectable(name.c_str(), name == backend))
                attempt(state, [&] { session.setBackend(name); });
        ImGui::EndCombo();
    }
    // Wrapped at a fixed width: an auto-resized window would otherwise grow to a long device name.
    ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + kTextWidth);
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyleColorVec4(ImGuiCol_TextDisabled));
    ImGui::TextWrapped("%s", pipeline.backend().description().c_str());
    ImGui::PopStyleColor();
    ImGui::PopTextWrapPos();

    // Scheme and tessellation.
    int tess = pipeline.tessellation();
    if (ImGui::SliderInt("tessellation", &tess, kMinTess, kMaxTess))
        attempt(state, [&] { session.setTessellation(tess); });
    int rule = pipeline.firstLevelRule() == far::FirstLevelRule::Section42 ? 0 : 1;
    ImGui::Text("first-level rule");
    ImGui::SameLine();
    bool ruleChanged = ImGui::RadioButton("Section 4.2", &rule, 0);
    ImGui::SameLine();
    ruleChanged |= ImGui::RadioButton("Section 3", &rule, 1);
    if (ruleChanged)
        attempt(state, [&] {
            session.setFirstLevelRule(rule == 0 ? far::FirstLevelRule::Section42 : far::FirstLevelRule::Section3);
        });

    // Knot strip and its interval.
    ImGui::Separator();
    int strip = session.selectedStrip();
    if (ImGui::SliderInt("strip", &strip, -1, cage.strips.size() - 1, strip < 0 ? "none" : "%d"))
        attempt(state, [&] { session.selectStrip(strip); });
    if (session.selectedStrip() >= 0) {
        const int s = session.selectedStrip();
        float scale = float(session.stripScale());
        if (ImGui::SliderFloat("interval scale", &scale, 0.05f, 20.0f, "%.3g", ImGuiSliderFlags_Logarithmic))
            attempt(state, [&] { session.setStripScale(scale); });
        ImGui::Text("strip %d: %d edges, interval %.4g (file: %.4g)", s, int(cage.strips.edges[s].size()),
                    pipeline.stripIntervals()[s], cage.strips.intervals[s]);
    }
    if (ImGui::Button("reset intervals")) attempt(state, [&] { session.resetIntervals(); });
    const RebuildInfo& rebuild = pipeline.lastRebuild();
    ImGui::Text("tables rebuilt in %.1f ms%s", rebuild.milliseconds,
                rebuild.factoryRebuilt ? " (factory too)" : "");
    ImGui::TextDisabled("%d samples, %lld stencil weights", pipeline.layout().numSamples(),
                        static_cast<long long>(rebuild.tableEntries));
    if (rebuild.firstLevelFallbacks > 0)
        ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "%d EPs fell back to the Section 3 rule",
                           rebuild.firstLevelFallbacks);
    if (rebuild.foldGuardBlends > 0)
        ImGui::TextColored(ImVec4(1, 0.8f, 0.3f, 1), "fold guard: %d EPs blended with Section 3",
                           rebuild.foldGuardBlends);

    // Animation and display.
    ImGui::Separator();
    ImGui::Checkbox("animate", &session.animation.enabled);
    ImGui::SameLine();
    int kind = session.animation.kind == AnimationKind::Twist ? 0 : 1;
    bool kindChanged = ImGui::RadioButton("twist", &kind, 0);
    ImGui::SameLine();
    kindChanged |= ImGui::RadioButton("wave", &kind, 1);
    if (kindChanged) session.animation.kind = kind == 0 ? AnimationKind::Twist : AnimationKind::Wave;
    ImGui::SliderFloat("amplitude", &session.animation.amplitude, 0.0f, 2.0f);
    ImGui::Checkbox("cage", &session.style.cage);
    ImGui::SameLine();
    ImGui::Checkbox("EPs", &session.style.extraordinaryPoints);
    ImGui::SameLine();
    ImGui::Checkbox("patch lines", &session.style.patchLines);
    if (!session.cage().obj.topology.faceVarying.empty()) ImGui::Checkbox("checker (texture coordinates)", &session.style.checker);

    // Timings.
    ImGui::Separator();
    const FrameTimes t = session.frameTimes().recentMean(60);
    ImGui::Text("eval %.2f ms  upload %.2f ms  draw %.2f ms", t.eval, t.upload, t.draw);
    ImGui::TextDisabled("mean of the last 60 frames; %d degenerate normals",
                        pipeline.vertices().degenerate);
    if (!state.message.empty()) {
        ImGui::PushTextWrapPos(ImGui::GetCursorPosX() + kTextWidth);
        ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.4f, 0.4f, 1));
        ImGui::TextWrapped("%s", state.message.c_str());
        ImGui::PopStyleColor();
        ImGui::PopTextWrapPos();
    }
    ImGui::End();
}

}  // namespace hnuss::viewer
