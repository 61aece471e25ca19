// Commands of the contract that come in later issues: bench. It prints its usage on --help and
// otherwise "hnuss: 'X' is not implemented yet" with exit status 2 (main.cpp).
#include "commands.h"

namespace hnuss::cli {

const Command& benchCommand() {
    static const Command c{
        "bench", "...", "benchmarks", "", {}, nullptr,
    };
    return c;
}

}  // namespace hnuss::cli
