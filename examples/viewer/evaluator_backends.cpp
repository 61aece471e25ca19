// The backends this build offers: every one of osd::forEachBackend, each as a DeviceBackend over
// its traits (device_backend.h). A new evaluator appears here once it has traits and is listed in
// osd_kernels/backends/backends.h.
#include <string>

#include "device_backend.h"
#include "evaluator_backend.h"
#include "far/error.h"
#include "osd_kernels/backends/backends.h"

namespace hnuss::viewer {

std::vector<std::string> backendNames() { return osd::backendNames(); }

std::unique_ptr<EvaluatorBackend> createBackend(const std::string& name) {
    std::unique_ptr<EvaluatorBackend> made;
    const bool built = osd::withBackend(name, [&](auto backend) {
        try {
            made = std::make_unique<DeviceBackend<decltype(backend)>>();
        } catch (const std::exception& ex) {
            throw far::Error("backend " + name + ": " + ex.what());
        }
    });
    if (built) return made;
    // Backends hnuss knows but this build lacks: say what is missing.
    for (const osd::BackendStatus& b : osd::probeBackends())
        if (b.name == name) throw far::Error("backend " + name + ": not in this build (" + b.why + ")");
    std::string known;
    for (const auto& n : backendNames()) known += (known.empty() ? "" : ", ") + n;
    throw far::Error("unknown backend '" + name + "' (this build has: " + known + ")");
}

}  // namespace hnuss::viewer
