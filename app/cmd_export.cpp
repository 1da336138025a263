// aerobpm export INPUT.h5 [--csv PARTICLES BONDS] [--lammps FILE]: a specimen, or the final state of a result,
// in the layouts `aerobpm import` reads (experiments/export_job.hpp, docs/import_export.md).
#include <CLI/CLI.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "experiments/export_job.hpp"
#include "specimen/specimen_import.hpp"

namespace aerobpm::cli {

namespace {
struct ExportCommandOptions {
  ExportJob job;
  std::vector<std::string> csv;
  std::optional<double> length_unit, density_unit;
};

void run_export(ExportCommandOptions o) {
  if (!o.csv.empty()) o.job.particles_csv = o.csv[0], o.job.bonds_csv = o.csv[1];
  if (o.length_unit)
    o.job.options.length_unit = option_value(declared(import_option_params(), "length_unit_m"), *o.length_unit,
                                             "--length-unit");
  if (o.density_unit)
    o.job.options.density_unit = option_value(declared(import_option_params(), "density_unit_kg_m3"), *o.density_unit,
                                              "--density-unit");
  const ExportJobResult r = run_export_job(o.job);
  for (const std::string& w : r.warnings) spdlog::warn("{}", w);
  spdlog::info("{} of {}: {} particles, {} bonds", r.source, o.job.input, r.particles, r.bonds);
  spdlog::info("wrote {}", fmt::join(r.written, ", "));
}
}  // namespace

void add_export_command(CLI::App& app) {
  auto opt = std::make_shared<ExportCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "export",
      "Export a specimen (from generate or import) or the final state of a result (compress, bend) as CSV files "
      "(particles: id,x,y,z,radius; bonds: id1,id2,radius,length0) and / or a LAMMPS data file (atom style "
      "bpm/sphere, \"hybrid bond sphere\" or sphere; box bounds; Bonds), doubles with 17 significant digits, so "
      "that another tool runs the same packing and `import` reads it back bit for bit.");
  cmd->add_option("INPUT", opt->job.input, "specimen .h5, or a result .h5 of compress / bend")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--csv", opt->csv, "the particles CSV and the bonds CSV to write")->expected(2);
  cmd->add_option("--lammps", opt->job.lammps_data, "the LAMMPS data file to write");
  cmd->add_option("--atom-style", opt->job.options.atom_style, "LAMMPS atom style (default bpm/sphere)")
      ->check(CLI::IsMember(export_atom_styles()));
  cmd->add_option("--specimen", opt->job.specimen, "which specimen's final state of a result file, 1 to N as the run's log counts them (default 1)");
  cmd->add_option("--length-unit", opt->length_unit, "metres per length unit written, e.g. 1e-6 (default 1)");
  cmd->add_option("--density-unit", opt->density_unit, "kg/m^3 per density unit written, e.g. 1000 (default 1)");
  cmd->footer("Layouts and units: docs/import_export.md. The round trip is exact with the default length unit.");
  cmd->callback([opt] { run_export(*opt); });
}

}  // namespace aerobpm::cli
