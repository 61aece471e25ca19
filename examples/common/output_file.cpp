#include "output_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <system_error>
#include <vector>

#include "far/error.h"

namespace hnuss::tools {

namespace fs = std::filesystem;

namespace {

// The file a path finally names, following symbolic links (at most 40, as the kernel does).
fs::path followLinks(fs::path p) {
    std::error_code ec;
    for (int hops = 0; hops < 40 && fs::is_symlink(fs::symlink_status(p, ec)); ++hops) {
        const fs::path next = fs::read_symlink(p, ec);
        if (ec) break;
        p = next.is_absolute() ? next : p.parent_path() / next;
    }
    return p;
}

mode_t currentUmask() {
    const mode_t m = ::umask(0);
    ::umask(m);
    return m;
}

}  // namespace

OutputFile::OutputFile(const std::string& path) : path_(path) {
    if (path == "-") {
        toStdout_ = true;
        return;
    }
    auto cannotOpen = [&](const std::string& why) {
        return far::Error(path + ": cannot open for writing (" + why + ")");
    };
    if (path.empty()) throw cannotOpen("empty file name");
    const fs::path target = followLinks(path);
    std::error_code ec;
    const fs::file_status status = fs::status(target, ec);
    if (fs::is_directory(status)) throw cannotOpen("is a directory");
    if (fs::exists(status) && !fs::is_regular_file(status)) {
        // A device or a FIFO: nothing to rename over; written as it comes.
        file_.open(path, std::ios::binary | std::ios::out);
        if (!file_) throw cannotOpen(std::strerror(errno));
        return;
    }
    const fs::path folder = target.has_parent_path() ? target.parent_path() : fs::path(".");
    std::string name = (folder / ("." + target.filename().string() + ".hnuss-XXXXXX")).string();
    std::vector<char> templ(name.begin(), name.end());
    templ.push_back('\0');
    const int fd = ::mkstemp(templ.data());
    if (fd < 0) throw cannotOpen(std::strerror(errno));
    const mode_t mode = fs::exists(status) ? static_cast<mode_t>(status.permissions()) & 07777
                                           : static_cast<mode_t>(0666 & ~currentUmask());
    ::fchmod(fd, mode);
    ::close(fd);
    temporary_ = templ.data();
    target_ = target.string();
    file_.open(temporary_, std::ios::binary | std::ios::out | std::ios::trunc);
    if (!file_) {
        const std::string why = std::strerror(errno);
        std::remove(temporary_.c_str());
        throw cannotOpen(why);
    }
}

OutputFile::~OutputFile() {
    if (committed_ || toStdout_) return;
    file_.close();
    if (!temporary_.empty()) std::remove(temporary_.c_str());  // never the target
}

std::ostream& OutputFile::stream() {
    flush();
    if (toStdout_) return std::cout;
    return file_;
}

void OutputFile::flush() {
    if (buffer_.empty()) return;
    std::ostream& out = toStdout_ ? static_cast<std::ostream&>(std::cout) : file_;
    out.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
    if (!out) fail(std::strerror(errno));
}

void OutputFile::fail(const std::string& why) {
    committed_ = false;
    throw far::Error((toStdout_ ? std::string("standard output") : path_) + ": write failed (" + why + ")");
}

void OutputFile::commit() {
    flush();
    if (toStdout_) {
        std::cout.flush();
        if (!std::cout) fail("standard output closed");
        committed_ = true;
        return;
    }
    file_.flush();
    const bool written = static_cast<bool>(file_);
    const std::string why = std::strerror(errno);
    file_.close();
    if (!written || file_.fail()) fail(why);
    if (!temporary_.empty() && std::rename(temporary_.c_str(), target_.c_str()) != 0)
        fail(std::string("renaming the finished file over it: ") + std::strerror(errno));
    committed_ = true;
}

}  // namespace hnuss::tools
