// hnuss info MESH.obj [--json]: counts, valences, EPs, face sizes, knot intervals, weights;
// hnuss info --backends: the evaluators this build and machine have.
#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <string>

#include "commands.h"

#include "far/error.h"
#include "far/face_varying.h"
#include "far/limit_holes.h"
#include "far/fold_guard.h"
#include "examples/common/json.h"
#include "osd_kernels/backends/backends.h"

namespace hnuss::cli {

namespace {

// Distinct interval values listed in full up to this many (min/max and the count always).
constexpr size_t kMaxListedIntervals = 32;

struct MeshInfo {
    std::string name;
    int vertices = 0, faces = 0, edges = 0;
    int boundaryEdges = 0, boundaryVertices = 0;
    std::map<int, int> valences;          // valence -> vertices
    std::map<int, int> epValences;        // interior vertices of valence != 4
    std::map<int, int> boundaryEpValences;  // boundary vertices of valence > 3
    std::map<int, int> faceSizes;         // sides -> faces
    std::set<double> intervals;
    int zeroIntervalEdges = 0;
    bool rational = false;
    double minWeight = 0, maxWeight = 0;
    far::BoundaryInterpolation boundary = far::BoundaryInterpolation::EdgeAndCorner;  // the file's tag
    int holeTags = 0;  // faces tagged as holes
    int holes = 0;     // faces not part of the limit (tagged, or at the boundary with mode none)
    int corners = 0;   // vertices of positive sharpness (corner tags)
    double maxSharpness = 0;
    int creases = 0;   // edges of positive sharpness (crease tags)
    double maxEdgeSharpness = 0;
    struct Channel {
        std::string name;
        int values = 0, seamEdges = 0, channelVertices = 0;
    };
    std::vector<Channel> faceVarying;  // the file's vt, validated (far/face_varying.h)
    far::FaceVaryingInterpolation faceVaryingInterpolation = far::FaceVaryingInterpolation::LinearAll;  // the file's tag
};

int total(const std::map<int, int>& h) {
    int n = 0;
    for (const auto& kv : h) n += kv.second;
    return n;
}

MeshInfo gather(const std::string& path, const LoadedMesh& m) {
    MeshInfo info;
    info.name = path;
    const far::Mesh& mesh = m.mesh;
    info.vertices = mesh.numVertices();
    info.faces = mesh.numFaces();
    info.edges = mesh.numEdges();
    for (int e = 0; e < mesh.numEdges(); ++e) {
        if (mesh.isBoundaryEdge(e)) ++info.boundaryEdges;
        info.intervals.insert(mesh.edgeInterval(e));
        if (mesh.edgeInterval(e) == 0.0) ++info.zeroIntervalEdges;
    }
    for (int v = 0; v < mesh.numVertices(); ++v) {
        const int n = mesh.valence(v);
        ++info.valences[n];
        if (mesh.isBoundaryVertex(v)) {
            ++info.boundaryVertices;
            if (n > 3) ++info.boundaryEpValences[n];
        } else if (n != 4) {
            ++info.epValences[n];
        }
    }
    for (int f = 0; f < mesh.numFaces(); ++f) ++info.faceSizes[mesh.faceSize(f)];
    info.boundary = m.obj.boundaryInterpolation.value_or(far::BoundaryInterpolation::EdgeAndCorner);
    for (int e = 0; e < mesh.numEdges(); ++e)
        if (mesh.edgeSharpness(e) > 0) {
            ++info.creases;
            info.maxEdgeSharpness = std::max(info.maxEdgeSharpness, mesh.edgeSharpness(e));
        }
    for (int v = 0; v < mesh.numVertices(); ++v)
        if (mesh.vertexSharpness(v) > 0) {
            ++info.corners;
            info.maxSharpness = std::max(info.maxSharpness, mesh.vertexSharpness(v));
        }
    const std::vector<char> holes = far::limitHoles(mesh, info.boundary);
    for (int f = 0; f < mesh.numFaces(); ++f) {
        info.holeTags += mesh.isHole(f);
        info.holes += holes[f] != 0;
    }
    info.faceVaryingInterpolation = m.obj.faceVarying.value_or(far::FaceVaryingInterpolation::LinearAll);
    for (const far::FaceVaryingChannel& c : m.obj.topology.faceVarying) {
        const far::FaceVaryingRefiner channel(mesh, c);
        info.faceVarying.push_back({c.name, c.numValues, channel.numSeamEdges(), channel.numChannelVertices()});
    }
    const auto& w = m.obj.weights;
    info.rational = !w.empty();
    if (info.rational) {
        info.minWeight = *std::min_element(w.begin(), w.end());
        info.maxWeight = *std::max_element(w.begin(), w.end());
    }
    return info;
}

std::string histogramText(const std::map<int, int>& h) {
    if (h.empty()) return "-";
    std::string s;
    for (const auto& kv : h) {
        if (!s.empty()) s += ", ";
        s += std::to_string(kv.first) + ": " + std::to_string(kv.second);
    }
    return s;
}

std::string histogramJson(const std::map<int, int>& h) {
    std::string s = "{";
    for (const auto& kv : h) {
        if (s.size() > 1) s += ", ";
        s += "\"" + std::to_string(kv.first) + "\": " + std::to_string(kv.second);
    }
    return s + "}";
}

void printText(const MeshInfo& i) {
    auto row = [](const char* label, const std::string& value) {
        std::cout << std::left << std::setw(19) << label << " " << value << "\n";
    };
    row("mesh:", i.name);
    row("vertices:", std::to_string(i.vertices));
    row("faces:", std::to_string(i.faces));
    row("edges:", std::to_string(i.edges));
    row("boundary edges:", std::to_string(i.boundaryEdges));
    row("boundary vertices:", std::to_string(i.boundaryVertices));
    row("valences:", histogramText(i.valences));
    const int eps = total(i.epValences);
    row("EPs:", std::to_string(eps) + (eps ? " (valence " + histogramText(i.epValences) + ")" : ""));
    const int beps = total(i.boundaryEpValences);
    if (beps)
        row("boundary EPs:",
            std::to_string(beps) + " (valence " + histogramText(i.boundaryEpValences) + ")");
    row("face sizes:", histogramText(i.faceSizes));
    std::string iv = std::to_string(i.intervals.size()) + " distinct";
    if (!i.intervals.empty()) {
        iv += ", min " + shortNumber(*i.intervals.begin()) + ", max " +
              shortNumber(*i.intervals.rbegin());
        if (i.intervals.size() <= 8) {
            iv += " (";
            bool first = true;
            for (double d : i.intervals) {
                iv += (first ? "" : " ") + shortNumber(d);
                first = false;
            }
            iv += ")";
        }
    }
    row("intervals:", iv);
    row("zero intervals:", std::to_string(i.zeroIntervalEdges) + " edges");
    row("rational:", i.rational ? "yes (weights " + shortNumber(i.minWeight) + " .. " +
                                      shortNumber(i.maxWeight) + ")"
                                : std::string("no"));
    row("boundary mode:", std::string(far::boundaryInterpolationName(i.boundary)) + " (interpolateboundary " +
                              std::to_string(far::boundaryInterpolationTagValue(i.boundary)) + ")");
    row("holes:", std::to_string(i.holes) + " faces not part of the limit (" + std::to_string(i.holeTags) +
                      " tagged)");
    row("corners:", std::to_string(i.corners) + " sharp vertices" +
                        (i.corners ? " (max sharpness " + shortNumber(i.maxSharpness) + ")" : std::string()));
    row("creases:", std::to_string(i.creases) + " sharp edges" +
                        (i.creases ? " (max sharpness " + shortNumber(i.maxEdgeSharpness) + ")" : std::string()));
    std::string fv = i.faceVarying.empty() ? "none" : "";
    for (const MeshInfo::Channel& c : i.faceVarying)
        fv += (fv.empty() ? "" : "; ") + c.name + ": " + std::to_string(c.values) + " values, " +
              std::to_string(c.seamEdges) + " seam edges, " + std::to_string(c.channelVertices) + " channel vertices";
    if (!i.faceVarying.empty())
        fv += " (interpolation " + std::string(far::faceVaryingInterpolationName(i.faceVaryingInterpolation)) + ")";
    row("face-varying:", fv);
}

void printJson(const MeshInfo& i) {
    std::string s = "{\n";
    s += "  \"mesh\": " + jsonString(i.name) + ",\n";
    s += "  \"vertices\": " + std::to_string(i.vertices) + ",\n";
    s += "  \"faces\": " + std::to_string(i.faces) + ",\n";
    s += "  \"edges\": " + std::to_string(i.edges) + ",\n";
    s += "  \"boundaryEdges\": " + std::to_string(i.boundaryEdges) + ",\n";
    s += "  \"boundaryVertices\": " + std::to_string(i.boundaryVertices) + ",\n";
    s += "  \"valences\": " + histogramJson(i.valences) + ",\n";
    s += "  \"eps\": {\"count\": " + std::to_string(total(i.epValences)) +
         ", \"valences\": " + histogramJson(i.epValences) + "},\n";
    s += "  \"boundaryEps\": {\"count\": " + std::to_string(total(i.boundaryEpValences)) +
         ", \"valences\": " + histogramJson(i.boundaryEpValences) + "},\n";
    s += "  \"faceSizes\": " + histogramJson(i.faceSizes) + ",\n";
    s += "  \"intervals\": {\"distinct\": " + std::to_string(i.intervals.size());
    s += ", \"min\": " + (i.intervals.empty() ? "null" : jsonNumber(*i.intervals.begin()));
    s += ", \"max\": " + (i.intervals.empty() ? "null" : jsonNumber(*i.intervals.rbegin()));
    s += ", \"values\": [";
    size_t k = 0;
    for (double d : i.intervals) {
        if (k == kMaxListedIntervals) break;
        s += (k++ ? ", " : "") + jsonNumber(d);
    }
    s += "], \"valuesComplete\": " + jsonBool(i.intervals.size() <= kMaxListedIntervals);
    s += ", \"zeroEdges\": " + std::to_string(i.zeroIntervalEdges) + "},\n";
    s += "  \"boundaryInterpolation\": " + jsonString(far::boundaryInterpolationName(i.boundary)) + ",\n";
    s += "  \"holes\": {\"faces\": " + std::to_string(i.holes) + ", \"tagged\": " + std::to_string(i.holeTags) + "},\n";
    s += "  \"corners\": {\"vertices\": " + std::to_string(i.corners) + ", \"maxSharpness\": " + jsonNumber(i.maxSharpness) + "},\n";
    s += "  \"creases\": {\"edges\": " + std::to_string(i.creases) + ", \"maxSharpness\": " + jsonNumber(i.maxEdgeSharpness) + "},\n";
    s += "  \"faceVarying\": [";
    for (size_t k = 0; k < i.faceVarying.size(); ++k) {
        const MeshInfo::Channel& c = i.faceVarying[k];
        s += std::string(k ? ", " : "") + "{\"name\": " + jsonString(c.name) + ", \"values\": " + std::to_string(c.values) +
             ", \"seamEdges\": " + std::to_string(c.seamEdges) + ", \"channelVertices\": " + std::to_string(c.channelVertices) + "}";
    }
    s += "],\n";
    s += "  \"faceVaryingInterpolation\": " + jsonString(far::faceVaryingInterpolationName(i.faceVaryingInterpolation)) + ",\n";
    s += "  \"rational\": " + jsonBool(i.rational);
    if (i.rational)
        s += ",\n  \"weights\": {\"min\": " + jsonNumber(i.minWeight) +
             ", \"max\": " + jsonNumber(i.maxWeight) + "}";
    s += "\n}\n";
    std::cout << s;
}

// What this build and machine can evaluate on (osd::probeBackends): one line per backend
// (available or why not), or one JSON object.
void printBackends(bool json) {
    const std::vector<osd::BackendStatus> all = osd::probeBackends();
    if (json) {
        std::string s = "{\"backends\": [";
        for (size_t i = 0; i < all.size(); ++i) {
            const osd::BackendStatus& b = all[i];
            s += std::string(i ? "," : "") + "\n  {\"name\": " + jsonString(b.name) + ", \"built\": " +
                 (b.built ? "true" : "false") + ", \"available\": " + (b.available ? "true" : "false");
            if (b.available)
                s += ", \"device\": " + jsonString(b.device) + ", \"double\": " + (b.doublePrecision ? "true" : "false");
            else
                s += ", \"why\": " + jsonString(b.why);
            s += "}";
        }
        std::cout << s << "\n]}\n";
        return;
    }
    for (const osd::BackendStatus& b : all) {
        std::string head = b.label + ":";
        head.resize(std::max<size_t>(head.size() + 1, 14), ' ');
        std::cout << head;
        if (!b.available)
            std::cout << "no (" << b.why << ")\n";
        else if (b.name == "serial" || b.name == "openmp")
            std::cout << "yes (" << b.device << ")\n";
        else
            std::cout << "yes (" << b.device << ", double: " << (b.doublePrecision ? "yes" : "no") << ")\n";
    }
}

int runInfo(const ParsedArgs& args) {
    if (args.has("--backends")) {
        // JSON output is one object: the backends' or the mesh's, not both.
        if (args.has("--json") && !args.positional.empty())
            throw UsageError("info: --backends --json lists the backends alone; run `hnuss info MESH.obj --json` "
                             "for the mesh");
        printBackends(args.has("--json"));
        if (args.positional.empty()) return kExitOk;
    }
    const std::string& path = args.meshPath();
    LoadedMesh m = loadMesh(path);
    MeshInfo info = gather(path, m);
    if (args.has("--json"))
        printJson(info);
    else
        printText(info);
    return kExitOk;
}

}  // namespace

LoadedMesh loadMesh(const std::string& path) {
    far::ObjData obj = far::readObj(path);
    for (const std::string& w : obj.warnings) std::cerr << "hnuss: warning: " << w << "\n";
    far::Mesh mesh = far::Mesh::fromDescriptor(obj.topology);
    return LoadedMesh{std::move(obj), std::move(mesh)};
}

namespace {
std::string meshName(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    return name.empty() ? path : name;
}
}  // namespace

void rethrowWithMesh(const std::string& path, const far::Error& e) {
    throw far::Error(meshName(path) + ": " + e.what());
}

void warnFirstLevelFallbacks(const std::string& path, const far::Refiner& refiner) {
    // After a NURSS step the EPs are vertices of level 1, not of the file.
    const std::string vertex = refiner.hybridBaseLevel() == 1 ? "level-1 vertex " : "vertex ";
    for (const far::FirstLevelFallback& f : refiner.firstLevelFallbacks()) {
        std::cerr << "hnuss: warning: " << meshName(path) << ": " << vertex << f.vertex;
        if (f.foldGuard)
            std::cerr << ": fold guard: " << f.reason << "\n";
        else
            std::cerr << ": first-level rule section42 not applicable (" << f.reason << "); section3 used there\n";
    }
}

far::RefineOptions meshOptions(const ParsedArgs& args, const std::string& path, const LoadedMesh& m) {
    far::RefineOptions options = schemeOptions(args);
    if (m.obj.boundaryInterpolation && !boundaryFlagGiven(args))
        options.boundaryInterpolation = *m.obj.boundaryInterpolation;
    if (m.obj.faceVarying && !faceVaryingFlagGiven(args)) options.faceVarying = *m.obj.faceVarying;
    if (!foldGuardEnabled(args) || options.firstLevelRule != far::FirstLevelRule::Section42) return options;
    // Rational control points are refined in homogeneous coordinates: guard those.
    std::vector<double> points = m.obj.positions;
    int stride = 3;
    if (!m.obj.weights.empty()) {
        stride = 4;
        points.assign(m.obj.weights.size() * 4, 0.0);
        for (size_t v = 0; v < m.obj.weights.size(); ++v) {
            const double w = m.obj.weights[v];
            for (int c = 0; c < 3; ++c) points[4 * v + c] = w * m.obj.positions[3 * v + c];
            points[4 * v + 3] = w;
        }
    }
    far::FoldGuardResult guard;
    try {
        guard = far::guardFirstLevel(m.mesh, points, stride, options);
    } catch (const far::Error& e) {
        rethrowWithMesh(path, e);
    }
    if (!guard.skipped.empty())
        std::cerr << "hnuss: warning: " << meshName(path) << ": fold guard not applied (" << guard.skipped << ")\n";
    const std::string vertex = guard.hybridBaseLevel == 1 ? "level-1 vertex " : "vertex ";
    for (int v : guard.foldsWithEitherRule)
        std::cerr << "hnuss: warning: " << meshName(path) << ": " << vertex << v
                  << ": the surface folds around this EP with either first-level rule (the control "
                     "points fold it, not the rule)\n";
    options.firstLevelBlends = std::move(guard.blends);
    return options;
}

const Command& infoCommand() {
    static const Command c{
        "info",
        "MESH.obj [--json] | --backends",
        "counts, valences, extraordinary points, face sizes, knot intervals, rational weights",
        "EPs are interior vertices of valence != 4; boundary EPs are boundary vertices of\n"
        "valence > 3. Intervals are those of the edges after tag propagation (untagged: 1).\n"
        "--backends lists the evaluators this build and machine have (MESH.obj optional).",
        {{"--json", "", "print one JSON object instead of text"},
         {"--backends", "", "list the evaluation backends (serial, OpenMP, OpenCL, Vulkan)"}},
        &runInfo,
    };
    return c;
}

}  // namespace hnuss::cli
