#include "options.h"

#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "far/refiner.h"

namespace hnuss::cli {

namespace {

const char* const kAlphaFlag = "--alpha";
const char* const kFirstLevelFlag = "--first-level";
const char* const kMemoryBudgetFlag = "--memory-budget";
const char* const kFoldGuardFlag = "--fold-guard";
const char* const kBoundaryFlag = "--boundary-interpolation";
const char* const kFaceVaryingFlag = "--face-varying";
const char* const kProgressFlag = "--progress";
// Largest --memory-budget: 2^20 GiB (1 PiB) keeps the byte count far inside int64.
constexpr double kMaxBudgetGib = 1048576.0;

}  // namespace

std::string quoted(const std::string& token) {
    constexpr size_t kMax = 60;
    std::string s = "'";
    for (size_t i = 0; i < token.size() && i < kMax; ++i) {
        unsigned char c = static_cast<unsigned char>(token[i]);
        s += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
    }
    if (token.size() > kMax) s += "...";
    return s + "'";
}

namespace {

template <class E>
std::string valueList(const std::vector<EnumValue<E>>& values) {
    std::string s;
    for (size_t i = 0; i < values.size(); ++i) s += (i ? "|" : "") + std::string(values[i].name);
    return s;
}

template <class E>
E parseEnum(const std::vector<EnumValue<E>>& values, const std::string& command,
            const std::string& flag, const std::string& text) {
    for (const auto& v : values)
        if (text == v.name) return v.value;
    throw UsageError(command + ": unknown value " + quoted(text) + " for " + flag + " (expected " +
                     valueList(values) + ")");
}

template <class E>
const char* enumName(const std::vector<EnumValue<E>>& values, E e) {
    for (const auto& v : values)
        if (v.value == e) return v.name;
    return "?";
}

template <class E>
std::string enumHelp(const char* flag, const std::vector<EnumValue<E>>& values, const char* what) {
    std::string s = "  " + std::string(flag) + " " + valueList(values) + "\n      " + what +
                    " (default " + values.front().name + ")\n";
    for (const auto& v : values) s += "        " + std::string(v.name) + ": " + v.help + "\n";
    return s;
}

struct Spec {
    bool takesValue;
};

}  // namespace

// The first row of each table is the default (it must match far::RefineOptions).
const std::vector<EnumValue<far::AlphaVariant>>& alphaValues() {
    static const std::vector<EnumValue<far::AlphaVariant>> v = {
        {"corrected", far::AlphaVariant::Corrected,
         "d_j d_{j+1} in the numerator; reproduces bicubic NURBS at valence 4"},
        {"printed", far::AlphaVariant::Printed, "d_{j-1} d_{j+2}, as printed in the paper"},
    };
    return v;
}

const std::vector<EnumValue<far::FirstLevelRule>>& firstLevelValues() {
    static const std::vector<EnumValue<far::FirstLevelRule>> v = {
        {"section42", far::FirstLevelRule::Section42,
         "Section 4.2: limit point and tangent plane at each EP from the eigen-polyhedron\n"
         "          scheme; an EP where that scheme is unstable or Eq 9/13 has no root uses section3\n"
         "          (warning on stderr)"},
        {"section3", far::FirstLevelRule::Section3,
         "the EP points P^{0,0} of the first level as in Section 3 of the paper (p_i, q_i)"},
    };
    return v;
}

const std::vector<EnumValue<far::BoundaryInterpolation>>& boundaryValues() {
    static const std::vector<EnumValue<far::BoundaryInterpolation>> v = {
        {"edge-and-corner", far::BoundaryInterpolation::EdgeAndCorner,
         "the boundary is the B-spline curve of the boundary polygon, corners interpolated\n"
         "          (OpenSubdiv's VTX_BOUNDARY_EDGE_AND_CORNER, tag value 1; the default)"},
        {"edge-only", far::BoundaryInterpolation::EdgeOnly,
         "corners of one face smoothed: the boundary curve runs through them (tag value 2)"},
        {"none", far::BoundaryInterpolation::None,
         "faces with a boundary vertex not part of the limit (tag value 0)"},
    };
    return v;
}

const std::vector<EnumValue<far::FaceVaryingInterpolation>>& faceVaryingValues() {
    using F = far::FaceVaryingInterpolation;
    static const std::vector<EnumValue<F>> v = {
        {"all", F::LinearAll, "bilinear on every face (OpenSubdiv's FVAR_LINEAR_ALL; the default)"},
        {"none", F::LinearNone, "the scheme on the channel's own topology, seams its boundaries, their\n"
                                "          corners smoothed (FVAR_LINEAR_NONE)"},
        {"corners-only", F::LinearCornersOnly, "the same with the channel's corners interpolated (FVAR_LINEAR_CORNERS_ONLY)"},
        {"corners-plus1", F::LinearCornersPlus1, "corners-only, and junctions of three charts or more held\n"
                                                 "          (FVAR_LINEAR_CORNERS_PLUS1)"},
        {"corners-plus2", F::LinearCornersPlus2, "plus1, and both sides of a corner of one face and the inside\n"
                                                 "          ends of seams held (FVAR_LINEAR_CORNERS_PLUS2)"},
        {"boundaries", F::LinearBoundaries, "the scheme inside, every seam and boundary linear between its\n"
                                             "          values, which stay put (FVAR_LINEAR_BOUNDARIES)"},
    };
    return v;
}

const char* toString(far::AlphaVariant a) { return enumName(alphaValues(), a); }
const char* toString(far::FirstLevelRule r) { return enumName(firstLevelValues(), r); }

const std::string& ParsedArgs::required(const std::string& flag, const std::string& valueName) const {
    auto it = values.find(flag);
    if (it == values.end()) throw UsageError(command + ": missing " + flag + " " + valueName);
    return it->second;
}

const std::string& ParsedArgs::meshPath() const {
    if (positional.empty()) throw UsageError(command + ": missing MESH.obj");
    if (positional.size() > 1)
        throw UsageError(command + ": unexpected argument " + quoted(positional[1]) +
                         " (one MESH.obj expected)");
    return positional[0];
}

ParsedArgs parseArgs(const std::string& command, const std::vector<std::string>& args,
                     const std::vector<FlagSpec>& flags) {
    ParsedArgs out;
    out.command = command;
    for (const auto& a : args) {
        if (a == "--") break;
        if (a == "--help" || a == "-h") {
            out.help = true;
            return out;
        }
    }

    std::map<std::string, Spec> specs;
    for (const auto& f : flags) specs[f.name] = Spec{!f.value.empty()};
    specs[kAlphaFlag] = Spec{true};
    specs[kFirstLevelFlag] = Spec{true};
    specs[kMemoryBudgetFlag] = Spec{true};
    specs[kFoldGuardFlag] = Spec{true};
    specs[kBoundaryFlag] = Spec{true};
    specs[kFaceVaryingFlag] = Spec{true};
    specs[kProgressFlag] = Spec{false};

    bool flagsDone = false;
    for (size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (flagsDone || a.size() < 2 || a[0] != '-') {
            out.positional.push_back(a);
            continue;
        }
        if (a == "--") {
            flagsDone = true;
            continue;
        }
        std::string name = a, value;
        bool inlineValue = false;
        if (a.compare(0, 2, "--") == 0) {
            size_t eq = a.find('=');
            if (eq != std::string::npos) {
                name = a.substr(0, eq);
                value = a.substr(eq + 1);
                inlineValue = true;
            }
        }
        auto it = specs.find(name);
        if (it == specs.end())
            throw UsageError(command + ": unknown flag " + quoted(name) + " (see 'hnuss " + command +
                             " --help')");
        if (!it->second.takesValue) {
            if (inlineValue) throw UsageError(command + ": flag " + name + " takes no value");
            out.switches.insert(name);
            continue;
        }
        if (!inlineValue) {
            if (i + 1 >= args.size()) throw UsageError(command + ": flag " + name + " needs a value");
            value = args[++i];
        }
        if (value.empty()) throw UsageError(command + ": flag " + name + " needs a non-empty value");
        if (out.values.count(name)) throw UsageError(command + ": flag " + name + " given twice");
        out.values[name] = value;
    }

    // Validate the scheme flags now, so that every command reports them the same way.
    (void)schemeOptions(out);
    (void)foldGuardEnabled(out);
    return out;
}

bool boundaryFlagGiven(const ParsedArgs& args) { return args.values.count(kBoundaryFlag) != 0; }
bool faceVaryingFlagGiven(const ParsedArgs& args) { return args.values.count(kFaceVaryingFlag) != 0; }

bool progressForced(const ParsedArgs& args) { return args.has(kProgressFlag); }

bool foldGuardEnabled(const ParsedArgs& args) {
    auto it = args.values.find(kFoldGuardFlag);
    if (it == args.values.end() || it->second == "on") return true;
    if (it->second == "off") return false;
    throw UsageError(args.command + ": unknown value " + quoted(it->second) + " for " + kFoldGuardFlag +
                     " (expected on|off)");
}

far::RefineOptions schemeOptions(const ParsedArgs& args) {
    far::RefineOptions o;
    auto it = args.values.find(kAlphaFlag);
    if (it != args.values.end()) o.alpha = parseEnum(alphaValues(), args.command, kAlphaFlag, it->second);
    it = args.values.find(kFirstLevelFlag);
    if (it != args.values.end())
        o.firstLevelRule = parseEnum(firstLevelValues(), args.command, kFirstLevelFlag, it->second);
    it = args.values.find(kBoundaryFlag);
    if (it != args.values.end())
        o.boundaryInterpolation = parseEnum(boundaryValues(), args.command, kBoundaryFlag, it->second);
    it = args.values.find(kFaceVaryingFlag);
    if (it != args.values.end())
        o.faceVarying = parseEnum(faceVaryingValues(), args.command, kFaceVaryingFlag, it->second);
    it = args.values.find(kMemoryBudgetFlag);
    if (it != args.values.end()) {
        // GiB, fractions allowed ("0.5"); digits and one '.' only (no exponents, signs, inf, nan).
        const std::string& text = it->second;
        bool ok = !text.empty() && text.size() <= 20;
        int dots = 0, digits = 0;
        for (char c : text) {
            if (c == '.') ++dots;
            else if (c >= '0' && c <= '9') ++digits;
            else ok = false;
        }
        const double gib = ok && dots <= 1 && digits > 0 ? std::strtod(text.c_str(), nullptr) : -1.0;
        if (!(gib > 0.0) || gib > kMaxBudgetGib)
            throw UsageError(args.command + ": " + kMemoryBudgetFlag + " must be a number of GiB above 0 and at most " +
                             std::to_string(static_cast<int64_t>(kMaxBudgetGib)) + ", got " + quoted(text));
        o.memoryBudgetBytes = static_cast<int64_t>(gib * double(int64_t(1) << 30));
        if (o.memoryBudgetBytes < 1) o.memoryBudgetBytes = 1;
    }
    return o;
}

int ParsedArgs::level(const std::string& flag) const {
    const std::string& text = required(flag, "N");
    bool digits = !text.empty();
    for (char c : text) digits = digits && c >= '0' && c <= '9';
    if (!digits) throw UsageError(command + ": " + flag + " must be a non-negative integer, got " + quoted(text));
    int64_t level = 0;
    for (char c : text) {
        level = level * 10 + (c - '0');
        if (level > far::Refiner::kMaxLevel) break;  // stop before any overflow
    }
    if (level > far::Refiner::kMaxLevel)
        throw UsageError(command + ": " + flag + " " + quoted(text) + " exceeds the maximum level " +
                         std::to_string(far::Refiner::kMaxLevel));
    return static_cast<int>(level);
}

std::string schemeFlagsHelp() {
    const far::RefineOptions defaults;
    return enumHelp(kAlphaFlag, alphaValues(), "alpha_j of the zero-face rule") +
           enumHelp(kFirstLevelFlag, firstLevelValues(), "rule for the EP points of level 1") +
           enumHelp(kBoundaryFlag, boundaryValues(),
                    "boundary mode; overrides the file's \"t interpolateboundary\" tag") +
           enumHelp(kFaceVaryingFlag, faceVaryingValues(), "how texture coordinates (the file's vt) are interpolated") +
           "  " + kFoldGuardFlag + " on|off\n"
           "      fold guard for section42 (default on): where the rule folds the surface around an\n"
           "      EP for these control points, that EP blends it with section3 (warning on stderr)\n"
           "  " + kMemoryBudgetFlag + " GIB\n"
           "      memory budget in GiB (default " + std::to_string(defaults.memoryBudgetBytes >> 30) +
           "): refinement, factorized and limit tables whose\n"
           "      estimated memory is larger are refused before they are allocated\n"
           "  " + kProgressFlag + "\n"
           "      a progress line on stderr during long operations even when stderr is not a\n"
           "      terminal (on a terminal it is shown anyway)\n"
           "  (refinement also refuses a vertex of valence, or a face with more corners, above " +
           std::to_string(defaults.maxValence) + ")\n";
}

std::string flagsHelp(const std::vector<FlagSpec>& flags) {
    std::string s;
    for (const auto& f : flags) {
        std::string head = "  " + f.name + (f.value.empty() ? "" : " " + f.value);
        s += head + "\n      " + f.help + "\n";
    }
    return s;
}

}  // namespace hnuss::cli
