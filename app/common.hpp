#pragma once
// What the commands of the executable share: the key reference of --help, the check of the command's name.
#include <string>
#include <string_view>

namespace CLI {
class App;
}

namespace aerobpm::cli {

// When the first argument is neither an option nor one of app's subcommands: the message naming it and the known
// commands (CLI11 itself would only say that a subcommand is required). Empty otherwise.
std::string unknown_command(const CLI::App& app, int argc, char** argv);

// A message as it is shown: bytes that are neither printable ASCII, a line end, a tab nor part of a UTF-8
// character (a binary file read as text) as \xNN, so that they cannot garble the terminal.
std::string printable(std::string_view message);

// --version on every command too ("aerobpm compress --version"), with the text of the main one.
void add_version_flags(CLI::App& app, const std::string& version);

// The keys of an experiment config: [specimen], [output], the command's own table(s) and [model] / [solver].
std::string experiment_keys_help(const std::string& experiment_keys);

}  // namespace aerobpm::cli
