#pragma once
// What the commands of the executable share: the key reference of --help.
#include <string>

namespace aerobpm::cli {

// The keys of an experiment config: [specimen], [output], the command's own table(s) and [model] / [solver].
std::string experiment_keys_help(const std::string& experiment_keys);

}  // namespace aerobpm::cli
