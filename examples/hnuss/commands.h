#pragma once
// The `hnuss` commands: one Command per cmd_*.cpp, dispatched by main.cpp.
#include <string>
#include <vector>

#include "examples/common/json.h"
#include "far/error.h"
#include "far/mesh.h"
#include "far/obj_io.h"
#include "far/refiner.h"
#include "options.h"

namespace hnuss::cli {

// The JSON and number formatting the tools share (examples/common/json.h).
using tools::jsonBool;
using tools::jsonNumber;
using tools::jsonShortNumber;
using tools::jsonString;
using tools::shortNumber;

struct Command {
    std::string name;
    std::string synopsis;  // arguments after the name, e.g. "MESH.obj --level N -o OUT.obj"
    std::string summary;   // one line for `hnuss --help`
    std::string details;   // further help for `hnuss NAME --help` (may be empty)
    std::vector<FlagSpec> flags;
    // Runs the command and returns the exit status; null: not implemented yet (exit 2).
    int (*run)(const ParsedArgs& args) = nullptr;
};

const Command& infoCommand();
const Command& refineCommand();
const Command& stencilsCommand();
const Command& evalCommand();
const Command& limitCommand();
const Command& benchCommand();

// A control mesh read from an OBJ file and validated (throws far::Error naming the problem).
struct LoadedMesh {
    far::ObjData obj;
    far::Mesh mesh;
};
LoadedMesh loadMesh(const std::string& path);

// Errors of the refinement rules name vertices and faces but not the file: this puts the mesh's
// file name in front ("cube.obj: vertex 3 ..."), as the OBJ reader does for its own messages.
[[noreturn]] void rethrowWithMesh(const std::string& path, const far::Error& e);

// The scheme options for this mesh: schemeOptions, and with --fold-guard on (the default) the
// fold guard's blends for its control points (far/fold_guard.h). Warns on stderr about EPs whose
// control net folds with either first-level rule.
far::RefineOptions meshOptions(const ParsedArgs& args, const std::string& path, const LoadedMesh& m);

// One warning line on stderr per EP where --first-level section42 fell back to section3, or was
// blended with it by the fold guard.
void warnFirstLevelFallbacks(const std::string& path, const far::Refiner& refiner);

}  // namespace hnuss::cli
