#pragma once
// The one command-line layer of the tools: each declares its options once, in a
// table, and that table both parses the arguments and prints --help, so the help
// lists every option a tool accepts (and nothing it does not).
//
//   --opt value and --opt=value alike; --help (-h) and --version on every tool;
//   an unknown option, a missing value or a bad number is a usage error that names
//   the option (exit status 2, see ExitStatus).
//
// Numbers are read with option_values.h (finite, in range, the option named).

#include <functional>
#include <string>
#include <vector>

#include "common/option_values.h"

namespace thorlx::cli {

/// The exit-status scheme of every tool (README, "Exit status and outputs").
enum ExitStatus : int {
    kDone = 0,      ///< the work is done and its outputs are written
    kFailed = 1,    ///< a run, fit or diagnosis failed (outputs: as they were before)
    kBadInput = 2,  ///< bad usage or input (nothing run, nothing written)
};

class CommandLine {
public:
    /// `tool`: the program's name; `purpose`: one line saying what it does.
    CommandLine(std::string tool, std::string purpose);

    /// A synopsis line after the tool's name, e.g. "SCENARIO [SCENARIO ...] --out DIR [options]";
    /// one per way of calling the tool.
    CommandLine& usage(std::string synopsis);
    /// A switch without a value.
    CommandLine& flag(std::string name, std::string help, std::function<void()> on);
    /// An option with one value, e.g. option("--out", "DIR", "output folder", ...).
    /// `help` says the unit and the default.
    CommandLine& option(std::string name, std::string value_name, std::string help,
                        std::function<void(const std::string&)> on);
    /// An option taking every following argument up to the next option (--measurements DIR [DIR ...]);
    /// it may also be given again.
    CommandLine& list(std::string name, std::string value_name, std::string help,
                      std::function<void(const std::string&)> on);
    /// The arguments that are not options (scenario files, ...).
    CommandLine& positional(std::string value_name, std::string help, std::function<void(const std::string&)> on);

    /// Parses the arguments, calling each option's action in order. Returns false when
    /// it printed --help or --version (the tool then exits 0).
    /// @throws thorlx::Error naming the option for a usage error (exit status 2).
    bool parse(int argc, const char* const* argv) const;
    /// The --help text: synopsis, purpose, every option with its help, notes.
    std::string help() const;
    /// "thorlx-sim (libthorlx 0.1.0)".
    std::string version() const;

    /// Every option the tool accepts, "--name" (tests check --help against it).
    std::vector<std::string> optionNames() const;

private:
    enum class Kind { kFlag, kValue, kList };
    struct Option {
        std::string name, value_name, help;
        Kind kind;
        std::function<void()> on_flag;
        std::function<void(const std::string&)> on_value;
    };
    const Option* find(const std::string& name) const;

    std::string tool_, purpose_;
    std::vector<std::string> usages_;
    std::vector<Option> options_;
    std::string positional_name_, positional_help_;
    std::function<void(const std::string&)> on_positional_;
};

/// Runs a tool's body with the exit-status scheme: an Error before `inputs_read` is set
/// is bad input (2), after it a failure of the work (1); the message goes to stderr
/// prefixed with the tool's name.
int runTool(const std::string& tool, const std::function<int(bool& inputs_read)>& body);

}  // namespace thorlx::cli
