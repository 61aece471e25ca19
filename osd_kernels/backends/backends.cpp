#include "backends.h"

#include "../../far/error.h"

namespace hnuss::osd {

std::vector<std::string> backendNames() {
    std::vector<std::string> names;
    forEachBackend([&](auto backend) { names.push_back(decltype(backend)::kName); });
    return names;
}

std::vector<BackendStatus> probeBackends() {
    std::vector<BackendStatus> out;
    forEachBackend([&](auto backend) {
        using B = decltype(backend);
        BackendStatus s;
        s.name = B::kName;
        s.label = B::kLabel;
        s.built = true;
        try {
            const auto device = B::createDevice();
            s.available = true;
            s.device = device->description();
            s.doublePrecision = device->supportsDouble();
        } catch (const far::Error& e) {
            s.why = e.what();
        }
        out.push_back(std::move(s));
    });
    auto notBuilt = [&](const char* name, const char* label, const char* why) {
        for (const BackendStatus& s : out)
            if (s.name == name) return;
        BackendStatus s;
        s.name = name;
        s.label = label;
        s.why = why;
        out.push_back(std::move(s));
    };
    notBuilt("opencl", "OpenCL", "built without OpenCL: CMake did not find it (on Debian: ocl-icd-opencl-dev "
                                 "opencl-clhpp-headers, and a driver such as pocl-opencl-icd)");
    notBuilt("vulkan", "Vulkan", "built without Vulkan: CMake did not find the Vulkan loader and glslc (on Debian: "
                                 "libvulkan-dev glslc, and a driver such as mesa-vulkan-drivers)");
    return out;
}

}  // namespace hnuss::osd
