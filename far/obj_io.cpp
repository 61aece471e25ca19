// OBJ reading (docs/conventions.md §1); tags are read by internal/obj_tags.cpp, files written by
// obj_write.cpp.
//
// Decisions worth knowing:
// - Vertices must be defined before the faces that use them (OBJ semantics; it is also what makes
//   negative indices meaningful). Negative face indices are accepted as in the OBJ spec: -1 is the
//   last vertex defined before the face line.
// - A face index past the vertices defined so far is reported once the file has been read, so
//   the message can say whether the vertex comes later or does not exist (unless an error on a
//   later line comes first: errors are always reported in line order).
// - Interval tags use 0-based indices and may appear anywhere; they are range-checked once the
//   whole file has been read.
// - A line ending in '\' continues on the next one (OBJ spec); errors name the line on which the
//   statement starts.
// - '#' starts a comment anywhere on a line.
// - Lines end at LF, CR LF or a lone CR (old Mac files).
#include "obj_io.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <string_view>
#include <system_error>

#include "error.h"
#include "internal/obj_statement.h"
#include "internal/obj_tags.h"
#include "mesh.h"

namespace hnuss::far {

namespace {

using obj::kEndLine;
using obj::kHeaderPrefix;
using obj::kMaxCount;
using obj::printable;
using obj::quote;

constexpr int64_t kMaxFaceCorners = 1000000;
// A statement longer than this is not a mesh a person meant to write; refuse before allocating.
constexpr size_t kMaxStatementBytes = size_t(64) << 20;

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string vertexCount(int64_t n) {
    return std::to_string(n) + (n == 1 ? " vertex" : " vertices");
}

// Reads physical lines in large chunks (fast on big files, and a line can never allocate past
// kMaxStatementBytes).
class LineReader {
public:
    explicit LineReader(std::istream& in) : in_(in), buf_(size_t(1) << 20) {}

    // Appends the next physical line (without '\n') to `line`. Returns false at end of input.
    // Sets `tooLong` if the line would exceed the limit.
    bool next(std::string& line, bool& tooLong) {
        tooLong = false;
        bool any = false;
        for (;;) {
            if (pos_ == end_) {
                if (eof_) return any;
                in_.read(buf_.data(), static_cast<std::streamsize>(buf_.size()));
                end_ = static_cast<size_t>(in_.gcount());
                pos_ = 0;
                if (end_ < buf_.size()) {
                    eof_ = true;
                    if (in_.bad()) failed_ = true;
                }
                if (end_ == 0) return any;
            }
            const char* start = buf_.data() + pos_;
            if (afterCr_) {  // the '\n' of a CR LF pair that a chunk boundary split
                afterCr_ = false;
                if (*start == '\n') {
                    ++pos_;
                    continue;
                }
            }
            any = true;
            // Lines end at LF, CR LF, or a lone CR (old Mac files).
            const void* lf = std::memchr(start, '\n', end_ - pos_);
            size_t n = lf ? static_cast<size_t>(static_cast<const char*>(lf) - start) : end_ - pos_;
            const void* cr = std::memchr(start, '\r', n);
            const bool endsAtCr = cr != nullptr;
            if (endsAtCr) n = static_cast<size_t>(static_cast<const char*>(cr) - start);
            if (line.size() + n > kMaxStatementBytes) {
                tooLong = true;
                return true;
            }
            line.append(start, n);
            pos_ += n;
            if (endsAtCr) {
                ++pos_;
                if (pos_ < end_) {
                    if (buf_[pos_] == '\n') ++pos_;
                } else {
                    afterCr_ = true;
                }
                return true;
            }
            if (lf) {
                ++pos_;
                return true;
            }
        }
    }
    bool failed() const { return failed_; }

private:
    std::istream& in_;
    std::vector<char> buf_;
    size_t pos_ = 0, end_ = 0;
    bool eof_ = false, failed_ = false;
    bool afterCr_ = false;  // the last line ended at a CR that was the chunk's last byte
};

class Parser : public obj::Reporter {
public:
    Parser(std::istream& in, std::string sourceName)
        : reader_(in), source_(std::move(sourceName)), name_(source_.empty() ? "input" : source_), tags_(data_) {}

    ObjData run() {
        data_.topology.sourceName = source_;
        std::string stmt;
        int physical = 0;
        for (;;) {
            stmt.clear();
            bool tooLong = false;
            if (!reader_.next(stmt, tooLong)) break;
            if (physical == std::numeric_limits<int>::max()) fail("more than 2^31-1 lines");
            ++physical;
            line_ = physical;
            if (tooLong)
                fail("line longer than " + std::to_string(kMaxStatementBytes >> 20) + " MiB");
            if (physical == 1 && stmt.compare(0, 3, "\xEF\xBB\xBF") == 0) stmt.erase(0, 3);  // BOM
            if (physical == 1) readHeader(stmt);
            if (endLine_ == 0 && expected_.present && isEndLine(stmt)) endLine_ = physical;
            else if (endLine_ != 0 && hasStatement(stmt)) fail("statement after the end line '" + std::string(kEndLine) + "'");
            stripComment(stmt, 0);
            // Continuation lines: a trailing backslash joins the next physical line.
            while (endsWithBackslash(stmt)) {
                size_t keep = stmt.find_last_of('\\');
                stmt.resize(keep);
                stmt += ' ';
                size_t from = stmt.size();
                if (!reader_.next(stmt, tooLong))
                    fail("file ends inside a continued line (trailing '\\')");
                if (physical == std::numeric_limits<int>::max()) fail("more than 2^31-1 lines");
                ++physical;
                if (tooLong)
                    fail("statement longer than " + std::to_string(kMaxStatementBytes >> 20) +
                         " MiB");
                stripComment(stmt, from);
            }
            statement(stmt);
        }
        if (reader_.failed()) {
            line_ = physical;
            fail("read error");
        }
        finish();
        checkComplete(physical);
        return std::move(data_);
    }

private:
    LineReader reader_;
    std::string source_;
    std::string name_;  // for messages
    int line_ = 0;
    ObjData data_;
    obj::TagReader tags_;
    int64_t numVertices_ = 0;
    bool haveWeights_ = false;
    int64_t numTexCoords_ = 0;
    int textured_ = 0;  // 0: no face corner yet; 1: corners carry texture indices; -1: they do not
    int texturedLine_ = 0;
    std::vector<int> uvIndices_;  // per face corner, 0-based, while textured_ > 0
    bool warnedNormals_ = false, warnedTexW_ = false;
    // First face index that named a vertex not yet defined (reported at the end, when we know
    // whether the vertex exists later in the file or not at all).
    int pendingLine_ = 0;
    int64_t pendingIndex_ = 0;
    int64_t pendingDefined_ = 0;
    std::vector<std::string_view> tokens_;
    // The counts of a file written by writeObj (its first line), and the line of its end line.
    struct Expected {
        bool present = false;
        long long vertices = 0, faces = 0, tags = 0;
    } expected_;
    int endLine_ = 0;

    void readHeader(const std::string& s) {
        long long v = 0, f = 0, t = 0;
        char rest = 0;
        const std::string format = std::string(kHeaderPrefix) + " %lld vertices, %lld faces, %lld interval tags%c";
        const int n = std::sscanf(s.c_str(), format.c_str(), &v, &f, &t, &rest);
        if (n == 3 || (n == 4 && isSpace(rest))) expected_ = {true, v, f, t};
    }
    static bool isEndLine(std::string_view s) {
        while (!s.empty() && isSpace(s.back())) s.remove_suffix(1);
        return s == kEndLine;
    }
    static bool hasStatement(std::string_view s) {
        for (char c : s) {
            if (c == '#') return false;
            if (!isSpace(c)) return true;
        }
        return false;
    }
    // A file that says it was written by writeObj must be all there.
    void checkComplete(int lastLine) {
        if (!expected_.present) return;
        line_ = lastLine;
        if (endLine_ == 0)
            fail("the file ends without its last line '" + std::string(kEndLine) +
                 "' (it was cut short, or is still being written)");
        const auto& t = data_.topology;
        const long long v = numVertices_, f = static_cast<long long>(t.faceVertexCounts.size()),
                        tags = static_cast<long long>(t.intervals.size());
        if (v != expected_.vertices || f != expected_.faces || tags != expected_.tags)
            failAt(1, "the first line says " + std::to_string(expected_.vertices) + " vertices, " +
                          std::to_string(expected_.faces) + " faces, " + std::to_string(expected_.tags) +
                          " interval tags; the file has " + std::to_string(v) + ", " + std::to_string(f) +
                          ", " + std::to_string(tags));
    }

    int line() const override { return line_; }
    const std::string& sourceName() const override { return name_; }
    // Errors are reported in line order: a face index still pending from an earlier line wins.
    [[noreturn]] void fail(const std::string& what) const override {
        if (pendingLine_ != 0 && pendingLine_ < line_) failPending(false);
        failAt(line_, what);
    }
    [[noreturn]] void failPending(bool atEnd) const {
        const std::string index = "face index " + std::to_string(pendingIndex_);
        if (!atEnd)
            failAt(pendingLine_, index + " out of range (" + vertexCount(pendingDefined_) +
                                     " defined before this line; vertices must precede the faces "
                                     "that use them)");
        if (pendingIndex_ <= numVertices_)
            failAt(pendingLine_, index + " refers to a vertex defined after this line (" +
                                     vertexCount(pendingDefined_) +
                                     " before it); vertices must precede the faces that use them");
        failAt(pendingLine_, index + " out of range (" + vertexCount(numVertices_) + ")");
    }
    [[noreturn]] void failAt(int line, const std::string& what) const {
        throw Error(name_ + ":" + std::to_string(line) + ": " + what);
    }

    static void stripComment(std::string& s, size_t from) {
        size_t h = s.find('#', from);
        if (h != std::string::npos) s.resize(h);
    }
    static bool endsWithBackslash(const std::string& s) {
        size_t i = s.size();
        while (i > 0 && isSpace(s[i - 1])) --i;
        return i > 0 && s[i - 1] == '\\';
    }

    // Splits on whitespace. Stops after kMaxTokens fields (returns false) so that a huge line
    // cannot allocate a huge token list.
    static constexpr size_t kMaxTokens = kMaxFaceCorners + 1;
    bool tokenize(std::string_view s) {
        tokens_.clear();
        size_t i = 0, n = s.size();
        while (i < n) {
            while (i < n && isSpace(s[i])) ++i;
            size_t b = i;
            while (i < n && !isSpace(s[i])) ++i;
            if (i > b) {
                if (tokens_.size() == kMaxTokens) return false;
                tokens_.push_back(s.substr(b, i - b));
            }
        }
        return true;
    }

    double parseReal(std::string_view t, const char* where) const { return obj::parseReal(t, where, *this); }
    int64_t parseInt(std::string_view t, const char* where) const { return obj::parseInt(t, where, *this); }

    static bool ignored(std::string_view kw) {
        return kw == "g" || kw == "o" || kw == "s" || kw == "usemtl" || kw == "mtllib";
    }

    void statement(std::string_view s) {
        const bool complete = tokenize(s);
        if (tokens_.empty()) return;
        std::string_view kw = tokens_[0];
        if (!complete) {
            if (ignored(kw) || kw == "vn") return;
            if (kw == "f")
                fail("face has more than " + std::to_string(kMaxFaceCorners) + " vertices");
            fail("statement " + quote(kw) + " has more than " + std::to_string(kMaxTokens) +
                 " fields");
        }
        if (kw == "v")
            vertex();
        else if (kw == "f")
            face();
        else if (kw == "t")
            tag();
        else if (kw == "vt")
            texCoord();
        else if (kw == "vn")
            warnOnce(warnedNormals_, "'vn' normals ignored: hnuss gives the limit surface's own (du x dv)");
        else if (ignored(kw))
            return;
        else
            fail("unknown statement " + quote(kw));
    }

    void vertex() {
        size_t n = tokens_.size() - 1;
        if (n != 3 && n != 4)
            fail("vertex has " + std::to_string(n) + " values (expected x y z [w])");
        if (numVertices_ >= kMaxCount) fail("more than " + std::to_string(kMaxCount) + " vertices");
        for (size_t i = 1; i <= 3; ++i) data_.positions.push_back(parseReal(tokens_[i], "vertex"));
        double w = 1.0;
        if (n == 4) {
            w = parseReal(tokens_[4], "vertex weight");
            if (!(w > 0)) fail("vertex weight " + quote(tokens_[4]) + " must be > 0");
            // Refinement works on (w x, w y, w z, w) (Remark 2): those must be finite too.
            for (size_t i = 1; i <= 3; ++i)
                if (!std::isfinite(w * data_.positions[data_.positions.size() - 4 + i]))
                    fail("vertex weight " + quote(tokens_[4]) + " times coordinate " + quote(tokens_[i]) +
                         " is not a finite number (the homogeneous coordinates w x, w y, w z must be)");
            if (!haveWeights_) {
                // Earlier vertices without w get the default weight.
                haveWeights_ = true;
                data_.weights.assign(static_cast<size_t>(numVertices_), 1.0);
            }
        }
        if (haveWeights_) data_.weights.push_back(w);
        data_.topology.vertexSourceLines.push_back(line_);
        ++numVertices_;
    }

    void warnOnce(bool& done, const std::string& what) {
        if (done) return;
        done = true;
        data_.warnings.push_back(name_ + ":" + std::to_string(line_) + ": " + what);
    }

    // "vt u [v [w]]": u and v kept (v = 0 if absent, as the OBJ format says), w dropped.
    void texCoord() {
        const size_t n = tokens_.size() - 1;
        if (n < 1 || n > 3) fail("texture coordinate has " + std::to_string(n) + " values (expected u [v [w]])");
        if (numTexCoords_ >= kMaxCount) fail("more than " + std::to_string(kMaxCount) + " texture coordinates");
        data_.uvs.push_back(parseReal(tokens_[1], "texture coordinate"));
        data_.uvs.push_back(n >= 2 ? parseReal(tokens_[2], "texture coordinate") : 0.0);
        if (n == 3 && parseReal(tokens_[3], "texture coordinate") != 0.0)
            warnOnce(warnedTexW_, "texture coordinates' third component (w) ignored: hnuss keeps u and v");
        ++numTexCoords_;
    }

    // Texture part of a face corner (0 if none) as a 0-based index into the vt lines so far.
    int textureIndex(std::string_view corner, int64_t b) const {
        int64_t x = b > 0 ? b - 1 : numTexCoords_ + b;
        if (b == 0) fail("face texture index 0 is invalid in " + quote(corner) + " (OBJ indices start at 1)");
        if (x < 0 || x >= numTexCoords_)
            fail("face texture index " + std::to_string(b) + " in " + quote(corner) + " out of range (" +
                 std::to_string(numTexCoords_) + " texture coordinates defined before this line; vt lines must "
                 "precede the faces that use them)");
        return static_cast<int>(x);
    }

    // Vertex part of "a", "a/b", "a//c" or "a/b/c" (its texture part in *texture, 0 if none); the
    // normal part is checked for form and ignored.
    int64_t faceCorner(std::string_view t, int64_t* texture) const {
        *texture = 0;
        size_t s1 = t.find('/');
        std::string_view a = t.substr(0, s1);
        if (a.empty()) fail("malformed face corner " + quote(t) + " (no vertex index)");
        if (s1 != std::string_view::npos) {
            std::string_view rest = t.substr(s1 + 1);
            size_t s2 = rest.find('/');
            std::string_view b = rest.substr(0, s2);
            std::string_view c =
                s2 == std::string_view::npos ? std::string_view() : rest.substr(s2 + 1);
            bool ok = s2 == std::string_view::npos
                          ? !b.empty()                                            // a/b
                          : !c.empty() && c.find('/') == std::string_view::npos;  // a//c, a/b/c
            if (!ok)
                fail("malformed face corner " + quote(t) + " (expected a, a/b, a//c or a/b/c)");
            if (!b.empty()) *texture = parseInt(b, "face texture index");
            if (!b.empty() && *texture == 0) fail("face texture index 0 is invalid in " + quote(t) + " (OBJ indices start at 1)");
            if (!c.empty()) parseInt(c, "face normal index");
        }
        return parseInt(a, "face");
    }

    void face() {
        auto& topo = data_.topology;
        int64_t n = static_cast<int64_t>(tokens_.size()) - 1;
        if (n < 3) fail("face has " + std::to_string(n) + " vertices (need at least 3)");
        if (n > kMaxFaceCorners)
            fail("face has more than " + std::to_string(kMaxFaceCorners) + " vertices");
        if (static_cast<int64_t>(topo.faceVertexIndices.size()) + n > kMaxCount)
            fail("more than " + std::to_string(kMaxCount) + " face-vertex indices in the file");
        if (static_cast<int64_t>(topo.faceVertexCounts.size()) >= kMaxCount)
            fail("more than " + std::to_string(kMaxCount) + " faces");
        for (int64_t k = 1; k <= n; ++k) {
            int64_t texture = 0;
            int64_t i = faceCorner(tokens_[static_cast<size_t>(k)], &texture);
            // Every corner has a texture index, or none: the first corner of the file decides.
            if (textured_ == 0) {
                textured_ = texture != 0 ? 1 : -1;
                texturedLine_ = line_;
            }
            if ((texture != 0) != (textured_ > 0))
                fail("face corner " + quote(tokens_[static_cast<size_t>(k)]) + (texture != 0 ? " has" : " has no") +
                     " texture index, but the first face corner (line " + std::to_string(texturedLine_) + ")" +
                     (texture != 0 ? " has none" : " has one") + ": every corner needs one, or none");
            if (texture != 0) uvIndices_.push_back(textureIndex(tokens_[static_cast<size_t>(k)], texture));
            int64_t v;
            if (i > 0) {
                v = i - 1;
                if (v >= numVertices_ && pendingLine_ == 0) {
                    pendingLine_ = line_;
                    pendingIndex_ = i;
                    pendingDefined_ = numVertices_;
                }
            } else if (i < 0) {
                v = numVertices_ + i;  // -1 is the last vertex defined so far
                if (v < 0)
                    fail("relative face index " + std::to_string(i) + " out of range (" +
                         vertexCount(numVertices_) + " defined before this line)");
            } else {
                fail("face index 0 is invalid (OBJ indices start at 1)");
            }
            topo.faceVertexIndices.push_back(static_cast<int>(v));
        }
        topo.faceVertexCounts.push_back(static_cast<int>(n));
        topo.faceSourceLines.push_back(line_);
    }

    void tag() { tags_.read(tokens_, *this); }

    void finish() {
        auto& topo = data_.topology;
        topo.numVertices = static_cast<int>(numVertices_);
        for (const IntervalTag& t : topo.intervals) {
            int bad = t.vertex0 >= numVertices_   ? t.vertex0
                      : t.vertex1 >= numVertices_ ? t.vertex1
                                                  : -1;
            if (bad < 0) continue;
            if (pendingLine_ != 0 && pendingLine_ < t.sourceLine) failPending(true);
            failAt(t.sourceLine, "interval tag names vertex " + std::to_string(bad) +
                                     " but there " + (numVertices_ == 1 ? "is " : "are ") +
                                     vertexCount(numVertices_) + " (tag indices are 0-based)");
        }
        if (pendingLine_ != 0) failPending(true);
        if (textured_ > 0) {
            FaceVaryingChannel uv;
            uv.name = "uv";
            uv.numValues = static_cast<int>(numTexCoords_);
            uv.valueIndices = std::move(uvIndices_);
            topo.faceVarying.push_back(std::move(uv));
        } else if (numTexCoords_ > 0) {
            data_.warnings.push_back(name_ + ": " + std::to_string(numTexCoords_) +
                                     " texture coordinates (vt) ignored: no face corner uses them");
            data_.uvs.clear();
        }
    }
};

}  // namespace

ObjData parseObj(std::istream& in, const std::string& sourceName) {
    return Parser(in, sourceName).run();
}

ObjData readObj(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw Error(path + ": cannot open file (is a directory)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path + ": cannot open file (" + std::strerror(errno) + ")");
    return parseObj(in, name.empty() ? path : name);
}

}  // namespace hnuss::far
