// aerobpm generate CONFIG -o specimen.h5 [--seed N]: builds a specimen from a TOML config (docs/specimen.md),
// prints its statistics and writes the HDF5 file with an XDMF file beside it.
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "app/commands.hpp"
#include "io/folder_lock.hpp"
#include "io/xdmf.hpp"
#include "specimen/generator.hpp"
#include "specimen/specimen_config.hpp"
#include "specimen/specimen_io.hpp"

namespace aerobpm::cli {

namespace {

struct GenerateOptions {
  std::string config;
  std::string output;
  std::optional<std::string> seed;  // text, checked against the declaration of the config's seed
  bool keys = false;
};

void log_lines(const std::string& text) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) spdlog::info("  {}", line);
}

void run_generate(const GenerateOptions& o) {
  if (o.keys) {
    fmt::print("{}", describe_specimen_config());
    return;
  }
  if (o.config.empty() || o.output.empty())
    throw CLI::RequiredError("CONFIG and --output (give --keys alone to list the config keys)");
  check_writable_folder(o.output);  // fail now, not after the generation
  const FileLock lock(o.output, "aerobpm generate " + o.config);  // a second run into the same file refuses at once
  std::string text;
  GeneratorSpec spec = load_generator_spec(o.config, &text);
  if (o.seed)
    spec.seed = static_cast<std::uint64_t>(option_integer(declared(top_level_params(), "seed"), *o.seed, "--seed"));
  spdlog::info("generating {} (seed {}) ...", o.config, spec.seed);
  Specimen s = generate(spec);
  s.config_text = text;
  log_lines(format_stats(s));
  save_specimen(o.output, s);
  spdlog::info("wrote {} and {}", o.output, xdmf::path_beside(o.output));
}

}  // namespace

void add_generate_command(CLI::App& app) {
  auto opt = std::make_shared<GenerateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "generate",
      "Generate a bonded-particle specimen: force-biased packing of spheres in a cylinder at an inflated radius, "
      "shrink to the particle radius, a bond between every pair closer than the bond distance, Morton order. "
      "Prints the statistics; writes HDF5 (particles, bonds, parameters, seed, version, config) and an XDMF file "
      "beside it for ParaView. Both are written atomically.");
  cmd->add_option("CONFIG", opt->config, "specimen config (TOML), e.g. configs/specimens/full_scale.toml")
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "output HDF5 file (the .xdmf is written beside it)");
  cmd->add_option("--seed", opt->seed, "random seed, an integer >= 0 (overrides the config's seed)");
  cmd->add_flag("--keys", opt->keys, "print the config keys (Markdown table) and exit");
  cmd->footer("Config keys (lengths at full scale; see docs/specimen.md):\n\n" + describe_specimen_config());
  cmd->callback([opt] { run_generate(*opt); });
}

}  // namespace aerobpm::cli
