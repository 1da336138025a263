#pragma once
// A specimen: the bonded-particle structure of a cylindrical sample (docs/model.md section 2), with the parameters
// and seed that generated it and its statistics. Material values are filled from SpecimenMaterial.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "kernel/bonds.hpp"
#include "kernel/params.hpp"
#include "kernel/particles.hpp"

namespace aerobpm {

// Cylinder the specimen fills. Axis along z (vertical, compression) or x (horizontal, bending); the base centre
// is the origin: z in [0, length] (vertical) or x in [0, length] (horizontal). The config gives the diameter.
struct CylinderShape {
  double diameter = 12.2 * units::mm;
  double length = 27.8 * units::mm;
  bool horizontal = false;
  double radius() const { return 0.5 * diameter; }
};

struct SpecimenMaterial {
  double particle_density = 147.0;     // kg/m^3: aerogel density / packing fraction of the spheres
  double particle_youngs = 100.0 * units::MPa;
  double particle_poisson = 0.2;
  double bond_youngs = 100.0 * units::MPa;
  double bond_poisson = 0.2;
};

// All lengths are the effective ones (already coarse-grained, see coarse_grain() in generator.hpp).
// The defaults are the full-scale compression specimen of the paper's Table 1.
struct GeneratorSpec {
  CylinderShape shape;
  double particle_radius = 152.5 * units::um;  // final radius after the shrink
  double bond_radius = 122.5 * units::um;      // a bond gets min(r_b, r_i, r_j)
  double bond_distance = 366.5 * units::um;    // centre-distance threshold for a bond
  double packing_fraction = 0.4525;    // final (after the shrink); sets the particle count
  std::size_t particle_count = 0;      // if > 0 it overrides packing_fraction
  double packing_fraction_initial = 0.58;  // during the force-biased stage (sets the inflated radius)
  double overlap_tolerance = 1e-3;     // largest relative overlap (of the inflated radius) left after packing
  int max_iterations = 20000;
  double relaxation = 1.0;             // fraction of the summed half-overlap shifts applied per iteration
  double momentum = 0.9;               // fraction of its previous shift a particle repeats (heavy ball)
  double coarse_graining = 1.0;        // s: radii and distances multiplied by s relative to full scale
  std::uint64_t seed = 1;
  SpecimenMaterial material;
};

struct SpecimenStats {
  std::size_t particles = 0, bonds = 0, unbonded_particles = 0;
  double bonds_per_particle = 0.0;     // coordination number 2 * bonds / particles
  double interior_bonds_per_particle = 0.0;  // the same over particles deeper than bond_distance below the surface
  double bond_length_mean = 0.0, bond_length_min = 0.0, bond_length_max = 0.0;  // m
  double packing_fraction_initial = 0.0, packing_fraction_final = 0.0;
  double inflated_radius = 0.0;        // m, radius during the force-biased stage
  double max_residual_overlap = 0.0;   // relative to the inflated radius, at the end of packing
  double min_gap = 0.0;                // m, smallest surface gap between final spheres (> 0: no contacts)
  double boundary_fraction = 0.0;      // particles whose centre is closer than bond_distance to the surface
  int iterations = 0;
  int shakes = 0;                      // random kicks that broke jammed arches during packing
  double seconds = 0.0;                // wall-clock time of generate()
};

// Calls f(name, member) for every field of s, the name with its SI unit (the HDF5 attributes of /stats, the Python
// module's dict).
template <class Stats, class F>
void visit_stats(Stats& s, F&& f) {
  f("particles", s.particles);
  f("bonds", s.bonds);
  f("unbonded_particles", s.unbonded_particles);
  f("bonds_per_particle", s.bonds_per_particle);
  f("interior_bonds_per_particle", s.interior_bonds_per_particle);
  f("bond_length_mean_m", s.bond_length_mean);
  f("bond_length_min_m", s.bond_length_min);
  f("bond_length_max_m", s.bond_length_max);
  f("packing_fraction_initial", s.packing_fraction_initial);
  f("packing_fraction_final", s.packing_fraction_final);
  f("inflated_radius_m", s.inflated_radius);
  f("max_residual_overlap", s.max_residual_overlap);
  f("min_gap_m", s.min_gap);
  f("boundary_fraction", s.boundary_fraction);
  f("iterations", s.iterations);
  f("shakes", s.shakes);
  f("seconds", s.seconds);
}

// Where an imported specimen came from (`aerobpm import`, specimen_import.hpp); empty for a generated one.
struct SourceFile {
  std::string role;    // "particles", "bonds" (CSV) or "lammps-data"
  std::string path;    // as given on the command line
  std::string sha256;  // of the file's bytes, 64 hex digits
};
struct Provenance {
  std::string format;  // "csv" or "lammps-data"; empty: the specimen was generated
  std::vector<SourceFile> sources;
  std::string config_path;  // the specimen config that gave the material (its text is the specimen's config_text)
  std::string atom_style;   // LAMMPS: the style the Atoms section was read as
  double length_unit = 1.0;          // metres per length unit of the sources
  double density_unit = 1.0;         // kg/m^3 per density unit of a LAMMPS file
  double overlap_tolerance = 0.0;    // largest overlap accepted, of the smaller radius of a pair
  bool bonds_by_distance = false;    // the bonds were made from the config's distance, not read
  bool empty() const { return format.empty(); }
};

struct Specimen {
  GeneratorSpec spec;
  SpecimenStats stats;
  std::string version;      // aerobpm version that generated (or imported) it
  std::string config_text;  // the TOML it was generated from (empty when built in code)
  Provenance provenance;    // imported specimens only
  Particles particles;
  Bonds bonds;
};

}  // namespace aerobpm
