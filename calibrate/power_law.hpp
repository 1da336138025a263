#pragma once
// The paper's Eq. 1, ln E = a + b ln rho (E in MPa, rho in kg/m^3), fitted by least squares to (density, modulus)
// pairs, with the standard errors of a and b and R^2 (of ln E).
#include <string>
#include <vector>

namespace aerobpm {

struct PowerLaw {
  double a = -11.25, b = 3.11;  // the paper's values
  double se_a = 0.0, se_b = 0.0, r2 = 0.0;
  std::size_t points = 0;
  double modulus_MPa(double density) const;
  // E(rho_new) / E(rho_ref) = (rho_new / rho_ref)^b
  double ratio(double density, double reference_density) const;
};

struct DensityModulusData {
  std::vector<double> density, modulus_MPa;
  std::vector<std::string> group;  // e.g. the concentration column, when present
};

// CSV with a header naming density_kg_m3 and youngs_modulus_MPa (other columns are kept as the group label when
// named concentration_g_L); '#' comment lines. Errors name the file and the line.
DensityModulusData read_density_modulus(const std::string& path);
DensityModulusData parse_density_modulus(const std::string& text, const std::string& source);

// Needs at least 3 points with distinct densities.
PowerLaw fit_power_law(const std::vector<double>& density, const std::vector<double>& modulus_MPa);

}  // namespace aerobpm
