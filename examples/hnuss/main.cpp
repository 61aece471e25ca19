// `hnuss`: command-line tool for Hybrid Non-Uniform Subdivision Surfaces (README,
// "The hnuss tool"; `hnuss --help`). Exit status: 0 success; 1 the input or the computation failed
// (one line "hnuss: MESSAGE" on stderr); 2 bad usage or a command not implemented yet.
#include <cstdio>
#include <exception>
#include <iostream>
#include <new>
#include <string>
#include <vector>

#include "commands.h"
#include "far/error.h"
#include "far/refiner.h"
#include "options.h"

namespace hnuss::cli {

namespace {

const std::vector<const Command*>& allCommands() {
    static const std::vector<const Command*> c = {&infoCommand(),  &refineCommand(),
                                                  &evalCommand(),  &limitCommand(),
                                                  &stencilsCommand(), &benchCommand()};
    return c;
}

const Command* findCommand(const std::string& name) {
    for (const Command* c : allCommands())
        if (c->name == name) return c;
    return nullptr;
}

std::string usage() {
    std::string s =
        "hnuss: Hybrid Non-Uniform Subdivision Surfaces\n"
        "\n"
        "usage: hnuss COMMAND [ARGS] [SCHEME FLAGS]\n"
        "       hnuss COMMAND --help      help on one command\n"
        "       hnuss --help | help [COMMAND]\n"
        "\n"
        "commands:\n";
    for (const Command* c : allCommands()) {
        s += "  hnuss " + c->name + " " + c->synopsis + "\n      " + c->summary +
             (c->run ? "" : " (not implemented yet)") + "\n";
    }
    s += "\nscheme flags (every command):\n" + schemeFlagsHelp();
    s += "\nLevels: 0 is the control mesh; level 1 is the hybrid step followed by the first split;\n"
         "level k >= 2 is one more split of level k-1 (maximum " +
         std::to_string(far::Refiner::kMaxLevel) +
         ").\n"
         "Exit status: 0 success, 1 the input or the computation failed, 2 bad usage or a\n"
         "command that is not implemented yet; errors are one line on stderr.\n";
    return s;
}

std::string commandHelp(const Command& c) {
    std::string s = "usage: hnuss " + c.name + " " + c.synopsis + "\n\n" + c.summary +
                    (c.run ? "" : " (not implemented yet)") + "\n";
    if (!c.details.empty()) s += "\n" + c.details + "\n";
    if (!c.flags.empty()) s += "\nflags:\n" + flagsHelp(c.flags);
    s += "\nscheme flags:\n" + schemeFlagsHelp();
    return s;
}

void printLine(std::ostream& out, const std::string& message) {
    // One line: a message with a newline in it would break "one line on stderr".
    std::string m = message;
    for (char& ch : m)
        if (ch == '\n' || ch == '\r') ch = ' ';
    out << "hnuss: " << m << std::endl;
}

int run(const std::vector<std::string>& argv) {
    if (argv.empty()) throw UsageError("missing command (see 'hnuss --help')");
    const std::string& name = argv[0];
    if (name == "--help" || name == "-h") {
        std::cout << usage();
        return kExitOk;
    }
    if (name == "help") {
        if (argv.size() == 1) {
            std::cout << usage();
            return kExitOk;
        }
        if (argv.size() > 2) throw UsageError("help: expected at most one COMMAND");
        const Command* c = findCommand(argv[1]);
        if (!c) throw UsageError("help: unknown command " + quoted(argv[1]) + " (see 'hnuss --help')");
        std::cout << commandHelp(*c);
        return kExitOk;
    }
    const Command* c = findCommand(name);
    if (!c) {
        if (!name.empty() && name[0] == '-')
            throw UsageError("unknown flag " + quoted(name) + " before the command (see 'hnuss --help')");
        throw UsageError("unknown command " + quoted(name) + " (see 'hnuss --help')");
    }
    std::vector<std::string> rest(argv.begin() + 1, argv.end());
    if (!c->run) {
        for (const auto& a : rest) {
            if (a == "--") break;
            if (a == "--help" || a == "-h") {
                std::cout << commandHelp(*c);
                return kExitOk;
            }
        }
        printLine(std::cerr, "'" + c->name + "' is not implemented yet");
        return kExitUsage;
    }
    ParsedArgs args = parseArgs(c->name, rest, c->flags);
    if (args.help) {
        std::cout << commandHelp(*c);
        return kExitOk;
    }
    return c->run(args);
}

}  // namespace

}  // namespace hnuss::cli

int main(int argc, char** argv) {
    using namespace hnuss::cli;
    std::vector<std::string> args;
    try {
        for (int i = 1; i < argc; ++i) args.emplace_back(argv[i]);
        int status = run(args);
        std::cout.flush();
        if (!std::cout) {
            printLine(std::cerr, "error writing to standard output");
            return kExitError;
        }
        return status;
    } catch (const UsageError& e) {
        printLine(std::cerr, e.what());
        return kExitUsage;
    } catch (const hnuss::far::Error& e) {
        printLine(std::cerr, e.what());
        return kExitError;
    } catch (const std::bad_alloc&) {
        printLine(std::cerr, "out of memory");
        return kExitError;
    } catch (const std::exception& e) {
        printLine(std::cerr, e.what());
        return kExitError;
    } catch (...) {
        printLine(std::cerr, "unknown error");
        return kExitError;
    }
}
