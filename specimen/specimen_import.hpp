#pragma once
// Specimens from other tools (docs/import_export.md): plain CSV files (particles: id, x, y, z, radius; bonds: the
// two particle ids, optionally radius and length0) or a LAMMPS data file (an atom style with a diameter: sphere,
// bpm/sphere, or hybrid with one of them; its Bonds), turned into an aerobpm specimen: the material from a
// specimen config's [material], a bond's missing radius and length computed as the generator does (radius
// min(r_b, r_i, r_j) with the config's coarse-grained r_b, L0 the centre distance), the statistics of the
// generator, and the provenance (the source files and their SHA-256).
//
// Every error names the file and the line: a malformed line, a non-finite coordinate, a non-finite or
// non-positive radius, a length beyond the limits (radii in [1e-12, 1e3] m, coordinates within 1e6 m), an unknown
// or duplicate id, a bond to a missing particle, a self-bond, a duplicate bond (a-b twice, or a-b and b-a), a
// non-positive bond length, two particles that overlap by more than the tolerance (found with a cell grid, O(N)).
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/params.hpp"
#include "kernel/vec3.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

struct ImportOptions {
  double length_unit = 1.0;         // metres per length unit of the files (1e-6: micrometres)
  double density_unit = 1.0;        // kg/m^3 per density unit of a LAMMPS file (1000: g/cm^3)
  double overlap_tolerance = 1e-6;  // largest overlap r_i + r_j - d accepted, relative to min(r_i, r_j)
  std::string atom_style;           // LAMMPS: the style of the Atoms section when its comment does not name it
                                    // fully (e.g. "hybrid bond sphere"); it wins over the comment when given
  bool bonds_by_distance = false;   // no bonds in the files: bond every pair closer than the config's distance
};
// The declared ranges of the numeric options (checked by option_value, named by the command line's options).
Fields<ImportOptions> import_option_params();

// What the files hold, before the checks that span lines: per particle its id, centre and radius (SI, the length
// unit applied) and its line; per bond the two ids, optionally radius and L0 (SI; NaN where not given), its line.
struct ImportedPacking {
  std::string format;  // "csv" or "lammps-data"
  std::string particle_file, bond_file;
  std::string particle_sha256, bond_sha256;  // of the bytes read
  std::string atom_style;  // LAMMPS: the style the atoms were read as
  std::vector<std::int64_t> id;
  std::vector<Vec3> position;
  std::vector<double> radius;
  std::vector<double> density;  // kg/m^3 (LAMMPS; empty for CSV)
  std::vector<std::size_t> line;
  std::vector<std::int64_t> bond_a, bond_b;
  std::vector<double> bond_radius, bond_length0;
  std::vector<std::size_t> bond_line;
};

// CSV: '#' comment lines and blank lines are skipped, the first other line is the header naming the columns (any
// order): particles id, x, y, z, radius; bonds id1, id2 and optionally radius, length0. bonds_csv may be empty
// (no bonds file). Throws std::runtime_error "file:line: what".
ImportedPacking read_csv_packing(const std::string& particles_csv, const std::string& bonds_csv,
                                 const ImportOptions& options);
// LAMMPS data file: the header (counts, box), then the sections Atoms, Bonds, and Masses, Velocities, coefficient,
// Angles, Dihedrals, Impropers (skipped). Atom lines may end with three image flags; non-zero flags unwrap the
// position by the box lengths of an orthogonal box.
ImportedPacking read_lammps_data(const std::string& path, const ImportOptions& options);

struct ImportResult {
  Specimen specimen;
  std::vector<std::string> warnings;  // e.g. particles outside the config's cylinder, densities that differ
};

// The cross-line checks, then the specimen: particles in ascending id order, bonds sorted by (first, second) with
// first < second, the config's material (spec.material) and bond radius; spec.particle_radius becomes the mean
// radius and spec.particle_count the count; stats as the generator computes them over the config's cylinder, with
// max_residual_overlap the largest overlap found (of the smaller radius) and no packing iterations. config_text
// is stored as the specimen's config, sources with their checksums in its provenance.
ImportResult build_imported_specimen(const ImportedPacking& packing, const GeneratorSpec& config,
                                     const std::string& config_text, const ImportOptions& options);

// Reads the sources, builds the specimen and records the provenance (config_path and the SHA-256 of each file).
ImportResult import_csv_specimen(const std::string& particles_csv, const std::string& bonds_csv,
                                 const std::string& config_path, const ImportOptions& options);
ImportResult import_lammps_specimen(const std::string& data_file, const std::string& config_path,
                                    const ImportOptions& options);

// Human-readable statistics of an imported specimen (the generator's, without the packing's).
std::string format_import_stats(const Specimen& specimen);

}  // namespace aerobpm
