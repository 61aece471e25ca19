// OBJ reading and writing (docs/conventions.md §1).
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

#include <array>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <istream>
#include <limits>
#include <ostream>
#include <string_view>
#include <system_error>

#include "error.h"
#include "mesh.h"

namespace hnuss::far {

namespace {

constexpr int64_t kMaxFaceCorners = 1000000;
constexpr int64_t kMaxCount = std::numeric_limits<int>::max();
// A statement longer than this is not a mesh a person meant to write; refuse before allocating.
constexpr size_t kMaxStatementBytes = size_t(64) << 20;

// What writeObj puts first and last: "# hnuss: V vertices, F faces, T interval tags" and the end
// line. A file that starts with the first must end with the second and hold those counts.
constexpr const char* kHeaderPrefix = "# hnuss:";
constexpr const char* kEndLine = "# hnuss: end";

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// A token as shown in a message: bounded length, printable characters only (one-line messages).
std::string printable(std::string_view token) {
    constexpr size_t kMax = 40;
    std::string s;
    for (size_t i = 0; i < token.size() && i < kMax; ++i) {
        unsigned char c = static_cast<unsigned char>(token[i]);
        s += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
    }
    if (token.size() > kMax) s += "...";
    return s;
}
std::string quote(std::string_view token) { return "'" + printable(token) + "'"; }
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

class Parser {
public:
    Parser(std::istream& in, std::string sourceName)
        : reader_(in), source_(std::move(sourceName)), name_(source_.empty() ? "input" : source_) {}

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
    int boundaryLine_ = 0;  // of the interpolateboundary tag, for a conflicting one
    ObjData data_;
    int64_t numVertices_ = 0;
    bool haveWeights_ = false;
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

    // Errors are reported in line order: a face index still pending from an earlier line wins.
    [[noreturn]] void fail(const std::string& what) const {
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

    double parseReal(std::string_view t, const char* where) const {
        std::string_view u = t;
        // from_chars rejects a leading '+', which OBJ writers occasionally emit.
        if (u.size() > 1 && u[0] == '+' && u[1] != '-' && u[1] != '+') u.remove_prefix(1);
        double v = 0;
        auto r = std::from_chars(u.data(), u.data() + u.size(), v);
        if (r.ec == std::errc::result_out_of_range)
            fail("number " + quote(t) + " out of range in " + where);
        if (r.ec != std::errc() || r.ptr != u.data() + u.size())
            fail("malformed number " + quote(t) + " in " + where);
        if (!std::isfinite(v)) fail("non-finite number " + quote(t) + " in " + where);
        return v;
    }

    // Integer with overflow detection; int64 so that callers can name absurd values exactly.
    int64_t parseInt(std::string_view t, const char* where) const {
        std::string_view u = t;
        if (u.size() > 1 && u[0] == '+' && u[1] != '-' && u[1] != '+') u.remove_prefix(1);
        int64_t v = 0;
        auto r = std::from_chars(u.data(), u.data() + u.size(), v);
        if (r.ec == std::errc::result_out_of_range ||
            (r.ec == std::errc() && r.ptr == u.data() + u.size() &&
             (v > kMaxCount || v < -kMaxCount)))
            fail("integer " + quote(t) + " out of range in " + where);
        if (r.ec != std::errc() || r.ptr != u.data() + u.size())
            fail("malformed integer " + quote(t) + " in " + where);
        return v;
    }

    static bool ignored(std::string_view kw) {
        return kw == "vt" || kw == "vn" || kw == "g" || kw == "o" || kw == "s" || kw == "usemtl" ||
               kw == "mtllib";
    }

    void statement(std::string_view s) {
        const bool complete = tokenize(s);
        if (tokens_.empty()) return;
        std::string_view kw = tokens_[0];
        if (!complete) {
            if (ignored(kw)) return;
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

    // Vertex part of "a", "a/b", "a//c" or "a/b/c"; the others are checked for form and ignored.
    int64_t faceCorner(std::string_view t) const {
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
            if (!b.empty()) parseInt(b, "face texture index");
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
            int64_t i = faceCorner(tokens_[static_cast<size_t>(k)]);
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

    void tag() {
        if (tokens_.size() < 2) fail("tag without a name");
        std::string_view name = tokens_[1];
        if (name == "interval")
            intervalTag();
        else if (name == "interpolateboundary")
            boundaryTag();
        else if (name == "hole")
            holeTag();
        else if (name == "corner")
            cornerTag();
        else if (const char* why = ignoredTagReason(name))
            ignoredTag(name, why);
        else
            fail("unsupported tag " + quote(name));
    }

    // "t interpolateboundary 1/0/0 N": OpenSubdiv's boundary mode (refine_options.h), N = 0, 1, 2.
    void boundaryTag() {
        if (tokens_.size() < 3) fail("interpolateboundary tag without counts (expected 1/0/0 N)");
        const std::array<int64_t, 3> counts = tagCounts(tokens_[2]);
        if (counts[0] != 1 || counts[1] != 0 || counts[2] != 0)
            fail("interpolateboundary tag counts " + quote(tokens_[2]) + " must be 1/0/0 (one integer)");
        if (tokens_.size() != 4)
            fail("interpolateboundary tag has " + std::to_string(tokens_.size() - 3) +
                 " values after 1/0/0 (expected 1: 0 none, 1 edge and corner, 2 edge only)");
        const int64_t n = parseInt(tokens_[3], "interpolateboundary tag");
        if (n < 0 || n > 2)
            fail("interpolateboundary " + std::to_string(n) +
                 " is not a boundary mode (0 none, 1 edge and corner, 2 edge only)");
        const BoundaryInterpolation mode = n == 0   ? BoundaryInterpolation::None
                                           : n == 1 ? BoundaryInterpolation::EdgeAndCorner
                                                    : BoundaryInterpolation::EdgeOnly;
        if (data_.boundaryInterpolation && *data_.boundaryInterpolation != mode)
            fail("interpolateboundary " + std::to_string(n) + " conflicts with interpolateboundary " +
                 std::to_string(boundaryInterpolationTagValue(*data_.boundaryInterpolation)) + " on line " +
                 std::to_string(boundaryLine_));
        data_.boundaryInterpolation = mode;
        boundaryLine_ = line_;
    }

    // "t hole N/0/0 f0 ... fN-1": faces (0-based) that are not part of the limit (limit_holes.h).
    void holeTag() {
        if (tokens_.size() < 3) fail("hole tag without counts (expected N/0/0 f0 ... fN-1)");
        const std::array<int64_t, 3> counts = tagCounts(tokens_[2]);
        if (counts[0] < 1 || counts[1] != 0 || counts[2] != 0)
            fail("hole tag counts " + quote(tokens_[2]) + " must be N/0/0 (N >= 1 face indices)");
        if (static_cast<int64_t>(tokens_.size()) - 3 != counts[0])
            fail("hole tag has " + std::to_string(tokens_.size() - 3) + " values after " +
                 std::string(tokens_[2]) + " (expected " + std::to_string(counts[0]) + " face indices)");
        auto& topo = data_.topology;
        if (static_cast<int64_t>(topo.holeFaces.size()) + counts[0] > kMaxCount)
            fail("more than " + std::to_string(kMaxCount) + " hole faces in the file");
        for (size_t k = 3; k < tokens_.size(); ++k) {
            const int64_t f = parseInt(tokens_[k], "hole tag");
            if (f < 0 || f >= kMaxCount)
                fail("hole tag names face " + std::to_string(f) + " (tag indices are 0-based)");
            topo.holeFaces.push_back(static_cast<int>(f));
            topo.holeSourceLines.push_back(line_);
        }
    }

    // "t corner N/M/0 v0 ... vN-1 s0 ... sM-1": vertex sharpness (OpenSubdiv's), one value per
    // vertex (M = N) or one for all (M = 1); vertices 0-based.
    void cornerTag() {
        if (tokens_.size() < 3) fail("corner tag without counts (expected N/1/0 v0 ... vN-1 s)");
        const std::array<int64_t, 3> counts = tagCounts(tokens_[2]);
        if (counts[0] < 1 || counts[2] != 0 || (counts[1] != 1 && counts[1] != counts[0]))
            fail("corner tag counts " + quote(tokens_[2]) +
                 " must be N/1/0 or N/N/0 (N vertices, one sharpness or one per vertex)");
        if (static_cast<int64_t>(tokens_.size()) - 3 != counts[0] + counts[1])
            fail("corner tag has " + std::to_string(tokens_.size() - 3) + " values after " + std::string(tokens_[2]) +
                 " (expected " + std::to_string(counts[0] + counts[1]) + ")");
        auto& topo = data_.topology;
        if (static_cast<int64_t>(topo.corners.size()) + counts[0] > kMaxCount)
            fail("more than " + std::to_string(kMaxCount) + " corner tags in the file");
        for (int64_t k = 0; k < counts[0]; ++k) {
            const int64_t v = parseInt(tokens_[static_cast<size_t>(3 + k)], "corner tag");
            if (v < 0 || v >= kMaxCount)
                fail("corner tag names vertex " + std::to_string(v) + " (tag indices are 0-based)");
            const int64_t sk = counts[1] == 1 ? 0 : k;
            const double s = parseReal(tokens_[static_cast<size_t>(3 + counts[0] + sk)], "corner tag");
            if (s < 0) fail("corner tag on vertex " + std::to_string(v) + ": negative sharpness " + quote(tokens_[static_cast<size_t>(3 + counts[0] + sk)]));
            topo.corners.push_back({static_cast<int>(v), s, line_});
        }
    }

    // OpenSubdiv's tags that do not change this scheme's surface, and why.
    static const char* ignoredTagReason(std::string_view name) {
        if (name == "facevaryinginterpolateboundary" || name == "facevaryingpropagatecorners")
            return "face-varying interpolation; hnuss does not refine face-varying data (vt) yet";
        if (name == "smoothtriangles")
            return "it selects Catmull-Clark's triangle weights; hnuss splits non-quad faces with its NURSS step";
        if (name == "creasemethod")
            return "it selects how semi-sharp creases decay; this file's creases would be refused anyway";
        return nullptr;
    }

    // Checked like any tag (counts and values), then named once.
    void ignoredTag(std::string_view name, const char* why) {
        if (tokens_.size() < 3) fail(std::string(name) + " tag without counts (expected ints/floats/strings)");
        const std::array<int64_t, 3> counts = tagCounts(tokens_[2]);
        const int64_t values = static_cast<int64_t>(tokens_.size()) - 3;
        if (values != counts[0] + counts[1] + counts[2])
            fail(std::string(name) + " tag has " + std::to_string(values) + " values after " + std::string(tokens_[2]) +
                 " (expected " + std::to_string(counts[0] + counts[1] + counts[2]) + ")");
        for (int64_t k = 0; k < counts[0]; ++k) parseInt(tokens_[static_cast<size_t>(3 + k)], "tag");
        for (int64_t k = 0; k < counts[1]; ++k) parseReal(tokens_[static_cast<size_t>(3 + counts[0] + k)], "tag");
        for (const std::string& w : data_.warnings)
            if (w.find("tag " + quote(name) + " ignored") != std::string::npos) return;
        data_.warnings.push_back(name_ + ":" + std::to_string(line_) + ": tag " + quote(name) + " ignored: " + why);
    }

    // "numInts/numFloats/numStrings": exactly three non-negative integers.
    std::array<int64_t, 3> tagCounts(std::string_view c) const {
        std::array<int64_t, 3> counts = {-1, -1, -1};
        {
            size_t pos = 0;
            int k = 0;
            for (; k < 3; ++k) {
                size_t slash = c.find('/', pos);
                std::string_view part =
                    c.substr(pos, slash == std::string_view::npos ? c.npos : slash - pos);
                auto r = std::from_chars(part.data(), part.data() + part.size(), counts[k]);
                if (part.empty() || r.ec != std::errc() || r.ptr != part.data() + part.size() ||
                    counts[k] < 0)
                    break;
                if (slash == std::string_view::npos) {
                    if (k != 2) break;
                    k = 3;
                    break;
                }
                if (k == 2) break;  // a fourth part ("2/1/0/x")
                pos = slash + 1;
            }
            if (k != 3)
                fail("malformed tag counts " + quote(c) + " (expected ints/floats/strings)");
        }
        return counts;
    }

    void intervalTag() {
        if (tokens_.size() < 3) fail("interval tag without counts (expected 2/1/0 i j d)");
        std::string_view c = tokens_[2];
        const std::array<int64_t, 3> counts = tagCounts(c);
        if (counts[0] != 2 || counts[1] != 1 || counts[2] != 0)
            fail("interval tag counts " + quote(c) + " must be 2/1/0 (two vertices, one interval)");
        if (tokens_.size() != 6)
            fail("interval tag has " + std::to_string(tokens_.size() - 3) +
                 " values after 2/1/0 (expected 3: i j d)");
        int64_t i = parseInt(tokens_[3], "interval tag");
        int64_t j = parseInt(tokens_[4], "interval tag");
        if (i < 0 || j < 0)
            fail("negative vertex index " + std::to_string(i < 0 ? i : j) +
                 " in interval tag (tag indices are 0-based)");
        std::string edge = std::to_string(i) + "-" + std::to_string(j);
        if (i == j) fail("interval tag names edge " + edge + " (same vertex twice)");
        std::string_view dt = tokens_[5];
        double d = 0;
        {
            std::string_view u = dt;
            if (u.size() > 1 && u[0] == '+' && u[1] != '-' && u[1] != '+') u.remove_prefix(1);
            auto r = std::from_chars(u.data(), u.data() + u.size(), d);
            if (r.ec == std::errc::result_out_of_range)
                fail("knot interval " + quote(dt) + " out of range on edge " + edge);
            if (r.ec != std::errc() || r.ptr != u.data() + u.size())
                fail("malformed knot interval " + quote(dt) + " on edge " + edge);
        }
        if (!std::isfinite(d)) fail("non-finite knot interval " + quote(dt) + " on edge " + edge);
        if (d < 0) fail("negative knot interval " + printable(dt) + " on edge " + edge);
        if (static_cast<int64_t>(data_.topology.intervals.size()) >= kMaxCount)
            fail("more than " + std::to_string(kMaxCount) + " interval tags");
        IntervalTag t;
        t.vertex0 = static_cast<int>(i);
        t.vertex1 = static_cast<int>(j);
        t.value = d == 0 ? 0.0 : d;  // no negative zero
        t.sourceLine = line_;
        data_.topology.intervals.push_back(t);
    }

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

void writeObj(std::ostream& out, const Mesh& mesh, const std::vector<double>& positions,
              const std::vector<double>* weights, std::optional<BoundaryInterpolation> boundary,
              const std::vector<char>* holes, const std::vector<double>* sharpness) {
    if (sharpness && !sharpness->empty() && sharpness->size() != static_cast<size_t>(mesh.numVertices()))
        throw Error("writeObj: " + std::to_string(sharpness->size()) + " sharpness values for " +
                    std::to_string(mesh.numVertices()) + " vertices");
    if (holes && holes->size() != static_cast<size_t>(mesh.numFaces()))
        throw Error("writeObj: " + std::to_string(holes->size()) + " hole flags for " +
                    std::to_string(mesh.numFaces()) + " faces");
    const int nv = mesh.numVertices();
    if (positions.size() != static_cast<size_t>(nv) * 3)
        throw Error("writeObj: " + std::to_string(positions.size()) + " position values for " +
                    std::to_string(nv) + " vertices (expected " + std::to_string(int64_t(nv) * 3) +
                    ")");
    if (weights && weights->size() != static_cast<size_t>(nv))
        throw Error("writeObj: " + std::to_string(weights->size()) + " weights for " +
                    std::to_string(nv) + " vertices");
    // Refuse what would not reload (parseObj requires finite coordinates and weights > 0).
    for (size_t i = 0; i < positions.size(); ++i)
        if (!std::isfinite(positions[i]))
            throw Error("writeObj: vertex " + std::to_string(i / 3) +
                        " has a non-finite coordinate");
    if (weights)
        for (size_t i = 0; i < weights->size(); ++i)
            if (!((*weights)[i] > 0) || !std::isfinite((*weights)[i]))
                throw Error("writeObj: vertex " + std::to_string(i) + " has weight " +
                            std::to_string((*weights)[i]) + " (must be finite and > 0)");
    // Format into a local buffer and write in blocks: ostream formatting per number is slow.
    std::string buf;
    buf.reserve(size_t(1) << 16);
    char tmp[160];
    auto flush = [&](bool force) {
        if (force || buf.size() > (size_t(1) << 16) - 200) {
            out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
            buf.clear();
        }
    };
    // First and last lines: the counts, and the end (docs/conventions.md §1), so that a reader can
    // tell a complete file from one cut short.
    {
        const int len = std::snprintf(tmp, sizeof tmp, "%s %d vertices, %d faces, %d interval tags\n",
                                      kHeaderPrefix, nv, mesh.numFaces(), mesh.numEdges());
        buf.append(tmp, static_cast<size_t>(len));
    }
    for (int v = 0; v < nv; ++v) {
        const double* p = &positions[static_cast<size_t>(v) * 3];
        int len = weights
                      ? std::snprintf(tmp, sizeof tmp, "v %.17g %.17g %.17g %.17g\n", p[0], p[1],
                                      p[2], (*weights)[v])
                      : std::snprintf(tmp, sizeof tmp, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
        buf.append(tmp, static_cast<size_t>(len));
        flush(false);
    }
    for (int f = 0; f < mesh.numFaces(); ++f) {
        buf += 'f';
        for (int k = 0; k < mesh.faceSize(f); ++k) {
            int len = std::snprintf(tmp, sizeof tmp, " %d", mesh.faceVertex(f, k) + 1);
            buf.append(tmp, static_cast<size_t>(len));
            flush(false);
        }
        buf += '\n';
    }
    for (int e = 0; e < mesh.numEdges(); ++e) {
        auto ev = mesh.edgeVertices(e);
        int len = std::snprintf(tmp, sizeof tmp, "t interval 2/1/0 %d %d %.17g\n", ev[0], ev[1],
                                mesh.edgeInterval(e));
        buf.append(tmp, static_cast<size_t>(len));
        flush(false);
    }
    for (int v = 0; v < nv; ++v) {
        const double s = sharpness ? (sharpness->empty() ? 0.0 : (*sharpness)[v]) : mesh.vertexSharpness(v);
        if (s <= 0.0) continue;
        const int len = std::snprintf(tmp, sizeof tmp, "t corner 1/1/0 %d %.17g\n", v, s);
        buf.append(tmp, static_cast<size_t>(len));
        flush(false);
    }
    for (int f = 0; f < mesh.numFaces(); ++f)
        if (holes ? (*holes)[f] != 0 : mesh.isHole(f)) {
            const int len = std::snprintf(tmp, sizeof tmp, "t hole 1/0/0 %d\n", f);
            buf.append(tmp, static_cast<size_t>(len));
            flush(false);
        }
    if (boundary) {
        const int len = std::snprintf(tmp, sizeof tmp, "t interpolateboundary 1/0/0 %d\n",
                                      boundaryInterpolationTagValue(*boundary));
        buf.append(tmp, static_cast<size_t>(len));
    }
    buf += kEndLine;
    buf += '\n';
    flush(true);
    if (!out) throw Error("writeObj: write failed");
}

}  // namespace hnuss::far
