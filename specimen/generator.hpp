#pragma once
// Top level of the specimen generator: spec -> force-biased packing -> shrink -> bonds by distance -> Morton order
// -> statistics. Plain data in and out.
#include <cstddef>
#include <string>

#include "specimen/packing.hpp"
#include "specimen/specimen.hpp"

namespace aerobpm {

// Densest packing of equal spheres (Kepler): no packing fraction can exceed it.
inline constexpr double kDensestPacking = 0.74048;
// Random packings of equal spheres jam near 0.64: the force-biased stage cannot remove the overlaps above it.
inline constexpr double kRandomPackingLimit = 0.64;

// Throws std::invalid_argument with a message naming the quantity, its value and what is possible.
void validate(const GeneratorSpec& spec);

// Number of particles: spec.particle_count if set, else round(packing_fraction * V / (4/3 pi r^3)).
std::size_t particle_count(const GeneratorSpec& spec);
// Peak memory of generate() per particle, measured (1.8 kB at 5,000 and 20,000 particles: packing grid, bond
// candidates, the specimen), rounded up.
inline constexpr double kGeneratorBytesPerParticle = 2048.0;
// Throws std::invalid_argument when the specimen would need more memory than the machine has available now.
void check_memory(const GeneratorSpec& spec);

// Radius of the force-biased stage. The wall holds the final spheres inside the cylinder, so the inflated spheres
// live in a cylinder enlarged by (r_inflated - r); r_inflated solves N 4/3 pi r_inf^3 = phi_initial V_enlarged.
double inflated_radius(const GeneratorSpec& spec);
// The cylinder the inflated spheres of radius r_inf occupy (see above).
CylinderShape enlarged_cylinder(const GeneratorSpec& spec, double r_inf);

// The force-biased stage of the spec: its count, the inflated radius for the pairs, the final radius at the wall.
PackingProblem packing_problem(const GeneratorSpec& spec);

// Coarse graining (docs/specimen.md): the same cylinder and packing fractions with larger particles,
// r = s r_full; the bond radius and the bond distance scale with r, so the structure is self-similar (same bonds
// per particle and relative gaps) except near the surface. s = (N_full / target_particles)^(1/3).
GeneratorSpec coarse_grain(const GeneratorSpec& full, double target_particles);
GeneratorSpec coarse_grain_by_factor(const GeneratorSpec& full, double s);

// Generates the specimen; throws std::runtime_error when the packing does not converge.
Specimen generate(const GeneratorSpec& spec);

// Statistics that depend only on the structure (counts, bond lengths, final packing fraction, gaps, boundary).
SpecimenStats structure_stats(const GeneratorSpec& spec, const Particles& particles, const Bonds& bonds);

// Multi-line human-readable summary of the statistics.
std::string format_stats(const Specimen& specimen);

}  // namespace aerobpm
