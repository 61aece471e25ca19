#pragma once
// Where the bundled meshes are for a program of examples/: beside an installed program's bin/ in
// share/hnuss/data (cmake --install puts them there), else the source tree's examples/data
// (`sourceTree`, compiled in), so that the same binary works installed and in the build tree.
#include <filesystem>
#include <string>
#include <system_error>

namespace hnuss::examples {

inline std::string bundledDataDirectory(const std::string& sourceTree) {
    std::error_code ec;
    const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        const std::filesystem::path installed = exe.parent_path().parent_path() / "share" / "hnuss" / "data";
        if (std::filesystem::exists(installed / "closed_ep56.obj", ec)) return installed.string();
    }
    return sourceTree;
}

}  // namespace hnuss::examples
