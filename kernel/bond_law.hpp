#pragma once
// Normal-force laws of the solid bond (docs/model.md section 3). Only the normal force is elasto-plastic; the beam's
// tangential force, bending and torsion are elastic (beam_bond.hpp). Every law is a small struct with the same
// interface, so a variant is a new struct plus one line in the registry below:
//   name, params               declaration (config keys, ranges, meaning)
//   Coeffs(ParamValues)         the parameters in SI
//   stress(k, c, E, status, c_max)   compressive stress [Pa] (> 0 compression) at compressive strain c = -eps,
//                                    updating the law state
//   energy(k, c, E, status, c_max)   stored (recoverable) elastic energy per unit bond volume A L0 [J/m^3]
//   stiffness_ratio(k, status)       stiffest branch reachable from this state, in units of k_n (time step)
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <string_view>

#include "kernel/bonds.hpp"
#include "kernel/params.hpp"

namespace aerobpm {

// Linear elastic in tension and compression; no state.
struct LinearElasticLaw {
  static constexpr std::string_view name = "linear_elastic";
  static constexpr std::array<ParamSpec, 0> params{};
  struct Coeffs {
    explicit Coeffs(const ParamValues&) {}
  };
  static double stress(const Coeffs&, double c, double e, BondStatus&, double&) { return e * c; }
  static double energy(const Coeffs&, double c, double e, BondStatus, double) { return 0.5 * e * c * c; }
  static double stiffness_ratio(const Coeffs&, BondStatus) { return 1.0; }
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
  static constexpr std::string_view name = "aerogel";
  static constexpr std::array<ParamSpec, 3> params{{
      {"yield_strain", 1.0, 0.0352, 1e-6, 1.0, "compressive yield strain eps_y (paper: 0.0352)"},
      {"softening_ratio", 1.0, -0.3, -100.0, -1e-6, "softening stiffness ratio beta < 0 (paper: -0.3)"},
      {"interlocking_ratio", 1.0, 30.0, 1e-6, 1e4, "interlocking tension stiffness ratio alpha (paper: 30)"},
  }};
  struct Coeffs {
    double eps_y, beta, alpha;
    explicit Coeffs(const ParamValues& v) : eps_y(v[0]), beta(v[1]), alpha(v[2]) {}
  };
  static double stress(const Coeffs& k, double c, double e, BondStatus& s, double& c_max) {
    return detail::aerogel_stress(c, e, k.eps_y, k.beta, k.alpha, s, c_max);
  }
  static double energy(const Coeffs& k, double c, double e, BondStatus s, double c_max) {
    return detail::aerogel_energy(c, e, k.eps_y, k.beta, k.alpha, s, c_max);
  }
  static double stiffness_ratio(const Coeffs& k, BondStatus s) {
    return detail::aerogel_stiffness_ratio(k.beta, k.alpha, s);
  }
};

// Beyond the paper: yield at a compressive stress sigma_y, i.e. a per-bond yield strain sigma_y / E.
struct AerogelStressYieldLaw {
  static constexpr std::string_view name = "aerogel_stress_yield";
  static constexpr std::array<ParamSpec, 3> params{{
      {"yield_stress_MPa", 1e6, 2.0, 1e-9, 1e6, "compressive yield stress sigma_y of a bond"},
      {"softening_ratio", 1.0, -0.3, -100.0, -1e-6, "softening stiffness ratio beta < 0"},
      {"interlocking_ratio", 1.0, 30.0, 1e-6, 1e4, "interlocking tension stiffness ratio alpha"},
  }};
  struct Coeffs {
    double sigma_y, beta, alpha;
    explicit Coeffs(const ParamValues& v) : sigma_y(v[0]), beta(v[1]), alpha(v[2]) {}
  };
  static double stress(const Coeffs& k, double c, double e, BondStatus& s, double& c_max) {
    return detail::aerogel_stress(c, e, k.sigma_y / e, k.beta, k.alpha, s, c_max);
  }
  static double energy(const Coeffs& k, double c, double e, BondStatus s, double c_max) {
    return detail::aerogel_energy(c, e, k.sigma_y / e, k.beta, k.alpha, s, c_max);
  }
  static double stiffness_ratio(const Coeffs& k, BondStatus s) {
    return detail::aerogel_stiffness_ratio(k.beta, k.alpha, s);
  }
};

// The law a scene uses: which one (by name) and its parameter values in SI.
enum class BondLawKind { linear_elastic, aerogel, aerogel_stress_yield };

struct BondLawChoice {
  BondLawKind kind = BondLawKind::aerogel;
  ParamValues values = default_values(AerogelLaw::params);
};

struct BondLawInfo {
  BondLawKind kind;
  std::string_view name;
  std::span<const ParamSpec> params;
};
// All registered laws, for lookup by name and for documentation.
std::span<const BondLawInfo> bond_laws();
// Throws std::invalid_argument listing the known names when `name` is unknown.
const BondLawInfo& bond_law_info(std::string_view name);
const BondLawInfo& bond_law_info(BondLawKind kind);
BondLawChoice default_bond_law(std::string_view name);

// Calls f(LawType{}) with the law type that `kind` names: the one place a runtime choice becomes a template.
template <class F>
decltype(auto) with_bond_law(BondLawKind kind, F&& f) {
  switch (kind) {
    case BondLawKind::linear_elastic: return f(LinearElasticLaw{});
    case BondLawKind::aerogel: return f(AerogelLaw{});
    case BondLawKind::aerogel_stress_yield: return f(AerogelStressYieldLaw{});
  }
  return f(AerogelLaw{});
}

}  // namespace aerobpm
