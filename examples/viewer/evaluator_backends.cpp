// The list of backends this build offers. To add one: a source file with a class implementing
// EvaluatorBackend and a make...Backend() factory, declared in evaluator_backend.h, one row in
// kBackends below, and its source and library in CMakeLists.txt.
#include <string>

#include "evaluator_backend.h"
#include "far/error.h"

namespace hnuss::viewer {

namespace {

struct BackendEntry {
    const char* name;
    std::unique_ptr<EvaluatorBackend> (*make)();
};

const std::vector<BackendEntry>& backendEntries() {
    static const std::vector<BackendEntry> entries = {
        {"serial", &makeSerialBackend},
        {"openmp", &makeOpenMpBackend},
#ifdef HNUSS_HAVE_OPENCL
        {"opencl", &makeOpenClBackend},
#endif
#ifdef HNUSS_HAVE_VULKAN
        {"vulkan", &makeVulkanBackend},
#endif
    };
    return entries;
}

}  // namespace

std::vector<std::string> backendNames() {
    std::vector<std::string> names;
    for (const auto& e : backendEntries()) names.emplace_back(e.name);
    return names;
}

std::unique_ptr<EvaluatorBackend> createBackend(const std::string& name) {
    for (const auto& e : backendEntries()) {
        if (name != e.name) continue;
        try {
            return e.make();
        } catch (const std::exception& ex) {
            throw far::Error("backend " + name + ": " + ex.what());
        }
    }
    // Backends the viewer knows but this build lacks: say which library is missing.
    if (name == "opencl")
        throw far::Error("backend opencl: not in this build (hnuss was configured without OpenCL: "
                         "install ocl-icd-opencl-dev opencl-clhpp-headers pocl-opencl-icd)");
    if (name == "vulkan")
        throw far::Error("backend vulkan: not in this build (hnuss was configured without Vulkan: "
                         "install libvulkan-dev glslc mesa-vulkan-drivers)");
    std::string known;
    for (const auto& n : backendNames()) known += (known.empty() ? "" : ", ") + n;
    throw far::Error("unknown backend '" + name + "' (this build has: " + known + ")");
}

}  // namespace hnuss::viewer
