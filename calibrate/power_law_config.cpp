#include "calibrate/power_law_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <stdexcept>

#include "calibrate/measured_curve.hpp"
#include "experiments/specimen_source.hpp"

namespace aerobpm {

namespace {
// a and b when they are given, not fitted (b > 0: any aerogel's modulus rises with its density).
constexpr std::array<Field<PowerLaw>, 2> kPowerLaw{{
    {{"a", 1.0, -100.0, 100.0, "Eq. 1, ln E = a + b ln rho (E in MPa, rho in kg/m^3): the intercept"},
     &PowerLaw::a},
    {{"b", 1.0, 0.1, 20.0, "Eq. 1: the exponent of the density"}, &PowerLaw::b},
}};
constexpr KeyDoc kData{"data", "path", "(density, modulus) CSV that a and b are fitted to (replaces a and b)"};
}  // namespace

PowerLawConfig read_power_law_config(const ConfigTable& t, const std::string& base) {
  PowerLawConfig c;
  if (t.has(kData.key)) {
    c.data = resolve_path(base, t.string(kData.key));
    const DensityModulusData d = read_density_modulus(c.data);
    const auto [lo, hi] = std::minmax_element(d.density.begin(), d.density.end());
    if (lo != d.density.end()) c.data_densities = {*lo, *hi};
    c.law = fit_power_law(d.density, d.modulus_MPa);
    return c;
  }
  t.read(kPowerLaw, c.law);
  return c;
}

std::vector<KeyRow> power_law_key_rows() {
  std::vector<KeyRow> rows = key_rows(kPowerLaw, PowerLaw{});
  rows.push_back(key_row(kData, "none: a and b"));
  return rows;
}

std::string describe_power_law(const PowerLawConfig& c) {
  if (c.data.empty()) return fmt::format("ln E = {:.4f} + {:.4f} ln rho (given)", c.law.a, c.law.b);
  return fmt::format("ln E = {:.4f} (+- {:.4f}) + {:.4f} (+- {:.4f}) ln rho, fitted to {} points of {}, R^2 = {:.4f}",
                     c.law.a, c.law.se_a, c.law.b, c.law.se_b, c.law.points, c.data, c.law.r2);
}

double density_from_curve(const std::string& path) {
  const auto d = read_measured_curve(path, RequiredBranches::loading).number(std::string(kAerogelDensity.key));
  if (d && !(*d >= kAerogelDensity.min && *d <= kAerogelDensity.max))
    throw std::invalid_argument(fmt::format("{}: header density_kg_m3 = {} is outside the valid range [{}, {}]", path,
                                            *d, kAerogelDensity.min, kAerogelDensity.max));
  return d ? *d : 0.0;
}

}  // namespace aerobpm
