#include "experiments/wall_materials.hpp"

namespace aerobpm {

void WallMaterials::apply(Wall& wall, bool punch, const ModelSpec& model) const {
  if (walls_of_particle_material) wall.youngs_modulus = model.particle_youngs(), wall.poisson = model.poisson;
  else if (punch) wall.youngs_modulus = punch_youngs, wall.poisson = punch_poisson;
  else wall.youngs_modulus = support_youngs, wall.poisson = support_poisson;
}

void check_wall_materials(const ConfigTable& t, const WallMaterials& m, const SupportKeys& support) {
  if (!m.walls_of_particle_material) return;
  for (const ParamSpec& own : {support.youngs, support.poisson, kPunchYoungsKey, kPunchPoissonKey})
    if (t.has(own.key))
      t.fail(own.key, "give either walls_of_particle_material = true or the walls' own material, not both");
}

}  // namespace aerobpm
