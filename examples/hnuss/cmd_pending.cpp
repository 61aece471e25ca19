// Commands of the contract that come in later issues: eval, limit, bench. They print their usage
// on --help and otherwise "hnuss: 'X' is not implemented yet" with exit status 2 (main.cpp).
#include "commands.h"

namespace hnuss::cli {

const Command& evalCommand() {
    static const Command c{
        "eval",
        "MESH.obj --at LOCS.txt [--derivs] -o OUT.txt",
        "evaluate the limit surface at face-local (face, u, v) locations",
        "LOCS: one \"face u v\" per line. OUT: one line per location, \"x y z\", or with --derivs\n"
        "\"x y z dux duy duz dvx dvy dvz\", %.17g.",
        {{"--at", "LOCS.txt", "locations, one \"face u v\" per line"},
         {"--derivs", "", "also write the u and v derivatives"},
         {"-o", "OUT.txt", "output file"}},
        nullptr,
    };
    return c;
}

const Command& limitCommand() {
    static const Command c{
        "limit",
        "MESH.obj --tess K -o OUT.obj",
        "tessellate the limit surface, K*K quads with normals per face",
        "Per face (K+1)^2 vertices row-major (v outer, u inner) with vn normals and K*K quads;\n"
        "shared face boundaries coincide.",
        {{"--tess", "K", "quads per face side"}, {"-o", "OUT.obj", "output file"}},
        nullptr,
    };
    return c;
}

const Command& benchCommand() {
    static const Command c{
        "bench", "...", "benchmarks", "", {}, nullptr,
    };
    return c;
}

}  // namespace hnuss::cli
