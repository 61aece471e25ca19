#pragma once
// A file a tool writes, never in place: the data goes to a temporary file beside the target
// (".NAME.hnuss-XXXXXX" in the same folder, so that the rename cannot cross file systems) and
// commit() renames it over the target, which therefore holds either its old contents or the
// complete new ones, whatever happens in between (a failed command, SIGKILL, a full disk, two runs
// writing one path at once: the last complete one wins). Without commit() the temporary file is
// removed and the target left alone; a killed process leaves at most the hidden temporary file.
// A symbolic link is followed (the link stays, the file it names is replaced); a device or FIFO
// ("-o /dev/null", a pipe) is written directly, as there is nothing to rename; "-" is standard
// output. An existing target keeps its permission bits; a new one gets 0666 less the umask.
#include <cstddef>
#include <fstream>
#include <ostream>
#include <string>

namespace hnuss::tools {

class OutputFile {
public:
    // Throws far::Error "PATH: cannot open for writing (reason)".
    explicit OutputFile(const std::string& path);
    ~OutputFile();
    OutputFile(const OutputFile&) = delete;
    OutputFile& operator=(const OutputFile&) = delete;

    bool isStdout() const { return toStdout_; }
    const std::string& path() const { return path_; }
    // Text to append to; call flushIfFull() now and then (formatting into a string and writing in
    // large blocks is much faster than formatting through a stream).
    std::string& buffer() { return buffer_; }
    void flushIfFull() {
        if (buffer_.size() >= kFlushBytes) flush();
    }
    // The stream itself, for writers that take one (far::writeObj); the buffer is flushed first.
    std::ostream& stream();
    // Writes what is left, closes, and renames the temporary file over the target. Throws
    // far::Error "PATH: write failed (reason)" (and leaves the target alone) if anything failed.
    void commit();

private:
    static constexpr size_t kFlushBytes = size_t(1) << 20;
    void flush();
    [[noreturn]] void fail(const std::string& what);

    std::string path_;      // as given, for messages
    std::string target_;    // the file replaced on commit (links followed); empty: written directly
    std::string temporary_; // where the data goes until commit; empty: written directly
    bool toStdout_ = false;
    bool committed_ = false;
    std::ofstream file_;
    std::string buffer_;
};

}  // namespace hnuss::tools
