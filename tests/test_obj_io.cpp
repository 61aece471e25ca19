#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "far/error.h"
#include "far/mesh.h"
#include "far/obj_io.h"

using hnuss::far::Error;
using hnuss::far::Mesh;
using hnuss::far::ObjData;
using hnuss::far::parseObj;

namespace {

ObjData parse(const std::string& text, const std::string& name = "x.obj") {
    std::istringstream in(text);
    return parseObj(in, name);
}

// Parsing must fail with "x.obj:LINE: ..." containing `what`.
void expectError(const std::string& text, int line, const std::string& what) {
    try {
        parse(text);
    } catch (const Error& e) {
        std::string msg = e.what();
        std::string prefix = "x.obj:" + std::to_string(line) + ": ";
        EXPECT_EQ(msg.compare(0, prefix.size(), prefix), 0) << "message: " << msg;
        EXPECT_NE(msg.find(what), std::string::npos) << "message: " << msg;
        EXPECT_EQ(msg.find('\n'), std::string::npos) << "message: " << msg;
        return;
    }
    ADD_FAILURE() << "no error for input expecting '" << what << "'";
}

const char* kQuads = R"(# two quads and a triangle
mtllib x.mtl
o thing
v 0 0 0
v 1 0 0
v 2 0 0   # trailing comment
v 0 1 0
v 1 1 0 2.5
v 2 1 0

vt 0 0
vn 0 0 1
g group
s off
usemtl m
f 1/1 2/1 5/1 4/1
f 2/1 3/1 6/1 5/1
f 4/1/1 5/-1/1 \
  -1/1/1
t interval 2/1/0 0 1 0.5
t interval 2/1/0 1 2 +2e-1
)";

}  // namespace

TEST(ObjIo, ParsesQuadsIntervalsWeightsAndSlashForms) {
    ObjData d = parse(kQuads, "quads.obj");
    const auto& t = d.topology;
    EXPECT_EQ(t.sourceName, "quads.obj");
    EXPECT_EQ(t.numVertices, 6);
    ASSERT_EQ(d.positions.size(), 18u);
    EXPECT_EQ(d.positions[3 * 2 + 0], 2.0);
    EXPECT_EQ(d.positions[3 * 4 + 1], 1.0);
    // One vertex has w: all get weights, default 1.
    EXPECT_EQ(d.weights, (std::vector<double>{1, 1, 1, 1, 2.5, 1}));
    EXPECT_EQ(t.faceVertexCounts, (std::vector<int>{4, 4, 3}));
    // -1 is the last vertex defined before the face: vertex 6 (0-based 5).
    EXPECT_EQ(t.faceVertexIndices, (std::vector<int>{0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 5}));
    EXPECT_EQ(t.faceSourceLines, (std::vector<int>{16, 17, 18}));
    // The texture indices are a channel (tests/test_face_varying.cpp); the normals are named once.
    ASSERT_EQ(t.faceVarying.size(), 1u);
    EXPECT_EQ(t.faceVarying[0].valueIndices, std::vector<int>(11, 0));
    ASSERT_EQ(d.warnings.size(), 1u);
    EXPECT_NE(d.warnings[0].find("quads.obj:12: 'vn' normals ignored"), std::string::npos) << d.warnings[0];
    ASSERT_EQ(t.intervals.size(), 2u);
    EXPECT_EQ(t.intervals[0].vertex0, 0);
    EXPECT_EQ(t.intervals[0].vertex1, 1);
    EXPECT_EQ(t.intervals[0].value, 0.5);
    EXPECT_EQ(t.intervals[0].sourceLine, 20);
    EXPECT_EQ(t.intervals[1].vertex0, 1);
    EXPECT_EQ(t.intervals[1].vertex1, 2);
    EXPECT_EQ(t.intervals[1].value, 0.2);
    EXPECT_EQ(t.intervals[1].sourceLine, 21);
}

TEST(ObjIo, NoWeightsWhenNoVertexHasOne) {
    ObjData d = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\r\nf 1 2 3\r\n");
    EXPECT_TRUE(d.weights.empty());
    EXPECT_EQ(d.topology.numVertices, 3);
    EXPECT_TRUE(d.topology.intervals.empty());
    EXPECT_EQ(d.topology.faceVertexIndices, (std::vector<int>{0, 1, 2}));
}

TEST(ObjIo, ZeroIntervalAllowed) {
    ObjData d = parse("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nt interval 2/1/0 2 0 0\n");
    ASSERT_EQ(d.topology.intervals.size(), 1u);
    EXPECT_EQ(d.topology.intervals[0].value, 0.0);
}

// One test per class of bad input: message text and line number.
TEST(ObjIo, MalformedNumber) {
    expectError("v 0 0 0\nv 1 abc 0\n", 2, "malformed number 'abc' in vertex");
    expectError("v 0 0 1.5x\n", 1, "malformed number '1.5x' in vertex");
}

TEST(ObjIo, NonFiniteCoordinate) {
    expectError("v 0 0 0\n\nv 1 inf 0\n", 3, "non-finite number 'inf' in vertex");
    expectError("v nan 0 0\n", 1, "non-finite number 'nan'");
    expectError("v 1e999 0 0\n", 1, "out of range");
}

TEST(ObjIo, VertexValueCount) {
    expectError("v 0 0\n", 1, "vertex has 2 values");
    expectError("v 0 0 0 1 0.5 0.5\n", 1, "vertex has 6 values");
}

TEST(ObjIo, BadWeight) {
    expectError("v 0 0 0 1\nv 0 0 0 0\n", 2, "vertex weight '0' must be > 0");
    expectError("v 0 0 0 -2\n", 1, "vertex weight '-2' must be > 0");
    expectError("v 0 0 0 inf\n", 1, "non-finite number 'inf' in vertex weight");
}

TEST(ObjIo, FaceIndexOutOfRange) {
    expectError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\nv 1 1 1\n", 4,
                "face index 9 out of range (4 vertices)");
}

TEST(ObjIo, ErrorsInLineOrder) {
    // The bad face on line 4 is reported before the bad vertex on line 5 and the bad tag on 6.
    expectError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\nv 1 x 1\n", 4,
                "face index 9 out of range (3 vertices defined before this line");
    expectError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\nt interval 2/1/0 0 7 1\n", 4,
                "face index 9 out of range (3 vertices)");
    expectError("t interval 2/1/0 0 7 1\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", 1,
                "interval tag names vertex 7");
}

TEST(ObjIo, FaceBeforeItsVertices) {
    expectError("v 0 0 0\nv 1 0 0\nf 1 2 3\nv 0 1 0\n", 3,
                "face index 3 refers to a vertex defined after this line");
}

TEST(ObjIo, FaceIndexZero) {
    expectError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4, "face index 0 is invalid");
}

TEST(ObjIo, RelativeIndexOutOfRange) {
    expectError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", 4,
                "relative face index -4 out of range (3 vertices defined before this line)");
}

TEST(ObjIo, TooFewCorners) {
    expectError("v 0 0 0\nv 1 0 0\nf 1 2\n", 3, "face has 2 vertices (need at least 3)");
}

TEST(ObjIo, MalformedFaceCorner) {
    const std::string v = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
    expectError(v + "f 1 2 3/\n", 4, "malformed face corner '3/'");
    expectError(v + "f 1 2 3//\n", 4, "malformed face corner '3//'");
    expectError(v + "f 1 2 1/2/3/4\n", 4, "malformed face corner '1/2/3/4'");
    expectError(v + "f 1 2 /3\n", 4, "malformed face corner '/3'");
    expectError(v + "f 1 2 x\n", 4, "malformed integer 'x' in face");
    expectError(v + "f 1 2 3/q\n", 4, "malformed integer 'q' in face texture index");
    expectError(v + "f 1 2 3.0\n", 4, "malformed integer '3.0' in face");
}

TEST(ObjIo, HugeIndex) {
    expectError("v 0 0 0\nf 1 2 99999999999\n", 2, "integer '99999999999' out of range in face");
}

TEST(ObjIo, FaceWithTooManyCorners) {
    std::string f = "v 0 0 0\nf";
    f.reserve(2100000);
    for (int i = 0; i < 1000001; ++i) f += " 1";
    f += "\n";
    expectError(f, 2, "face has more than 1000000 vertices");
    // Far more corners: refused before building a token list of that size.
    f.clear();
    f = "v 0 0 0\nf";
    for (int i = 0; i < 3000000; ++i) f += " 1";
    f += "\n";
    expectError(f, 2, "face has more than 1000000 vertices");
}

TEST(ObjIo, UnsupportedTag) {
    expectError("v 0 0 0\nt edgeweight 2/1/0 0 1 2.0\n", 2, "unsupported tag 'edgeweight'");
    expectError("t\n", 1, "tag without a name");
}

// OpenSubdiv's tags that do not change this scheme's surface: checked, then named once per tag
// name with the line of its first use; anything malformed in them is still an error.
TEST(ObjIo, TagsThatDoNotChangeTheSurfaceAreNamedOnce) {
    const ObjData d = parse("v 0 0 0\nt smoothtriangles 1/0/0 1\nt vertexedit 1/3/1 0 0.5 0 0 add\n"
                            "t smoothtriangles 1/0/0 1\nt creasemethod 1/0/0 0\nt facevaryingpropagatecorners 1/0/0 0\n");
    ASSERT_EQ(d.warnings.size(), 4u);
    EXPECT_NE(d.warnings[0].find("x.obj:2: tag 'smoothtriangles' ignored: "), std::string::npos) << d.warnings[0];
    EXPECT_NE(d.warnings[1].find("x.obj:3: tag 'vertexedit' ignored: hierarchical edits, which OpenSubdiv 3 dropped too"),
              std::string::npos) << d.warnings[1];
    EXPECT_NE(d.warnings[2].find("x.obj:5: tag 'creasemethod'"), std::string::npos);
    EXPECT_NE(d.warnings[3].find("x.obj:6: tag 'facevaryingpropagatecorners'"), std::string::npos);
    EXPECT_TRUE(parse("v 0 0 0\n").warnings.empty());
    expectError("v 0 0 0\nt smoothtriangles 1/0/0\n", 2, "smoothtriangles tag has 0 values after 1/0/0 (expected 1)");
    expectError("v 0 0 0\nt creasemethod 1/0/0 x\n", 2, "malformed integer 'x'");
    expectError("v 0 0 0\nt vertexedit 1/0/0\n", 2, "vertexedit tag has 0 values after 1/0/0 (expected 1)");
    expectError("v 0 0 0\nt creasemethod 1/0/0 1\n", 2, "creasemethod 1 (Chaikin) is not supported yet");
}

// OpenSubdiv's face-varying option, with its shapes' numbers (0 none ... 5 all).
TEST(ObjIo, FaceVaryingInterpolationTag) {
    EXPECT_FALSE(parse("v 0 0 0\n").faceVarying.has_value());
    EXPECT_EQ(*parse("v 0 0 0\nt facevaryinginterpolateboundary 1/0/0 0\n").faceVarying,
              hnuss::far::FaceVaryingInterpolation::LinearNone);
    EXPECT_EQ(*parse("v 0 0 0\nt facevaryinginterpolateboundary 1/0/0 3\n").faceVarying,
              hnuss::far::FaceVaryingInterpolation::LinearCornersPlus2);
    EXPECT_EQ(*parse("v 0 0 0\nt facevaryinginterpolateboundary 1/0/0 5\nt facevaryinginterpolateboundary 1/0/0 5\n").faceVarying,
              hnuss::far::FaceVaryingInterpolation::LinearAll);
    expectError("v 0 0 0\nt facevaryinginterpolateboundary 1/0/0 6\n", 2, "facevaryinginterpolateboundary 6 is not an option");
    expectError("v 0 0 0\nt facevaryinginterpolateboundary 1/0/0 1\nt facevaryinginterpolateboundary 1/0/0 2\n", 3,
                "conflicts with the one on line 2");
    expectError("v 0 0 0\nt facevaryinginterpolateboundary 2/0/0 1 1\n", 2, "must be 1/0/0 N");
}

TEST(ObjIo, IntervalTagCounts) {
    expectError("t interval 2/0/0 0 1\n", 1, "interval tag counts '2/0/0' must be 2/1/0");
    expectError("t interval 2/1 0 1 1\n", 1, "malformed tag counts '2/1'");
    expectError("t interval 2/1/x 0 1 1\n", 1, "malformed tag counts '2/1/x'");
    expectError("t interval 2/1/0/garbage 0 1 1\n", 1, "malformed tag counts '2/1/0/garbage'");
    expectError("t interval\n", 1, "interval tag without counts");
    expectError("t interval 2/1/0 0 1\n", 1, "interval tag has 2 values after 2/1/0 (expected 3");
    expectError("t interval 2/1/0 0 1 1 1\n", 1, "interval tag has 4 values");
}

TEST(ObjIo, NegativeInterval) {
    std::string v;
    for (int i = 0; i < 6; ++i) v += "v 0 0 0\n";
    expectError(v + "t interval 2/1/0 2 5 -1\n", 7, "negative knot interval -1 on edge 2-5");
}

TEST(ObjIo, BadIntervalValue) {
    expectError("t interval 2/1/0 2 5 nan\n", 1, "non-finite knot interval 'nan' on edge 2-5");
    expectError("t interval 2/1/0 2 5 one\n", 1, "malformed knot interval 'one' on edge 2-5");
}

TEST(ObjIo, IntervalTagVertexOutOfRange) {
    std::string v;
    for (int i = 0; i < 8; ++i) v += "v 0 0 0\n";
    expectError("# tags may come first; checked at the end\n" + v.substr(0, 16) +
                    "t interval 2/1/0 12 1 1\n" + v.substr(16),
                4, "interval tag names vertex 12 but there are 8 vertices");
}

TEST(ObjIo, IntervalTagBadVertices) {
    expectError("t interval 2/1/0 -1 1 1\n", 1, "negative vertex index -1 in interval tag");
    expectError("t interval 2/1/0 3 3 1\n", 1, "interval tag names edge 3-3 (same vertex twice)");
    expectError("t interval 2/1/0 3 a 1\n", 1, "malformed integer 'a' in interval tag");
}

TEST(ObjIo, UnknownStatement) {
    expectError("v 0 0 0\nl 1 2\n", 2, "unknown statement 'l'");
    expectError("\n\nbogus\n", 3, "unknown statement 'bogus'");
}

TEST(ObjIo, FileEndsInsideContinuation) {
    expectError("v 0 0 0\nf 1 2 \\\n", 2, "file ends inside a continued line");
}

TEST(ObjIo, ContinuationKeepsStartLine) {
    // The statement starts on line 2 and its bad token is on line 3: report line 2, and the line
    // after it is line 4.
    expectError("v 0 0 0\nv 1 \\\n x 0\n", 2, "malformed number 'x'");
    expectError("v 0 0 0\nv 1 \\\n 0 0\nq\n", 4, "unknown statement 'q'");
}

TEST(ObjIo, ReadObjMissingFile) {
    try {
        hnuss::far::readObj("/nonexistent/dir/missing.obj");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        std::string msg = e.what();
        EXPECT_NE(msg.find("/nonexistent/dir/missing.obj: cannot open file"), std::string::npos)
            << msg;
    }
}

TEST(ObjIo, ReadObjUsesFileNameInMessages) {
    std::string path = testing::TempDir() + "hnuss_test_bad.obj";
    {
        std::ofstream out(path);
        out << "v 0 0 0\nv 0 0 zz\n";
    }
    try {
        hnuss::far::readObj(path);
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("hnuss_test_bad.obj:2: ", 0), 0u) << e.what();
    }
    {
        std::ofstream out(path);
        out << kQuads;
    }
    ObjData d = hnuss::far::readObj(path);
    EXPECT_EQ(d.topology.sourceName, "hnuss_test_bad.obj");
    EXPECT_EQ(d.topology.faceVertexCounts.size(), 3u);
    std::remove(path.c_str());
}

TEST(ObjIo, WriteObjRoundTrip) {
    // A 3x2 grid of quads with non-trivial intervals and positions that need 17 digits.
    std::string text;
    char line[200];
    for (int j = 0; j < 3; ++j)
        for (int i = 0; i < 4; ++i) {
            std::snprintf(line, sizeof line, "v %.17g %.17g %.17g %.17g\n", i * 0.1 + 0.2, j / 3.0,
                          i * j * 1e-7, 1.0 + i * 0.25);
            text += line;
        }
    for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 3; ++i) {
            int a = j * 4 + i + 1;
            std::snprintf(line, sizeof line, "f %d %d %d %d\n", a, a + 1, a + 5, a + 4);
            text += line;
        }
    text += "t interval 2/1/0 0 1 0.1\nt interval 2/1/0 1 2 0.33333333333333331\n";
    text += "t interval 2/1/0 0 4 2.5\nt interval 2/1/0 5 9 0\n";

    ObjData d = parse(text, "grid.obj");
    Mesh m = Mesh::fromDescriptor(d.topology);
    std::ostringstream out;
    hnuss::far::writeObj(out, m, d.positions, &d.weights);

    ObjData d2 = parse(out.str(), "grid2.obj");
    EXPECT_EQ(d2.positions, d.positions);
    EXPECT_EQ(d2.weights, d.weights);
    EXPECT_EQ(d2.topology.numVertices, d.topology.numVertices);
    EXPECT_EQ(d2.topology.faceVertexCounts, d.topology.faceVertexCounts);
    EXPECT_EQ(d2.topology.faceVertexIndices, d.topology.faceVertexIndices);
    EXPECT_EQ(static_cast<int>(d2.topology.intervals.size()), m.numEdges());
    Mesh m2 = Mesh::fromDescriptor(d2.topology, /*defaultInterval=*/7.0);  // every edge is tagged
    ASSERT_EQ(m2.numEdges(), m.numEdges());
    EXPECT_EQ(m2.edgeIntervals(), m.edgeIntervals());

    // Without weights: 3 values per "v" line, and the reload has none.
    std::ostringstream out2;
    hnuss::far::writeObj(out2, m, d.positions);
    ObjData d3 = parse(out2.str());
    EXPECT_TRUE(d3.weights.empty());
    EXPECT_EQ(d3.positions, d.positions);

    std::vector<double> shortPositions(d.positions.begin(), d.positions.end() - 1);
    EXPECT_THROW(hnuss::far::writeObj(out2, m, shortPositions), Error);
    std::vector<double> nanPositions = d.positions;
    nanPositions[4] = std::nan("");
    EXPECT_THROW(hnuss::far::writeObj(out2, m, nanPositions), Error);
    std::vector<double> zeroWeights(d.weights.size(), 0.0);
    EXPECT_THROW(hnuss::far::writeObj(out2, m, d.positions, &zeroWeights), Error);
}

TEST(ObjIo, EmptySourceNameSaysInput) {
    std::istringstream in("v 0 0 q\n");
    try {
        parseObj(in, "");
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind("input:1: ", 0), 0u) << e.what();
    }
}

TEST(ObjIo, AbsurdLineLength) {
    std::string text = "v 0 0 0\ng ";
    text.append(size_t(65) << 20, 'a');
    text += "\n";
    expectError(text, 2, "line longer than 64 MiB");
}

TEST(ObjIo, LinesEndAtLfCrLfOrALoneCr) {
    // The same quad with each line ending; errors name the same line in every one.
    const std::string lines[] = {"v 0 0 0", "v 1 0 0", "v 1 1 0", "v 0 1 0", "f 1 2 3 4"};
    for (const char* end : {"\n", "\r\n", "\r"}) {
        SCOPED_TRACE(::testing::PrintToString(std::string(end)));
        std::string text;
        for (const std::string& l : lines) text += l + end;
        const ObjData d = parse(text);
        EXPECT_EQ(d.topology.numVertices, 4);
        EXPECT_EQ(d.topology.faceVertexCounts.size(), 1u);
        expectError("v 0 0 0" + std::string(end) + "v 1 x 0" + end, 2, "malformed number 'x'");
    }
}

TEST(ObjIo, ACrLfSplitByTheReadersChunksIsOneLineEnd) {
    // The reader takes 1 MiB at a time: put the CR of a CR LF at the last byte of the first chunk.
    const size_t chunk = size_t(1) << 20;
    std::string text = "v 0 0 0\r\n";
    const std::string comment = "# padding\r\n";
    while (text.size() + comment.size() < chunk - 16) text += comment;
    std::string last = "v 1 0 0";
    last += std::string(chunk - 1 - text.size() - last.size(), ' ');
    text += last + "\r\n";
    ASSERT_EQ(text[chunk - 1], '\r');
    ASSERT_EQ(text[chunk], '\n');
    const int line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
    text += "v 1 1 0\r\nv 0 1 0\r\nf 1 2 3 4\r\nv 0 x 0\r\n";
    // The LF after the split CR is not an empty line: the bad vertex is on the line counted by LFs.
    expectError(text, line + 3, "malformed number 'x'");
}
