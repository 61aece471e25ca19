// hnuss_poisson: the convergence study of the paper's Section 5 (Poisson on HNUSS bases against
// Catmull–Clark), see README.md here. Errors are one line on stderr: exit 1 for a failed input or
// computation, 2 for bad usage.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "examples/common/data_directory.h"
#include "examples/common/json.h"
#include "examples/common/output_file.h"
#include "examples/common/progress.h"
#include "discretization.h"
#include "far/error.h"
#include "far/obj_io.h"
#include "far/refine_options.h"
#include "poisson.h"

namespace poisson = hnuss::poisson;
namespace far = hnuss::far;
namespace tools = hnuss::tools;

namespace {

class UsageError : public std::runtime_error {
public:
    explicit UsageError(const std::string& m) : std::runtime_error(m) {}
};

const char* kHelp =
    "usage: hnuss_poisson [MESH.obj ...] [options]\n"
    "Solves -Laplace(u) = f on each planar mesh with the limit basis of levels A..B, HNUSS and\n"
    "Catmull-Clark (OpenSubdiv), and prints L2 / H1 errors and observed rates per mesh and solution.\n"
    "Without meshes: the bundled examples/data/square_val{3,4,5,6,7,8}.obj.\n"
    "  --levels A-B            levels (or one level N); default 1-6\n"
    "  --solution LIST         comma-separated: sin (Eq 14), exp (Eq 15), linear (patch test),\n"
    "                          bubble ((16 x(1-x) y(1-y))^3, flat at the boundary), all (the first\n"
    "                          three); default all\n"
    "  --scheme hnuss|catmark|both   default both (catmark needs OpenSubdiv)\n"
    "  --ep-subdivisions S     halvings of each element at an EP for quadrature (3S+1 sub-elements,\n"
    "                          9S+1 next to a boundary EP; Gauss per sub-element); default 16\n"
    "  --gauss N               Gauss points per direction (1..8); default 4\n"
    "  --solver ldlt|cg        sparse LDLT (default) or conjugate gradients with incomplete Cholesky\n"
    "  --alpha corrected|printed, --first-level section42|section3   HNUSS scheme (as `hnuss`)\n"
    "  --json                  JSON on stdout instead of the tables\n"
    "  --progress              a progress line on stderr even where it is not a terminal\n"
    "  --plot-data FILE.csv    also write one CSV row per mesh, solution, scheme and level\n"
    "  -h, --help\n";

struct Options {
    std::vector<std::string> meshes;
    int firstLevel = 1, lastLevel = 6;
    std::vector<std::string> solutions{"sin", "exp", "linear"};
    bool hnuss = true, catmark = true;
    poisson::SolveOptions solve;
    far::RefineOptions refine;
    bool json = false;
    bool progress = false;  // the progress line even where stderr is not a terminal
    std::string plotData;
};

int parseInt(const std::string& flag, const std::string& s, int lo, int hi) {
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || *end != '\0' || v < lo || v > hi)
        throw UsageError(flag + ": '" + s + "' is not an integer in " + std::to_string(lo) + ".." + std::to_string(hi));
    return static_cast<int>(v);
}

Options parse(int argc, char** argv) {
    Options o;
    bool schemeGiven = false;
    for (int i = 1; i < argc; ++i) {
        std::string a = argv[i], value;
        const size_t eq = a.find('=');
        const bool hasInline = a.rfind("--", 0) == 0 && eq != std::string::npos;
        if (hasInline) {
            value = a.substr(eq + 1);
            a = a.substr(0, eq);
        }
        auto next = [&]() -> std::string {
            if (hasInline) return value;
            if (i + 1 >= argc) throw UsageError(a + ": missing value");
            return argv[++i];
        };
        if (a == "-h" || a == "--help") {
            std::cout << kHelp;
            std::exit(0);
        } else if (a == "--levels") {
            const std::string v = next();
            const size_t dash = v.find('-');
            o.firstLevel = parseInt(a, v.substr(0, dash), 0, 10);
            o.lastLevel = dash == std::string::npos ? o.firstLevel : parseInt(a, v.substr(dash + 1), 0, 10);
            if (o.lastLevel < o.firstLevel) throw UsageError("--levels: '" + v + "' is an empty range");
        } else if (a == "--solution") {
            const std::string v = next();
            o.solutions.clear();
            std::stringstream ss(v);
            for (std::string s; std::getline(ss, s, ',');) {
                if (s == "all") {
                    o.solutions = {"sin", "exp", "linear"};
                    break;
                }
                if (s != "sin" && s != "exp" && s != "linear" && s != "bubble")
                    throw UsageError("--solution: '" + s + "' is not sin, exp, linear, bubble or all");
                // Each once (a repeat would be a duplicate key in the JSON).
                if (std::find(o.solutions.begin(), o.solutions.end(), s) == o.solutions.end()) o.solutions.push_back(s);
            }
            if (o.solutions.empty()) throw UsageError("--solution: empty list");
        } else if (a == "--scheme") {
            const std::string v = next();
            if (v != "hnuss" && v != "catmark" && v != "both")
                throw UsageError("--scheme: '" + v + "' is not hnuss, catmark or both");
            o.hnuss = v != "catmark";
            o.catmark = v != "hnuss";
            schemeGiven = true;
        } else if (a == "--ep-subdivisions") {
            o.solve.epSubdivisions = parseInt(a, next(), 0, 30);
        } else if (a == "--gauss") {
            o.solve.gaussPoints = parseInt(a, next(), 1, 8);
        } else if (a == "--solver") {
            const std::string v = next();
            if (v != "ldlt" && v != "cg") throw UsageError("--solver: '" + v + "' is not ldlt or cg");
            o.solve.solver = v == "cg" ? poisson::Solver::Cg : poisson::Solver::Ldlt;
        } else if (a == "--alpha") {
            const std::string v = next();
            if (v != "corrected" && v != "printed") throw UsageError("--alpha: '" + v + "' is not corrected or printed");
            o.refine.alpha = v == "printed" ? far::AlphaVariant::Printed : far::AlphaVariant::Corrected;
        } else if (a == "--first-level") {
            const std::string v = next();
            if (v != "section42" && v != "section3")
                throw UsageError("--first-level: '" + v + "' is not section42 or section3");
            o.refine.firstLevelRule = v == "section3" ? far::FirstLevelRule::Section3 : far::FirstLevelRule::Section42;
        } else if (a == "--progress") {
            o.progress = true;
        } else if (a == "--json") {
            o.json = true;
        } else if (a == "--plot-data") {
            o.plotData = next();
        } else if (a.size() > 1 && a[0] == '-') {
            throw UsageError("unknown option '" + a + "' (see --help)");
        } else {
            o.meshes.push_back(a);
        }
    }
    if (o.meshes.empty())
        for (int n : {3, 4, 5, 6, 7, 8})
            o.meshes.push_back(hnuss::examples::bundledDataDirectory(std::string(HNUSS_SOURCE_DIR) + "/examples/data") +
                               "/square_val" + std::to_string(n) + ".obj");
    if (o.catmark && !poisson::haveCatmark()) {
        if (schemeGiven) throw UsageError("--scheme: this build has no OpenSubdiv, so no Catmull-Clark basis");
        o.catmark = false;
    }
    return o;
}

std::string baseName(const std::string& path) {
    const size_t s = path.find_last_of('/');
    return s == std::string::npos ? path : path.substr(s + 1);
}

struct Run {
    std::string mesh;
    poisson::Scheme scheme;
    std::vector<poisson::LevelResult> levels;
};

double rate(double coarse, double fine) { return std::log2(coarse / fine); }

std::string num(double x, const char* fmt = "%.17g") {
    if (!std::isfinite(x)) return "null";
    char buf[40];
    std::snprintf(buf, sizeof buf, fmt, x);
    return buf;
}

void printTables(const Options& o, const std::vector<const poisson::Solution*>& sols, const std::vector<Run>& runs) {
    std::printf("Poisson -Laplace(u) = f, Dirichlet u on the boundary (least-squares fit), Gauss %dx%d, "
                "%d EP subdivisions (%d sub-elements per EP element, %d next to a boundary EP).\n"
                "h = element size in the control faces' parameters; H1 = full H1 norm of the error; "
                "rate = log2(e(2h) / e(h)).\n",
                o.solve.gaussPoints, o.solve.gaussPoints, o.solve.epSubdivisions, 3 * o.solve.epSubdivisions + 1,
                9 * o.solve.epSubdivisions + 1);
    for (size_t m = 0; m < runs.size();) {
        size_t m1 = m;
        while (m1 < runs.size() && runs[m1].mesh == runs[m].mesh) ++m1;
        for (size_t s = 0; s < sols.size(); ++s) {
            std::printf("\n%s, u = %s\n", runs[m].mesh.c_str(), sols[s]->label.c_str());
            std::printf("level  h        ");
            for (size_t r = m; r < m1; ++r)
                std::printf("| %-52s", runs[r].scheme == poisson::Scheme::Hnuss ? "HNUSS" : "Catmull-Clark");
            std::printf("\n                 ");
            for (size_t r = m; r < m1; ++r) std::printf("| %7s %10s %10s %7s %7s   ", "DOFs", "L2", "H1", "rate L2", "rate H1");
            std::printf("\n");
            const size_t nl = runs[m].levels.size();
            for (size_t l = 0; l < nl; ++l) {
                std::printf("%5d  %-9.6g", runs[m].levels[l].level, runs[m].levels[l].h);
                for (size_t r = m; r < m1; ++r) {
                    const auto& L = runs[r].levels[l];
                    const auto& e = L.errors[s];
                    std::printf("| %7d %10.3e %10.3e", L.dofs, e.l2, e.h1);
                    if (l == 0) std::printf(" %7s %7s   ", "", "");
                    else {
                        const auto& c = runs[r].levels[l - 1].errors[s];
                        std::printf(" %7.2f %7.2f   ", rate(c.l2, e.l2), rate(c.h1, e.h1));
                    }
                }
                std::printf("\n");
            }
        }
        std::printf("\n%s, times (s; per DOF in microseconds; assembly = basis at all quadrature points, "
                    "stiffness and the loads of %zu solution(s))\n", runs[m].mesh.c_str(), sols.size());
        std::printf("%-8s %5s %8s %8s %9s %10s %9s %9s %10s %9s %9s\n", "scheme", "level", "DOFs", "qpoints",
                    "assembly", "us/DOF", "boundary", "factor", "solve", "us/DOF", "errors");
        for (size_t r = m; r < m1; ++r)
            for (const auto& L : runs[r].levels) {
                const double solve = L.factorSeconds + L.solveSeconds / sols.size();
                std::printf("%-8s %5d %8d %8d %9.3f %10.2f %9.3f %9.3f %10.3f %9.2f %9.3f\n",
                            poisson::schemeName(runs[r].scheme), L.level, L.dofs, L.quadPoints, L.assemblySeconds,
                            1e6 * L.assemblySeconds / L.dofs, L.boundarySeconds, L.factorSeconds, L.solveSeconds,
                            1e6 * solve / L.dofs, L.errorSeconds);
            }
        m = m1;
    }
    std::printf("\n(solve us/DOF: one factorization and one right-hand side)\n");
}

void printJson(const Options& o, const std::vector<const poisson::Solution*>& sols, const std::vector<Run>& runs) {
    std::ostringstream j;
    j << "{\n  \"gaussPoints\": " << o.solve.gaussPoints << ",\n  \"epSubdivisions\": " << o.solve.epSubdivisions
      << ",\n  \"solver\": \"" << (o.solve.solver == poisson::Solver::Cg ? "cg" : "ldlt")
      << "\",\n  \"h1\": \"full norm\",\n  \"solutions\": [";
    for (size_t s = 0; s < sols.size(); ++s) j << (s ? ", " : "") << tools::jsonString(sols[s]->name);
    j << "],\n  \"runs\": [";
    for (size_t r = 0; r < runs.size(); ++r) {
        j << (r ? "," : "") << "\n    {\"mesh\": " << tools::jsonString(runs[r].mesh) << ", \"scheme\": \""
          << poisson::schemeName(runs[r].scheme) << "\", \"levels\": [";
        for (size_t l = 0; l < runs[r].levels.size(); ++l) {
            const auto& L = runs[r].levels[l];
            j << (l ? "," : "") << "\n      {\"level\": " << L.level << ", \"h\": " << num(L.h) << ", \"dofs\": " << L.dofs
              << ", \"boundaryDofs\": " << L.boundaryDofs << ", \"elements\": " << L.elements
              << ", \"epElements\": " << L.epElements << ", \"quadPoints\": " << L.quadPoints
              << ", \"maxInteriorTrace\": " << num(L.maxInteriorTrace, "%.3g")
              << ", \"assemblySeconds\": " << num(L.assemblySeconds, "%.6g")
              << ", \"boundarySeconds\": " << num(L.boundarySeconds, "%.6g")
              << ", \"factorSeconds\": " << num(L.factorSeconds, "%.6g")
              << ", \"solveSeconds\": " << num(L.solveSeconds, "%.6g")
              << ", \"errorSeconds\": " << num(L.errorSeconds, "%.6g");
            if (o.solve.solver == poisson::Solver::Cg) j << ", \"cgIterations\": " << L.cgIterations;
            j << ", \"errors\": {";
            for (size_t s = 0; s < sols.size(); ++s) {
                const auto& e = L.errors[s];
                j << (s ? ", " : "") << tools::jsonString(sols[s]->name) << ": {\"l2\": " << num(e.l2) << ", \"h1\": " << num(e.h1)
                  << ", \"h1Semi\": " << num(e.h1Semi);
                if (l > 0) {
                    const auto& c = runs[r].levels[l - 1].errors[s];
                    j << ", \"rateL2\": " << num(rate(c.l2, e.l2), "%.4f") << ", \"rateH1\": " << num(rate(c.h1, e.h1), "%.4f");
                }
                j << "}";
            }
            j << "}}";
        }
        j << "]}";
    }
    j << "\n  ]\n}\n";
    std::cout << j.str();
}

void writePlotData(const std::string& path, const std::vector<const poisson::Solution*>& sols,
                   const std::vector<Run>& runs) {
    tools::OutputFile file(path);  // never in place (examples/common/output_file.h)
    std::ostream& out = file.stream();
    out << "mesh,solution,scheme,level,h,dofs,l2,h1,h1_semi\n";
    for (const Run& r : runs)
        for (size_t s = 0; s < sols.size(); ++s)
            for (const auto& L : r.levels)
                out << r.mesh << "," << sols[s]->name << "," << poisson::schemeName(r.scheme) << "," << L.level << ","
                    << num(L.h) << "," << L.dofs << "," << num(L.errors[s].l2) << "," << num(L.errors[s].h1) << ","
                    << num(L.errors[s].h1Semi) << "\n";
    file.commit();
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    try {
        o = parse(argc, argv);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "hnuss_poisson: %s\n", e.what());
        return 2;
    }
    try {
        std::vector<const poisson::Solution*> sols;
        for (const std::string& s : o.solutions) sols.push_back(&poisson::manufacturedSolution(s));
        std::vector<Run> runs;
        // Progress by solves, each level weighing 4 times the one before (its DOFs).
        tools::Progress progress("hnuss_poisson", o.progress);
        double done = 0, total = 0;
        for (int l = o.firstLevel; l <= o.lastLevel; ++l) total += std::pow(4.0, l);
        total *= double(o.meshes.size()) * ((o.hnuss ? 1 : 0) + (o.catmark ? 1 : 0));
        auto step = [&](const std::string& path, const char* scheme, int l) {
            progress.update(baseName(path) + ", " + scheme + " level " + std::to_string(l), done / total);
            done += std::pow(4.0, l);
        };
        for (const std::string& path : o.meshes) {
            const far::ObjData obj = far::readObj(path);
            if (o.hnuss) {
                poisson::HnussBasisFamily family(obj, o.refine);
                Run run{baseName(path), poisson::Scheme::Hnuss, {}};
                for (int l = o.firstLevel; l <= o.lastLevel; ++l) {
                    step(path, "hnuss", l);
                    std::unique_ptr<poisson::Discretization> d = family.atLevel(l);
                    run.levels.push_back(poisson::solvePoisson(*d, sols, o.solve));
                }
                runs.push_back(std::move(run));
            }
            if (o.catmark) {
                Run run{baseName(path), poisson::Scheme::Catmark, {}};
                for (int l = o.firstLevel; l <= o.lastLevel; ++l) {
                    step(path, "catmark", l);
                    std::unique_ptr<poisson::Discretization> d = poisson::catmarkDiscretization(obj, l);
                    run.levels.push_back(poisson::solvePoisson(*d, sols, o.solve));
                }
                runs.push_back(std::move(run));
            }
        }
        progress.clear();
        if (!o.plotData.empty()) writePlotData(o.plotData, sols, runs);
        if (o.json) printJson(o, sols, runs);
        else printTables(o, sols, runs);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "hnuss_poisson: %s\n", e.what());
        return 1;
    }
    return 0;
}
