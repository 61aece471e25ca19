#pragma once
// Command-line parsing shared by every `hnuss` command: flags with or without a value
// ("--level 2", "--level=2", "-o out.obj"), positionals, the scheme flags every command accepts
// (--alpha, --first-level, --fold-guard, --memory-budget) and --help. Bad usage throws UsageError (exit status 2).
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "far/refine_options.h"

namespace hnuss::cli {

// Exit statuses.
constexpr int kExitOk = 0;
constexpr int kExitError = 1;  // the input or the computation failed (far::Error, std::exception)
constexpr int kExitUsage = 2;  // bad command line, or a command that is not implemented yet

// Bad command line: unknown command or flag, missing or malformed argument.
class UsageError : public std::runtime_error {
public:
    explicit UsageError(const std::string& message) : std::runtime_error(message) {}
};

// A user-supplied token for a one-line message: in single quotes, printable, bounded length.
std::string quoted(const std::string& token);

// A value of an enum flag: its spelling on the command line and one line of help. Adding a value
// to far::AlphaVariant or far::FirstLevelRule means adding one row to the tables in options.cpp.
template <class E>
struct EnumValue {
    const char* name;
    E value;
    const char* help;
};
const std::vector<EnumValue<far::AlphaVariant>>& alphaValues();
const std::vector<EnumValue<far::FirstLevelRule>>& firstLevelValues();
const char* toString(far::AlphaVariant a);
const char* toString(far::FirstLevelRule r);

// A command-specific flag. `value` names the argument in help ("N", "OUT.obj"); empty for a switch.
struct FlagSpec {
    std::string name;  // "--level", "-o"
    std::string value;
    std::string help;
};

struct ParsedArgs {
    std::string command;
    std::vector<std::string> positional;
    std::map<std::string, std::string> values;  // flags with a value
    std::set<std::string> switches;             // flags without one
    bool help = false;

    bool has(const std::string& flag) const { return switches.count(flag) || values.count(flag); }
    // The value of a flag, or UsageError "COMMAND: missing FLAG VALUE" if it was not given.
    const std::string& required(const std::string& flag, const std::string& valueName) const;
    // A refinement level given with `flag`: required, a non-negative integer <=
    // far::Refiner::kMaxLevel, else UsageError.
    int level(const std::string& flag) const;
    // The single positional MESH.obj (UsageError if missing or if there are more).
    const std::string& meshPath() const;
};

// Parses the arguments after the command name. The scheme flags and --help/-h are accepted by
// every command in addition to `flags`. "--" ends the flags.
ParsedArgs parseArgs(const std::string& command, const std::vector<std::string>& args,
                     const std::vector<FlagSpec>& flags);

// The scheme options from --alpha / --first-level / --memory-budget (defaults where absent).
// The fold guard's per-EP blends need the control points: meshOptions (commands.h) adds them.
far::RefineOptions schemeOptions(const ParsedArgs& args);
// Whether --boundary-interpolation was given (it overrides the file's interpolateboundary tag).
bool boundaryFlagGiven(const ParsedArgs& args);
// Whether --face-varying was given (it overrides the file's "t facevaryinginterpolateboundary" tag).
bool faceVaryingFlagGiven(const ParsedArgs& args);
// --fold-guard on|off (default on).
bool foldGuardEnabled(const ParsedArgs& args);
// --progress: show the progress line even where stderr is not a terminal.
bool progressForced(const ParsedArgs& args);

// Help text: the shared scheme flags, and a command's flags, one per line, indented.
std::string schemeFlagsHelp();
std::string flagsHelp(const std::vector<FlagSpec>& flags);

}  // namespace hnuss::cli
