#pragma once
// What the commands of the executable share: the key reference of --help, the check of the command's name.
#include <string>

namespace CLI {
class App;
}

namespace aerobpm::cli {

// When the first argument is neither an option nor one of app's subcommands: the message naming it and the known
// commands (CLI11 itself would only say that a subcommand is required). Empty otherwise.
std::string unknown_command(const CLI::App& app, int argc, char** argv);

// The keys of an experiment config: [specimen], [output], the command's own table(s) and [model] / [solver].
std::string experiment_keys_help(const std::string& experiment_keys);

}  // namespace aerobpm::cli
