#pragma once
// The materials of an experiment's walls, declared and read once for compression (platform and punch) and bending
// (the two supports and the punch): steel unless given, or the particles' own (the model's particle modulus and
// Poisson ratio) with walls_of_particle_material. An experiment's spec derives from WallMaterials, so that these
// keys bind to members of the spec and stand in its table's declarations beside its own keys.
#include <array>

#include "experiments/model.hpp"
#include "io/config.hpp"
#include "kernel/walls.hpp"

namespace aerobpm {

struct WallMaterials {
  // The walls the specimen rests on (compression's platform, bending's supports), then the punch.
  double support_youngs = kSteelYoungsModulus;
  double support_poisson = kSteelPoisson;
  double punch_youngs = kSteelYoungsModulus;
  double punch_poisson = kSteelPoisson;
  bool walls_of_particle_material = false;

  // Gives `wall` (the punch, or a wall the specimen rests on) its material under `model`.
  void apply(Wall& wall, bool punch, const ModelSpec& model) const;
};

// The declarations of a wall's material keys, default steel (kernel/walls.hpp): Young's modulus in GPa from 1 Pa
// to 10 TPa, Poisson ratio in [-0.99, 0.5].
constexpr ParamSpec wall_youngs_key(std::string_view key, std::string_view meaning) {
  return {key, units::GPa, 1e-9, 1e4, meaning};
}
constexpr ParamSpec wall_poisson_key(std::string_view key, std::string_view meaning) {
  return {key, 1.0, -0.99, 0.5, meaning};
}
// An experiment's keys of the walls the specimen rests on (e.g. platform_youngs_modulus_GPa).
struct SupportKeys {
  ParamSpec youngs, poisson;
};

inline constexpr ParamSpec kPunchYoungsKey =
    wall_youngs_key("punch_youngs_modulus_GPa", "Young's modulus of the punch (default steel)");
inline constexpr ParamSpec kPunchPoissonKey =
    wall_poisson_key("punch_poisson_ratio", "Poisson ratio of the punch (default steel)");
inline constexpr ParamSpec kParticleWallsKey =
    flag("walls_of_particle_material",
         "the walls take the particles' modulus and Poisson ratio ([model]) instead of their own keys");

// The declarations of the walls' keys, for the table of a spec that derives from WallMaterials.
template <class Spec>
constexpr std::array<Field<Spec>, 5> wall_material_fields(const SupportKeys& support) {
  return {{
      {support.youngs, &WallMaterials::support_youngs},
      {support.poisson, &WallMaterials::support_poisson},
      {kPunchYoungsKey, &WallMaterials::punch_youngs},
      {kPunchPoissonKey, &WallMaterials::punch_poisson},
      {kParticleWallsKey, &WallMaterials::walls_of_particle_material},
  }};
}

// Refuses a wall's own material beside walls_of_particle_material = true (t: the experiment's table).
void check_wall_materials(const ConfigTable& t, const WallMaterials& m, const SupportKeys& support);

}  // namespace aerobpm
