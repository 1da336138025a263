// aerobpm import CONFIG (--csv PARTICLES [BONDS] | --lammps FILE) -o specimen.h5: a specimen from another tool's
// files (specimen/specimen_import.hpp, docs/import_export.md), written as `generate` writes one.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "io/folder_lock.hpp"
#include "io/xdmf.hpp"
#include "specimen/specimen_import.hpp"
#include "specimen/specimen_io.hpp"

namespace aerobpm::cli {

namespace {

struct ImportCommandOptions {
  std::string config;
  std::vector<std::string> csv;
  std::string lammps;
  std::string output;
  std::optional<double> length_unit, density_unit, overlap_tolerance;
  std::string atom_style;
  bool bonds_by_distance = false;
};

void run_import(const ImportCommandOptions& o) {
  if (o.csv.empty() == o.lammps.empty())
    throw CLI::RequiredError("one source: --csv PARTICLES [BONDS] or --lammps FILE");
  check_writable_folder(o.output);  // fail now, not after reading the files
  const FileLock lock(o.output, "aerobpm import " + o.config);  // a second run into the same file refuses at once
  ImportOptions options;
  const auto option = [&](const std::optional<double>& value, const char* key, const char* name, double& out) {
    if (value) out = option_value(declared(import_option_params(), key), *value, name);
  };
  option(o.length_unit, "length_unit_m", "--length-unit", options.length_unit);
  option(o.density_unit, "density_unit_kg_m3", "--density-unit", options.density_unit);
  option(o.overlap_tolerance, "overlap_tolerance", "--overlap-tolerance", options.overlap_tolerance);
  options.atom_style = o.atom_style;
  options.bonds_by_distance = o.bonds_by_distance;
  spdlog::info("importing {} with the material of {} ...", o.lammps.empty() ? o.csv.front() : o.lammps, o.config);
  const ImportResult r = o.lammps.empty()
                             ? import_csv_specimen(o.csv[0], o.csv.size() > 1 ? o.csv[1] : "", o.config, options)
                             : import_lammps_specimen(o.lammps, o.config, options);
  for (const std::string& w : r.warnings) spdlog::warn("{}", w);
  std::istringstream stats(format_import_stats(r.specimen));
  for (std::string line; std::getline(stats, line);) spdlog::info("  {}", line);
  save_specimen(o.output, r.specimen);
  spdlog::info("wrote {} and {}", o.output, xdmf::path_beside(o.output));
}

}  // namespace

void add_import_command(CLI::App& app) {
  auto opt = std::make_shared<ImportCommandOptions>();
  CLI::App* cmd = app.add_subcommand(
      "import",
      "Import a specimen from CSV files (particles: id,x,y,z,radius; bonds: id1,id2[,radius,length0]) or a LAMMPS "
      "data file (atom style sphere, bpm/sphere or hybrid with sphere; Bonds). The material, and a bond's radius "
      "where the files give none, come from the specimen config; a bond's missing length is its centre distance. "
      "Checks ids, bonds, overlaps and numbers (errors name the file and the line); writes the specimen as "
      "`generate` does (HDF5 + XDMF, atomically) with its statistics and the source files' SHA-256.");
  cmd->add_option("CONFIG", opt->config, "specimen config (TOML) giving [material], [bonds] and [cylinder]")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--csv", opt->csv, "the particles CSV, then (optional) the bonds CSV")
      ->expected(1, 2)
      ->check(CLI::ExistingFile);
  cmd->add_option("--lammps", opt->lammps, "a LAMMPS data file")->check(CLI::ExistingFile);
  cmd->add_option("-o,--output", opt->output, "output HDF5 file (the .xdmf is written beside it)")->required();
  cmd->add_option("--length-unit", opt->length_unit,
                  "metres per length unit of the files, e.g. 1e-6 for micrometres (default 1)");
  cmd->add_option("--density-unit", opt->density_unit,
                  "kg/m^3 per density unit of a LAMMPS file, e.g. 1000 for g/cm^3 (default 1)");
  cmd->add_option("--overlap-tolerance", opt->overlap_tolerance,
                  "largest overlap of two particles, as a fraction of the smaller radius (default 1e-6)");
  cmd->add_option("--atom-style", opt->atom_style,
                  "the LAMMPS atom style when the Atoms comment does not name it fully, e.g. \"hybrid bond sphere\"");
  cmd->add_flag("--bonds-by-distance", opt->bonds_by_distance,
                "no bonds in the files: bond every pair closer than the config's [bonds] distance_um, as generate does");
  cmd->footer("Layouts, units and errors: docs/import_export.md.");
  cmd->callback([opt] { run_import(*opt); });
}

}  // namespace aerobpm::cli
