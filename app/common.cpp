#include "app/common.hpp"

#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <vector>

#include "experiments/model.hpp"

namespace aerobpm::cli {

std::string experiment_keys_help(const std::string& experiment_keys) {
  return "Config tables and keys (units in the names):\n\n[specimen] config = \"<generator config>\", seeds = [..] "
         "(or files = [\"specimen.h5\", ..])\n[output] directory, measured_curve\n\n" +
         experiment_keys + "\n" + describe_model_keys();
}

std::string unknown_command(const CLI::App& app, int argc, char** argv) {
  if (argc < 2 || argv[1][0] == '-') return {};
  std::vector<std::string> known;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->get_name() == argv[1]) return {};
    known.push_back(sub->get_name());
  }
  return fmt::format("unknown command '{}' (the commands: {}; aerobpm --help describes them)", argv[1],
                     fmt::join(known, ", "));
}

}  // namespace aerobpm::cli
