// Golden hashes of every table hnuss builds for the bundled meshes (examples/data, fuzz/seeds):
// per-level and factorized refinement tables, limit tables (positions, first and second
// derivatives; over the control vertices and over level 1; in double and in float), the limit
// elements, for the rule variants. A change of structure (issue 14) must leave every one
// bit-identical; a change of a rule changes them on purpose and regenerates the file:
//
//   HNUSS_WRITE_TABLE_HASHES=tests/data/table_hashes.txt ./build/tests/test_table_hashes
//
// The hashes are FNV-1a over the raw arrays. They were recorded with gcc on x86-64 (-O1 and -O2
// give the same bits); another compiler or FMA contraction may change last bits, which the file's
// tolerant fingerprint (counts, index sums, weighted sums to 1e-12) still checks.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "far/fold_guard.h"
#include "far/limit_elements.h"
#include "far/limit_stencil_factory.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"

using namespace hnuss;
namespace fs = std::filesystem;

namespace {

#ifdef HNUSS_SOURCE_DIR
const fs::path kSourceDir = HNUSS_SOURCE_DIR;
#else
const fs::path kSourceDir = ".";
#endif
const fs::path kHashFile = kSourceDir / "tests" / "data" / "table_hashes.txt";

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
constexpr bool kRecordedToolchain = true;
#else
constexpr bool kRecordedToolchain = false;
#endif

// One table's record: exact hash, and a fingerprint that survives last-bit differences.
struct Record {
    uint64_t hash = 1469598103934665603ull;
    int64_t count = 0, indexSum = 0;
    double weighted = 0, scale = 0;

    void bytes(const void* p, size_t n) {
        const auto* b = static_cast<const unsigned char*>(p);
        for (size_t i = 0; i < n; ++i) hash = (hash ^ b[i]) * 1099511628211ull;
    }
    template <class V>
    void array(const V& v) {
        const uint64_t n = v.size();
        bytes(&n, sizeof n);
        if (n) bytes(v.data(), n * sizeof(v[0]));
        count += static_cast<int64_t>(n);
    }
    void indices(const std::vector<int>& v) {
        array(v);
        for (int x : v) indexSum += x;
    }
    template <class Real>
    void weights(const std::vector<Real>& w) {
        array(w);
        for (size_t k = 0; k < w.size(); ++k) {
            const double mix = std::sin(0.7 * static_cast<double>(k) + 0.3 * static_cast<double>(count));
            weighted += mix * static_cast<double>(w[k]);
            scale += std::abs(static_cast<double>(w[k]));
        }
    }
};

template <class Real>
Record ofTable(const far::StencilTable<Real>& t) {
    Record r;
    r.array(t.sizes);
    r.array(t.offsets);
    r.indices(t.indices);
    r.weights(t.weights);
    return r;
}

template <class Real>
Record ofLimitTable(const far::LimitStencilTable<Real>& t) {
    Record r = ofTable(t);
    for (const auto* w : {&t.duWeights, &t.dvWeights, &t.duuWeights, &t.duvWeights, &t.dvvWeights}) r.weights(*w);
    return r;
}

Record ofElements(const std::vector<far::LimitElement>& e) {
    Record r;
    std::vector<double> values;
    std::vector<int> ints;
    for (const auto& x : e) {
        values.insert(values.end(), {x.u0, x.v0, x.size});
        ints.insert(ints.end(), {x.face, x.epCorners});
    }
    r.indices(ints);
    r.weights(values);
    return r;
}

// Every table of one mesh and option set, keyed "mesh variant table".
void addMesh(std::map<std::string, Record>& out, const std::string& name, const far::ObjData& obj,
             const std::string& variant, const far::RefineOptions& options) {
    const std::string key = name + " " + variant + " ";
    const far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
    far::Refiner refiner(mesh, options);
    const int levels = mesh.numFaces() > 400 ? 2 : 3;
    refiner.refineTo(levels);
    for (int l = 1; l <= levels; ++l) out[key + "level" + std::to_string(l)] = ofTable(refiner.levelTable(l));
    out[key + "factorized" + std::to_string(levels)] = ofTable(refiner.factorizedTable(levels));
    out[key + "hybrid"] = ofTable(refiner.hybridTable());

    far::LimitStencilFactory factory(mesh, options);
    std::vector<far::LimitLocation> locations;
    const double uv[][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {0.5, 0}, {0.3, 0.7}, {0.5, 0.5}, {0.01, 0.02}};
    for (int f = 0; f < factory.numFaces(); ++f)
        for (const auto& p : uv) locations.push_back({f, p[0], p[1]});
    far::LimitOptions second;
    second.secondDerivatives = true;
    out[key + "limit"] = ofLimitTable(factory.create(locations, second));
    out[key + "limit-float"] = ofLimitTable(factory.createAs<float>(locations));
    far::LimitOptions overLevel1;
    overLevel1.sourceLevel = 1;
    std::vector<far::LimitLocation> some;
    for (int f = 0; f < factory.numFaces(); f += 3) some.push_back({f, 0.3, 0.7});
    out[key + "limit-level1"] = ofLimitTable(factory.create(some, overLevel1));
    out[key + "limit-vertices1"] = ofLimitTable(factory.createForVertices(1));
    bool quads = true;
    for (int f = 0; f < mesh.numFaces(); ++f) quads = quads && mesh.faceSize(f) == 4;
    if (quads) out[key + "elements2"] = ofElements(far::limitElements(mesh, 2));
}

std::map<std::string, Record> computeAll() {
    std::map<std::string, Record> out;
    std::vector<fs::path> files;
    for (const char* dir : {"examples/data", "fuzz/seeds"})
        for (const auto& e : fs::directory_iterator(kSourceDir / dir))
            if (e.path().extension() == ".obj") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const fs::path& p : files) {
        const far::ObjData obj = far::readObj(p.string());
        const std::string name = p.filename().string();
        addMesh(out, name, obj, "default", {});
        // The fold guard's blends, where it makes any (the tables then differ from "default").
        const far::FoldGuardResult g =
            far::guardFirstLevel(far::Mesh::fromDescriptor(obj.topology), obj.positions, 3, {});
        if (!g.blends.empty()) {
            far::RefineOptions guarded;
            guarded.firstLevelBlends = g.blends;
            addMesh(out, name, obj, "guarded", guarded);
        }
    }
    // The other rule variants on the meshes with EPs of several valences.
    for (const char* name : {"closed_ep56.obj", "square_val5_nonuniform.obj", "nonquad.obj"}) {
        const far::ObjData obj = far::readObj((kSourceDir / "examples" / "data" / name).string());
        far::RefineOptions s3, printed;
        s3.firstLevelRule = far::FirstLevelRule::Section3;
        printed.alpha = far::AlphaVariant::Printed;
        addMesh(out, name, obj, "section3", s3);
        addMesh(out, name, obj, "printed-alpha", printed);
    }
    return out;
}

std::string line(const std::string& key, const Record& r) {
    char buf[160];
    std::snprintf(buf, sizeof buf, " %016llx %lld %lld %.17g %.17g", static_cast<unsigned long long>(r.hash),
                  static_cast<long long>(r.count), static_cast<long long>(r.indexSum), r.weighted, r.scale);
    return key + buf;
}

}  // namespace

TEST(TableHashes, EveryTableIsAsRecorded) {
    const std::map<std::string, Record> now = computeAll();
    if (const char* path = std::getenv("HNUSS_WRITE_TABLE_HASHES")) {
        std::ofstream out(path);
        out << "# mesh variant table | FNV-1a hash | entries | sum of indices | weighted sum | sum of |w|\n"
               "# written by tests/test_table_hashes.cpp (see there); do not edit by hand\n";
        for (const auto& [key, r] : now) out << line(key, r) << "\n";
        GTEST_SKIP() << "wrote " << now.size() << " records to " << path;
    }
    std::ifstream in(kHashFile);
    ASSERT_TRUE(in) << "cannot read " << kHashFile;
    std::map<std::string, std::string> recorded;
    std::string text;
    while (std::getline(in, text)) {
        if (text.empty() || text[0] == '#') continue;
        std::istringstream s(text);
        std::string mesh, variant, table;
        s >> mesh >> variant >> table;
        recorded[mesh + " " + variant + " " + table] = text;
    }
    EXPECT_EQ(recorded.size(), now.size()) << "a table was added or removed: regenerate (see the file comment)";
    for (const auto& [key, r] : now) {
        const auto it = recorded.find(key);
        if (it == recorded.end()) {
            ADD_FAILURE() << "not recorded: " << key;
            continue;
        }
        std::istringstream s(it->second);
        std::string a, b, c, hash;
        long long count = 0, indexSum = 0;
        double weighted = 0, scale = 0;
        s >> a >> b >> c >> hash >> count >> indexSum >> weighted >> scale;
        EXPECT_EQ(count, r.count) << key;
        EXPECT_EQ(indexSum, r.indexSum) << key;
        EXPECT_NEAR(weighted, r.weighted, 1e-12 * (1 + scale)) << key;
        if (kRecordedToolchain) {
            EXPECT_EQ(line(key, r), it->second) << "bits differ: " << key;
        }
    }
}
