#include "obj_tags.h"

#include <charconv>
#include <cmath>
#include <exception>
#include <string>
#include <system_error>

namespace hnuss::far::obj {

namespace {

// One tag statement being read.
class TagStatement {
public:
    TagStatement(const std::vector<std::string_view>& tokens, const Reporter& at, ObjData& data, TagReader::Lines& lines)
        : tokens_(tokens), at_(at), data_(data), lines_(lines) {}

    void tag() {
        if (tokens_.size() < 2) fail("tag without a name");
        std::string_view name = tokens_[1];
        if (name == "interval")
            intervalTag();
        else if (name == "interpolateboundary")
            boundaryTag();
        else if (name == "facevaryinginterpolateboundary")
            faceVaryingTag();
        else if (name == "hole")
            holeTag();
        else if (name == "corner")
            cornerTag();
        else if (name == "crease")
            creaseTag();
        else if (const char* why = ignoredTagReason(name))
            ignoredTag(name, why);
        else
            fail("unsupported tag " + quote(name));
    }

    // "t interpolateboundary 1/0/0 N": OpenSubdiv's boundary mode (refine_options.h), N = 0, 1, 2.
    void boundaryTag() {
        if (tokens_.size() < 3) fail("interpolateboundary tag without counts (expected 1/0/0 N)");
        const std::array<int64_t, 3> counts = parseTagCounts(tokens_[2], at_);
        if (counts[0] != 1 || counts[1] != 0 || counts[2] != 0)
            fail("interpolateboundary tag counts " + quote(tokens_[2]) + " must be 1/0/0 (one integer)");
        if (tokens_.size() != 4)
            fail("interpolateboundary tag has " + std::to_string(tokens_.size() - 3) +
                 " values after 1/0/0 (expected 1: 0 none, 1 edge and corner, 2 edge only)");
        const int64_t n = parseInt(tokens_[3], "interpolateboundary tag", at_);
        if (n < 0 || n > 2)
            fail("interpolateboundary " + std::to_string(n) +
                 " is not a boundary mode (0 none, 1 edge and corner, 2 edge only)");
        const BoundaryInterpolation mode = n == 0   ? BoundaryInterpolation::None
                                           : n == 1 ? BoundaryInterpolation::EdgeAndCorner
                                                    : BoundaryInterpolation::EdgeOnly;
        if (data_.boundaryInterpolation && *data_.boundaryInterpolation != mode)
            fail("interpolateboundary " + std::to_string(n) + " conflicts with interpolateboundary " +
                 std::to_string(boundaryInterpolationTagValue(*data_.boundaryInterpolation)) + " on line " +
                 std::to_string(lines_.boundary));
        data_.boundaryInterpolation = mode;
        lines_.boundary = at_.line();
    }

    // "t facevaryinginterpolateboundary 1/0/0 N": OpenSubdiv's face-varying interpolation with the
    // numbers of its regression shapes (regression/common/far_utils.h there): 0 none, 1 corners
    // only, 2 corners plus1, 3 corners plus2, 4 boundaries, 5 all (refine_options.h).
    void faceVaryingTag() {
        const char* expected = "0 none, 1 corners-only, 2 corners-plus1, 3 corners-plus2, 4 boundaries, 5 all";
        if (tokens_.size() < 3) fail("facevaryinginterpolateboundary tag without counts (expected 1/0/0 N)");
        const std::array<int64_t, 3> counts = parseTagCounts(tokens_[2], at_);
        if (counts[0] != 1 || counts[1] != 0 || counts[2] != 0 || tokens_.size() != 4)
            fail("facevaryinginterpolateboundary tag must be 1/0/0 N (" + std::string(expected) + ")");
        const int64_t n = parseInt(tokens_[3], "facevaryinginterpolateboundary tag", at_);
        using F = FaceVaryingInterpolation;
        static const F modes[] = {F::LinearNone, F::LinearCornersOnly, F::LinearCornersPlus1,
                                  F::LinearCornersPlus2, F::LinearBoundaries, F::LinearAll};
        if (n < 0 || n > 5) fail("facevaryinginterpolateboundary " + std::to_string(n) + " is not an option (" + expected + ")");
        const F mode = modes[n];
        if (data_.faceVarying && *data_.faceVarying != mode)
            fail("facevaryinginterpolateboundary " + std::to_string(n) + " conflicts with the one on line " +
                 std::to_string(lines_.faceVarying));
        data_.faceVarying = mode;
        lines_.faceVarying = at_.line();
    }

    // "t hole N/0/0 f0 ... fN-1": faces (0-based) that are not part of the limit (limit_holes.h).
    void holeTag() {
        if (tokens_.size() < 3) fail("hole tag without counts (expected N/0/0 f0 ... fN-1)");
        const std::array<int64_t, 3> counts = parseTagCounts(tokens_[2], at_);
        if (counts[0] < 1 || counts[1] != 0 || counts[2] != 0)
            fail("hole tag counts " + quote(tokens_[2]) + " must be N/0/0 (N >= 1 face indices)");
        if (static_cast<int64_t>(tokens_.size()) - 3 != counts[0])
            fail("hole tag has " + std::to_string(tokens_.size() - 3) + " values after " +
                 std::string(tokens_[2]) + " (expected " + std::to_string(counts[0]) + " face indices)");
        auto& topo = data_.topology;
        if (static_cast<int64_t>(topo.holeFaces.size()) + counts[0] > kMaxCount)
            fail("more than " + std::to_string(kMaxCount) + " hole faces in the file");
        for (size_t k = 3; k < tokens_.size(); ++k) {
            const int64_t f = parseInt(tokens_[k], "hole tag", at_);
            if (f < 0 || f >= kMaxCount)
                fail("hole tag names face " + std::to_string(f) + " (tag indices are 0-based)");
            topo.holeFaces.push_back(static_cast<int>(f));
            topo.holeSourceLines.push_back(at_.line());
        }
    }

    // "t corner N/M/0 v0 ... vN-1 s0 ... sM-1": vertex sharpness (OpenSubdiv's), one value per
    // vertex (M = N) or one for all (M = 1); vertices 0-based.
    // "t crease N/M/0 v0 ... vN-1 s..." (OpenSubdiv's): the chain's N-1 edges, one sharpness for
    // all (M = 1) or one per edge (M = N-1); vertices 0-based, edges checked by the mesh.
    void creaseTag() {
        if (tokens_.size() < 3) fail("crease tag without counts (expected N/1/0 v0 ... vN-1 s)");
        const std::array<int64_t, 3> counts = parseTagCounts(tokens_[2], at_);
        if (counts[0] < 2 || counts[2] != 0 || (counts[1] != 1 && counts[1] != counts[0] - 1))
            fail("crease tag counts " + quote(tokens_[2]) +
                 " must be N/1/0 or N/(N-1)/0 (a chain of N >= 2 vertices, one sharpness or one per edge)");
        if (static_cast<int64_t>(tokens_.size()) - 3 != counts[0] + counts[1])
            fail("crease tag has " + std::to_string(tokens_.size() - 3) + " values after " + std::string(tokens_[2]) +
                 " (expected " + std::to_string(counts[0] + counts[1]) + ")");
        auto& topo = data_.topology;
        if (static_cast<int64_t>(topo.creases.size()) + counts[0] > kMaxCount)
            fail("more than " + std::to_string(kMaxCount) + " crease edges in the file");
        std::vector<int64_t> chain;
        for (int64_t k = 0; k < counts[0]; ++k) {
            const int64_t v = parseInt(tokens_[static_cast<size_t>(3 + k)], "crease tag", at_);
            if (v < 0 || v >= kMaxCount) fail("crease tag names vertex " + std::to_string(v) + " (tag indices are 0-based)");
            chain.push_back(v);
        }
        for (int64_t k = 0; k + 1 < counts[0]; ++k) {
            const std::string_view token = tokens_[static_cast<size_t>(3 + counts[0] + (counts[1] == 1 ? 0 : k))];
            const double s = parseReal(token, "crease tag", at_);
            if (s < 0) fail("crease tag on edge " + std::to_string(chain[k]) + "-" + std::to_string(chain[k + 1]) +
                            ": negative sharpness " + quote(token));
            topo.creases.push_back({static_cast<int>(chain[k]), static_cast<int>(chain[k + 1]), s, at_.line()});
        }
    }

    void cornerTag() {
        if (tokens_.size() < 3) fail("corner tag without counts (expected N/1/0 v0 ... vN-1 s)");
        const std::array<int64_t, 3> counts = parseTagCounts(tokens_[2], at_);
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
            const int64_t v = parseInt(tokens_[static_cast<size_t>(3 + k)], "corner tag", at_);
            if (v < 0 || v >= kMaxCount)
                fail("corner tag names vertex " + std::to_string(v) + " (tag indices are 0-based)");
            const int64_t sk = counts[1] == 1 ? 0 : k;
            const double s = parseReal(tokens_[static_cast<size_t>(3 + counts[0] + sk)], "corner tag", at_);
            if (s < 0) fail("corner tag on vertex " + std::to_string(v) + ": negative sharpness " + quote(tokens_[static_cast<size_t>(3 + counts[0] + sk)]));
            topo.corners.push_back({static_cast<int>(v), s, at_.line()});
        }
    }

    // OpenSubdiv's tags that do not change this scheme's surface, and why.
    static const char* ignoredTagReason(std::string_view name) {
        if (name == "facevaryingpropagatecorners")
            return "OpenSubdiv 3 has no such option either (Hbr's propagated corners are corners-plus2, "
                   "facevaryinginterpolateboundary 1/0/0 3)";
        if (name == "vertexedit" || name == "edgeedit" || name == "faceedit")
            return "hierarchical edits, which OpenSubdiv 3 dropped too: the surface is the unedited one, as there";
        if (name == "smoothtriangles")
            return "it selects Catmull-Clark's triangle weights; hnuss splits non-quad faces with its NURSS step";
        if (name == "creasemethod")
            return "uniform (0) is how hnuss decays semi-sharp creases (OpenSubdiv's default)";
        return nullptr;
    }

    // Checked like any tag (counts and values), then named once.
    void ignoredTag(std::string_view name, const char* why) {
        if (tokens_.size() < 3) fail(std::string(name) + " tag without counts (expected ints/floats/strings)");
        const std::array<int64_t, 3> counts = parseTagCounts(tokens_[2], at_);
        const int64_t values = static_cast<int64_t>(tokens_.size()) - 3;
        if (values != counts[0] + counts[1] + counts[2])
            fail(std::string(name) + " tag has " + std::to_string(values) + " values after " + std::string(tokens_[2]) +
                 " (expected " + std::to_string(counts[0] + counts[1] + counts[2]) + ")");
        for (int64_t k = 0; k < counts[0]; ++k) parseInt(tokens_[static_cast<size_t>(3 + k)], "tag", at_);
        for (int64_t k = 0; k < counts[1]; ++k) parseReal(tokens_[static_cast<size_t>(3 + counts[0] + k)], "tag", at_);
        // Chaikin's decay of semi-sharp creases (1) would change the surface: not ignorable.
        if (name == "creasemethod" && counts[0] >= 1 && parseInt(tokens_[3], "tag", at_) != 0)
            fail("creasemethod " + std::string(tokens_[3]) + " (Chaikin) is not supported yet (uniform, 0, is)");
        for (const std::string& w : data_.warnings)
            if (w.find("tag " + quote(name) + " ignored") != std::string::npos) return;
        data_.warnings.push_back(at_.sourceName() + ":" + std::to_string(at_.line()) + ": tag " + quote(name) + " ignored: " + why);
    }

    void intervalTag() {
        if (tokens_.size() < 3) fail("interval tag without counts (expected 2/1/0 i j d)");
        std::string_view c = tokens_[2];
        const std::array<int64_t, 3> counts = parseTagCounts(c, at_);
        if (counts[0] != 2 || counts[1] != 1 || counts[2] != 0)
            fail("interval tag counts " + quote(c) + " must be 2/1/0 (two vertices, one interval)");
        if (tokens_.size() != 6)
            fail("interval tag has " + std::to_string(tokens_.size() - 3) +
                 " values after 2/1/0 (expected 3: i j d)");
        int64_t i = parseInt(tokens_[3], "interval tag", at_);
        int64_t j = parseInt(tokens_[4], "interval tag", at_);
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
        t.sourceLine = at_.line();
        data_.topology.intervals.push_back(t);
    }


private:
    [[noreturn]] void fail(const std::string& what) const {
        at_.fail(what);
        std::terminate();  // not reached: Reporter::fail throws (the attribute does not pass through virtual calls)
    }

    const std::vector<std::string_view>& tokens_;
    const Reporter& at_;
    ObjData& data_;
    TagReader::Lines& lines_;
};

}  // namespace

void TagReader::read(const std::vector<std::string_view>& tokens, const Reporter& at) {
    TagStatement(tokens, at, data_, lines_).tag();
}

}  // namespace hnuss::far::obj
