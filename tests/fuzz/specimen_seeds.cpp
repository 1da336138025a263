// Writes the seed corpus of fuzz_specimen: tiny specimens (a few KB) saved by the project's own writer, so the
// fuzzer starts from files with every group, dataset and attribute the loader reads.
//   specimen_seeds FOLDER   ->  FOLDER/three_particles.h5, FOLDER/one_particle.h5
#include <filesystem>
#include <string>

#include "specimen/specimen_io.hpp"

using namespace aerobpm;

namespace {
Specimen tiny(std::size_t n) {
  Specimen s;
  s.version = AEROBPM_VERSION;
  s.config_text = "seed = 1\n";
  const SpecimenMaterial m;
  const double r = s.spec.particle_radius;
  for (std::size_t i = 0; i < n; ++i)
    s.particles.add(Vec3(2.0 * r * double(i), 0.0, r), r, m.particle_density, m.particle_youngs, m.particle_poisson);
  for (std::uint32_t i = 0; i + 1 < n; ++i) s.bonds.add(i, i + 1, 2.0 * r, s.spec.bond_radius, m.bond_youngs, m.bond_poisson);
  s.stats.particles = n;
  s.stats.bonds = s.bonds.size();
  return s;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  const std::filesystem::path folder = argv[1];
  std::filesystem::create_directories(folder);
  save_specimen((folder / "three_particles.h5").string(), tiny(3));
  save_specimen((folder / "one_particle.h5").string(), tiny(1));
  for (const char* xdmf : {"three_particles.xdmf", "one_particle.xdmf"}) std::filesystem::remove(folder / xdmf);
  return 0;
}
