// hnuss eval MESH.obj --at LOCS.txt [--derivs] -o OUT.txt: the limit surface (and its first
// derivatives) at face-local locations.
//
// LOCS: one "face u v" per line; blank lines and '#' comments (to the end of the line) are
// skipped; a line may end in CR LF. face is an integer in [0, numFaces) of the evaluation domain
// (far/limit_stencil_table.h: control quads in input order, then the NURSS quads of non-quad
// faces), u and v are numbers in [0, 1]. Anything else is an error "LOCS.txt:LINE: ...".
// LOCS.txt may be '-' for standard input, OUT.txt '-' for standard output. Reads are bounded: a
// line longer than 4096 bytes is refused as soon as it is that long, and the locations as soon as
// their list would pass the memory budget (--memory-budget).
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "commands.h"
#include "examples/common/progress.h"
#include "far/error.h"
#include "far/face_varying.h"
#include "far/limit_stencil_factory.h"
#include "examples/common/json.h"
#include "limit_eval.h"

namespace hnuss::cli {

namespace {

// A LOCS line longer than this is not a location a person or a program meant to write.
constexpr size_t kMaxLineBytes = 4096;

struct Locations {
    std::vector<far::LimitLocation> locations;
    std::vector<int> lines;  // 1-based line of each location in LOCS
};

std::string_view trimmed(std::string_view s) {
    const char* ws = " \t\r\v\f";
    const size_t a = s.find_first_not_of(ws);
    if (a == std::string_view::npos) return {};
    return s.substr(a, s.find_last_not_of(ws) - a + 1);
}

std::vector<std::string_view> fields(std::string_view s) {
    std::vector<std::string_view> out;
    const char* ws = " \t\r\v\f";
    size_t p = 0;
    while (out.size() < 4) {  // more than 3 is an error whatever the rest is
        p = s.find_first_not_of(ws, p);
        if (p == std::string_view::npos) break;
        size_t e = s.find_first_of(ws, p);
        if (e == std::string_view::npos) e = s.size();
        out.push_back(s.substr(p, e - p));
        p = e;
    }
    return out;
}

std::string_view withoutPlus(std::string_view t) {
    return (t.size() > 1 && t[0] == '+' && t[1] != '-' && t[1] != '+') ? t.substr(1) : t;
}

bool parseInt(std::string_view t, int64_t& out) {
    t = withoutPlus(t);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool parseDouble(std::string_view t, double& out) {
    t = withoutPlus(t);
    const auto r = std::from_chars(t.data(), t.data() + t.size(), out);
    // Out of range (1e999) is not a location either: report it as not a number in [0, 1].
    return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

void parseLine(std::string_view text, const std::string& where, int numFaces, Locations& out,
               int lineNumber) {
    const size_t hash = text.find('#');
    if (hash != std::string_view::npos) text = text.substr(0, hash);
    text = trimmed(text);
    if (text.empty()) return;
    const std::vector<std::string_view> f = fields(text);
    if (f.size() != 3)
        throw far::Error(where + ": expected \"face u v\", got " +
                         (f.size() > 3 ? std::string("more than 3") : std::to_string(f.size())) +
                         " field" + (f.size() == 1 ? "" : "s"));
    far::LimitLocation loc;
    int64_t face = 0;
    if (!parseInt(f[0], face))
        throw far::Error(where + ": face " + quoted(std::string(f[0])) +
                         " is not an integer (expected \"face u v\")");
    if (face < 0 || face >= numFaces)
        throw far::Error(where + ": face " + quoted(std::string(f[0])) + " out of range (the mesh has " +
                         std::to_string(numFaces) + " faces: 0 to " + std::to_string(numFaces - 1) +
                         ")");
    loc.face = static_cast<int>(face);
    double* uv[2] = {&loc.u, &loc.v};
    for (int k = 0; k < 2; ++k) {
        const char* name = k == 0 ? "u" : "v";
        const std::string token(f[1 + k]);
        if (!parseDouble(f[1 + k], *uv[k]))
            throw far::Error(where + ": " + name + " " + quoted(token) + " is not a number in [0, 1]");
        if (!(*uv[k] >= 0.0 && *uv[k] <= 1.0))  // also NaN
            throw far::Error(where + ": " + name + " " + quoted(token) + " outside [0, 1]");
        if (*uv[k] == 0.0) *uv[k] = 0.0;  // -0 -> 0
    }
    out.locations.push_back(loc);
    out.lines.push_back(lineNumber);
}

std::string gibText(int64_t bytes) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3g GiB", double(bytes) / double(int64_t(1) << 30));
    return text;
}

// Reads one line (without its '\n') into `line`; false at the end of the input. A line longer than
// kMaxLineBytes is an error as soon as that many bytes are read: a file with no newline at all
// (/dev/zero, a 200 MB line) is never buffered.
bool readBoundedLine(std::istream& in, std::string& line, const std::string& where) {
    line.clear();
    std::streambuf* buf = in.rdbuf();
    bool any = false;
    for (;;) {
        const int c = buf->sbumpc();
        if (c == std::char_traits<char>::eof()) {
            in.setstate(std::ios::eofbit);
            return any;
        }
        any = true;
        if (c == '\n') return true;
        if (line.size() == kMaxLineBytes)
            throw far::Error(where + ": line longer than " + std::to_string(kMaxLineBytes) +
                             " bytes (expected \"face u v\")");
        line.push_back(static_cast<char>(c));
    }
}

// budgetBytes: the list of locations (a LimitLocation and a line number each) must fit it, so an
// endless input (yes "0 0.5 0.5") is refused instead of filling memory.
Locations readLocations(const std::string& path, int numFaces, int64_t budgetBytes) {
    std::ifstream file;
    std::istream* in = &std::cin;
    if (path != "-") {
        std::error_code ec;
        if (std::filesystem::is_directory(path, ec))
            throw far::Error(path + ": is a directory, not a file of locations");
        file.open(path, std::ios::binary);
        if (!file) throw far::Error(path + ": cannot open (" + std::strerror(errno) + ")");
        in = &file;
    }
    const std::string name = path == "-" ? std::string("<stdin>") : path;
    constexpr int64_t kBytesPerLocation = sizeof(far::LimitLocation) + sizeof(int);
    const int64_t maxLocations = std::max<int64_t>(1, budgetBytes / kBytesPerLocation);
    Locations out;
    std::string line;
    int lineNumber = 0;
    for (;;) {
        if (lineNumber == std::numeric_limits<int>::max())
            throw far::Error(name + ": more than " + std::to_string(lineNumber) + " lines");
        const std::string where = name + ":" + std::to_string(lineNumber + 1);
        if (!readBoundedLine(*in, line, where)) break;
        ++lineNumber;
        if (static_cast<int64_t>(out.locations.size()) == maxLocations)
            throw far::Error(where + ": more than " + std::to_string(maxLocations) +
                             " locations: their list alone would pass the memory budget of " +
                             gibText(budgetBytes) + " (--memory-budget)");
        parseLine(line, where, numFaces, out, lineNumber);
    }
    if (in->bad()) throw far::Error(name + ": read failed");
    return out;
}

void appendSample(std::string& out, const LimitSamples& s, size_t i, bool derivs) {
    const std::vector<double>* parts[3] = {&s.position, &s.du, &s.dv};
    const int n = derivs ? 3 : 1;
    for (int p = 0; p < n; ++p)
        for (int c = 0; c < 3; ++c) {
            if (p || c) out += ' ';
            appendNumber(out, (*parts[p])[3 * i + c]);
        }
    out += '\n';
}

int runEval(const ParsedArgs& args) {
    const std::string& path = args.meshPath();
    const std::string& locsPath = args.required("--at", "LOCS.txt");
    const std::string& outPath = args.required("-o", "OUT.txt");
    const bool derivs = args.has("--derivs");

    const auto t0 = std::chrono::steady_clock::now();
    LoadedMesh m = loadMesh(path);
    const ControlPoints points = controlPoints(m.obj);
    const far::RefineOptions options = meshOptions(args, path, m);
    std::unique_ptr<far::LimitStencilFactory> factory;
    int numFaces = 0;
    try {
        factory = std::make_unique<far::LimitStencilFactory>(m.mesh, options);
        numFaces = factory->numFaces();
    } catch (const far::Error& e) {
        rethrowWithMesh(path, e);
    }
    warnFirstLevelFallbacks(path, factory->refiner());
    const Locations locs = readLocations(locsPath, numFaces, options.memoryBudgetBytes);
    const std::string locsName = locsPath == "-" ? std::string("<stdin>") : locsPath;
    // Holes (and faces without area) are refused here, naming the line of the locations file.
    for (size_t i = 0; i < locs.locations.size(); ++i)
        if (factory->isHole(locs.locations[i].face))
            throw far::Error(locsName + ":" + std::to_string(locs.lines[i]) + ": not on the limit surface: " +
                             factory->holeReason(locs.locations[i].face));

    // --channel NAME: the face-varying channel's limit (far/face_varying.h) instead of the surface.
    std::unique_ptr<far::FaceVaryingRefiner> channel;
    if (args.has("--channel")) {
        const std::string& name = args.required("--channel", "NAME");
        std::string names;
        for (const far::FaceVaryingChannel& c : m.obj.topology.faceVarying) {
            names += (names.empty() ? "" : ", ") + c.name;
            if (c.name != name) continue;
            try {
                channel = std::make_unique<far::FaceVaryingRefiner>(m.mesh, c, options);
            } catch (const far::Error& e) {
                rethrowWithMesh(path, e);
            }
        }
        if (!channel)
            throw far::Error(std::filesystem::path(path).filename().string() + ": no face-varying channel " + quoted(name) +
                             " (the mesh has " + (names.empty() ? std::string("none") : names) + ")");
    }

    OutputFile out(outPath);
    tools::Progress progress("hnuss eval", progressForced(args));
    for (size_t begin = 0; begin < locs.locations.size(); begin += kLimitBatch) {
        const size_t end = std::min(locs.locations.size(), begin + kLimitBatch);
        progress.update("locations " + std::to_string(begin + 1) + " to " + std::to_string(end) + " of " +
                            std::to_string(locs.locations.size()),
                        double(begin) / double(locs.locations.size()));
        const std::vector<far::LimitLocation> batch(locs.locations.begin() + begin,
                                                    locs.locations.begin() + end);
        if (channel) {
            const far::LimitPoints c = far::applyLimitTable(channel->limitStencils(batch), m.obj.uvs, 2);
            for (size_t i = 0; i < batch.size(); ++i) {
                std::string& b = out.buffer();
                const double* parts[3] = {&c.position[2 * i], &c.du[2 * i], &c.dv[2 * i]};
                for (int p = 0; p < (derivs ? 3 : 1); ++p)
                    for (int k = 0; k < 2; ++k) {
                        if (p || k) b += ' ';
                        appendNumber(b, parts[p][k]);
                    }
                b += '\n';
                out.flushIfFull();
            }
            continue;
        }
        const LimitSamples s = evaluateLimit(*factory, points, batch, path, [&](size_t i) {
            return locsName + ":" + std::to_string(locs.lines[begin + i]);
        });
        for (size_t i = 0; i < s.size(); ++i) {
            appendSample(out.buffer(), s, i, derivs);
            out.flushIfFull();
        }
    }
    out.commit();
    progress.clear();
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (!out.isStdout())
        std::cout << outPath << ": " << locs.locations.size() << " location"
                  << (locs.locations.size() == 1 ? "" : "s")
                  << (channel ? ", channel " + channel->name() : std::string())
                  << (channel ? (derivs ? ", values and derivatives" : ", values")
                              : (derivs ? ", positions and derivatives" : ", positions"))
                  << (points.stride == 4 ? ", rational" : "") << " (" << shortNumber(ms)
                  << " ms)\n";
    return kExitOk;
}

}  // namespace

const Command& evalCommand() {
    static const Command c{
        "eval",
        "MESH.obj --at LOCS.txt [--derivs] -o OUT.txt",
        "evaluate the limit surface at face-local (face, u, v) locations",
        "LOCS: one \"face u v\" per line (blank lines and '#' comments skipped); face in\n"
        "[0, faces) of the evaluation domain: the control quads in input order, then for each\n"
        "non-quad face (input order) its n NURSS quads; u, v in [0, 1], (0,0) at the face's first\n"
        "corner, (1,0) at its second, (0,1) at its last. OUT: one line per location, \"x y z\",\n"
        "or with --derivs \"x y z dux duy duz dvx dvy dvz\" (derivatives with respect to u and v),\n"
        "%.17g. Rational meshes are evaluated in homogeneous coordinates and projected (the\n"
        "derivatives by the quotient rule). LOCS.txt and OUT.txt may be '-' for standard input\n"
        "and output (then no summary line is printed).",
        {{"--at", "LOCS.txt", "locations, one \"face u v\" per line"},
         {"--derivs", "", "also write the u and v derivatives"},
         {"--channel", "NAME", "the face-varying channel's limit instead (\"uv\": the file's vt): \"s t\", with\n"
                               "      --derivs \"s t dus dut dvs dvt\" (--face-varying says how it is interpolated)"},
         {"-o", "OUT.txt", "output file"}},
        &runEval,
    };
    return c;
}

}  // namespace hnuss::cli
