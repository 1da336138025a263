#pragma once
// Normal-force laws of the solid bond (docs/model.md section 3). Only the normal force is elasto-plastic; the beam's tangential force,
// bending and torsion are elastic (bond_forces.hpp). Every law is a small struct that holds its coefficients (SI)
// and has the same interface:
//   name, fields                      the law's name in configs, and its coefficients' declarations
//   stress(law, c, E, status, c_max)  compressive stress [Pa] (> 0 compression) at compressive strain c = -eps,
//                                     updating the law state
//   energy(law, c, E, status, c_max)  stored (recoverable) elastic energy per unit bond volume A L0 [J/m^3]
//   stiffness_ratio(law, status)      stiffest branch reachable from this state, in units of k_n (time step)
// A new law is such a struct plus its entry in BondLaw below: lookup by name, the config tables, --help,
// fitted.toml and the dispatch to the force loops all follow from that list.
#include <algorithm>
#include <array>
#include <cmath>
#include <string_view>
#include <variant>
#include <vector>

#include "kernel/bonds.hpp"
#include "kernel/params.hpp"

namespace aerobpm {

// Linear elastic in tension and compression; no state.
struct LinearElasticLaw {
  static constexpr std::string_view name = "linear_elastic";
  static constexpr std::array<Field<LinearElasticLaw>, 0> fields{};
  static constexpr std::string_view unloading_field = {};
  static double stress(const LinearElasticLaw&, double c, double e, BondStatus&, double&) { return e * c; }
  static double energy(const LinearElasticLaw&, double c, double e, BondStatus, double) { return 0.5 * e * c * c; }
  static double stiffness_ratio(const LinearElasticLaw&, BondStatus) { return 1.0; }
  bool operator==(const LinearElasticLaw&) const = default;
};

namespace detail {
// The paper's elasto-plastic normal law for a bond whose compressive yield strain is eps_y.
// Intact: elastic up to eps_y, then the path-independent softening branch of slope beta*E; collapse when that
// stress reaches zero, at c = eps_y (1 - 1/beta). Collapsed: no compression, interlocking tension
// alpha*E*(c_max - c) below the largest compression reached.
inline double aerogel_stress(double c, double e, double eps_y, double beta, double alpha, BondStatus& status,
                             double& c_max) {
  c_max = std::max(c_max, c);
  if (status == BondStatus::intact) {
    if (c <= eps_y) return e * c;
    const double s = e * (eps_y + beta * (c - eps_y));
    if (s > 0.0) return s;
    status = BondStatus::collapsed;
  }
  return -alpha * e * (c_max - c);
}

inline double aerogel_energy(double c, double e, double eps_y, double beta, double alpha, BondStatus status,
                             double c_max) {
  if (status == BondStatus::collapsed) {
    const double t = std::max(0.0, c_max - c);
    return 0.5 * alpha * e * t * t;
  }
  if (c <= eps_y) return 0.5 * e * c * c;
  const double u = c - eps_y;
  return e * (0.5 * eps_y * eps_y + eps_y * u + 0.5 * beta * u * u);
}

inline double aerogel_stiffness_ratio(double beta, double alpha, BondStatus status) {
  return status == BondStatus::collapsed ? alpha : std::max(1.0, -beta);
}
}  // namespace detail

// The paper's law: yield at a compressive strain (the default).
struct AerogelLaw {
  double eps_y = 0.0352;  // the paper's values
  double beta = -0.3;
  double alpha = 30.0;
  static constexpr std::string_view name = "aerogel";
  static constexpr std::array<Field<AerogelLaw>, 3> fields{{
      {{"yield_strain", 1.0, 1e-6, 1.0, "compressive yield strain eps_y (paper: 0.0352)"}, &AerogelLaw::eps_y},
      {{"softening_ratio", 1.0, -100.0, -1e-6, "softening stiffness ratio beta < 0 (paper: -0.3)"}, &AerogelLaw::beta},
      {{"interlocking_ratio", 1.0, 1e-6, 1e4, "interlocking tension stiffness ratio alpha (paper: 30)"},
       &AerogelLaw::alpha},
  }};
  // Acts only on collapsed bonds pulled back from their largest compression: mostly in the unloading.
  static constexpr std::string_view unloading_field = "interlocking_ratio";
  static double stress(const AerogelLaw& k, double c, double e, BondStatus& s, double& c_max) {
    return detail::aerogel_stress(c, e, k.eps_y, k.beta, k.alpha, s, c_max);
  }
  static double energy(const AerogelLaw& k, double c, double e, BondStatus s, double c_max) {
    return detail::aerogel_energy(c, e, k.eps_y, k.beta, k.alpha, s, c_max);
  }
  static double stiffness_ratio(const AerogelLaw& k, BondStatus s) {
    return detail::aerogel_stiffness_ratio(k.beta, k.alpha, s);
  }
  bool operator==(const AerogelLaw&) const = default;
};

// Beyond the paper: yield at a compressive stress sigma_y, i.e. a per-bond yield strain sigma_y / E.
struct AerogelStressYieldLaw {
  double sigma_y = 2.0 * units::MPa;
  double beta = -0.3;
  double alpha = 30.0;
  static constexpr std::string_view name = "aerogel_stress_yield";
  static constexpr std::array<Field<AerogelStressYieldLaw>, 3> fields{{
      {{"yield_stress_MPa", units::MPa, 1e-9, 1e6, "compressive yield stress sigma_y of a bond"},
       &AerogelStressYieldLaw::sigma_y},
      {{"softening_ratio", 1.0, -100.0, -1e-6, "softening stiffness ratio beta < 0"}, &AerogelStressYieldLaw::beta},
      {{"interlocking_ratio", 1.0, 1e-6, 1e4, "interlocking tension stiffness ratio alpha"},
       &AerogelStressYieldLaw::alpha},
  }};
  // Acts only on collapsed bonds pulled back from their largest compression: mostly in the unloading.
  static constexpr std::string_view unloading_field = "interlocking_ratio";
  static double stress(const AerogelStressYieldLaw& k, double c, double e, BondStatus& s, double& c_max) {
    return detail::aerogel_stress(c, e, k.sigma_y / e, k.beta, k.alpha, s, c_max);
  }
  static double energy(const AerogelStressYieldLaw& k, double c, double e, BondStatus s, double c_max) {
    return detail::aerogel_energy(c, e, k.sigma_y / e, k.beta, k.alpha, s, c_max);
  }
  static double stiffness_ratio(const AerogelStressYieldLaw& k, BondStatus s) {
    return detail::aerogel_stiffness_ratio(k.beta, k.alpha, s);
  }
  bool operator==(const AerogelStressYieldLaw&) const = default;
};

// The registry: every law, the first one the default. A scene's law is one of them, with its coefficients.
using BondLaw = std::variant<AerogelLaw, AerogelStressYieldLaw, LinearElasticLaw>;

// Calls f(Law{}) for every registered law, in registry order.
template <class F>
void for_each_bond_law(F&& f) {
  [&]<class... Law>(std::variant<Law...>*) { (f(Law{}), ...); }(static_cast<BondLaw*>(nullptr));
}

// Each bond status's stiffest reachable branch in units of k_n (intact, collapsed, broken): the weights of the
// time step's bound (time_step.hpp).
inline std::array<double, 3> status_stiffness_ratios(const BondLaw& law) {
  return std::visit(
      [](const auto& l) {
        using Law = std::decay_t<decltype(l)>;
        return std::array<double, 3>{Law::stiffness_ratio(l, BondStatus::intact),
                                     Law::stiffness_ratio(l, BondStatus::collapsed), 0.0};
      },
      law);
}

std::string_view bond_law_name(const BondLaw& law);
// The registered names, in registry order.
std::vector<std::string_view> bond_law_names();
// The law of that name with its default coefficients; throws std::invalid_argument listing the known names.
BondLaw bond_law_named(std::string_view name);

// The law's coefficients as a vector, by field index (the calibration's parameters): count, declaration, SI value.
std::size_t parameter_count(const BondLaw& law);
const ParamSpec& parameter_spec(const BondLaw& law, std::size_t k);
double parameter(const BondLaw& law, std::size_t k);
void set_parameter(BondLaw& law, std::size_t k, double si);
// Whether field k acts only where collapsed bonds are pulled back (the unloading, mostly): the calibration fits
// the others to the loading branch first (calibration.hpp).
bool acts_in_unloading(const BondLaw& law, std::size_t k);

}  // namespace aerobpm
