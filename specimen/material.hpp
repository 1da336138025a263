#pragma once
// Material of a specimen: particle mass and inertia from the density, moduli and Poisson ratios of particles and
// bonds. Experiments re-assign it, e.g. to scale the moduli in calibration step 1 or for another density.
#include "specimen/specimen.hpp"

namespace aerobpm {

// Throws std::invalid_argument naming the offending field when a value is not positive (or a Poisson ratio is
// outside (-1, 0.5)).
void validate(const SpecimenMaterial& m);

// Sets mass = rho 4/3 pi r^3, inertia = 2/5 m r^2, E and nu of every particle and bond, and records m in
// specimen.spec.material. Geometry and bond law state are untouched.
void apply_material(Specimen& specimen, const SpecimenMaterial& m);

}  // namespace aerobpm
