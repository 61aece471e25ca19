#pragma once
// The evaluation backends of this build, for programs that offer a choice (hnuss info --backends,
// hnuss bench, the viewer, the benchmarks): their traits (cpu_backend.h, opencl/cl_evaluator.h,
// vulkan/vk_evaluator.h) in one fixed order, their names, and whether this machine can run each,
// with the reason when it cannot. Library hnuss::osd_backends (links every backend built).
#include <string>
#include <vector>

#include "../cpu_backend.h"
#ifdef HNUSS_OSD_HAVE_OPENCL
#include "../opencl/cl_evaluator.h"
#endif
#ifdef HNUSS_OSD_HAVE_VULKAN
#include "../vulkan/vk_evaluator.h"
#endif

namespace hnuss::osd {

// Calls f(SerialBackend{}), f(OpenMpBackend{}), then f(ClBackend{}) and f(VulkanBackend{}) where
// built: `f` is generic over the traits (decltype of its argument).
template <class F>
void forEachBackend(F&& f) {
    f(SerialBackend{});
    f(OpenMpBackend{});
#ifdef HNUSS_OSD_HAVE_OPENCL
    f(ClBackend{});
#endif
#ifdef HNUSS_OSD_HAVE_VULKAN
    f(VulkanBackend{});
#endif
}

// Calls f with the traits of the backend called `name` (kName); false if this build has none.
template <class F>
bool withBackend(const std::string& name, F&& f) {
    bool found = false;
    forEachBackend([&](auto backend) {
        if (!found && name == decltype(backend)::kName) {
            found = true;
            f(backend);
        }
    });
    return found;
}

// The names of this build's backends, in forEachBackend's order.
std::vector<std::string> backendNames();

struct BackendStatus {
    std::string name;   // "serial", "openmp", "opencl", "vulkan"
    std::string label;  // "serial CPU", "threaded CPU", "OpenCL", "Vulkan"
    bool built = false;
    bool available = false;        // built, and its device could be created here
    std::string device;            // its description, when available
    bool doublePrecision = false;  // when available
    std::string why;               // when not available: the device's error, or how to build it
};

// Every backend hnuss has (built or not), creating each device once to see whether it works.
std::vector<BackendStatus> probeBackends();

}  // namespace hnuss::osd
