// aerobpm curve-from-texture EXPORT... --diameter D --height H -o curve.csv: the measured curve of a material from a
// texture analyser's exports of its replicate samples (calibrate/texture_analyser.hpp, docs/calibration.md).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "calibrate/texture_analyser.hpp"

namespace aerobpm::cli {

namespace {

struct TextureCommandOptions {
  std::vector<std::string> files;
  std::string output;
  double diameter = 0.0, height = 0.0;
  std::optional<double> strain_spacing, trigger_force, negative_force_tolerance, density;
  std::string force_column, travel_column;
  bool loading_only = false;
};

void run_curve_from_texture(const TextureCommandOptions& o) {
  TextureOptions options;
  const auto option = [&](double value, const char* key, const char* name, double& out) {
    out = option_value(declared(texture_option_params(), key), value, name);
  };
  option(o.diameter, "diameter_mm", "--diameter", options.diameter);
  option(o.height, "height_mm", "--height", options.height);
  if (o.strain_spacing) option(*o.strain_spacing, "strain_spacing", "--strain-spacing", options.strain_spacing);
  if (o.trigger_force) option(*o.trigger_force, "trigger_force_N", "--trigger-force", options.trigger_force);
  if (o.negative_force_tolerance)
    option(*o.negative_force_tolerance, "negative_force_tolerance", "--negative-force-tolerance",
           options.negative_force_tolerance);
  if (o.density) option(*o.density, "density_kg_m3", "--density", options.density);
  options.force_column = o.force_column;
  options.travel_column = o.travel_column;
  options.loading_only = o.loading_only;
  const TextureCurveResult r = curve_from_texture(o.files, o.output, options);
  for (const Replicate& x : r.replicates)
    spdlog::info("{}: contact on line {}, turning point on line {} at strain {:.4g}", x.path, x.contact_line,
                 x.turn_line, x.curve.load.strain.back());
  for (const std::string& w : r.curve.warnings) spdlog::warn("{}", w);
  const Curve& c = r.curve.curve;
  spdlog::info("wrote {}: {} replicate(s), loading to strain {:.4g} ({} points){}", o.output, r.replicates.size(),
               c.load.strain.back(), c.load.size(),
               c.unload.empty()
                   ? std::string()
                   : fmt::format(", unloading to {:.4g} ({} points)", c.unload.strain.back(), c.unload.size()));
}

}  // namespace

void add_curve_from_texture_command(CLI::App& app) {
  auto opt = std::make_shared<TextureCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "curve-from-texture",
      "Turn a texture analyser's exports (TA.XT, Instron, Zwick: one CSV per replicate sample, columns of force and "
      "travel) of a compression loaded and unloaded into a measured curve (CSV: strain, stress_MPa, stress_std_MPa, "
      "branch): stress = F / (pi d^2 / 4), strain = travel from the contact / height, each replicate split at its "
      "largest travel, both branches interpolated onto one strain grid over the range all replicates cover, mean and "
      "sample standard deviation per point. Errors name the file and the line; written atomically.");
  cmd->add_option("EXPORTS", opt->files, "the exports, one file per replicate sample of one material")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "the curve CSV to write (e.g. configs/curves/my_material.csv)")
      ->required();
  cmd->add_option("--diameter", opt->diameter, "the samples' diameter in mm")->required();
  cmd->add_option("--height", opt->height, "the samples' height before the test in mm")->required();
  cmd->add_option("--strain-spacing", opt->strain_spacing, "strain step of the curve's grid (default 0.002)");
  cmd->add_option("--trigger-force", opt->trigger_force,
                  "N: the travel's zero is the first row whose force reaches it; earlier rows are dropped (default 0: "
                  "the first row, for an export that starts at the instrument's trigger)");
  cmd->add_option("--negative-force-tolerance", opt->negative_force_tolerance,
                  "a force below -this x the file's largest force is refused (default 0.01)");
  cmd->add_option("--force-column", opt->force_column,
                  "the header's name of the force column, when it is not one of the accepted names");
  cmd->add_option("--travel-column", opt->travel_column,
                  "the header's name of the travel column, when it is not one of the accepted names");
  cmd->add_flag(
      "--loading-only", opt->loading_only,
      "write the loading branch alone (tests without unloading; calibrate with [compression] unload = false)");
  cmd->add_option("--density", opt->density, "the aerogel's density in kg/m^3, written as the curve's density_kg_m3");
  cmd->footer("Columns, units and rules: docs/calibration.md, \"Curves from a texture analyser\".");
  cmd->callback([opt] { run_curve_from_texture(*opt); });
}

}  // namespace aerobpm::cli
