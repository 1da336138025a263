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

std::string printable(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size();) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c == '\n' || c == '\t' || (c >= 0x20 && c < 0x7f)) {
      out += s[i++];
      continue;
    }
    const std::size_t n = c >= 0xc2 && c < 0xe0 ? 2 : c >= 0xe0 && c < 0xf0 ? 3 : c >= 0xf0 && c < 0xf5 ? 4 : 0;
    bool character = n > 0 && i + n <= s.size();
    for (std::size_t k = 1; character && k < n; ++k) character = (static_cast<unsigned char>(s[i + k]) & 0xc0) == 0x80;
    if (character) {
      out += s.substr(i, n);
      i += n;
    } else {
      out += fmt::format("\\x{:02x}", c);
      ++i;
    }
  }
  return out;
}

void add_version_flags(CLI::App& app, const std::string& version) {
  app.set_version_flag("--version", version);
  for (CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) sub->set_version_flag("--version", version);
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
