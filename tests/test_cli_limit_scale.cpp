// `hnuss limit` normals do not depend on the mesh's scale: the cube scaled by 1e150 or 1e-150
// (finite coordinates whose squares overflow or underflow) has the unit cube's normals, none
// replaced by the degenerate-normal fallback.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "cli_support.h"

using namespace hnuss::test;

namespace {

class CliLimitScale : public CliTest {
protected:
    std::string scaledCube(double s) {
        std::istringstream in(readFile(dataMesh("cube.obj")));
        std::string line, out;
        while (std::getline(in, line)) {
            double x = 0, y = 0, z = 0;
            if (line.compare(0, 2, "v ") == 0 && std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3) {
                char buf[128];
                std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g", x * s, y * s, z * s);
                line = buf;
            }
            out += line + "\n";
        }
        const std::string path = tmp("cube_" + std::to_string(std::ilogb(s)) + ".obj");
        writeFile(path, out);
        return path;
    }
    // The "vn" lines of a limit output, 3 numbers each.
    static std::vector<double> normals(const std::string& obj) {
        std::istringstream in(obj);
        std::string line;
        std::vector<double> n;
        while (std::getline(in, line))
            if (line.compare(0, 3, "vn ") == 0) {
                double a = 0, b = 0, c = 0;
                std::sscanf(line.c_str(), "vn %lf %lf %lf", &a, &b, &c);
                n.insert(n.end(), {a, b, c});
            }
        return n;
    }
};

TEST_F(CliLimitScale, NormalsOfHugeAndTinyMeshesAreThoseOfTheUnitMesh) {
    const std::string unit = tmp("unit.obj");
    const Result r1 = expectSuccess("limit " + sh(dataMesh("cube.obj")) + " --tess 4 -o " + sh(unit));
    const std::vector<double> expected = normals(readFile(unit));
    ASSERT_EQ(expected.size(), 150u * 3);
    for (double s : {1e150, 1e-150}) {
        SCOPED_TRACE(s);
        const std::string out = tmp("scaled.obj");
        const Result r = expectSuccess("limit " + sh(scaledCube(s)) + " --tess 4 -o " + sh(out));
        EXPECT_FALSE(contains(r.out, "degenerate")) << r.out;
        const std::vector<double> got = normals(readFile(out));
        ASSERT_EQ(got.size(), expected.size());
        double worst = 0;
        for (size_t i = 0; i < got.size(); ++i) worst = std::max(worst, std::fabs(got[i] - expected[i]));
        EXPECT_LT(worst, 1e-12);
    }
}

}  // namespace
