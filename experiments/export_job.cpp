#include "experiments/export_job.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <stdexcept>

#include "experiments/model.hpp"
#include "experiments/outputs.hpp"
#include "experiments/run_result.hpp"
#include "io/atomic_file.hpp"
#include "io/config.hpp"
#include "io/hdf5_file.hpp"
#include "specimen/specimen_io.hpp"
#include "io/input_error.hpp"

namespace aerobpm {

namespace {
// The final state as a packing: its broken bonds left out; L0 and radius where the file has them; the density of
// the run's [model].
ExportPacking final_state_packing(const std::string& path, std::optional<std::int64_t> number, ExportJobResult& r) {
  const h5::File f = h5::File::open(path);
  std::int64_t held = 0;
  while (f.exists(fmt::format("/final_state/specimen_{}/position", held))) ++held;
  const std::int64_t k = number.value_or(1);
  if (k < 1 || k > held)
    throw std::invalid_argument(fmt::format("--specimen {}: {} holds the final states of {} specimen(s); give 1 to {} "
                                            "(counted from 1, as the run's log counts them)",
                                            k, path, held, held));
  const FinalState s = read_final_state(path, static_cast<std::size_t>(k - 1));
  const std::string kind = f.has_attribute("/", "kind") ? f.string_attribute("/", "kind") : "experiment";
  ExportPacking e;
  e.description = fmt::format("final state of specimen {} of the {} result {}, exported by aerobpm {}", k, kind, path,
                              AEROBPM_VERSION);
  e.position = s.position;
  e.radius = s.radius;
  const bool full = !s.bond_length0.empty() && !s.bond_radius.empty();
  for (std::size_t q = 0; q < s.bond_first.size(); ++q) {
    if (s.bond_status[q] == static_cast<std::uint8_t>(BondStatus::broken)) {
      ++r.broken_left_out;
      continue;
    }
    e.bond_first.push_back(s.bond_first[q]), e.bond_second.push_back(s.bond_second[q]);
    if (full) e.bond_length0.push_back(s.bond_length0[q]), e.bond_radius.push_back(s.bond_radius[q]);
  }
  if (!full)
    r.warnings.push_back(fmt::format("{}: the final state records no bond lengths and radii (a file written before "
                                     "they were stored): the bonds file has only the two ids, and an import computes "
                                     "them from the current positions and its config",
                                     path));
  if (r.broken_left_out > 0)
    r.warnings.push_back(fmt::format("{} broken bond(s) left out", r.broken_left_out));
  const ConfigTable config = ConfigTable::parse(f.read_string("/config"), path + " (/config)");
  e.density = read_model(config).particle_density;
  r.source = fmt::format("final state of specimen {} of the {} result", k, kind);
  return e;
}
// Two outputs at one path would leave only the last one written (the bonds in place of the particles), and an
// output at the input's path would replace what is being read.
void check_distinct_outputs(const ExportJob& job) {
  namespace fs = std::filesystem;
  const std::vector<std::pair<std::string, std::string>> paths = {
      {"the input", job.input}, {"--csv (particles)", job.particles_csv}, {"--csv (bonds)", job.bonds_csv},
      {"--lammps", job.lammps_data}};
  for (std::size_t a = 0; a < paths.size(); ++a)
    for (std::size_t b = a + 1; b < paths.size(); ++b) {
      if (paths[a].second.empty() || paths[b].second.empty()) continue;
      std::error_code ec;
      if (fs::weakly_canonical(paths[a].second, ec) == fs::weakly_canonical(paths[b].second, ec))
        throw std::invalid_argument(fmt::format("{} and {} name the same file {}: give each output a file of its own",
                                                paths[a].first, paths[b].first, paths[b].second));
    }
}
}  // namespace

ExportJobResult run_export_job(const ExportJob& job) {
  if (job.particles_csv.empty() != job.bonds_csv.empty())
    throw std::invalid_argument("--csv needs two files: the particles and the bonds");
  if (job.particles_csv.empty() && job.lammps_data.empty())
    throw std::invalid_argument("nothing to write: give --csv PARTICLES BONDS and / or --lammps FILE");
  check_distinct_outputs(job);
  for (const std::string* out : {&job.particles_csv, &job.bonds_csv, &job.lammps_data})
    if (!out->empty()) check_writable_folder(*out, "the export");
  ExportJobResult r;
  ExportPacking packing;
  const h5::File f = h5::File::open(job.input);
  const std::string format = f.has_attribute("/", "format") ? f.string_attribute("/", "format") : "";
  if (format == "aerobpm-specimen") {
    const Specimen s = load_specimen(job.input);
    if (job.specimen)
      throw std::invalid_argument(fmt::format("--specimen {}: {} is a specimen file, not a result with several",
                                              *job.specimen, job.input));
    packing = export_packing(s, fmt::format("aerobpm specimen {}, exported by aerobpm {}", job.input, AEROBPM_VERSION));
    r.source = "specimen";
  } else if (format == "aerobpm-result") {
    packing = final_state_packing(job.input, job.specimen, r);
  } else {
    throw InputFileError(fmt::format("{}: neither an aerobpm specimen nor a result (attribute format is \"{}\")",
                                         job.input, format));
  }
  r.particles = packing.position.size();
  r.bonds = packing.bond_first.size();
  OutputSet set;  // the CSV pair and the LAMMPS file: all replaced, or none
  if (!job.particles_csv.empty()) {
    set.write(job.particles_csv, particles_csv(packing, job.options));
    set.write(job.bonds_csv, bonds_csv(packing, job.options));
    r.written.push_back(job.particles_csv), r.written.push_back(job.bonds_csv);
  }
  if (!job.lammps_data.empty()) {
    if (job.options.atom_style == "sphere" && r.bonds > 0)
      r.warnings.push_back(fmt::format("{}: atom style sphere has no bonds: the {} bonds are not in the file (create "
                                       "them in LAMMPS, or export bpm/sphere)",
                                       job.lammps_data, r.bonds));
    set.write(job.lammps_data, lammps_data(packing, job.options));
    r.written.push_back(job.lammps_data);
  }
  set.commit();
  return r;
}

}  // namespace aerobpm
